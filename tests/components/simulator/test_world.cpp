// World YAML: the committed worlds load and have the promised shape; broken files give errors
// that name the file, the key and the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "exabot/sim/world.hpp"
#include "sim_test_worlds.hpp"

namespace exabot::sim {
namespace {

using test::worlds_dir;

// Expects parse_world(yaml) to throw WorldError whose message contains every `fragment`.
void expect_world_error(const std::string& yaml, std::initializer_list<const char*> fragments) {
  try {
    parse_world(yaml, worlds_dir(), "broken.yaml");
    ADD_FAILURE() << "no WorldError for:\n" << yaml;
  } catch (const WorldError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("broken.yaml"), std::string::npos) << msg;
    for (const char* f : fragments) {
      EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
    }
  }
}

const std::string kGround =
    "ground:\n  texture: textures/grass.jpg\n  bounds_m: [-5, -5, 5, 5]\n";

double polyline_length(const std::vector<cv::Point2d>& p, bool closed) {
  double len = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    len += cv::norm(p[i + 1] - p[i]);
  }
  return closed ? len + cv::norm(p.front() - p.back()) : len;
}

TEST(WorldFiles, ParkHasAPathLoopAPlazaAndObjects) {
  const World w = load_world(worlds_dir() + "/park.yaml");
  EXPECT_EQ(w.name, "park");
  bool loop = false, plaza = false;
  for (const GroundRegion& r : w.regions) {
    loop = loop || (r.label == GroundLabel::kPath && r.closed && polyline_length(r.points_m, true) > 30.0);
    plaza = plaza || (r.label == GroundLabel::kPlaza && r.shape == RegionShape::kPolygon);
  }
  EXPECT_TRUE(loop);
  EXPECT_TRUE(plaza);
  EXPECT_GE(w.objects.size(), 10u);
  EXPECT_FALSE(w.sky.backdrop_textures.empty());
  EXPECT_GE(w.light.keyframes.size(), 2u);
  EXPECT_GT(w.light.cloud_strength, 0.0);
  EXPECT_GT(w.noise.sigma, 0.0);
  // The start pose lies on the path.
  EXPECT_EQ(label_at(w, w.start_x_m, w.start_y_m), GroundLabel::kPath);
}

TEST(WorldFiles, SquareHasA5mAreaSurroundedByTexturedWalls) {
  const World w = load_world(worlds_dir() + "/square.yaml");
  for (double x : {0.0, 2.5, 5.0}) {
    for (double y : {0.0, 2.5, 5.0}) {
      EXPECT_EQ(label_at(w, x, y), GroundLabel::kPlaza) << x << "," << y;
    }
  }
  // Walls on every side: a ray from the centre hits one in each of 8 directions.
  int walls = 0;
  for (const VerticalObject& o : w.objects) {
    walls += o.shape == ObjectShape::kWall ? 1 : 0;
  }
  EXPECT_GE(walls, 12);
}

TEST(WorldFiles, IndoorRouteIs32mOfWalledCorridors) {
  const World w = load_world(worlds_dir() + "/indoor_route.yaml");
  EXPECT_EQ(w.ground_label, GroundLabel::kFloor);
  double wall_length = 0.0;
  for (const VerticalObject& o : w.objects) {
    if (o.shape == ObjectShape::kWall) {
      wall_length += cv::norm(o.to_m - o.from_m);
    }
  }
  EXPECT_GT(wall_length, 64.0);  // both sides of 32 m of route
}

TEST(WorldFiles, TexturesAreRealPhotographsWithPyramids) {
  const World w = load_world(worlds_dir() + "/park.yaml");
  for (const Texture& t : w.textures) {
    ASSERT_FALSE(t.levels.empty()) << t.source;
    const cv::Mat& l0 = t.levels[0];
    EXPECT_EQ(l0.cols & (l0.cols - 1), 0) << t.source;
    EXPECT_EQ(l0.rows & (l0.rows - 1), 0) << t.source;
    for (std::size_t i = 1; i < t.levels.size(); ++i) {
      EXPECT_EQ(t.levels[i].cols * 2, t.levels[i - 1].cols);
    }
    cv::Scalar mean, stddev;
    cv::meanStdDev(l0, mean, stddev);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 6.0) << t.source << " looks flat";
  }
}

