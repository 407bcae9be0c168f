#pragma once
// Algorithm 5 of the thesis for one frame of one segment: landmarks with f <= d <= g, processed
// by decreasing k, predict their image position by linear interpolation
// p = (d - f) / (g - f) * (v - u) + u (p = u when f == g); each is matched against the current
// features with the ratio test and p_x - u_ax votes in the histogram (thesis 5.3.5).
// Several descriptor channels (our extension; e.g. BRIEF and GRIEF descriptors of the same
// keypoints): a segment holds one landmark list per channel (maps::LandmarkSegment::
// extra_channels), each landmark is matched against the current frame's features of its own
// channel, and all votes go into one histogram. Landmarks of all channels are processed in one
// order, by decreasing k (stable: channel 0 first at equal k), so a deadline cuts all channels
// alike.
// Per frame: no allocation once set_segment() has sized the buffers and the feature count does
// not exceed the largest seen; errors are status values, never exceptions.

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "exabot/maps/topological_map.hpp"
#include "exabot/teach_replay/config.hpp"
#include "exabot/teach_replay/frame_channel.hpp"
#include "exabot/teach_replay/histogram.hpp"

namespace exabot::teach_replay {

using Clock = std::chrono::steady_clock;

enum class ReplayStatus {
  kOk,                  // a mode was estimated
  kNoSegment,           // set_segment() was not called
  kBadFeatures,         // descriptors are not CV_8U with 32 columns and one row per keypoint,
                        // or the frame has fewer channels than the segment
  kNoFeatures,          // no channel has 2 features (no ratio test possible)
  kNoActiveLandmarks,   // no landmark was seen at this distance
  kNoMode,              // landmarks were matched but the histogram window has < min_votes
};
const char* to_string(ReplayStatus status);

// One accepted landmark-feature pair, for the debug overlay and the status.
struct Correspondence {
  std::uint32_t landmark = 0;   // index into its channel's landmark list (as given)
  std::uint32_t feature = 0;    // index into its channel's keypoints of the frame
  std::uint32_t channel = 0;    // descriptor channel (0 = LandmarkSegment::landmarks)
  cv::Point2f predicted_px;     // p
  float difference_px = 0.0F;   // p_x - u_ax
  float weight = 1.0F;          // its histogram weight (ReplayConfig::vote_weight; 1 = thesis)
};

struct ReplayResult {
  ReplayStatus status = ReplayStatus::kNoSegment;
  ModeEstimate mode;
  int active_landmarks = 0;     // |T|: landmarks with f <= d <= g (and k >= min_landmark_count)
  int processed_landmarks = 0;  // how many of T were matched before the deadline
  int matched_landmarks = 0;    // passed the ratio test
  bool cut_short = false;       // the deadline stopped the loop before T was exhausted
  double elapsed_ms = 0.0;      // time spent in process()
};

// The histogram weight of a pair whose nearest / second-nearest Hamming distances are given:
// 1 for VoteWeight::kNone, else see VoteWeight; in [0, 1].
float vote_weight(const ReplayConfig& config, int best_distance, int second_distance);


class SegmentReplayer {
 public:
  explicit SegmentReplayer(const ReplayConfig& config = {});  // throws ConfigError

  // Copies the landmarks of every channel (sorted by decreasing k, stable) into contiguous
  // buffers.
  void set_segment(const maps::LandmarkSegment& segment);
  std::size_t channel_count() const { return channels_; }  // 1 + segment.extra_channels
  bool has_segment() const { return has_segment_; }
  double length_m() const { return length_m_; }
  double azimuth_rad() const { return azimuth_rad_; }
  std::size_t landmark_count() const { return count_.size(); }  // all channels

  // frame[c]: the current frame's features of channel c (at least channel_count() entries;
  // more are ignored). distance_m: odometric distance from the segment start. deadline:
  // optional absolute limit, combined with config.frame_budget_ms (the earlier wins); at least
  // one block of deadline_check_interval landmarks is processed.
  ReplayResult process(std::span<const FrameChannel> frame, double distance_m,
                       std::optional<Clock::time_point> deadline = std::nullopt);
  // The channels of a features::FramePipeline frame.
  ReplayResult process(const std::vector<features::ChannelFeatures>& frame, double distance_m,
                       std::optional<Clock::time_point> deadline = std::nullopt);
  // One channel (a one-channel segment): keypoints[i] <-> descriptors.row(i).
  ReplayResult process(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& descriptors,
                       double distance_m, std::optional<Clock::time_point> deadline = std::nullopt);

  // State of the last process() call.
  const DisplacementHistogram& histogram() const { return histogram_; }
  const std::vector<Correspondence>& correspondences() const { return correspondences_; }
  // Predicted positions p of the landmarks processed in the last frame (matched or not).
  const std::vector<cv::Point2f>& predictions() const { return predictions_; }
  const ReplayConfig& config() const { return config_; }

 private:
  ReplayConfig config_;
  DisplacementHistogram histogram_;
  bool has_segment_ = false;
  double length_m_ = 0.0;
  double azimuth_rad_ = 0.0;
  std::size_t channels_ = 1;
  // Landmarks of all channels in processing order (decreasing k).
  std::vector<std::uint8_t> descriptors_;   // 32 bytes each
  std::vector<std::uint8_t> channel_;       // channel of each landmark
  std::vector<std::uint32_t> count_;
  std::vector<std::uint32_t> original_index_;
  std::vector<cv::Point2f> first_px_, last_px_;
  std::vector<double> first_m_, last_m_;
  // Per-frame scratch.
  std::vector<std::vector<std::uint8_t>> frame_descriptors_;  // per channel, when not contiguous
  std::vector<Correspondence> correspondences_;
  std::vector<cv::Point2f> predictions_;
};

}  // namespace exabot::teach_replay
