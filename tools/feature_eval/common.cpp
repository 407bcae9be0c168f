#include "common.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <span>

namespace exabot::feature_eval {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// FeatureSet (the tool's matching input) from a pipeline channel.
void take(features::ChannelFeatures& channel, FeatureSet& out) {
  out.kps = std::move(channel.keypoints);
  out.descriptors = channel.descriptors;
  channel.descriptors = cv::Mat();
}

}  // namespace

features::FramePipeline make_pipeline(const std::string& detector, const std::string& extractor, int features,
                                      const std::string& grief_pairs) {
  features::FramePipelineConfig c;
  c.detector = detector;
  c.extractors = {extractor};
  c.max_features = features;
  c.extractor_config.grief_pairs_file = grief_pairs;
  return features::FramePipeline(c);
}

std::vector<FeatureSet> extract_all(const Dataset& ds, features::FramePipeline& pipeline, double* ms_per_image,
                                    const std::string& what) {
  std::vector<FeatureSet> out(ds.images.size());
  double total_ms = 0;
  for (std::size_t i = 0; i < ds.images.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    pipeline.process(ds.images[i].gray);
    take(pipeline.channels()[0], out[i]);
    total_ms += ms_since(t0);
    if ((i + 1) % 20 == 0 || i + 1 == ds.images.size()) {
      std::cerr << "  " << what << ": features of " << (i + 1) << "/" << ds.images.size() << " images\n";
    }
  }
  if (ms_per_image) *ms_per_image = total_ms / std::max<std::size_t>(1, ds.images.size());
  return out;
}

std::vector<features::FrameDetection> detect_all(const Dataset& ds, features::FramePipeline& pipeline, double* ms) {
  std::vector<features::FrameDetection> out(ds.images.size());
  for (std::size_t i = 0; i < ds.images.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    pipeline.detect(ds.images[i].gray, out[i]);
    if (ms) *ms += ms_since(t0);
  }
  return out;
}

std::vector<FeatureSet> describe_all(const std::vector<features::FrameDetection>& detections,
                                     features::Extractor& extractor, double* ms, const std::function<bool(int)>& which) {
  std::vector<FeatureSet> out(detections.size());
  features::ChannelFeatures channel;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    if (which && !which(static_cast<int>(i))) continue;
    const auto t0 = std::chrono::steady_clock::now();
    features::FramePipeline::describe(detections[i], extractor, channel);
    if (ms) *ms += ms_since(t0);
    take(channel, out[i]);
  }
  return out;
}

std::vector<std::vector<cv::KeyPoint>> keypoints_of(const std::vector<features::FrameDetection>& detections) {
  std::vector<std::vector<cv::KeyPoint>> out;
  out.reserve(detections.size());
  for (const auto& d : detections) out.push_back(d.keypoints);
  return out;
}

ScoreOptions score_options(const Options& o) {
  ScoreOptions so;
  so.method = o.method;
  so.tolerance_px = o.tolerance_px;
  so.ratio = o.vote.ratio;
  so.match.cross_check = o.cross_check;
  so.match.max_vertical_difference_px = o.vote.max_vertical_difference_px;
  so.e = o.e;
  so.bin_width_px = static_cast<int>(o.vote.bin_width_px);  // a whole number (check())
  return so;
}

std::vector<int> all_comparisons(const Dataset& ds) {
  std::vector<int> v(ds.comparisons.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int>(i);
  return v;
}

void score_into(const Dataset& ds, const std::vector<int>& cmps, const std::vector<FeatureSet>& fs, int norm,
                int n_features, const ScoreOptions& so, int threads, Tally& total, std::vector<Tally>& per_location) {
  std::vector<Outcome> outcomes(cmps.size());
  parallel_for(static_cast<int>(cmps.size()), threads, [&](int k) {
    const Comparison& c = ds.comparisons[cmps[k]];
    outcomes[k] =
        score_comparison(fs[c.query], fs[c.train], norm, c.truth_dx_px, n_features, ds.images[c.query].gray.size(), so)
            .outcome;
  });
  for (std::size_t k = 0; k < cmps.size(); ++k) {
    total.add(outcomes[k]);
    per_location[ds.comparisons[cmps[k]].location].add(outcomes[k]);
  }
}

VoteResult vote_comparison(const Comparison& c, const std::vector<const std::vector<FeatureSet>*>& channels,
                           const teach_replay::ReplayConfig& vo, VoteOrientation orientation) {
  std::array<teach_replay::FrameChannel, teach_replay::kMaxChannels> query{}, train{};
  const std::size_t n = std::min(channels.size(), teach_replay::kMaxChannels);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& fs = *channels[k];
    query[k] = teach_replay::FrameChannel{&fs[c.query].kps, &fs[c.query].descriptors};
    train[k] = teach_replay::FrameChannel{&fs[c.train].kps, &fs[c.train].descriptors};
  }
  return vote(std::span(query.data(), n), std::span(train.data(), n), vo, orientation);
}

bool two_way_consistent(const VoteResult& forward, const VoteResult& backward, float max_px) {
  return forward.ok && backward.ok && std::fabs(forward.estimate_px + backward.estimate_px) <= max_px;
}

features::PairSet evolve_for_fold(const Dataset& ds, const Fold& fold, const std::vector<std::vector<cv::KeyPoint>>& kps,
                                  const Options& o, float ratio, TrainReport& report) {
  TrainOptions to;
  to.generations = o.generations;
  to.threads = o.threads;
  to.seed = 1;
  to.ratio = ratio;  // evolve for the matching that is scored
  std::cerr << "[cross-validate] evolving without " << ds.locations[fold.held] << "\n";
  return evolve_pairs(ds, training_comparisons(ds, fold.train_locations), kps, features::brief_pairs(32), to, &report,
                      [](int g, double f) {
                        if (g % 25 == 0) std::cerr << "  generation " << g << " fitness " << f << "\n";
                      });
}

}  // namespace exabot::feature_eval
