// Software renderer: geometry (horizon, occlusion), the path mask against the analytic world,
// determinism, and whether the images carry what the vision algorithms need.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "exabot/sim/renderer.hpp"
#include "sim_test_worlds.hpp"

namespace exabot::sim {
namespace {

using test::plain_world;
using test::worlds_dir;

CameraConfig flat_camera(int w = 320, int h = 240) {
  CameraConfig c;
  c.width_px = w;
  c.height_px = h;
  c.tilt_deg = 0.0;
  return c;
}

// GIVEN zero tilt and a ground reaching far, WHEN rendering, THEN every row above the principal
// point sees sky and every row below sees ground (ground labelled path: mask = ground).
TEST(Renderer, HorizonRowForZeroTiltIsThePrincipalPoint) {
  Renderer r(plain_world("path"), flat_camera());
  cv::Mat image, mask;
  RenderStats st;
  ASSERT_EQ(r.render(Pose2D{0, 0, 0.3}, 0.0, 0, image, &mask, &st), RenderStatus::kOk);
  EXPECT_EQ(cv::countNonZero(mask.rowRange(0, 120)), 0);
  EXPECT_EQ(cv::countNonZero(mask.rowRange(120, 240)), 120 * 320);
  EXPECT_EQ(st.ground_px, 120 * 320);
  EXPECT_EQ(st.sky_px, 120 * 320);
  EXPECT_EQ(st.path_px, st.ground_px);
}

// GIVEN a small path patch on the ground at a known world position, WHEN rendering, THEN the
// centroid of its pixels in the path mask is where the camera projects the patch's centre.
TEST(Renderer, GroundPointAppearsAtItsProjectedPixel) {
  for (const cv::Point2d centre : {cv::Point2d(2.0, 0.1), cv::Point2d(1.7, -0.1), cv::Point2d(2.8, 0.4)}) {
    const double h = 0.4;
    const std::string patch =
        "regions:\n  - {shape: polygon, label: path, texture: textures/gravel.jpg, points: [[" +
        std::to_string(centre.x - h) + ", " + std::to_string(centre.y - h) + "], [" +
        std::to_string(centre.x + h) + ", " + std::to_string(centre.y - h) + "], [" +
        std::to_string(centre.x + h) + ", " + std::to_string(centre.y + h) + "], [" +
        std::to_string(centre.x - h) + ", " + std::to_string(centre.y + h) + "]]}\n";
    World world = plain_world("grass", 60.0, patch);
    world.ground_resolution_m = 0.01;
    world.bounds_m = cv::Rect2d(-2.0, -4.0, 10.0, 8.0);  // small raster at 1 cm
    for (const auto& size : {cv::Size(320, 240), cv::Size(640, 480)}) {
      CameraConfig cam;
      cam.width_px = size.width;
      cam.height_px = size.height;
      Renderer r(world, cam);
      const Pose2D pose{0.2, 0.1, 0.05};
      cv::Mat image, mask;
      r.render(pose, 0.0, 0, image, &mask);
      const cv::Moments m = cv::moments(mask, true);
      ASSERT_GT(m.m00, 4.0);
      cv::Point2d expected;
      ASSERT_TRUE(r.camera().project(pose, {centre.x, centre.y, 0.0}, expected));
      // Perspective shifts the centroid of a square's image a little off its centre's image.
      const double tolerance_px = 0.02 * size.width;
      EXPECT_NEAR(m.m10 / m.m00 + 0.5, expected.x, tolerance_px);
      EXPECT_NEAR(m.m01 / m.m00 + 0.5, expected.y, tolerance_px);
      // Exact up to a pixel: points inside the patch by more than a pixel's ground footprint
      // are path pixels, points outside by as much are not.
      const PinholeCamera& pc = r.camera();
      auto ground_of = [&](double u, double v) {
        const cv::Vec3d d = pc.ray_robot(u, v);
        const double t = cam.height_m / -d[2];
        const cv::Point3d o = pc.optical_centre(pose);
        const double cs = std::cos(pose.yaw_rad), sn = std::sin(pose.yaw_rad);
        return cv::Point2d(o.x + t * (cs * d[0] - sn * d[1]), o.y + t * (sn * d[0] + cs * d[1]));
      };
      const double footprint_m = std::max(cv::norm(ground_of(expected.x, expected.y + 1.0) -
                                                   ground_of(expected.x, expected.y)),
                                          cv::norm(ground_of(expected.x + 1.0, expected.y) -
                                                   ground_of(expected.x, expected.y)));
      const double margin_m = 1.5 * footprint_m + world.ground_resolution_m;
      ASSERT_LT(margin_m, 0.5 * h) << "patch too small in this view for the exact check";
      auto mask_at = [&](double x, double y) {
        cv::Point2d px;
        const bool in_front = pc.project(pose, {x, y, 0.0}, px);
        const bool inside = in_front && px.x >= 0 && px.y >= 0 && px.x < size.width && px.y < size.height;
        EXPECT_TRUE(inside) << "point " << x << "," << y << " out of view";
        return inside ? mask.at<uchar>(static_cast<int>(px.y), static_cast<int>(px.x)) : uchar{128};
      };
      EXPECT_EQ(mask_at(centre.x, centre.y), 255);
      for (const double d : {-1.0, 1.0}) {
        EXPECT_EQ(mask_at(centre.x + d * (h - margin_m), centre.y), 255);
        EXPECT_EQ(mask_at(centre.x, centre.y + d * (h - margin_m)), 255);
        EXPECT_EQ(mask_at(centre.x + d * (h + margin_m), centre.y), 0);
        EXPECT_EQ(mask_at(centre.x, centre.y + d * (h + margin_m)), 0);
      }
    }
  }
}

// GIVEN a 1 m wall across the view at x = 3 m, WHEN looking along x, THEN the ground point at
// x = 5 m is hidden (its ray crosses x = 3 m at 0.16 m height), the one at 2 m is not, and a
// board raised to 0.5 m lets the ray to 5 m pass below it.
TEST(Renderer, WallInFrontOccludesTheGroundBehindIt) {
  const std::string wall =
      "objects:\n  - {shape: wall, from: [3, -2], to: [3, 2], bottom_m: BOTTOM, top_m: 1.0, "
      "texture: textures/facade_a.jpg}\n";
  auto with_wall = [&](const std::string& bottom) {
    std::string yaml = wall;
    yaml.replace(yaml.find("BOTTOM"), 6, bottom);
    return plain_world("path", 1000.0, yaml);
  };
  const CameraConfig cam = flat_camera();
  const Pose2D pose{0, 0, 0};
  cv::Point2d behind, before;
  const PinholeCamera pc(cam);
  ASSERT_TRUE(pc.project(pose, {5.0, 0.0, 0.0}, behind));
  ASSERT_TRUE(pc.project(pose, {2.0, 0.0, 0.0}, before));
  auto mask_at = [&](const World& w, const cv::Point2d& p) {
    Renderer r(w, cam);
    cv::Mat image, mask;
    r.render(pose, 0.0, 0, image, &mask);
    return mask.at<uchar>(static_cast<int>(p.y), static_cast<int>(p.x));
  };
  EXPECT_EQ(mask_at(plain_world("path"), behind), 255);  // no wall: ground
  EXPECT_EQ(mask_at(with_wall("0.0"), behind), 0);       // wall: hidden
  EXPECT_EQ(mask_at(with_wall("0.0"), before), 255);     // in front of the wall: ground
  EXPECT_EQ(mask_at(with_wall("0.5"), behind), 255);     // under a raised board: ground

  // The wall's pixels show the photograph, not the sky colour.
  Renderer r(with_wall("0.0"), cam);
  cv::Mat image, mask;
  RenderStats st;
  r.render(pose, 0.0, 0, image, &mask, &st);
  cv::Point2d top;
  ASSERT_TRUE(pc.project(pose, {3.0, 0.0, 0.9}, top));
  const int col = static_cast<int>(top.x);
  const cv::Mat wall_strip = image(cv::Range(static_cast<int>(top.y), 120), cv::Range(col - 40, col + 40));
  cv::Scalar mean, stddev;
  cv::meanStdDev(wall_strip, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 15.0);
  EXPECT_GT(st.object_px, 0);
  EXPECT_EQ(st.ground_px + st.object_px + st.sky_px, 320 * 240);
}

// GIVEN the park without its objects, WHEN rendering from poses along the loop, THEN the path
// mask equals the analytic path geometry at every ground pixel, except within a map cell of a
// border (the renderer samples a 2 cm raster of the same geometry).
TEST(Renderer, PathMaskAgreesWithGeometry) {
  World world = load_world(worlds_dir() + "/park.yaml");
  world.objects.clear();
  const double res = world.ground_resolution_m;
  for (const auto& size : {cv::Size(320, 240), cv::Size(640, 480)}) {
    CameraConfig cam;
    cam.width_px = size.width;
    cam.height_px = size.height;
    Renderer r(world, cam);
    const PinholeCamera& pc = r.camera();
    for (const Pose2D pose : {Pose2D{10.0, 0.0, M_PI / 2}, Pose2D{0.0, 7.0, M_PI},
                              Pose2D{-9.5, -1.0, -1.2}, Pose2D{9.0, 0.3, 0.05}}) {
      cv::Mat image, mask;
      r.render(pose, 0.0, 0, image, &mask);
      const cv::Point3d o = pc.optical_centre(pose);
      const double cs = std::cos(pose.yaw_rad), sn = std::sin(pose.yaw_rad);
      int checked = 0, agree = 0, path = 0;
      for (int v = 0; v < size.height; ++v) {
        for (int u = 0; u < size.width; ++u) {
          const cv::Vec3d d = pc.ray_robot(u + 0.5, v + 0.5);
          if (d[2] >= 0.0) {
            EXPECT_EQ(mask.at<uchar>(v, u), 0);
            continue;
          }
          const double t = cam.height_m / -d[2];
          if (t * std::hypot(d[0], d[1]) > world.max_ground_distance_m - 1.0) {
            continue;  // near the far limit of the ground
          }
          const double x = o.x + t * (cs * d[0] - sn * d[1]);
          const double y = o.y + t * (sn * d[0] + cs * d[1]);
          const bool expected = label_at(world, x, y) == GroundLabel::kPath;
          const bool got = mask.at<uchar>(v, u) == 255;
          ++checked;
          path += expected ? 1 : 0;
          if (expected == got) {
            ++agree;
            continue;
          }
          // A disagreement is only allowed right at a border.
          bool border = false;
          for (const cv::Point2d off : {cv::Point2d(res, 0), cv::Point2d(-res, 0), cv::Point2d(0, res),
                                        cv::Point2d(0, -res)}) {
            border = border || (label_at(world, x + 1.5 * off.x, y + 1.5 * off.y) == GroundLabel::kPath) != expected;
          }
          EXPECT_TRUE(border) << "pixel " << u << "," << v << " world " << x << "," << y;
        }
      }
      EXPECT_GT(path, checked / 20) << "the pose should see the path";
      EXPECT_GT(static_cast<double>(agree) / checked, 0.99);
    }
  }
}

// GIVEN the same inputs THEN the same image; the frame index changes only the noise; the seed
// changes the noise and the clouds.
TEST(Renderer, DeterministicGivenSeedPoseTimeAndFrame) {
  const World world = load_world(worlds_dir() + "/park.yaml");
  Renderer a(world, CameraConfig{}, 7), b(world, CameraConfig{}, 7), c(world, CameraConfig{}, 8);
  const Pose2D pose{10.0, 0.0, M_PI / 2};
  cv::Mat ia, ib, ic, ma, mb, mc, ia2, ma2;
  a.render(pose, 3.0, 5, ia, &ma);
  b.render(pose, 3.0, 5, ib, &mb);
  c.render(pose, 3.0, 5, ic, &mc);
  a.render(pose, 3.0, 6, ia2, &ma2);
  EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(ma, mb, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(ia, ia2, cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(ma, ma2, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(ia, ic, cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(ma, mc, cv::NORM_INF), 0.0);
  // Noise has roughly the configured spread: frames differ by sigma * sqrt(2) per channel.
  cv::Mat diff;
  cv::subtract(ia, ia2, diff, cv::noArray(), CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  EXPECT_NEAR(stddev[0], world.noise.sigma * std::sqrt(2.0), 0.6);
}

// GIVEN the park, THEN its path is separable from the grass by hue (the path follower segments
// in HSV, thesis 4.6) and the ground is textured, not flat.
TEST(Renderer, PathIsSegmentableFromGrassInHsv) {
  World world = load_world(worlds_dir() + "/park.yaml");
  world.objects.clear();  // only ground below the horizon; the plaza is out of these views
  Renderer r(world, CameraConfig{});
  for (const Pose2D pose : {Pose2D{0.0, 7.0, M_PI}, Pose2D{-10.0, 0.0, -M_PI / 2}}) {
    cv::Mat image, mask, hsv;
    r.render(pose, 0.0, 0, image, &mask);
    cv::cvtColor(image, hsv, cv::COLOR_BGR2HSV);
    // Hue histograms of path and non-path ground pixels below the horizon (row ~76).
    std::vector<int> path_h(180, 0), grass_h(180, 0);
    int n_path = 0, n_grass = 0;
    cv::Mat path_px(0, 1, CV_8UC1), grass_px(0, 1, CV_8UC1);
    for (int v = 90; v < 240; ++v) {
      for (int u = 0; u < 320; ++u) {
        const int hue = hsv.at<cv::Vec3b>(v, u)[0];
        if (mask.at<uchar>(v, u)) {
          ++path_h[static_cast<std::size_t>(hue)];
          ++n_path;
          path_px.push_back(image.at<cv::Vec3b>(v, u)[1]);
        } else {
          ++grass_h[static_cast<std::size_t>(hue)];
          ++n_grass;
        }
      }
    }
    ASSERT_GT(n_path, 1000);
    ASSERT_GT(n_grass, 1000);
    // Best single hue threshold: fraction of ground pixels it classifies right.
    double best = 0.0;
    int below_path = 0, below_grass = 0;
    for (int t = 0; t < 180; ++t) {
      below_path += path_h[static_cast<std::size_t>(t)];
      below_grass += grass_h[static_cast<std::size_t>(t)];
      const double acc_low = static_cast<double>(below_path + (n_grass - below_grass)) / (n_path + n_grass);
      best = std::max({best, acc_low, 1.0 - acc_low});
    }
    EXPECT_GT(best, 0.9);
    cv::Scalar mean, stddev;
    cv::meanStdDev(path_px, mean, stddev);
    EXPECT_GT(stddev[0], 3.0) << "path texture looks flat";
  }
}

// GIVEN the square world, THEN the walls around it carry many corners for landmarks (FAST as a
// stand-in for STAR), far more than a bare world.
TEST(Renderer, SurroundingsCarryFeatures) {
  const World square = load_world(worlds_dir() + "/square.yaml");
  Renderer r(square, CameraConfig{});
  Renderer bare(plain_world("grass", 60.0), CameraConfig{});
  auto corners = [](Renderer& renderer, const Pose2D& pose) {
    cv::Mat image, grey;
    renderer.render(pose, 0.0, 0, image);
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::KeyPoint> kp;
    cv::FAST(grey, kp, 20, true);
    return kp.size();
  };
  for (const Pose2D pose : {Pose2D{0, 0, 0}, Pose2D{5, 0, M_PI / 2}, Pose2D{2.5, 2.5, -2.0}}) {
    EXPECT_GT(corners(r, pose), 100u);
  }
  EXPECT_LT(corners(bare, Pose2D{0, 0, 0}), 30u);
}

// GIVEN light key frames (park: brightness 0.8 at 120 s) THEN the image darkens; cloud
// shadows move with time; the mask does not change with light.
TEST(Renderer, LightChangesAndMovingShadows) {
  const World world = load_world(worlds_dir() + "/park.yaml");
  World no_clouds = world;
  no_clouds.light.cloud_strength = 0.0;  // so that only the key frames change the light
  const Pose2D pose{10.0, 0.0, M_PI / 2};
  {
    Renderer r(no_clouds, CameraConfig{});
    cv::Mat i0, i120, m0, m120;
    r.render(pose, 0.0, 0, i0, &m0);
    r.render(pose, 120.0, 0, i120, &m120);
    EXPECT_LT(cv::mean(i120)[1], 0.9 * cv::mean(i0)[1]);
    EXPECT_EQ(cv::norm(m0, m120, cv::NORM_INF), 0.0);
  }
  Renderer r(world, CameraConfig{});
  cv::Mat i0, i5;
  r.render(pose, 0.0, 0, i0);
  r.render(pose, 5.0, 0, i5);
  // Between 0 s and 5 s the brightness barely changes but the clouds move 4 m.
  cv::Mat d;
  cv::absdiff(i0, i5, d);
  cv::Mat grey;
  cv::cvtColor(d, grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey > 12), 500);
}

TEST(Renderer, OutputsAreReusedAndBadPosesRejected) {
  Renderer r(plain_world("grass", 60.0), CameraConfig{});
  cv::Mat image, mask;
  r.render(Pose2D{}, 0.0, 0, image, &mask);
  const uchar* data = image.data;
  const uchar* mdata = mask.data;
  r.render(Pose2D{1.0, 0.0, 0.5}, 0.1, 1, image, &mask);
  EXPECT_EQ(image.data, data);
  EXPECT_EQ(mask.data, mdata);
  EXPECT_EQ(image.type(), CV_8UC3);
  EXPECT_EQ(mask.type(), CV_8UC1);
  cv::Mat before = image.clone();
  EXPECT_EQ(r.render(Pose2D{std::nan(""), 0.0, 0.0}, 0.0, 0, image), RenderStatus::kBadPose);
  EXPECT_EQ(r.render(Pose2D{0.0, 0.0, 0.0}, INFINITY, 0, image), RenderStatus::kBadPose);
  EXPECT_EQ(cv::norm(before, image, cv::NORM_INF), 0.0);
}

// GIVEN a raster and the analytic geometry THEN they agree on labels away from borders.
TEST(Renderer, RasterisedGroundMatchesRegions) {
  const World world = load_world(worlds_dir() + "/park.yaml");
  Renderer r(world, CameraConfig{});
  int checked = 0, agree = 0;
  for (double x = -14.0; x < 22.0; x += 0.173) {
    for (double y = -10.0; y < 10.0; y += 0.191) {
      ++checked;
      agree += r.ground_label_at(x, y) == label_at(world, x, y) ? 1 : 0;
    }
  }
  EXPECT_GT(static_cast<double>(agree) / checked, 0.995);
  EXPECT_EQ(r.ground_label_at(1000.0, 1000.0), world.ground_label);
}

}  // namespace
}  // namespace exabot::sim
