// --method vote without cross-validation: the teach_replay core's voting on every comparison,
// no confidence threshold (a comparison fails only when there is no mode); nothing is learnt.
// Issue 13: --calibrate-threshold / --threshold-file add the landmark confidence threshold (the
// navigator's own status confidence per comparison, threshold.hpp); every comparison is then
// voted in the navigator's orientation (VoteOrientation::kNavigator), the tallies too.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <optional>
#include <iostream>
#include <stdexcept>

#include "common.hpp"
#include "exabot/teach_replay/navigator.hpp"
#include "protocols.hpp"
#include "report.hpp"

namespace exabot::feature_eval {
namespace {

std::string utc_date() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char b[16];
  std::strftime(b, sizeof b, "%Y-%m-%d", &tm);
  return b;
}

// --threshold-file: the file, refused (usage error naming the parameter) unless it was
// calibrated with this run's navigator configuration.
ThresholdFile read_matching_threshold_file(const Options& o) {
  const ThresholdFile f = read_threshold_file(o.threshold_file);
  const auto configuration = navigator_configuration(o);
  for (const auto& [key, value] : f.configuration) {
    const auto it = std::find_if(configuration.begin(), configuration.end(), [&](const auto& c) { return c.first == key; });
    const std::string here = it == configuration.end() ? std::string("(none)") : it->second;
    if (here != value) {
      throw cli::UsageError("--threshold-file " + o.threshold_file + ": calibrated with " + key + " " + value +
                            ", this run has " + here);
    }
  }
  if (f.configuration.size() != configuration.size()) {
    throw cli::UsageError("--threshold-file " + o.threshold_file + ": its configuration has " +
                          std::to_string(f.configuration.size()) + " parameters, this run " +
                          std::to_string(configuration.size()));
  }
  if (f.tolerance_px != static_cast<double>(o.tolerance_px)) {
    throw cli::UsageError("--threshold-file " + o.threshold_file + ": calibrated with --tolerance-px " +
                          std::to_string(f.tolerance_px) + ", this run has " + std::to_string(o.tolerance_px));
  }
  return f;
}

// --calibrate-threshold: the pre-registered rule on these samples, written to the file.
void calibrate_and_write(const Dataset& ds, const Options& o, const std::vector<ConfidenceSample>& samples,
                         RunResult& r) {
  ThresholdFile f;
  try {
    f.value = threshold_keeping_correct(samples);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("--calibrate-threshold: " + std::string(e.what()) + " in " + ds.name);
  }
  f.rule = keeping_correct_rule();
  f.dataset = ds.name;
  f.dataset_dir = o.dataset.empty() ? o.pairs_dataset : o.dataset;
  f.tolerance_px = o.tolerance_px;
  f.counts = apply_threshold(samples, f.value);
  f.date = utc_date();
  f.command = o.command_line;
  f.configuration = navigator_configuration(o);
  write_threshold_file(o.calibrate_threshold, f);
  std::cerr << "wrote " << o.calibrate_threshold << "\n";
  r.threshold = f.counts;
  r.threshold_origin = "chosen here: " + f.rule;
}

}  // namespace

RunResult run_vote(const Dataset& ds, const Options& o) {
  std::optional<ThresholdFile> given;  // checked before any work
  if (!o.threshold_file.empty()) given = read_matching_threshold_file(o);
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
  // With a threshold flag every comparison is voted exactly as the navigator votes (its sign), so
  // that the confidence is the navigator's; the tallies then come from those votes too.
  const bool threshold = !o.calibrate_threshold.empty() || !o.threshold_file.empty();
  const VoteOrientation orientation = threshold ? VoteOrientation::kNavigator : VoteOrientation::kTruthSign;
  parallel_for(n_cmp, o.threads,
               [&](int k) { votes[k] = vote_comparison(ds.comparisons[k], channels, vo, orientation); });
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
  r.extra["vote"] = {{"two_way_px", json_number(o.two_way_px)},
                     {"orientation", threshold ? "navigator" : "truth_sign"}};
  if (threshold) {
    std::vector<ConfidenceSample> samples(static_cast<std::size_t>(n_cmp));
    for (int k = 0; k < n_cmp; ++k) {
      ConfidenceSample& s = samples[static_cast<std::size_t>(k)];
      s.confidence = teach_replay::status_confidence(votes[k].mode);  // what the navigator publishes
      s.has_mode = votes[k].ok;
      s.correct = votes[k].ok && std::fabs(votes[k].estimate_px - ds.comparisons[k].truth_dx_px) <= o.tolerance_px;
    }
    if (given) {
      r.threshold = apply_threshold(samples, given->value);
      r.threshold_origin = o.threshold_file + ": chosen on " + given->dataset + " (" + given->date + "): " + given->rule;
    } else {
      calibrate_and_write(ds, o, samples, r);
    }
  }
  return r;
}

}  // namespace exabot::feature_eval
