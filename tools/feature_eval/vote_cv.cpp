// --method vote --cross-validate: leave-one-location-out with the teach_replay voting. Per fold
// (held-out location L) the pair set (grief) is evolved without L, every comparison is voted,
// the confidence kind (auto), its failure threshold and (--config-grid) the voting configuration
// are chosen on the other locations' comparisons only, then L is scored.
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "common.hpp"
#include "exabot/executor/atomic_file.hpp"
#include "protocols.hpp"
#include "report.hpp"
#include "vote_grid.hpp"

namespace exabot::feature_eval {
namespace {

// The scores a threshold is calibrated on: the confidence kinds tried and --two-way's pairing of
// each comparison with its reverse.
class Scorer {
 public:
  Scorer(const Dataset& ds, const Options& o) : ds_(ds), o_(o) {
    Confidence fixed;
    if (o.confidence == "auto") kinds_ = all_confidences();
    else if (parse_confidence(o.confidence, &fixed)) kinds_ = {fixed};
    const int n_cmp = static_cast<int>(ds.comparisons.size());
    reverse_.assign(static_cast<std::size_t>(n_cmp), -1);
    std::map<std::pair<int, int>, int> by_pair;
    for (int k = 0; k < n_cmp; ++k) by_pair[{ds.comparisons[k].query, ds.comparisons[k].train}] = k;
    for (int k = 0; k < n_cmp; ++k) {
      const auto it = by_pair.find({ds.comparisons[k].train, ds.comparisons[k].query});
      if (it != by_pair.end()) reverse_[k] = it->second;
    }
  }
  const std::vector<Confidence>& kinds() const { return kinds_; }
  // The confidence of comparison k, or -2 (below every threshold: failure) when --two-way is on
  // and the reverse comparison (absent, or) does not estimate the opposite shift.
  double score(const std::vector<VoteResult>& v, int k, Confidence kind) const {
    if (o_.two_way_px >= 0.0f) {
      const int rev = reverse_[k];
      if (rev < 0 || !two_way_consistent(v[k], v[rev], o_.two_way_px)) return -2.0;
    }
    return confidence(v[k], kind);
  }
  bool correct(const std::vector<VoteResult>& v, int k) const {
    return v[k].ok && std::fabs(v[k].estimate_px - ds_.comparisons[k].truth_dx_px) <= o_.tolerance_px;
  }

