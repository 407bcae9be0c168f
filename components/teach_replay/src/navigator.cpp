#include "exabot/teach_replay/navigator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "exabot/teach_replay/teacher.hpp"

namespace exabot::teach_replay {

const char* to_string(NavigationPhase phase) {
  switch (phase) {
    case NavigationPhase::kIdle: return "idle";
    case NavigationPhase::kTurning: return "turning";
    case NavigationPhase::kFollowing: return "following";
    case NavigationPhase::kFinished: return "finished";
  }
  return "unknown";
}

std::vector<maps::LandmarkSegment> landmark_segments(const maps::TopologicalMap& map) {
  std::vector<maps::LandmarkSegment> segments;
  for (maps::EdgeId id : map.chain()) {
    const auto* segment = std::get_if<maps::LandmarkSegment>(&map.edge(id).kind);
    if (segment == nullptr) {
      throw maps::MapError("edge " + std::to_string(id) + " is a path-following edge, not a landmark segment");
    }
    segments.push_back(*segment);
  }
  return segments;
}

std::vector<maps::LandmarkSegment> landmark_segments(const maps::TopologicalMap& map,
                                                     std::span<const maps::EdgeId> edge_ids,
                                                     double azimuth_offset_rad) {
  if (!std::isfinite(azimuth_offset_rad)) {
    throw std::invalid_argument("azimuth_offset_rad " + std::to_string(azimuth_offset_rad) + " is not finite");
  }
  std::vector<maps::LandmarkSegment> segments;
  if (edge_ids.empty()) {
    segments = landmark_segments(map);
  } else {
    for (std::size_t i = 0; i < edge_ids.size(); ++i) {
      const maps::Edge& edge = map.edge(edge_ids[i]);  // MapError naming an unknown id
      const auto* segment = std::get_if<maps::LandmarkSegment>(&edge.kind);
      if (segment == nullptr) {
        throw maps::MapError("edge " + std::to_string(edge.id) +
                             " is a path-following edge, not a landmark segment (edge_ids[" + std::to_string(i) + "])");
      }
      if (i > 0) {
        const maps::Edge& previous = map.edge(edge_ids[i - 1]);
        if (previous.to != edge.from) {
          throw maps::MapError("edges " + std::to_string(previous.id) + " and " + std::to_string(edge.id) +
                               " are not connected: edge " + std::to_string(previous.id) + " ends at node " +
                               std::to_string(previous.to) + ", edge " + std::to_string(edge.id) +
                               " starts at node " + std::to_string(edge.from));
        }
      }
      segments.push_back(*segment);
    }
  }
  for (auto& s : segments) s.azimuth_rad = wrap_angle_rad(s.azimuth_rad + azimuth_offset_rad);
  return segments;
}

float status_confidence(const ModeEstimate& mode) { return mode.valid ? mode.confidence : 0.0F; }

Navigator::Navigator(const NavigatorConfig& config) : config_(config), replayer_(config.replay) {
  config_.validate();
}

void Navigator::set_motion(const NavigatorConfig& config) {
  config.validate();
  const ReplayConfig replay = config_.replay;
  config_ = config;
  config_.replay = replay;
}

void Navigator::start(std::vector<maps::LandmarkSegment> segments) {
  segments_ = std::move(segments);
  segment_ = segments_.empty() ? -1 : 0;
  phase_ = segments_.empty() ? NavigationPhase::kFinished : NavigationPhase::kTurning;
  last_angular_radps_ = 0.0;
  if (!segments_.empty()) replayer_.set_segment(segments_.front());
}

void Navigator::stop() {
  phase_ = NavigationPhase::kIdle;
  segment_ = -1;
  last_angular_radps_ = 0.0;
}

NavigationOutput Navigator::advance(double odometer_m, double heading_rad) {
  NavigationOutput out;
  if (phase_ == NavigationPhase::kTurning) {
    const auto& segment = segments_[static_cast<std::size_t>(segment_)];
    const double error = wrap_angle_rad(segment.azimuth_rad - heading_rad);
    if (std::abs(error) > config_.turn_tolerance_rad) {
      out.phase = phase_;
      out.segment = segment_;
      out.heading_error_rad = error;
      out.angular_radps = std::clamp(config_.turn_gain_per_s * error, -config_.max_turn_speed_radps,
                                     config_.max_turn_speed_radps);
      return out;
    }
    phase_ = NavigationPhase::kFollowing;  // odometry is "reset" at the segment start
    segment_start_odometer_m_ = odometer_m;
    last_angular_radps_ = 0.0;
  }
  if (phase_ == NavigationPhase::kFollowing) {
    const double distance = odometer_m - segment_start_odometer_m_;
    if (distance >= segments_[static_cast<std::size_t>(segment_)].length_m) {
      if (segment_ + 1 < static_cast<int>(segments_.size())) {
        ++segment_;
        replayer_.set_segment(segments_[static_cast<std::size_t>(segment_)]);
        phase_ = NavigationPhase::kTurning;
        return advance(odometer_m, heading_rad);
      }
      phase_ = NavigationPhase::kFinished;
    } else {
      out.phase = phase_;
      out.segment = segment_;
      out.distance_m = distance;
      out.linear_mps = config_.forward_speed_mps;
      out.angular_radps = last_angular_radps_;
      return out;
    }
  }
  out.phase = phase_;
  out.segment = phase_ == NavigationPhase::kFinished ? static_cast<int>(segments_.size()) - 1 : -1;
  return out;
}

NavigationOutput Navigator::update(double odometer_m, double heading_rad) { return advance(odometer_m, heading_rad); }

NavigationOutput Navigator::update(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& descriptors,
                                   double odometer_m, double heading_rad, std::optional<Clock::time_point> deadline) {
  const FrameChannel channel{&keypoints, &descriptors};
  return update(std::span<const FrameChannel>(&channel, 1), odometer_m, heading_rad, deadline);
}

NavigationOutput Navigator::update(std::span<const FrameChannel> frame, double odometer_m, double heading_rad,
                                   std::optional<Clock::time_point> deadline) {
  NavigationOutput out = advance(odometer_m, heading_rad);
  if (out.phase != NavigationPhase::kFollowing) return out;
  const ReplayResult r = replayer_.process(frame, out.distance_m, deadline);
  // No valid mode: drive straight rather than keep a stale correction (thesis 5.3.5).
  last_angular_radps_ = r.mode.valid ? std::clamp(config_.steering_gain_radps_per_px * r.mode.mode_px,
                                                  -config_.max_angular_speed_radps, config_.max_angular_speed_radps)
                                     : 0.0;
  out.angular_radps = last_angular_radps_;
  out.confidence = status_confidence(r.mode);
  out.replay = r;
  return out;
}

}  // namespace exabot::teach_replay
