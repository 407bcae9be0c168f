#pragma once
// The simulated world: a flat ground plane painted with regions (paths, grass, plazas, floors),
// vertical textured objects (walls, boards, tree trunks and crowns), a sky with an optional
// photographic backdrop, light changes and camera noise. Loaded from YAML (params/worlds/*.yaml;
// the schema is documented in components/simulator/README.md). Middleware-free.
//
// Frames and units: world frame x east, y north, z up, metres; angles in the YAML in degrees,
// in the structs in radians where the name says _rad. Colours in the YAML are [r, g, b] 0..255;
// stored here as BGR like the rendered images.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace exabot::sim {

// Any problem with a world file: the message names the file, the key and the reason.
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A texture with its mip pyramid. Level 0 is the photograph resized to power-of-two sides so
// that tiling is a bit mask; level i+1 halves level i (box filter). BGR, CV_8UC3.
struct Texture {
  std::string source;            // file it was loaded from (for messages)
  std::vector<cv::Mat> levels;   // levels[0] full size; each level continuous
};

// What a ground region is, for scoring: only kPath regions enter the path mask.
enum class GroundLabel : std::uint8_t { kGround = 0, kPath = 1, kGrass = 2, kPlaza = 3, kFloor = 4 };

enum class RegionShape { kPolyline, kPolygon };

// A painted part of the ground. Later regions paint over earlier ones.
struct GroundRegion {
  std::string name;
  RegionShape shape = RegionShape::kPolyline;
  GroundLabel label = GroundLabel::kPath;
  std::vector<cv::Point2d> points_m;  // polyline vertices or polygon corners, world frame
  bool closed = false;                // polyline: last point joins the first
  double width_m = 1.0;               // polyline only: full width, > 0
  double edge_noise_m = 0.0;          // irregular border amplitude, 0..width/2 (0 = straight)
  int texture = -1;                   // index in World::textures
  double texture_size_m = 1.0;        // one texture tile covers this many metres (width), > 0
};

enum class ObjectShape { kWall, kCylinder };

// A vertical object standing on (or above) the ground. Walls are vertical rectangles from
// `from_m` to `to_m` (both faces show the texture); cylinders stand at `center_m`.
struct VerticalObject {
  std::string name;
  ObjectShape shape = ObjectShape::kWall;
  cv::Point2d from_m{0, 0}, to_m{1, 0};  // wall
  cv::Point2d center_m{0, 0};            // cylinder
  double radius_m = 0.2;                 // cylinder, > 0
  double bottom_m = 0.0;                 // lowest point above ground, >= 0
  double top_m = 2.0;                    // highest point, > bottom_m
  int texture = -1;                      // index in World::textures
  // Horizontal metres covered by one texture tile (0 = stretch once over the whole width);
  // vertically the texture always spans bottom..top once.
  double texture_width_m = 0.0;
};

// Lighting at one instant; the renderer interpolates linearly between key frames.
struct LightKeyframe {
  double time_s = 0.0;
  double brightness = 1.0;       // gain on all channels, 0.1..3
  double contrast = 1.0;         // scale around mid-grey, 0.1..3
  double temperature_k = 6500;   // colour temperature of the light, 2000..12000 (6500 neutral)
};

struct Lighting {
  std::vector<LightKeyframe> keyframes{LightKeyframe{}};  // sorted by time_s, at least one
  // Sun for cast shadows of the vertical objects (baked into the ground at load).
  double sun_azimuth_rad = 0.0;       // direction the light comes from, world frame
  double sun_elevation_rad = 0.0;     // 0 = no cast shadows
  double shadow_darkness = 0.0;       // 0..1: fraction of light removed in shadow
  // Moving cloud shadows: a smooth random pattern drifting over the ground.
  double cloud_strength = 0.0;        // 0..1: darkest fraction removed
  double cloud_scale_m = 8.0;         // size of one cloud cell, > 0
  cv::Point2d cloud_velocity_mps{0.0, 0.0};
};

struct CameraNoise {
  double sigma = 0.0;        // standard deviation of additive noise, grey levels, 0..50
  double vignetting = 0.0;   // relative darkening at the image corners, 0..0.9
};

struct Sky {
  cv::Vec3b zenith_bgr{235, 180, 120};
  cv::Vec3b horizon_bgr{250, 230, 215};
  // Photographic backdrop at infinity (tree lines, buildings), wrapped around 360 degrees:
  // the textures are placed side by side, each covering 360/N degrees of azimuth.
  std::vector<int> backdrop_textures;
  double backdrop_bottom_rad = -0.05;  // elevation of the textures' bottom row
  double backdrop_top_rad = 0.45;      // elevation of their top row
  double backdrop_azimuth_rad = 0.0;   // azimuth of the left edge of the first texture
};

struct World {
  std::string name;
  std::filesystem::path source;            // the YAML file ("" when parsed from a string)
  std::vector<Texture> textures;
  int ground_texture = -1;                 // base ground (outside every region)
  double ground_texture_size_m = 2.0;
  GroundLabel ground_label = GroundLabel::kGrass;
  double ground_resolution_m = 0.02;       // cell of the rasterised ground map, 0.005..0.2
  cv::Rect2d bounds_m{-10, -10, 20, 20};   // area of the ground map (outside: base ground)
  double max_ground_distance_m = 60.0;     // ground farther away shows the backdrop/sky
  std::vector<GroundRegion> regions;
  std::vector<VerticalObject> objects;
  Lighting light;
  CameraNoise noise;
  Sky sky;
  double start_x_m = 0.0, start_y_m = 0.0, start_yaw_rad = 0.0;  // suggested start pose
};

// Loads a world YAML file; texture paths are relative to the file's folder.
// Throws WorldError naming the file, the key and the reason.
World load_world(const std::filesystem::path& file);

// Same from YAML text (for tests); `source_name` appears in error messages and textures are
// looked up relative to `base_dir`.
World parse_world(const std::string& yaml_text, const std::filesystem::path& base_dir,
                  const std::string& source_name);

// True when world point (x, y) lies on region `r` (border noise included).
bool region_contains(const GroundRegion& r, double x_m, double y_m);

// Analytic ground query: index of the topmost region covering world point (x, y), or -1 for
// the base ground. Uses the same border noise as the rasterised map.
int region_at(const World& world, double x_m, double y_m);

// Label of the ground at (x, y) by region_at.
GroundLabel label_at(const World& world, double x_m, double y_m);

// Border offset (metres, in [-1, 1] x edge_noise_m) of a region at a world point: smooth value
// noise, deterministic, shared by the rasteriser and region_at.
double edge_noise(double x_m, double y_m, double amplitude_m);

}  // namespace exabot::sim
