#include "exabot/robot_io/sim_world.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace exabot::robot_io {

double SimWorld::ray_distance(double ox, double oy, double angle, double max_m) const noexcept {
  const double dx = std::cos(angle), dy = std::sin(angle);
  double best = max_m;
  for (const auto& c : circles) {
    const double fx = ox - c.x_m, fy = oy - c.y_m;
    const double b = fx * dx + fy * dy;
    const double cc = fx * fx + fy * fy - c.radius_m * c.radius_m;
    if (cc <= 0) return 0.0;  // the origin is inside an obstacle
    const double disc = b * b - cc;
    if (disc < 0) continue;
    const double t = -b - std::sqrt(disc);
    if (t >= 0 && t < best) best = t;
  }
  for (const auto& s : segments) {
    const double ex = s.x1_m - s.x0_m, ey = s.y1_m - s.y0_m;
    const double denom = dx * ey - dy * ex;
    if (std::abs(denom) < 1e-12) continue;  // parallel
    const double wx = s.x0_m - ox, wy = s.y0_m - oy;
    const double t = (wx * ey - wy * ex) / denom;  // along the ray
    const double u = (wx * dy - wy * dx) / denom;  // along the segment
    if (t >= 0 && u >= 0 && u <= 1 && t < best) best = t;
  }
  return best;
}

double SimWorld::clearance(double x, double y, double* direction) const noexcept {
  double best = std::numeric_limits<double>::infinity();
  double dir = 0;
  for (const auto& c : circles) {
    const double dx = c.x_m - x, dy = c.y_m - y;
    const double d = std::hypot(dx, dy) - c.radius_m;
    if (d < best) {
      best = d;
      dir = std::atan2(dy, dx);
    }
  }
  for (const auto& s : segments) {
    const double ex = s.x1_m - s.x0_m, ey = s.y1_m - s.y0_m;
    const double len2 = ex * ex + ey * ey;
    const double t = len2 > 0 ? std::clamp(((x - s.x0_m) * ex + (y - s.y0_m) * ey) / len2, 0.0, 1.0) : 0.0;
    const double px = s.x0_m + t * ex - x, py = s.y0_m + t * ey - y;
    const double d = std::hypot(px, py);
    if (d < best) {
      best = d;
      dir = std::atan2(py, px);
    }
  }
  if (direction != nullptr) *direction = dir;
  return best;
}

namespace {
double number(const YAML::Node& n, const char* key, const std::string& where) {
  if (!n[key]) throw WorldError(where + ": missing '" + key + "'");
  try {
    const double v = n[key].as<double>();
    if (!std::isfinite(v)) throw WorldError(where + ": '" + key + "' is not finite");
    return v;
  } catch (const YAML::Exception&) {
    throw WorldError(where + ": '" + key + "' is not a number");
  }
}
}  // namespace

SimWorld parse_world_yaml(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw WorldError(std::string("world YAML: ") + e.what());
  }
  SimWorld world;
  if (!root || root.IsNull()) return world;
  const YAML::Node obstacles = root["obstacles"];
  if (!obstacles) return world;
  if (!obstacles.IsSequence()) throw WorldError("world YAML: 'obstacles' must be a list");
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const YAML::Node o = obstacles[i];
    const std::string where = "obstacles[" + std::to_string(i) + "]";
    if (!o.IsMap() || !o["type"]) throw WorldError(where + ": needs a 'type' (circle or segment)");
    const std::string type = o["type"].as<std::string>();
    if (type == "circle") {
      CircleObstacle c{number(o, "x", where), number(o, "y", where), number(o, "radius", where)};
      if (!(c.radius_m > 0)) throw WorldError(where + ": radius must be > 0");
      world.circles.push_back(c);
    } else if (type == "segment") {
      world.segments.push_back(
          {number(o, "x0", where), number(o, "y0", where), number(o, "x1", where), number(o, "y1", where)});
    } else {
      throw WorldError(where + ": unknown type '" + type + "' (circle or segment)");
    }
  }
  return world;
}

SimWorld load_world_yaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw WorldError("world file '" + path + "': cannot open");
  std::stringstream s;
  s << in.rdbuf();
  try {
    return parse_world_yaml(s.str());
  } catch (const WorldError& e) {
    throw WorldError("world file '" + path + "': " + e.what());
  }
}

}  // namespace exabot::robot_io
