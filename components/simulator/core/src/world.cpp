#include "exabot/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

namespace exabot::sim {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Parsing context: knows the file name for messages and where textures live.
class Parser {
 public:
  Parser(std::string source_name, std::filesystem::path base_dir)
      : source_(std::move(source_name)), base_dir_(std::move(base_dir)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw WorldError(source_ + ": " + key + ": " + reason);
  }

  // Rejects keys outside `allowed`, so that a typo does not silently become a default.
  void check_keys(const YAML::Node& node, const std::string& key,
                  const std::set<std::string>& allowed) const {
    if (!node.IsMap()) {
      fail(key, "expected a mapping");
    }
    for (const auto& kv : node) {
      const std::string name = kv.first.as<std::string>();
      if (allowed.count(name) == 0) {
        std::string list;
        for (const auto& a : allowed) {
          list += (list.empty() ? "" : ", ") + a;
        }
        fail(join(key, name), "unknown key (allowed: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& parent, const std::string& child) {
    return parent.empty() ? child : parent + "." + child;
  }

  double number(const YAML::Node& node, const std::string& key, double fallback, double lo,
                double hi, bool required = false) const {
    if (!node) {
      if (required) {
        fail(key, "missing (required)");
      }
      return fallback;
    }
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number");
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream os;
      os << "must be in [" << lo << ", " << hi << "], got " << v;
      fail(key, os.str());
    }
    return v;
  }

  std::string text(const YAML::Node& node, const std::string& key, const std::string& fallback,
                   bool required = false) const {
    if (!node) {
      if (required) {
        fail(key, "missing (required)");
      }
      return fallback;
    }
    if (!node.IsScalar()) {
      fail(key, "expected a string");
    }
    return node.as<std::string>();
  }

  bool flag(const YAML::Node& node, const std::string& key, bool fallback) const {
    if (!node) {
      return fallback;
    }
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "expected true or false");
    }
  }

  cv::Point2d point(const YAML::Node& node, const std::string& key) const {
    if (!node) {
      fail(key, "missing (required)");
    }
    if (!node.IsSequence() || node.size() != 2) {
      fail(key, "expected [x, y] in metres");
    }
    return {number(node[0], key + "[0]", 0, -1e5, 1e5), number(node[1], key + "[1]", 0, -1e5, 1e5)};
  }

  cv::Vec3b colour(const YAML::Node& node, const std::string& key, cv::Vec3b fallback_bgr) const {
    if (!node) {
      return fallback_bgr;
    }
    if (!node.IsSequence() || node.size() != 3) {
      fail(key, "expected [r, g, b] with values 0..255");
    }
    const auto r = static_cast<uchar>(number(node[0], key + "[0]", 0, 0, 255));
    const auto g = static_cast<uchar>(number(node[1], key + "[1]", 0, 0, 255));
    const auto b = static_cast<uchar>(number(node[2], key + "[2]", 0, 0, 255));
    return {b, g, r};
  }

