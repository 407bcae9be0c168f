// Pieces the protocols share: the frame pipeline over a data set, matching scores, the voting
// options and one comparison's votes, GRIEF evolution for a fold.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dataset.hpp"
#include "exabot/features/frame_pipeline.hpp"
#include "folds.hpp"
#include "grief_training.hpp"
#include "options.hpp"
#include "voting.hpp"

namespace exabot::feature_eval {

// The frame pipeline of the tool: `detector` + one `extractor` channel, `features` detections,
// no CLAHE (the data set's images are equalised once, by with_clahe).
features::FramePipeline make_pipeline(const std::string& detector, const std::string& extractor, int features,
                                      const std::string& grief_pairs = {});

// Every image through pipeline.process(); ms_per_image (when not null) the mean time; progress
// lines "  <what>: features of i/n images" every 20 images.
std::vector<FeatureSet> extract_all(const Dataset& ds, features::FramePipeline& pipeline, double* ms_per_image,
                                    const std::string& what);

// Every image through pipeline.detect(); *ms (when not null) is increased by the time taken.
std::vector<features::FrameDetection> detect_all(const Dataset& ds, features::FramePipeline& pipeline, double* ms);

// The detections described with `extractor` (FramePipeline::describe); only the images for
// which `which(i)` holds when it is given (the others stay empty). *ms increased by the time.
std::vector<FeatureSet> describe_all(const std::vector<features::FrameDetection>& detections,
                                     features::Extractor& extractor, double* ms,
                                     const std::function<bool(int)>& which = {});

// The keypoints of each detection (what evolve_pairs takes).
std::vector<std::vector<cv::KeyPoint>> keypoints_of(const std::vector<features::FrameDetection>& detections);

ScoreOptions score_options(const Options& o);

std::vector<int> all_comparisons(const Dataset& ds);

// Scores comparisons `cmps` (indices into ds.comparisons) on o.threads threads into total and
// per_location (n_features: detections used, <= 0 all).
void score_into(const Dataset& ds, const std::vector<int>& cmps, const std::vector<FeatureSet>& fs, int norm,
                int n_features, const ScoreOptions& so, int threads, Tally& total, std::vector<Tally>& per_location);

// Votes of comparison c: each channel's descriptors (one FeatureSet vector per descriptor), all
// votes in one histogram.
VoteResult vote_comparison(const Comparison& c, const std::vector<const std::vector<FeatureSet>*>& channels,
                           const teach_replay::ReplayConfig& vo,
                           VoteOrientation orientation = VoteOrientation::kTruthSign);

// --two-way: a comparison and its reverse (same images swapped) agree when both have a mode and
// their estimates are opposite within max_px.
bool two_way_consistent(const VoteResult& forward, const VoteResult& backward, float max_px);

// GRIEF pairs evolved from BRIEF's on the fold's training locations for the matching that is
// scored (ratio), o.generations generations, seed 1; progress on stderr.
features::PairSet evolve_for_fold(const Dataset& ds, const Fold& fold, const std::vector<std::vector<cv::KeyPoint>>& kps,
                                  const Options& o, float ratio, TrainReport& report);

}  // namespace exabot::feature_eval
