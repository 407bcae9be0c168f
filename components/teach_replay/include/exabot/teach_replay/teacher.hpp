#pragma once
// Algorithm 4 of the thesis (learn one segment) and the turn-move teach session around it.
// Per frame, each tracked landmark (oldest first) takes its nearest current feature if it
// passes the ratio test: k += 1, v = position, g = d, and that feature is removed from S.
// Tracks that find no match move to the map L (thesis 5.3.3); the remaining features start
// new tracks (k = 1, u = v = position, f = g = d). At the segment end s = d and L = L u T.

#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "exabot/maps/topological_map.hpp"
#include "exabot/teach_replay/config.hpp"
#include "exabot/teach_replay/frame_channel.hpp"

namespace exabot::teach_replay {

enum class TeachStatus {
  kOk,
  kNotLearning,      // no segment started
  kBadFeatures,      // descriptors not CV_8U x 32 with one row per keypoint
  kDistanceBackwards, // distance decreased more than 1 mm: frame ignored
  kSkipped           // nearer than TeachConfig::keyframe_spacing_m to the last processed frame
};
const char* to_string(TeachStatus status);

struct TeachFrameResult {
  TeachStatus status = TeachStatus::kNotLearning;
  int tracked = 0;      // |T| after the frame
  int continued = 0;    // tracks that matched in this frame
  int started = 0;      // new tracks
  int finished = 0;     // tracks moved to L in this frame
  int map_landmarks = 0;  // |L| so far
};

class SegmentTeacher {
 public:
  explicit SegmentTeacher(const TeachConfig& config = {});  // throws ConfigError

  // Starts a segment; clears T and L. azimuth_rad in [-pi, pi] (wrapped by the caller).
  void start(double azimuth_rad);
  bool learning() const { return learning_; }
  // distance_m: odometric distance from the segment start (non-decreasing).
  TeachFrameResult process(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& descriptors,
                           double distance_m);
  // Ends the segment: s = max(distance_m, last frame's distance), L = L u T, landmarks with
  // k < min_count_to_keep dropped. Throws std::logic_error if no segment was started.
  maps::LandmarkSegment finish(double distance_m);
  // Whether a frame at distance_m would be processed (not kSkipped by keyframe_spacing_m), so a
  // caller can skip extracting features for it. A frame short of the spacing by less than
  // kKeyframeSpacingToleranceM still counts as due: frames taken every `spacing` metres (e.g.
  // distances i * 0.2) must not be skipped for a rounding error of their difference.
  static constexpr double kKeyframeSpacingToleranceM = 1e-6;
  bool keyframe_due(double distance_m) const {
    return !has_keyframe_ ||
           distance_m - keyframe_distance_m_ >= config_.keyframe_spacing_m - kKeyframeSpacingToleranceM;
  }

  std::size_t tracked() const { return tracks_.size(); }
  std::size_t finished_landmarks() const { return finished_.size(); }

 private:
  TeachConfig config_;
  bool learning_ = false;
  double azimuth_rad_ = 0.0;
  double last_distance_m_ = 0.0;
  bool has_keyframe_ = false;         // a frame has been processed in this segment
  double keyframe_distance_m_ = 0.0;  // distance of the last processed frame
  std::vector<maps::Landmark> tracks_;            // T, oldest first
  std::vector<std::uint8_t> track_descriptors_;   // T's descriptors, contiguous copy of e
  std::vector<maps::Landmark> finished_;          // L
  std::vector<std::uint8_t> taken_;               // per-frame: features already used
  std::vector<maps::Landmark> next_tracks_;
  std::vector<std::uint8_t> next_descriptors_;
};

// Algorithm 4 for several descriptor channels of the same frames (our extension; e.g. BRIEF and
// GRIEF descriptors of the same keypoints): one SegmentTeacher per channel, fed the same frames
// and distances; finish() returns channel 0's landmarks in `landmarks` and the others' in
// `extra_channels`, as SegmentReplayer reads them.
class ChannelTeachers {
 public:
  // channels in [1, kMaxChannels]; throws ConfigError.
  explicit ChannelTeachers(const TeachConfig& config = {}, std::size_t channels = 1);
  void start(double azimuth_rad);
  bool learning() const { return teachers_.front().learning(); }
  // frame[c] for every channel (kBadFeatures when fewer are given). Counts are summed over
  // the channels; the status is the first channel's that is not kOk, else kOk.
  TeachFrameResult process(std::span<const FrameChannel> frame, double distance_m);
  maps::LandmarkSegment finish(double distance_m);  // throws std::logic_error when not learning
  bool keyframe_due(double distance_m) const { return teachers_.front().keyframe_due(distance_m); }
  std::size_t channel_count() const { return teachers_.size(); }
  std::size_t tracked() const;  // all channels

 private:
  std::vector<SegmentTeacher> teachers_;
};

enum class TeachCommand { kStartSegment, kEndSegment };

// A whole teach run (thesis 5.3.3): commands from the operator (or teleop) start and end
// segments; the azimuth of a segment is the odometric heading when it starts (odometry is
// reset at the map start, so the replay's odometry frame equals the teach one when the robot
// starts at the same pose); distances are odometer differences from the segment start.
class Mapper {
 public:
  explicit Mapper(const TeachConfig& config = {}, std::string descriptor_type = "star_brief32");
  // One descriptor channel per type (1..kMaxChannels, distinct; maps::TopologicalMap
  // descriptor_types()); throws ConfigError, maps::MapError.
  Mapper(const TeachConfig& config, std::vector<std::string> descriptor_types);

  // kStartSegment while learning ends the current segment first; kEndSegment while not
  // learning is ignored (returns false). Returns true when the command changed the state.
  bool command(TeachCommand command, double odometer_m, double heading_rad);
  TeachFrameResult process(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& descriptors,
                           double odometer_m);  // a one-channel mapper
  // frame[c]: channel c of the frame (descriptor_types()[c]).
  TeachFrameResult process(std::span<const FrameChannel> frame, double odometer_m);
  TeachFrameResult process(const std::vector<features::ChannelFeatures>& frame, double odometer_m) {
    return process(FrameChannels(frame).span(), odometer_m);
  }
  bool learning() const { return teacher_.learning(); }
  bool keyframe_due(double odometer_m) const { return teacher_.keyframe_due(odometer_m - segment_start_odometer_m_); }
  std::size_t tracked() const { return teacher_.tracked(); }
  const maps::TopologicalMap& map() const { return map_; }

 private:
  ChannelTeachers teacher_;
  maps::TopologicalMap map_;
  double segment_start_odometer_m_ = 0.0;
};

// Wraps an angle to (-pi, pi].
double wrap_angle_rad(double angle_rad);

}  // namespace exabot::teach_replay
