// Rendered park frames for the path entrance tests: the simulator core (exabot_sim_core) renders
// params/worlds/park.yaml from poses given relative to its path polylines, with the renderer's
// noise-free path mask as ground truth. Test-only: the path_follower core never links the
// simulator.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

#include "exabot/sim/renderer.hpp"
#include "exabot/sim/world.hpp"

namespace exabot::path_follower::test {

inline const std::string kParkWorld = std::string(EXABOT_SOURCE_DIR) + "/params/worlds/park.yaml";

struct SimFrame {
  cv::Mat bgr;        // CV_8UC3, camera size
  cv::Mat path_mask;  // CV_8UC1, 255 where the pixel sees ground labelled path
};

// A point on a polyline region with the polyline's direction there.
struct PolylinePoint {
  cv::Point2d point_m;
  double heading_rad = 0.0;  // direction of travel along the vertex order, CCW from world x
};

inline double deg_to_rad(double deg) { return deg * M_PI / 180.0; }

// The point `arc_m` metres along `region`'s polyline from its first vertex (closed polylines
// wrap around). Throws std::invalid_argument for a polygon or fewer than two vertices.
inline PolylinePoint along_polyline(const sim::GroundRegion& region, double arc_m) {
  const auto& p = region.points_m;
  if (region.shape != sim::RegionShape::kPolyline || p.size() < 2) {
    throw std::invalid_argument("region '" + region.name + "' is not a polyline of two or more points");
  }
  const std::size_t segments = region.closed ? p.size() : p.size() - 1;
  double length = 0.0;
  for (std::size_t i = 0; i < segments; ++i) length += cv::norm(p[(i + 1) % p.size()] - p[i]);
  double s = region.closed ? std::fmod(std::fmod(arc_m, length) + length, length) : std::clamp(arc_m, 0.0, length);
  for (std::size_t i = 0; i < segments; ++i) {
    const cv::Point2d a = p[i], b = p[(i + 1) % p.size()];
    const double l = cv::norm(b - a);
    if (s <= l || i + 1 == segments) {
      const double t = l > 0.0 ? std::min(s / l, 1.0) : 0.0;
      return {a + t * (b - a), std::atan2(b.y - a.y, b.x - a.x)};
    }
    s -= l;
  }
  return {p.front(), 0.0};
}

// The robot pose `lateral_m` to the left of `at` (negative: right), facing the polyline's
// direction turned by `yaw_offset_deg` (positive: to the left, CCW).
inline sim::Pose2D beside(const PolylinePoint& at, double lateral_m, double yaw_offset_deg) {
  const double h = at.heading_rad;
  return {at.point_m.x - lateral_m * std::sin(h), at.point_m.y + lateral_m * std::cos(h),
          h + deg_to_rad(yaw_offset_deg)};
}

// The park world with the 320x240 camera of the simulated ExaBot (65 deg, 0.4 m, tilt 10 deg).
class Park {
 public:
  explicit Park(cv::Size size = {320, 240}) : renderer_(sim::load_world(kParkWorld), camera(size)) {}

  const sim::GroundRegion& region(const std::string& name) const {
    for (const auto& r : renderer_.world().regions) {
      if (r.name == name) return r;
    }
    throw std::invalid_argument("park.yaml has no region '" + name + "'");
  }

  // The view from `pose` at simulated time `time_s` (light changes, clouds); `frame_index`
  // seeds the camera noise.
  SimFrame render(const sim::Pose2D& pose, double time_s = 0.0, std::uint64_t frame_index = 0) {
    SimFrame f;
    if (renderer_.render(pose, time_s, frame_index, f.bgr, &f.path_mask) != sim::RenderStatus::kOk) {
      throw std::invalid_argument("pose or time not finite");
    }
    return f;
  }

 private:
  static sim::CameraConfig camera(cv::Size size) {
    sim::CameraConfig c;
    c.width_px = size.width;
    c.height_px = size.height;
    return c;
  }
  sim::Renderer renderer_;
};

// Intersection over union of two CV_8UC1 masks (non-zero = set); 0 when both are empty.
inline double mask_iou(const cv::Mat& a, const cv::Mat& b) {
  const int inter = cv::countNonZero(a & b);
  const int uni = cv::countNonZero(a | b);
  return uni > 0 ? static_cast<double>(inter) / uni : 0.0;
}

}  // namespace exabot::path_follower::test
