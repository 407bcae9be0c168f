// A flat obstacle map for the firmware emulator: circles and line segments (metres, world
// frame), loaded from YAML:
//   obstacles:
//     - {type: circle, x: 1.0, y: 0.0, radius: 0.1}
//     - {type: segment, x0: 0.0, y0: 1.0, x1: 2.0, y1: 1.0}
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace exabot::robot_io {

class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CircleObstacle {
  double x_m = 0, y_m = 0, radius_m = 0.1;  // radius > 0
};
struct SegmentObstacle {
  double x0_m = 0, y0_m = 0, x1_m = 1, y1_m = 0;
};

struct SimWorld {
  std::vector<CircleObstacle> circles;
  std::vector<SegmentObstacle> segments;

  // Distance along the ray (origin, unit direction angle) to the first obstacle, or max_m.
  double ray_distance(double x_m, double y_m, double angle_rad, double max_m) const noexcept;
  // Distance from a point to the nearest obstacle surface (negative inside a circle), and the
  // direction (world frame) from the point to that nearest surface point.
  double clearance(double x_m, double y_m, double* direction_rad = nullptr) const noexcept;
};

SimWorld load_world_yaml(const std::string& path);         // throws WorldError naming file and entry
SimWorld parse_world_yaml(const std::string& yaml_text);   // throws WorldError

}  // namespace exabot::robot_io