  // Loads (once per file) a texture and builds its mip pyramid; returns its index.
  int texture(const YAML::Node& node, const std::string& key, World& world) {
    const std::string rel = text(node, key, "", true);
    const std::filesystem::path file = base_dir_ / rel;
    const auto it = loaded_.find(file.string());
    if (it != loaded_.end()) {
      return it->second;
    }
    const cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (image.empty()) {
      fail(key, "cannot read texture image '" + file.string() + "'");
    }
    Texture tex;
    tex.source = file.string();
    // Power-of-two sides (nearest in log scale) make wrapping a mask in the inner loop.
    auto pow2 = [](int n) {
      int p = 1;
      while (p * 2 <= n) {
        p *= 2;
      }
      return (n - p > 2 * p - n) ? 2 * p : p;
    };
    cv::Mat level;
    const int w = std::max(4, pow2(image.cols));
    const int h = std::max(4, pow2(image.rows));
    cv::resize(image, level, cv::Size(w, h), 0, 0, w < image.cols ? cv::INTER_AREA : cv::INTER_LINEAR);
    tex.levels.push_back(level);
    while (level.cols > 4 && level.rows > 4) {
      cv::Mat half;
      cv::resize(level, half, cv::Size(level.cols / 2, level.rows / 2), 0, 0, cv::INTER_AREA);
      tex.levels.push_back(half);
      level = half;
    }
    world.textures.push_back(std::move(tex));
    const int index = static_cast<int>(world.textures.size()) - 1;
    loaded_[file.string()] = index;
    return index;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::filesystem::path base_dir_;
  std::map<std::string, int> loaded_;
};

GroundLabel parse_label(const Parser& p, const std::string& value, const std::string& key) {
  if (value == "path") return GroundLabel::kPath;
  if (value == "grass") return GroundLabel::kGrass;
  if (value == "plaza") return GroundLabel::kPlaza;
  if (value == "floor") return GroundLabel::kFloor;
  if (value == "ground") return GroundLabel::kGround;
  p.fail(key, "unknown label '" + value + "' (path, grass, plaza, floor, ground)");
}

void parse_ground(Parser& p, const YAML::Node& node, World& w) {
  const std::string k = "ground";
  if (!node) {
    p.fail(k, "missing (required)");
  }
  p.check_keys(node, k,
               {"texture", "texture_size_m", "label", "resolution_m", "bounds_m", "max_distance_m"});
  w.ground_texture = p.texture(node["texture"], k + ".texture", w);
  w.ground_texture_size_m = p.number(node["texture_size_m"], k + ".texture_size_m", 2.0, 0.01, 100);
  w.ground_label = parse_label(p, p.text(node["label"], k + ".label", "grass"), k + ".label");
  w.ground_resolution_m = p.number(node["resolution_m"], k + ".resolution_m", 0.02, 0.005, 0.2);
  w.max_ground_distance_m =
      p.number(node["max_distance_m"], k + ".max_distance_m", 60.0, 1.0, 1000.0);
  const YAML::Node b = node["bounds_m"];
  if (!b || !b.IsSequence() || b.size() != 4) {
    p.fail(k + ".bounds_m", "expected [x_min, y_min, x_max, y_max] in metres");
  }
  const double x0 = p.number(b[0], k + ".bounds_m[0]", 0, -1e4, 1e4);
  const double y0 = p.number(b[1], k + ".bounds_m[1]", 0, -1e4, 1e4);
  const double x1 = p.number(b[2], k + ".bounds_m[2]", 0, -1e4, 1e4);
  const double y1 = p.number(b[3], k + ".bounds_m[3]", 0, -1e4, 1e4);
  if (x1 <= x0 || y1 <= y0) {
    p.fail(k + ".bounds_m", "x_max must exceed x_min and y_max must exceed y_min");
  }
  const double cells = (x1 - x0) * (y1 - y0) / (w.ground_resolution_m * w.ground_resolution_m);
  if (cells > 64e6) {
    p.fail(k + ".bounds_m", "ground map would have more than 64 million cells; "
                            "shrink the bounds or raise resolution_m");
  }
  w.bounds_m = cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
}

void parse_regions(Parser& p, const YAML::Node& node, World& w) {
  if (!node) {
    return;
  }
  if (!node.IsSequence()) {
    p.fail("regions", "expected a list");
  }
  if (node.size() > 254) {
    p.fail("regions", "at most 254 regions");
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node r = node[i];
    const std::string k = "regions[" + std::to_string(i) + "]";
    p.check_keys(r, k, {"name", "shape", "label", "points", "closed", "width_m", "edge_noise_m",
                        "texture", "texture_size_m"});
    GroundRegion g;
    g.name = p.text(r["name"], k + ".name", k);
    const std::string shape = p.text(r["shape"], k + ".shape", "", true);
    if (shape == "polyline") {
      g.shape = RegionShape::kPolyline;
    } else if (shape == "polygon") {
      g.shape = RegionShape::kPolygon;
    } else {
      p.fail(k + ".shape", "unknown shape '" + shape + "' (polyline, polygon)");
    }
    g.label = parse_label(p, p.text(r["label"], k + ".label", "", true), k + ".label");
    const YAML::Node pts = r["points"];
    if (!pts || !pts.IsSequence()) {
      p.fail(k + ".points", "expected a list of [x, y] points in metres");
    }
    for (std::size_t j = 0; j < pts.size(); ++j) {
      g.points_m.push_back(p.point(pts[j], k + ".points[" + std::to_string(j) + "]"));
    }
    const std::size_t min_points = g.shape == RegionShape::kPolyline ? 2 : 3;
    if (g.points_m.size() < min_points) {
      p.fail(k + ".points", "needs at least " + std::to_string(min_points) + " points for a " +
                                shape);
    }
    g.closed = p.flag(r["closed"], k + ".closed", false);
    if (g.shape == RegionShape::kPolyline) {
      g.width_m = p.number(r["width_m"], k + ".width_m", 1.0, 0.05, 50.0, true);
    } else if (r["width_m"]) {
      p.fail(k + ".width_m", "only polylines have a width");
    }
    const double max_noise = g.shape == RegionShape::kPolyline ? 0.5 * g.width_m : 5.0;
    g.edge_noise_m = p.number(r["edge_noise_m"], k + ".edge_noise_m", 0.0, 0.0, max_noise);
    g.texture = p.texture(r["texture"], k + ".texture", w);
    g.texture_size_m = p.number(r["texture_size_m"], k + ".texture_size_m", 1.0, 0.01, 100.0);
    w.regions.push_back(std::move(g));
  }
}

void parse_objects(Parser& p, const YAML::Node& node, World& w) {
  if (!node) {
    return;
  }
  if (!node.IsSequence()) {
    p.fail("objects", "expected a list");
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node o = node[i];
    const std::string k = "objects[" + std::to_string(i) + "]";
    const std::string shape = p.text(o["shape"], k + ".shape", "", true);
    VerticalObject v;
    v.name = p.text(o["name"], k + ".name", k);
    if (shape == "wall") {
      p.check_keys(o, k, {"name", "shape", "from", "to", "bottom_m", "top_m", "texture",
                          "texture_width_m"});
      v.shape = ObjectShape::kWall;
      v.from_m = p.point(o["from"], k + ".from");
      v.to_m = p.point(o["to"], k + ".to");
      if (cv::norm(v.to_m - v.from_m) < 0.01) {
        p.fail(k + ".to", "wall shorter than 1 cm");
      }
    } else if (shape == "cylinder") {
      p.check_keys(o, k, {"name", "shape", "center", "radius_m", "bottom_m", "top_m", "texture",
                          "texture_width_m"});
      v.shape = ObjectShape::kCylinder;
      v.center_m = p.point(o["center"], k + ".center");
      v.radius_m = p.number(o["radius_m"], k + ".radius_m", 0.2, 0.01, 50.0, true);
    } else if (shape == "tree") {
      // A tree is two cylinders: a trunk and a wider crown above it.
      p.check_keys(o, k, {"name", "shape", "center", "trunk_radius_m", "trunk_height_m",
                          "crown_radius_m", "crown_top_m", "trunk_texture", "crown_texture"});
      VerticalObject trunk;
      trunk.name = v.name + ".trunk";
      trunk.shape = ObjectShape::kCylinder;
      trunk.center_m = p.point(o["center"], k + ".center");
      trunk.radius_m = p.number(o["trunk_radius_m"], k + ".trunk_radius_m", 0.15, 0.02, 3.0);
      trunk.bottom_m = 0.0;
      trunk.top_m = p.number(o["trunk_height_m"], k + ".trunk_height_m", 2.0, 0.2, 30.0);
      trunk.texture = p.texture(o["trunk_texture"], k + ".trunk_texture", w);
      trunk.texture_width_m = 2.0 * M_PI * trunk.radius_m;
      VerticalObject crown = trunk;
      crown.name = v.name + ".crown";
      crown.radius_m = p.number(o["crown_radius_m"], k + ".crown_radius_m", 1.5, 0.1, 20.0);
      crown.bottom_m = trunk.top_m;
      crown.top_m = p.number(o["crown_top_m"], k + ".crown_top_m", trunk.top_m + 4.0,
                             trunk.top_m + 0.1, 60.0);
      crown.texture = p.texture(o["crown_texture"], k + ".crown_texture", w);
      crown.texture_width_m = 3.0;
      w.objects.push_back(trunk);
      w.objects.push_back(crown);
      continue;
    } else {
      p.fail(k + ".shape", "unknown shape '" + shape + "' (wall, cylinder, tree)");
    }
    v.bottom_m = p.number(o["bottom_m"], k + ".bottom_m", 0.0, 0.0, 100.0);
    v.top_m = p.number(o["top_m"], k + ".top_m", 2.0, 0.0, 200.0, true);
    if (v.top_m <= v.bottom_m) {
      p.fail(k + ".top_m", "must exceed bottom_m");
    }
    v.texture = p.texture(o["texture"], k + ".texture", w);
    v.texture_width_m = p.number(o["texture_width_m"], k + ".texture_width_m", 0.0, 0.0, 1000.0);
    w.objects.push_back(std::move(v));
  }
}

LightKeyframe parse_keyframe(const Parser& p, const YAML::Node& n, const std::string& k,
                             const LightKeyframe& fallback) {
  LightKeyframe f;
  f.time_s = p.number(n["time_s"], k + ".time_s", fallback.time_s, 0.0, 1e7);
  f.brightness = p.number(n["brightness"], k + ".brightness", fallback.brightness, 0.1, 3.0);
  f.contrast = p.number(n["contrast"], k + ".contrast", fallback.contrast, 0.1, 3.0);
  f.temperature_k =
      p.number(n["temperature_k"], k + ".temperature_k", fallback.temperature_k, 2000, 12000);
  return f;
}

void parse_light(Parser& p, const YAML::Node& node, World& w) {
  if (!node) {
    return;
  }
  const std::string k = "light";
  p.check_keys(node, k, {"brightness", "contrast", "temperature_k", "changes", "sun", "clouds"});
  LightKeyframe base = parse_keyframe(p, node, k, LightKeyframe{});
  base.time_s = 0.0;
  w.light.keyframes = {base};
  if (const YAML::Node ch = node["changes"]) {
    if (!ch.IsSequence()) {
      p.fail(k + ".changes", "expected a list of {time_s, brightness, contrast, temperature_k}");
    }
    for (std::size_t i = 0; i < ch.size(); ++i) {
      const std::string kk = k + ".changes[" + std::to_string(i) + "]";
      p.check_keys(ch[i], kk, {"time_s", "brightness", "contrast", "temperature_k"});
      if (!ch[i]["time_s"]) {
        p.fail(kk + ".time_s", "missing (required)");
      }
      const LightKeyframe f = parse_keyframe(p, ch[i], kk, w.light.keyframes.back());
      if (f.time_s <= w.light.keyframes.back().time_s) {
        p.fail(kk + ".time_s", "must increase along the list (and be > 0)");
      }
      w.light.keyframes.push_back(f);
    }
  }
  if (const YAML::Node sun = node["sun"]) {
    p.check_keys(sun, k + ".sun", {"azimuth_deg", "elevation_deg", "shadow_darkness"});
    w.light.sun_azimuth_rad =
        p.number(sun["azimuth_deg"], k + ".sun.azimuth_deg", 0.0, -360, 360) * kDegToRad;
    w.light.sun_elevation_rad =
        p.number(sun["elevation_deg"], k + ".sun.elevation_deg", 45.0, 5.0, 90.0) * kDegToRad;
    w.light.shadow_darkness =
        p.number(sun["shadow_darkness"], k + ".sun.shadow_darkness", 0.4, 0.0, 1.0);
  }
  if (const YAML::Node c = node["clouds"]) {
    p.check_keys(c, k + ".clouds", {"strength", "scale_m", "velocity_mps"});
    w.light.cloud_strength = p.number(c["strength"], k + ".clouds.strength", 0.3, 0.0, 1.0);
    w.light.cloud_scale_m = p.number(c["scale_m"], k + ".clouds.scale_m", 8.0, 0.5, 1000.0);
    if (c["velocity_mps"]) {
      w.light.cloud_velocity_mps = p.point(c["velocity_mps"], k + ".clouds.velocity_mps");
    }
  }
}

void parse_sky(Parser& p, const YAML::Node& node, World& w) {
  if (!node) {
    return;
  }
  const std::string k = "sky";
  p.check_keys(node, k, {"zenith_rgb", "horizon_rgb", "backdrop"});
  w.sky.zenith_bgr = p.colour(node["zenith_rgb"], k + ".zenith_rgb", w.sky.zenith_bgr);
  w.sky.horizon_bgr = p.colour(node["horizon_rgb"], k + ".horizon_rgb", w.sky.horizon_bgr);
  if (const YAML::Node b = node["backdrop"]) {
    const std::string kb = k + ".backdrop";
    p.check_keys(b, kb, {"textures", "bottom_deg", "top_deg", "azimuth_deg"});
    const YAML::Node t = b["textures"];
    if (!t || !t.IsSequence() || t.size() == 0) {
      p.fail(kb + ".textures", "expected a non-empty list of image files");
    }
    for (std::size_t i = 0; i < t.size(); ++i) {
      w.sky.backdrop_textures.push_back(
          p.texture(t[i], kb + ".textures[" + std::to_string(i) + "]", w));
    }
    w.sky.backdrop_bottom_rad = p.number(b["bottom_deg"], kb + ".bottom_deg", -3.0, -45, 45) *
                                kDegToRad;
    w.sky.backdrop_top_rad = p.number(b["top_deg"], kb + ".top_deg", 25.0, -44, 89) * kDegToRad;
    if (w.sky.backdrop_top_rad <= w.sky.backdrop_bottom_rad) {
      p.fail(kb + ".top_deg", "must exceed bottom_deg");
    }
    w.sky.backdrop_azimuth_rad =
        p.number(b["azimuth_deg"], kb + ".azimuth_deg", 0.0, -360, 360) * kDegToRad;
  }
}

World parse_node(Parser& p, const YAML::Node& root, const std::filesystem::path& source) {
  if (!root || !root.IsMap()) {
    p.fail("(top level)", "expected a mapping with at least 'ground'");
  }
  p.check_keys(root, "", {"name", "ground", "regions", "objects", "sky", "light", "noise",
                          "start"});
  World w;
  w.source = source;
  w.name = p.text(root["name"], "name", source.stem().string());
  parse_ground(p, root["ground"], w);
  parse_regions(p, root["regions"], w);
  parse_objects(p, root["objects"], w);
  parse_sky(p, root["sky"], w);
  parse_light(p, root["light"], w);
  if (const YAML::Node n = root["noise"]) {
    p.check_keys(n, "noise", {"sigma", "vignetting"});
    w.noise.sigma = p.number(n["sigma"], "noise.sigma", 0.0, 0.0, 50.0);
    w.noise.vignetting = p.number(n["vignetting"], "noise.vignetting", 0.0, 0.0, 0.9);
  }
  if (const YAML::Node s = root["start"]) {
    p.check_keys(s, "start", {"x_m", "y_m", "yaw_deg"});
    w.start_x_m = p.number(s["x_m"], "start.x_m", 0.0, -1e4, 1e4);
    w.start_y_m = p.number(s["y_m"], "start.y_m", 0.0, -1e4, 1e4);
    w.start_yaw_rad = p.number(s["yaw_deg"], "start.yaw_deg", 0.0, -360, 360) * kDegToRad;
  }
  return w;
}

double hash01(std::int64_t ix, std::int64_t iy) {
  std::uint64_t h = static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ULL ^
                    static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4FULL;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ULL;
  h ^= h >> 29;
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

double distance_to_segment(const cv::Point2d& p, const cv::Point2d& a, const cv::Point2d& b) {
  const cv::Point2d ab = b - a;
  const double len2 = ab.dot(ab);
  double t = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return cv::norm(p - (a + t * ab));
}

bool inside_polygon(const std::vector<cv::Point2d>& poly, const cv::Point2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const cv::Point2d& a = poly[i];
    const cv::Point2d& b = poly[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) {
        inside = !inside;
      }
    }
  }
  return inside;
}

double signed_distance_to_polygon_border(const std::vector<cv::Point2d>& poly,
                                         const cv::Point2d& p) {
  double d = 1e300;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    d = std::min(d, distance_to_segment(p, poly[j], poly[i]));
  }
  return inside_polygon(poly, p) ? d : -d;
}

}  // namespace