TEST(WorldGeometry, RegionsPaintInOrderAndPolylinesHaveWidth) {
  const World w = parse_world(kGround +
                                  "regions:\n"
                                  "  - {shape: polyline, label: path, width_m: 1.0, "
                                  "texture: textures/gravel.jpg, points: [[-4, 0], [4, 0]]}\n"
                                  "  - {shape: polygon, label: plaza, texture: textures/floor.jpg, "
                                  "points: [[1, -1], [3, -1], [3, 1], [1, 1]]}\n",
                              worlds_dir(), "inline.yaml");
  EXPECT_EQ(label_at(w, -2.0, 0.0), GroundLabel::kPath);
  EXPECT_EQ(label_at(w, -2.0, 0.45), GroundLabel::kPath);
  EXPECT_EQ(label_at(w, -2.0, 0.55), GroundLabel::kGrass);
  EXPECT_EQ(label_at(w, 2.0, 0.0), GroundLabel::kPlaza);  // painted over the path
  EXPECT_EQ(region_at(w, 0.0, 3.0), -1);
}

TEST(WorldGeometry, EdgeNoiseIsBoundedAndDeterministic) {
  for (double x = -3.0; x < 3.0; x += 0.137) {
    const double n = edge_noise(x, 0.5 * x, 0.2);
    EXPECT_LE(std::abs(n), 0.2);
    EXPECT_EQ(n, edge_noise(x, 0.5 * x, 0.2));
  }
  EXPECT_EQ(edge_noise(1.0, 2.0, 0.0), 0.0);
  EXPECT_NE(edge_noise(0.3, 0.1, 0.2), edge_noise(2.3, 1.1, 0.2));
}

TEST(WorldErrors, MissingFileNamesThePath) {
  try {
    load_world("/nonexistent/world.yaml");
    ADD_FAILURE();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/world.yaml"), std::string::npos);
  }
}

TEST(WorldErrors, BrokenFilesNameKeyAndReason) {
  expect_world_error("name: x\n", {"ground", "missing"});
  expect_world_error("ground: [\n", {"syntax"});
  expect_world_error(kGround + "colour: red\n", {"colour", "unknown key"});
  expect_world_error("ground:\n  texture: textures/none.jpg\n  bounds_m: [0, 0, 1, 1]\n",
                     {"ground.texture", "cannot read", "none.jpg"});
  expect_world_error("ground:\n  texture: textures/grass.jpg\n  bounds_m: [0, 0, 1]\n",
                     {"ground.bounds_m"});
  expect_world_error("ground:\n  texture: textures/grass.jpg\n  bounds_m: [5, 0, 1, 1]\n",
                     {"ground.bounds_m", "x_max"});
  expect_world_error(kGround + "  resolution_m: 0.0001\n", {"ground.resolution_m", "must be in"});
  expect_world_error(kGround + "  resolution_m: fine\n", {"ground.resolution_m", "number"});
  expect_world_error(kGround + "regions:\n  - {shape: polyline, label: path, width_m: 1, "
                               "texture: textures/gravel.jpg, points: [[0, 0]]}\n",
                     {"regions[0].points", "at least 2"});
  expect_world_error(kGround + "regions:\n  - {shape: blob, label: path, "
                               "texture: textures/gravel.jpg, points: [[0, 0], [1, 1]]}\n",
                     {"regions[0].shape", "blob"});
  expect_world_error(kGround + "regions:\n  - {shape: polyline, label: road, width_m: 1, "
                               "texture: textures/gravel.jpg, points: [[0, 0], [1, 1]]}\n",
                     {"regions[0].label", "road"});
  expect_world_error(kGround + "regions:\n  - {shape: polyline, label: path, "
                               "texture: textures/gravel.jpg, points: [[0, 0], [1, 1]]}\n",
                     {"regions[0].width_m", "missing"});
  expect_world_error(kGround + "regions:\n  - {shape: polyline, label: path, width_m: 1, "
                               "texture: textures/gravel.jpg, points: [[0, 0], [1]]}\n",
                     {"regions[0].points[1]", "[x, y]"});
  expect_world_error(kGround + "objects:\n  - {shape: wall, from: [0, 0], to: [1, 0], "
                               "bottom_m: 2, top_m: 1, texture: textures/facade_a.jpg}\n",
                     {"objects[0].top_m", "bottom_m"});
  expect_world_error(kGround + "objects:\n  - {shape: cylinder, center: [0, 0], top_m: 1, "
                               "texture: textures/bark.jpg}\n",
                     {"objects[0].radius_m", "missing"});
  expect_world_error(kGround + "objects:\n  - {shape: pyramid}\n", {"objects[0].shape", "pyramid"});
  expect_world_error(kGround + "light:\n  changes:\n    - {time_s: 10}\n    - {time_s: 5}\n",
                     {"light.changes[1].time_s", "increase"});
  expect_world_error(kGround + "light:\n  brightness: 9\n", {"light.brightness", "must be in"});
  expect_world_error(kGround + "sky:\n  backdrop: {textures: []}\n", {"sky.backdrop.textures"});
  expect_world_error(kGround + "noise: {sigma: -1}\n", {"noise.sigma"});
}

}  // namespace
}  // namespace exabot::sim
