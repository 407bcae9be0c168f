// The thesis' protocols: the ranking of detector/descriptor pairs (Tables 6.1/6.2, Fig. 6.18)
// and fully held-out GRIEF with histogram or epipolar voting.
#include <chrono>
#include <iostream>
#include <string>

#include "common.hpp"
#include "protocols.hpp"

namespace exabot::feature_eval {

RunResult run_thesis(const Dataset& ds, const Options& o, const std::string& detector, const std::string& extractor,
                     bool sweep) {
  RunResult r;
  r.detector = detector;
  r.descriptor = extractor;
  r.method = o.method;
  r.features = o.features;
  auto pipeline = make_pipeline(detector, extractor, o.features, o.grief_pairs);
  const int norm = pipeline.extractor(0).norm_type();
  const ScoreOptions so = score_options(o);
  std::cerr << "[" << detector << "+" << extractor << "] " << ds.images.size() << " images, " << ds.comparisons.size()
            << " comparisons\n";
  const auto fs = extract_all(ds, pipeline, &r.ms_per_image, detector + "+" + extractor);
  r.per_location.assign(ds.locations.size(), Tally{});
  score_into(ds, all_comparisons(ds), fs, norm, 0, so, o.threads, r.total, r.per_location);
  if (sweep) {
    const int max_n = 1600;
    auto sweep_pipeline = make_pipeline(detector, extractor, max_n, o.grief_pairs);
    const auto fs_sweep = o.features == max_n ? fs : extract_all(ds, sweep_pipeline, nullptr, "sweep");
    for (int n = 100; n <= max_n; n += 100) {
      Tally t;
      std::vector<Tally> pl(ds.locations.size());
      score_into(ds, all_comparisons(ds), fs_sweep, norm, n, so, o.threads, t, pl);
      r.by_features.emplace_back(n, t.pct(t.correct));
      std::cerr << "  by_features " << n << ": " << t.pct(t.correct) << " % correct\n";
    }
  }
  return r;
}

std::vector<RunResult> run_thesis_all(const Dataset& ds, const Options& o) {
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"star", "brief"}, {"sift", "sift"},  {"usurf", "usurf"},   {"star", "usurf"}, {"brisk", "brisk"},
      {"orb", "orb"},    {"fast", "brief"}, {"star", "brief64"}, {"star", "grief"}};
  std::vector<RunResult> results;
  for (const auto& [d, e] : pairs) results.push_back(run_thesis(ds, o, d, e, false));
  return results;
}

namespace {

// --calibrate-e: e from the fold's training locations only (their ordered comparisons, scored
// with e = 0).
int calibrate_fold_e(const Dataset& ds, const Fold& fold, const std::vector<features::FrameDetection>& detections,
                     features::Extractor& ext, const ScoreOptions& so, const Options& o) {
  const auto train_fs = describe_all(detections, ext, nullptr, [&](int i) { return fold.trains_on_image(ds, i); });
  ScoreOptions e0 = so;
  e0.e = 0;
  std::vector<ComparisonResult> res(fold.train_comparisons.size());
  parallel_for(static_cast<int>(fold.train_comparisons.size()), o.threads, [&](int k) {
    const Comparison& c = ds.comparisons[fold.train_comparisons[k]];
    res[k] = score_comparison(train_fs[c.query], train_fs[c.train], cv::NORM_HAMMING, c.truth_dx_px, 0,
                              ds.images[c.query].gray.size(), e0);
  });
  return calibrate_e(res, o.tolerance_px, o.calibrate_pct / 200.0);
}

}  // namespace

RunResult run_grief_cross_validation(const Dataset& ds, const Options& o) {
  RunResult r;
  r.detector = o.detector;
  r.descriptor = "grief (leave-one-location-out)";
  r.method = o.method;
  r.features = o.features;
  auto pipeline = make_pipeline(o.detector, "brief", o.features);
  double det_ms = 0, ext_ms = 0;
  const auto detections = detect_all(ds, pipeline, &det_ms);
  const auto kps = keypoints_of(detections);
  const ScoreOptions so = score_options(o);
  r.per_location.assign(ds.locations.size(), Tally{});
  for (const Fold& fold : leave_one_location_out(ds)) {
    const int held = fold.held;
    TrainReport rep;
    const auto set = evolve_for_fold(ds, fold, kps, o, o.vote.ratio, rep);
    auto ext = features::make_pair_extractor(set, "grief");
    ScoreOptions fold_so = so;
    if (o.calibrate_pct >= 0.0f) {
      fold_so.e = calibrate_fold_e(ds, fold, detections, *ext, so, o);
      std::cerr << "  calibrated e = " << fold_so.e << " on the training locations\n";
      r.note += ds.locations[held] + ": e=" + std::to_string(fold_so.e) + "; ";
    }
    const auto fs = describe_all(detections, *ext, &ext_ms, [&](int i) { return !fold.trains_on_image(ds, i); });
    Tally t;
    std::vector<Tally> pl(ds.locations.size());
    score_into(ds, fold.test_comparisons, fs, cv::NORM_HAMMING, 0, fold_so, o.threads, t, pl);
    r.total.correct += t.correct;
    r.total.incorrect += t.incorrect;
    r.total.failure += t.failure;
    r.per_location[held] = pl[held];
    std::cerr << "  " << ds.locations[held] << ": " << t.pct(t.correct) << " % correct, " << t.pct(t.incorrect)
              << " % incorrect (fitness " << rep.start_fitness << " -> " << rep.final_fitness << ")\n";
  }
  r.ms_per_image = (det_ms + ext_ms) / std::max<std::size_t>(1, ds.images.size());
  return r;
}

}  // namespace exabot::feature_eval
