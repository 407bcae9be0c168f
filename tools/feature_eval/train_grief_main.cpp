// exabot_train_grief: evolves BRIEF's comparison pairs (GRIEF) on a grid data set and writes the
// pair set as data (the format of components/features/data/grief_pairs.inc).
#include <algorithm>
#include <cstdint>
#include <iostream>
#include <string>

#include "dataset.hpp"
#include "exabot/cli/cli.hpp"
#include "exabot/features/frame_pipeline.hpp"
#include "folds.hpp"
#include "grief_training.hpp"

namespace {

namespace cli = exabot::cli;
using namespace exabot;
using namespace exabot::feature_eval;

struct Options {
  std::string dataset, out;
  int exclude_location = 0;  // 1-based; 0 = none
  int features = 500;
  std::uint64_t seed = 1;
  float calibrate_pct = 1.0f;
  double clahe = 0.0;
  int clahe_tiles = 8;
  TrainOptions train;
};

void add_flags(cli::App& app, Options& o) {
  auto& r = app.root();
  r.add_option("--dataset", o.dataset, "folder laid out like shared/data/stromovka")->type_name("DIR")->required();
  r.add_option("--out", o.out, "pair set to write (e.g. components/features/data/grief_pairs.inc)")
      ->type_name("FILE")
      ->required();
  cli::add_number(r, "--exclude-location", o.exclude_location, "L",
                  "leave location L (1-based, as in location_L.txt) out of training (default 0: none)")
      ->check(cli::in_range(0, 1000000));
  cli::add_number(r, "--generations", o.train.generations, "G", "fitness evaluations (default 250)")
      ->check(cli::in_range(1, 1000000));
  cli::add_features_flag(r, o.features, "STAR detections per image used in training (default 500)");
  cli::add_seed_flag(r, o.seed, "random seed (default 1)")
      ->check(cli::in_range<std::uint64_t>(0, UINT32_MAX));
  cli::add_number(r, "--ratio", o.train.ratio, "R",
                  "ratio test of the matching to evolve for (default 0.8; 1.0: nearest neighbours without the "
                  "ratio test)")
      ->check(cli::in_range(0.0f, 1.0f));
  cli::add_threads_flag(r, o.train.threads, "worker threads (default 2)");
  cli::add_number(r, "--clahe", o.clahe, "CLIP",
                  "OpenCV CLAHE with this clip limit on every image first, as the vote configuration uses (default "
                  "0 = off)")
      ->check(cli::in_range(0.0, 100.0));
  cli::add_number(r, "--clahe-tiles", o.clahe_tiles, "N", "CLAHE grid N x N (default 8)")->check(cli::in_range(1, 64));
  cli::add_number(r, "--calibrate-e", o.calibrate_pct, "PCT",
                  "also print the histogram margin e that keeps the training comparisons' incorrect rate at most "
                  "PCT/2 % with the evolved set (default 1)")
      ->check(cli::in_range(0.0f, 100.0f));
  app.footer("Exit status: 0 written, 1 failed (data set, training or file error), 2 usage error.");
}

// A STAR pipeline (the data set is equalised once, by with_clahe) with `features` detections.
features::FramePipeline star_pipeline(int features) {
  features::FramePipelineConfig c;
  c.detector = "star";
  c.max_features = features;
  return features::FramePipeline(c);
}

int run(Options o) {
  TrainOptions& to = o.train;
  to.features_per_image = o.features;
  to.seed = static_cast<unsigned>(o.seed);
  to.validate();
  const Dataset ds = with_clahe(load_grid_dataset(o.dataset), o.clahe, o.clahe_tiles);
  const std::vector<int> locs = locations_except(ds, "location " + std::to_string(o.exclude_location));
  auto trained = star_pipeline(o.features);
  std::vector<std::vector<cv::KeyPoint>> kps(ds.images.size());
  features::FrameDetection detection;
  for (std::size_t i = 0; i < ds.images.size(); ++i) {
    trained.detect(ds.images[i].gray, detection);
    kps[i] = std::move(detection.keypoints);
  }
  const auto cmps = training_comparisons(ds, locs);
  std::cerr << "training on " << cmps.size() << " comparisons of " << locs.size() << " locations\n";
  TrainReport rep;
  const auto set = evolve_pairs(ds, cmps, kps, features::brief_pairs(32), to, &rep, [](int g, double f) {
    if (g % 10 == 0) std::cerr << "generation " << g << " fitness " << f << "\n";
  });
  features::save_pair_set(o.out, set);
  // Calibrate e on the training data (all ordered comparisons of the training locations, 1000
  // features as in the evaluation), described with the evolved set.
  auto scored = star_pipeline(1000);
  auto ext = features::make_pair_extractor(set, "grief");
  auto trains = [&](int location) { return std::find(locs.begin(), locs.end(), location) != locs.end(); };
  std::vector<FeatureSet> fs(ds.images.size());
  features::ChannelFeatures channel;
  for (std::size_t i = 0; i < ds.images.size(); ++i) {
    if (!trains(ds.images[i].location)) continue;
    scored.detect(ds.images[i].gray, detection);
    features::FramePipeline::describe(detection, *ext, channel);
    fs[i].kps = std::move(channel.keypoints);
    fs[i].descriptors = channel.descriptors;
    channel.descriptors = cv::Mat();
  }
  std::vector<int> ordered;
  for (int c = 0; c < static_cast<int>(ds.comparisons.size()); ++c) {
    if (trains(ds.comparisons[c].location)) ordered.push_back(c);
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
  std::cout << "calibrated e = " << calibrate_e(res, so.tolerance_px, o.calibrate_pct / 200.0)
            << " (training comparisons, ratio " << to.ratio << ")\n";
  std::cout << "fitness " << rep.start_fitness << " -> " << rep.final_fitness << ", " << rep.accepted
            << " generations accepted; wrote " << o.out << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_train_grief",
               "Evolves the 256 BRIEF comparison pairs on all ordered month pairs of the data set's locations.");
  Options o;
  add_flags(app, o);
  return app.run(argc, argv, [&] { return run(o); });
}