 private:
  const Dataset& ds_;
  const Options& o_;
  std::vector<Confidence> kinds_;
  std::vector<int> reverse_;  // the comparison with query and train swapped; -1 when absent
};

struct Selection {
  std::size_t cand = 0;
  Confidence kind = Confidence::kShare;
  Calibration cal;
};

// The candidate vote set, confidence kind and threshold that keep the most training comparisons
// correct with at most max_incorrect_fraction incorrect (ties: the earlier). per_kind (when not
// null) gets one entry per candidate and kind.
Selection select_on_training(const Scorer& scorer, const Candidates& cands, const std::vector<int>& train_cmps,
                             double max_incorrect_fraction, cli::OrderedJson* per_kind) {
  Selection best;
  best.kind = scorer.kinds().front();
  bool have = false;
  for (std::size_t ci = 0; ci < cands.votes.size(); ++ci) {
    const std::vector<VoteResult>& votes = cands.votes[ci];
    std::vector<char> train_correct;
    for (int k : train_cmps) train_correct.push_back(scorer.correct(votes, k) ? 1 : 0);
    for (const Confidence kind : scorer.kinds()) {
      std::vector<double> scores;
      for (int k : train_cmps) scores.push_back(scorer.score(votes, k, kind));
      const Calibration cal = calibrate_threshold(scores, train_correct, max_incorrect_fraction);
      if (per_kind != nullptr) {
        per_kind->push_back({{"config", cands.names[ci]},
                             {"confidence", confidence_name(kind)},
                             {"threshold", cal.threshold},
                             {"train_correct", cal.accepted_correct},
                             {"train_incorrect", cal.accepted_incorrect}});
      }
      if (!have || cal.accepted_correct > best.cal.accepted_correct) {
        best = Selection{ci, kind, cal};
        have = true;
      }
    }
  }
  return best;
}

struct HeldOut {
  Tally thresholded;  // accepted only above the fold's threshold
  Tally raw;          // every comparison with a mode accepted
};

// The fold's held-out comparisons scored with its selection; --dump lines into `dump`.
HeldOut score_held_out(const Dataset& ds, const Scorer& scorer, const std::vector<VoteResult>& votes, const Fold& fold,
                       const Selection& sel, std::ostringstream* dump) {
  HeldOut h;
  for (int k : fold.test_comparisons) {
    const bool ok = votes[k].ok;
    const bool correct = scorer.correct(votes, k);
    const double score = scorer.score(votes, k, sel.kind);
    const bool accepted = score > sel.cal.threshold;
    if (dump != nullptr) {
      const Comparison& c = ds.comparisons[k];
      *dump << ds.images[c.query].path << ' ' << ds.images[c.train].path << " truth " << c.truth_dx_px << " estimate "
            << (ok ? std::to_string(votes[k].estimate_px) : std::string("none")) << ' ' << confidence_name(sel.kind)
            << ' ' << score << " threshold " << sel.cal.threshold << ' ' << (accepted ? "accepted" : "failure") << ' '
            << (correct ? "correct" : "wrong") << '\n';
    }
    h.raw.add(!ok ? Outcome::kFailure : correct ? Outcome::kCorrect : Outcome::kIncorrect);
    h.thresholded.add(!accepted ? Outcome::kFailure : correct ? Outcome::kCorrect : Outcome::kIncorrect);
  }
  return h;
}

// What a fold's GRIEF channel votes with: the data set, detections and voting options of the
// fold's configuration (as given, or chosen from the grid with BRIEF votes on its training side).
struct GriefFold {
  Candidates votes;
  cli::OrderedJson fitness;
};

GriefFold grief_fold_votes(const Dataset& ds, const Fold& fold, const std::vector<features::FrameDetection>& detections,
                           const std::vector<std::vector<cv::KeyPoint>>& kps, const std::vector<FeatureSet>& brief_fs, const Options& o, const Scorer& scorer,
                           const Candidates& grid, double* ext_ms) {
  Dataset fold_ds_storage;
  const Dataset* fold_ds = &ds;
  std::vector<features::FrameDetection> fold_detections;
  std::vector<std::vector<cv::KeyPoint>> fold_kps_storage;
  const std::vector<std::vector<cv::KeyPoint>>* fold_kps = &kps;
  float ratio = o.vote.ratio;
  teach_replay::ReplayConfig vo = o.vote;
  std::string name = "as given";
  if (o.config_grid) {
    const Selection pick = select_on_training(scorer, grid, fold.train_comparisons, o.max_train_incorrect_pct / 100.0,
                                              nullptr);
    const GridConfig& g = grid.configs[pick.cand];
    fold_ds_storage = with_clahe(ds, g.clahe);
    fold_ds = &fold_ds_storage;
    auto pipeline = make_pipeline(o.detector, "brief", g.features);
    fold_detections = detect_all(fold_ds_storage, pipeline, nullptr);
    fold_kps_storage = keypoints_of(fold_detections);
    fold_kps = &fold_kps_storage;
    ratio = g.ratio;
    vo.ratio = g.ratio;
    vo.vertical_bin_width_px = g.vertical_px;
    set_weight_exponent(vo, g.exponent);
    name = grid.names[pick.cand] + " (chosen with BRIEF on the training locations)";
    std::cerr << "  " << ds.locations[fold.held] << ": " << name << "\n";
  }
  TrainReport rep;
  const auto set = evolve_for_fold(*fold_ds, fold, *fold_kps, o, ratio, rep);
  GriefFold out;
  out.fitness = {rep.start_fitness, rep.final_fitness};
  auto ext = features::make_pair_extractor(set, "grief");
  const auto grief_fs = describe_all(o.config_grid ? fold_detections : detections, *ext, ext_ms);
  std::vector<const std::vector<FeatureSet>*> channels = {&grief_fs};
  if (o.with_brief) channels.push_back(&brief_fs);
  const int n_cmp = static_cast<int>(fold_ds->comparisons.size());
  auto& votes = out.votes.votes.emplace_back(static_cast<std::size_t>(n_cmp));
  out.votes.names.push_back(name);
  parallel_for(n_cmp, o.threads, [&](int k) { votes[k] = vote_comparison(fold_ds->comparisons[k], channels, vo); });
  return out;
}

// One entry of the JSON's "folds": what the fold chose on its training side and its held-out
// tallies (fitness: GRIEF's start and final fitness, null for BRIEF).
cli::OrderedJson fold_json(const std::string& location, const std::string& config, const Selection& sel,
                           const HeldOut& h, const cli::OrderedJson& fitness, cli::OrderedJson per_kind) {
  cli::OrderedJson f{{"location", location},
                     {"config", config},
                     {"confidence", confidence_name(sel.kind)},
                     {"threshold", sel.cal.threshold},
                     {"train_comparisons", sel.cal.n},
                     {"train_correct", sel.cal.accepted_correct},
                     {"train_incorrect", sel.cal.accepted_incorrect},
                     {"held_out_no_threshold", tally_json(h.raw)},
                     {"held_out", tally_json(h.thresholded)}};
  if (!fitness.is_null()) f["fitness"] = fitness;
  f["candidates"] = std::move(per_kind);
  return f;
}

}  // namespace

RunResult run_vote_cross_validation(const Dataset& ds, const Options& o) {
  const bool grief = o.extractor == "grief";
  RunResult r;
  r.detector = o.detector;
  r.descriptor = o.extractor + (o.with_brief && grief ? "+brief" : "") +
                 (grief ? " (leave-one-location-out)" : " (threshold leave-one-location-out)");
  r.method = "vote";
  r.features = o.features;
  const teach_replay::ReplayConfig& vo = o.vote;
  auto pipeline = make_pipeline(o.detector, "brief", o.features);
  double det_ms = 0, ext_ms = 0;
  const auto detections = detect_all(ds, pipeline, &det_ms);
  std::vector<FeatureSet> brief_fs;
  if (!grief || o.with_brief) {
    auto brief = features::make_extractor("brief");
    brief_fs = describe_all(detections, *brief, &ext_ms);
  }
  const Scorer scorer(ds, o);
  const int n_cmp = static_cast<int>(ds.comparisons.size());
  // grief with --config-grid: each fold picks its configuration from BRIEF votes of the grid.
  Candidates grid;
  if (grief && o.config_grid) grid = grid_votes(ds, o);
  std::vector<std::vector<cv::KeyPoint>> kps;
  if (grief) kps = keypoints_of(detections);
  // brief: the same candidates for every fold (the grid's, or the votes as given).
  Candidates shared;
  if (!grief && o.config_grid) {
    shared = grid_votes(ds, o);
  } else if (!grief) {
    const std::vector<const std::vector<FeatureSet>*> channels = {&brief_fs};
    auto& votes = shared.votes.emplace_back(static_cast<std::size_t>(n_cmp));
    parallel_for(n_cmp, o.threads, [&](int k) { votes[k] = vote_comparison(ds.comparisons[k], channels, vo); });
    shared.names.push_back("as given");
  }
  r.per_location.assign(ds.locations.size(), Tally{});
  Tally no_threshold;
  cli::OrderedJson folds = cli::OrderedJson::array();
  std::ostringstream dump;
  for (const Fold& fold : leave_one_location_out(ds)) {
    GriefFold grief_fold;
    if (grief) grief_fold = grief_fold_votes(ds, fold, detections, kps, brief_fs, o, scorer, grid, &ext_ms);
    const Candidates& cands = grief ? grief_fold.votes : shared;
    cli::OrderedJson per_kind = cli::OrderedJson::array();
    const Selection sel =
        select_on_training(scorer, cands, fold.train_comparisons, o.max_train_incorrect_pct / 100.0, &per_kind);
    const HeldOut h =
        score_held_out(ds, scorer, cands.votes[sel.cand], fold, sel, o.dump.empty() ? nullptr : &dump);
    const Tally& t = h.thresholded;
    const std::string& location = ds.locations[fold.held];
    const std::string& config = cands.names[sel.cand];
    r.total.correct += t.correct;
    r.total.incorrect += t.incorrect;
    r.total.failure += t.failure;
    r.per_location[fold.held] = t;
    no_threshold.correct += h.raw.correct;
    no_threshold.incorrect += h.raw.incorrect;
    no_threshold.failure += h.raw.failure;
    r.note += location + ": " + (cands.votes.size() > 1 ? config + ", " : std::string()) + confidence_name(sel.kind) +
              " > " + std::to_string(sel.cal.threshold) + "; ";
    folds.push_back(fold_json(location, config, sel, h, grief_fold.fitness, std::move(per_kind)));
    std::cerr << "  " << location << ": " << config << ", " << confidence_name(sel.kind) << " > "
              << sel.cal.threshold << " (train " << sel.cal.accepted_correct << " correct, "
              << sel.cal.accepted_incorrect << " incorrect of " << sel.cal.n << "); held out " << t.pct(t.correct)
              << " / " << t.pct(t.incorrect) << " / " << t.pct(t.failure) << " %, without threshold "
              << h.raw.pct(h.raw.correct) << " % correct\n";
  }
  r.extra["vote"] = {{"ratio", json_number(vo.ratio)},
                     {"weight_exponent", json_number(weight_exponent_of(vo))},
                     {"bin_width_px", json_number(vo.bin_width_px)},
                     {"vertical_bin_width_px", json_number(vo.vertical_bin_width_px)},
                     {"separation_px", json_number(vo.second_peak_separation_px)},
                     {"clahe", o.clahe},
                     {"clahe_tiles", o.clahe_tiles},
                     {"confidence", o.confidence},
                     {"max_train_incorrect_pct", json_number(o.max_train_incorrect_pct)},
                     {"generations", grief ? o.generations : 0},
                     {"with_brief", o.with_brief},
                     {"two_way_px", json_number(o.two_way_px)},
                     {"config_grid", o.config_grid}};
  r.extra["no_threshold"] = tally_json(no_threshold);
  r.extra["folds"] = std::move(folds);
  r.ms_per_image = (det_ms + ext_ms) / std::max<std::size_t>(1, ds.images.size());
  if (!o.dump.empty()) exabot::write_file_atomically(o.dump, dump.str());
  return r;
}

}  // namespace exabot::feature_eval
