#pragma once
// The replay of a taught map (thesis 5.3.4): for each segment turn in place to its azimuth by
// odometry, then drive forward steering with omega = c * mode (Algorithm 5) until the odometer
// says the segment length is done; then the next segment.

#include <optional>
#include <span>
#include <vector>

#include "exabot/maps/topological_map.hpp"
#include "exabot/teach_replay/config.hpp"
#include "exabot/teach_replay/replayer.hpp"

namespace exabot::teach_replay {

enum class NavigationPhase { kIdle, kTurning, kFollowing, kFinished };
const char* to_string(NavigationPhase phase);

struct NavigationOutput {
  NavigationPhase phase = NavigationPhase::kIdle;
  int segment = -1;                 // index in the segment list, -1 when idle
  double distance_m = 0.0;          // along the current segment (following)
  double heading_error_rad = 0.0;   // azimuth - heading (turning)
  double linear_mps = 0.0;          // command to publish on cmd_vel
  double angular_radps = 0.0;       // counter-clockwise positive
  std::optional<ReplayResult> replay;  // set when a frame was processed while following
  // status_confidence(replay->mode) when a frame was processed while following, else 0.
  float confidence = 0.0F;
};

// The confidence the landmark_navigator publishes (LandmarkNavStatus::confidence) and the
// hybrid mission compares with landmark_min_confidence (calibrated by exabot_feature_eval
// --calibrate-threshold through this function, params/calibration/landmark_confidence.yaml):
// window votes / all votes of the frame's histogram (ModeEstimate::confidence, in [0, 1]) when
// there is a mode, 0 when there is none (no votes at all, or fewer than min_votes in the window:
// the navigator then drives straight, thesis 5.3.5).
float status_confidence(const ModeEstimate& mode);

// The landmark segments of a map's chain, in order. Throws maps::MapError if the map is not
// a chain or holds a non-landmark edge (the hybrid mission hands those to the path follower).
std::vector<maps::LandmarkSegment> landmark_segments(const maps::TopologicalMap& map);

// Part of a hybrid map (START_REPLAY with edge_ids): the landmark segments of the edges
// `edge_ids`, in that order, each azimuth + azimuth_offset_rad wrapped to (-pi, pi] (the
// mission's offset: odometric heading now minus the heading the map expects here, so the
// taught azimuths are replayed in the current odometry frame). Empty edge_ids: the map's chain
// (as landmark_segments(map)), offset applied too. Throws maps::MapError naming the edge and
// the reason for an unknown edge id, an edge that is not a LandmarkSegment (its kind named),
// and two consecutive edges that are not connected (edge i's `to` != edge i+1's `from`), and
// std::invalid_argument for a non-finite offset.
std::vector<maps::LandmarkSegment> landmark_segments(const maps::TopologicalMap& map,
                                                     std::span<const maps::EdgeId> edge_ids,
                                                     double azimuth_offset_rad);

class Navigator {
 public:
  explicit Navigator(const NavigatorConfig& config = {});  // throws ConfigError

  // Loads the segments and starts turning to the first azimuth on the next update.
  void start(std::vector<maps::LandmarkSegment> segments);
  void stop();  // back to idle, zero command

  // Odometry only (no image this cycle, or while turning): advances the turn and the segment
  // end by odometry; while following keeps the last steering command.
  NavigationOutput update(double odometer_m, double heading_rad);
  // A camera frame: while following runs Algorithm 5 and sets omega = c * mode (zero when no
  // valid mode); otherwise as update(odometer_m, heading_rad).
  // frame[c]: the frame's features of descriptor channel c (as many as the map's segments
  // have: 1 + LandmarkSegment::extra_channels; all votes in one histogram).
  NavigationOutput update(std::span<const FrameChannel> frame, double odometer_m, double heading_rad,
                          std::optional<Clock::time_point> deadline = std::nullopt);
  NavigationOutput update(const std::vector<features::ChannelFeatures>& frame, double odometer_m,
                          double heading_rad, std::optional<Clock::time_point> deadline = std::nullopt) {
    return update(FrameChannels(frame).span(), odometer_m, heading_rad, deadline);
  }
  // One channel: keypoints[i] <-> descriptors.row(i).
  NavigationOutput update(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& descriptors,
                          double odometer_m, double heading_rad,
                          std::optional<Clock::time_point> deadline = std::nullopt);

  // The speeds, gains, limits and turn tolerance of `config` from the next update on (a runtime
  // parameter change; the replay settings stay those of construction). Throws ConfigError for an
  // invalid `config` (nothing changes then).
  void set_motion(const NavigatorConfig& config);

  const SegmentReplayer& replayer() const { return replayer_; }
  NavigationPhase phase() const { return phase_; }

 private:
  NavigationOutput advance(double odometer_m, double heading_rad);
  NavigatorConfig config_;
  SegmentReplayer replayer_;
  std::vector<maps::LandmarkSegment> segments_;
  NavigationPhase phase_ = NavigationPhase::kIdle;
  int segment_ = -1;
  double segment_start_odometer_m_ = 0.0;
  double last_angular_radps_ = 0.0;
};

}  // namespace exabot::teach_replay
