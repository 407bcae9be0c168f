// exabot_train_grief: evolves BRIEF's comparison pairs (GRIEF) on a grid data set and writes the
// pair set as data (the format of components/features/data/grief_pairs.inc).
#include "dataset.hpp"
#include "grief_training.hpp"

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <string>

namespace {
const char* kUsage = R"(usage: exabot_train_grief --dataset DIR --out FILE [options]

Evolves the 256 BRIEF comparison pairs on all ordered month pairs of the data set's locations.
  --dataset DIR        folder laid out like shared/data/stromovka
  --out FILE           pair set to write (e.g. components/features/data/grief_pairs.inc)
  --exclude-location L leave location L (1-based, as in location_L.txt) out of training
  --generations G      fitness evaluations (default 250)
  --features N         STAR detections per image used in training (default 500)
  --seed S             random seed (default 1)
  --ratio R            ratio test of the matching to evolve for (default 0.8; 1.0: nearest
                       neighbours without the ratio test)
  --threads N          worker threads (default 2)
  --clahe CLIP         OpenCV CLAHE with this clip limit on every image first, as the vote
                       configuration uses (default 0 = off); --clahe-tiles N grid (default 8)
  --calibrate-e PCT    also print the histogram margin e that keeps the training comparisons'
                       incorrect rate at most PCT/2 % with the evolved set (default 1)
  --help               this text
)";
[[noreturn]] void usage_error(const std::string& m) {
  std::cerr << "exabot_train_grief: " << m << "\n(see --help)\n";
  std::exit(2);
}
int to_int(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (!end || *end || x < 0 || x > 1000000) usage_error(flag + " '" + v + "': expected a non-negative integer");
  return static_cast<int>(x);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace exabot;
  using namespace exabot::feature_eval;
  std::string dataset, out;
  int exclude = 0, features_n = 500;
  float calibrate_pct = 1.0f;
  double clahe = 0.0;
  int clahe_tiles = 8;
  TrainOptions to;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto need = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(f + " needs a value");
      return argv[++i];
    };
    if (f == "--help" || f == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (f == "--dataset") dataset = need();
    else if (f == "--out") out = need();
    else if (f == "--exclude-location") exclude = to_int(f, need());
    else if (f == "--generations") to.generations = to_int(f, need());
    else if (f == "--features") features_n = to_int(f, need());
    else if (f == "--seed") to.seed = static_cast<unsigned>(to_int(f, need()));
    else if (f == "--threads") to.threads = to_int(f, need());
    else if (f == "--calibrate-e") calibrate_pct = std::strtof(need().c_str(), nullptr);
    else if (f == "--ratio") to.ratio = std::strtof(need().c_str(), nullptr);
    else if (f == "--clahe") {
      const std::string v = need();
      char* end = nullptr;
      clahe = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(clahe >= 0.0 && clahe <= 100.0)) usage_error("--clahe '" + v + "': expected a clip limit in [0, 100]");
    }
    else if (f == "--clahe-tiles") clahe_tiles = std::max(1, to_int(f, need()));
    else usage_error("unknown argument '" + f + "'");
  }
  if (dataset.empty()) usage_error("--dataset DIR is required");
  if (out.empty()) usage_error("--out FILE is required");
  to.features_per_image = features_n;
  try {
    to.validate();
    const Dataset ds = with_clahe(load_grid_dataset(dataset), clahe, clahe_tiles);
    std::vector<int> locs;
    for (int l = 0; l < static_cast<int>(ds.locations.size()); ++l) {
      if (ds.locations[l] != "location " + std::to_string(exclude)) locs.push_back(l);
    }
    auto det = features::make_detector("star");
    std::vector<std::vector<cv::KeyPoint>> kps(ds.images.size());
    for (std::size_t i = 0; i < ds.images.size(); ++i) det->detect(ds.images[i].gray, kps[i], features_n);
    const auto cmps = training_comparisons(ds, locs);
    std::cerr << "training on " << cmps.size() << " comparisons of " << locs.size() << " locations\n";
    TrainReport rep;
    const auto set = evolve_pairs(ds, cmps, kps, features::brief_pairs(32), to, &rep, [](int g, double f) {
      if (g % 10 == 0) std::cerr << "generation " << g << " fitness " << f << "\n";
    });
    features::save_pair_set(out, set);
    // Calibrate e on the training data (all ordered comparisons of the training locations,
    // 1000 features as in the evaluation).
    auto ext = features::make_pair_extractor(set, "grief");
    std::vector<FeatureSet> fs(ds.images.size());
    for (std::size_t i = 0; i < ds.images.size(); ++i) {
      if (std::find(locs.begin(), locs.end(), ds.images[i].location) == locs.end()) continue;
      det->detect(ds.images[i].gray, fs[i].kps, 1000);
      ext->compute(ds.images[i].gray, fs[i].kps, fs[i].descriptors);
    }
    std::vector<int> ordered;
    for (int c = 0; c < static_cast<int>(ds.comparisons.size()); ++c) {
      if (std::find(locs.begin(), locs.end(), ds.comparisons[c].location) != locs.end()) ordered.push_back(c);
    }
    ScoreOptions so;
    so.ratio = to.ratio;
    so.e = 0;
    std::vector<ComparisonResult> res(ordered.size());
    parallel_for(static_cast<int>(ordered.size()), to.threads, [&](int k) {
      const Comparison& c = ds.comparisons[ordered[k]];
      res[k] = score_comparison(fs[c.query], fs[c.train], cv::NORM_HAMMING, c.truth_dx_px, 0,
                                ds.images[c.query].gray.size(), so);
    });
    std::cout << "calibrated e = " << calibrate_e(res, so.tolerance_px, calibrate_pct / 200.0)
              << " (training comparisons, ratio " << to.ratio << ")\n";
    std::cout << "fitness " << rep.start_fitness << " -> " << rep.final_fitness << ", " << rep.accepted
              << " generations accepted; wrote " << out << "\n";
  } catch (const std::exception& e) {
    std::cerr << "exabot_train_grief: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
