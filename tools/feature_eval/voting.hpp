// Heading by the teach_replay core's replay (2-D (dx, dy) histogram, windowed peak, soft ratio
// weights, several descriptor channels in one histogram, confidence scores): the query image
// is taught as a one-frame map, the train image is the current frame. Plus the tool's own part:
// a failure threshold on a confidence score, calibrated on training comparisons only (issue 8:
// honest leave-one-location-out).
#pragma once

#include "exabot/teach_replay/config.hpp"
#include "exabot/teach_replay/frame_channel.hpp"
#include "exabot/teach_replay/histogram.hpp"

#include <opencv2/core.hpp>

#include <span>
#include <string>
#include <vector>

namespace exabot::feature_eval {

// feature_eval's voting defaults where they differ from teach_replay::ReplayConfig{} (issue 8's
// measured configuration: soft ratio weights w^0.5, 2-D voting with 20 px cells, the peak chosen
// by its window), set through replay_table() in this one place; the flags and --set come after.
teach_replay::ReplayConfig vote_defaults();

// The grid's "exponent" axis (vote_grid.hpp): 0 = unit weights (vote_weight none), else soft
// ratio weights with that exponent.
void set_weight_exponent(teach_replay::ReplayConfig& c, float exponent);
// The inverse, as the JSON and the table print it: 0 when vote_weight is none.
float weight_exponent_of(const teach_replay::ReplayConfig& c);

struct VoteResult {
  bool ok = false;            // a mode exists
  float estimate_px = 0.0f;   // estimated x_train - x_query (the mode, negated in kNavigator)
  int total_votes = 0, window_votes = 0;
  float total_weight = 0.0f, window_weight = 0.0f;
  float second_weight = 0.0f;  // ModeEstimate::second_weight
  teach_replay::ModeEstimate mode;  // all of it
};

// Which sign the histogram sees. The replayer votes p - u = x_map - x_current.
enum class VoteOrientation {
  // Both images point-reflected, so the votes are x_train - x_query, the truth's sign (the
  // tool's protocol since issue 12; every heading number was measured so).
  kTruthSign,
  // The images as they are: the votes are exactly the navigator's x_query - x_train (the query
  // image is the map), so the histogram, its peak and teach_replay::status_confidence are the
  // navigator's own; estimate_px is the negated mode. The histogram's bin edges are half-open,
  // so a vote on an edge (STAR's integer positions hit them) can fall in the other bin than in
  // kTruthSign: the confidence can differ between the two (issue 13 calibrates in this one).
  kNavigator,
};

// One comparison: query[c] and train[c] are channel c's features of the two images (same
// channel count, 32-byte binary rows). The query image's features become a one-frame segment
// (k = 1, u = v, f = g = 0) replayed by teach_replay::SegmentReplayer on the train image at
// d = 0, so every query feature is matched against the train features (ratio test, weight)
// and all channels vote in one histogram. Throws std::invalid_argument for malformed input.
VoteResult vote(std::span<const teach_replay::FrameChannel> query, std::span<const teach_replay::FrameChannel> train,
                const teach_replay::ReplayConfig& config, VoteOrientation orientation = VoteOrientation::kTruthSign);

// Confidence scores (teach_replay::Confidence; higher = more trustworthy); a comparison is
// accepted when score > threshold.
using teach_replay::Confidence;
using teach_replay::all_confidences;
using teach_replay::parse_confidence;
using teach_replay::confidence_name;
// -1 when !r.ok (never accepted by a threshold >= -1; failure anyway).
inline double confidence(const VoteResult& r, Confidence c) { return teach_replay::confidence_score(r.mode, c); }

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