double edge_noise(double x_m, double y_m, double amplitude_m) {
  if (amplitude_m <= 0.0) {
    return 0.0;
  }
  // Value noise on a 0.7 m lattice (a path border wavers on that scale), smoothstep-blended.
  constexpr double kCell = 0.7;
  const double gx = x_m / kCell;
  const double gy = y_m / kCell;
  const double fx = std::floor(gx);
  const double fy = std::floor(gy);
  const auto ix = static_cast<std::int64_t>(fx);
  const auto iy = static_cast<std::int64_t>(fy);
  const double tx = gx - fx, ty = gy - fy;
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  const double v00 = hash01(ix, iy), v10 = hash01(ix + 1, iy);
  const double v01 = hash01(ix, iy + 1), v11 = hash01(ix + 1, iy + 1);
  const double v = (v00 * (1 - sx) + v10 * sx) * (1 - sy) + (v01 * (1 - sx) + v11 * sx) * sy;
  return amplitude_m * (2.0 * v - 1.0);
}

bool region_contains(const GroundRegion& r, double x_m, double y_m) {
  const cv::Point2d p(x_m, y_m);
  const double noise = edge_noise(x_m, y_m, r.edge_noise_m);
  if (r.shape == RegionShape::kPolygon) {
    return signed_distance_to_polygon_border(r.points_m, p) + noise >= 0.0;
  }
  double d = 1e300;
  const std::size_t n = r.points_m.size();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    d = std::min(d, distance_to_segment(p, r.points_m[i], r.points_m[i + 1]));
  }
  if (r.closed) {
    d = std::min(d, distance_to_segment(p, r.points_m[n - 1], r.points_m[0]));
  }
  return d <= 0.5 * r.width_m + noise;
}

int region_at(const World& world, double x_m, double y_m) {
  for (int i = static_cast<int>(world.regions.size()) - 1; i >= 0; --i) {
    if (region_contains(world.regions[static_cast<std::size_t>(i)], x_m, y_m)) {
      return i;
    }
  }
  return -1;
}

GroundLabel label_at(const World& world, double x_m, double y_m) {
  const int r = region_at(world, x_m, y_m);
  return r < 0 ? world.ground_label : world.regions[static_cast<std::size_t>(r)].label;
}

World load_world(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw WorldError(file.string() + ": cannot open world file");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_world(ss.str(), file.parent_path(), file.string());
}

World parse_world(const std::string& yaml_text, const std::filesystem::path& base_dir,
                  const std::string& source_name) {
  Parser p(source_name, base_dir);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw WorldError(source_name + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                     ": " + e.msg);
  }
  try {
    return parse_node(p, root, std::filesystem::path(source_name));
  } catch (const YAML::Exception& e) {
    throw WorldError(source_name + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

}  // namespace exabot::sim
