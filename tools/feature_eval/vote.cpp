// --method vote without cross-validation: the teach_replay core's voting on every comparison,
// no confidence threshold (a comparison fails only when there is no mode); nothing is learnt.
#include <cmath>

#include "common.hpp"
#include "protocols.hpp"
#include "report.hpp"

namespace exabot::feature_eval {

RunResult run_vote(const Dataset& ds, const Options& o) {
  RunResult r;
  r.detector = o.detector;
  r.descriptor = o.extractor;
  r.method = "vote";
  r.features = o.features;
  const teach_replay::ReplayConfig& vo = o.vote;
  auto pipeline = make_pipeline(o.detector, o.extractor, o.features, o.grief_pairs);
  const auto fs = extract_all(ds, pipeline, &r.ms_per_image, o.detector + "+" + o.extractor);
  const int n_cmp = static_cast<int>(ds.comparisons.size());
  std::vector<VoteResult> votes(static_cast<std::size_t>(n_cmp));
  const std::vector<const std::vector<FeatureSet>*> channels = {&fs};
  parallel_for(n_cmp, o.threads, [&](int k) { votes[k] = vote_comparison(ds.comparisons[k], channels, vo); });
  // --two-way: each comparison is also voted the other way round (train as query); it counts
  // only when that estimate is the opposite shift within two_way_px, else it is a failure.
  std::vector<char> consistent(static_cast<std::size_t>(n_cmp), 1);
  if (o.two_way_px >= 0.0f) {
    parallel_for(n_cmp, o.threads, [&](int k) {
      const Comparison& c = ds.comparisons[k];
      const VoteResult back = vote_comparison(Comparison{c.train, c.query, c.location, -c.truth_dx_px}, channels, vo);
      consistent[k] = two_way_consistent(votes[k], back, o.two_way_px);
    });
  }
  r.per_location.assign(ds.locations.size(), Tally{});
  for (int k = 0; k < n_cmp; ++k) {
    const Comparison& c = ds.comparisons[k];
    const Outcome outcome = !votes[k].ok || !consistent[k]                                 ? Outcome::kFailure
                            : std::fabs(votes[k].estimate_px - c.truth_dx_px) <= o.tolerance_px ? Outcome::kCorrect
                                                                                                 : Outcome::kIncorrect;
    r.total.add(outcome);
    r.per_location[c.location].add(outcome);
  }
  r.extra["vote"] = {{"two_way_px", json_number(o.two_way_px)}};
  return r;
}

}  // namespace exabot::feature_eval
