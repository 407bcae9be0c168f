// Heading by the teach_replay core's voting (2-D (dx, dy) histogram, windowed peak, soft ratio
// weights) plus a confidence score per comparison and a failure threshold on it that is
// calibrated on training comparisons only (issue 8: honest leave-one-location-out).
#pragma once

#include "exabot/teach_replay/config.hpp"
#include "exabot/teach_replay/histogram.hpp"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace exabot::feature_eval {

struct Vote {
  float dx_px = 0.0f;   // x_train - x_query (the truth's sign convention)
  float dy_px = 0.0f;   // y_train - y_query
  float weight = 1.0f;  // (1 - d1/d2)^exponent, or 1
  float anchor_x_px = 0.0f, anchor_y_px = 0.0f;  // the query feature (for chance votes)
};

struct VotingOptions {
  float ratio = 1.0f;               // accept best < ratio * second (strict); (0, 1]
  float weight_exponent = 0.5f;     // soft ratio weight (1 - d1/d2)^exponent; 0 = unit weights
  float bin_width_px = 20.0f;
  int histogram_bins = 31;
  float vertical_bin_width_px = 20.0f;  // 0 = 1-D voting
  int vertical_bins = 15;
  float mode_window_px = 30.0f;
  bool peak_by_window = true;
  float separation_px = 60.0f;      // the second peak's centre must be farther than this (dx)
  bool subtract_chance_votes = false;  // peaks scored by votes minus expected chance votes
  teach_replay::ReplayConfig replay_config() const;  // the histogram's configuration
};

// For every query row: the two nearest train rows by Hamming distance (32-byte rows, CV_8U);
// a vote when best < ratio * second. kps index the rows (same order, same count).
std::vector<Vote> collect_votes(const std::vector<cv::KeyPoint>& q_kps, const cv::Mat& q_desc,
                                const std::vector<cv::KeyPoint>& t_kps, const cv::Mat& t_desc,
                                const VotingOptions& options);

// Adds the expected chance votes of `votes` (all from one channel, whose train keypoints are
// `train_kps`) to `chance` (teach_replay::ChanceVotes of options.replay_config()).
void add_chance(teach_replay::ChanceVotes& chance, const std::vector<Vote>& votes,
                const std::vector<cv::KeyPoint>& train_kps);

struct VoteResult {
  bool ok = false;            // a mode exists
  float estimate_px = 0.0f;   // the mode: estimated x_train - x_query
  int total_votes = 0, window_votes = 0;
  float total_weight = 0.0f, window_weight = 0.0f;
  float second_weight = 0.0f;  // best window score (weights, minus chance when subtracted) of a
                               // cell whose dx centre is farther than separation_px from the peak
  float chance_weight = 0.0f;  // expected chance weight of the peak window (0 without chance)
};

// The teach_replay DisplacementHistogram's mode and the separated second peak. With
// options.subtract_chance_votes, `chance` must be the ChanceVotes::expected() of these votes
// (add_chance()); throws std::invalid_argument when it is missing.
VoteResult vote(const std::vector<Vote>& votes, const VotingOptions& options,
                const std::vector<float>* chance = nullptr);

// Confidence scores (higher = more trustworthy); a comparison is accepted when score > threshold.
enum class Confidence {
  kShare,        // window_votes / total_votes
  kWeightShare,  // window_weight / total_weight
  kMargin,       // (window_weight - chance_weight) - second_weight (weighted votes)
  kRelMargin,    // 1 - second_weight / (window_weight - chance_weight)
};
const std::vector<Confidence>& all_confidences();
std::string confidence_name(Confidence c);
bool parse_confidence(const std::string& name, Confidence* out);  // false: unknown name
// -1 when !r.ok (never accepted by a threshold >= -1; failure anyway).
double confidence(const VoteResult& r, Confidence c);

struct Calibration {
  double threshold = 0.0;  // accept when score > threshold
  int accepted_correct = 0, accepted_incorrect = 0, n = 0;
};
// Smallest threshold (among -1, which accepts every comparison with a mode, and the given
// scores) such that at most
// max_incorrect_fraction * n of the comparisons would be accepted and incorrect; correct[i]
// says whether comparison i's estimate is within tolerance (an accepted comparison that is
// not correct is incorrect). scores and correct must have the same size.
Calibration calibrate_threshold(const std::vector<double>& scores, const std::vector<char>& correct,
                                double max_incorrect_fraction);

}  // namespace exabot::feature_eval
