// Pinhole geometry of the simulated camera: projection, rays, horizon, configuration errors.
#include <gtest/gtest.h>

#include <cmath>

#include "exabot/sim/camera.hpp"
#include "exabot/testkit/param_table_sweep.hpp"

namespace exabot::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// GIVEN a camera at 0.4 m with tilt t, WHEN a ground point straight ahead at distance d is
// projected, THEN it lands on the centre column at row cy + f tan(atan(h/d) - t).
TEST(PinholeCamera, GroundPointAheadProjectsToExpectedRow) {
  for (double tilt_deg : {0.0, 5.0, 10.0, 25.0}) {
    for (double d : {0.8, 1.5, 3.0, 10.0}) {
      CameraConfig c;
      c.tilt_deg = tilt_deg;
      const PinholeCamera cam(c);
      for (double yaw_deg : {0.0, 37.0, -120.0}) {
        const Pose2D pose{2.0, -1.0, yaw_deg * kDeg};
        const cv::Point3d p(pose.x_m + d * std::cos(pose.yaw_rad),
                            pose.y_m + d * std::sin(pose.yaw_rad), 0.0);
        cv::Point2d px;
        ASSERT_TRUE(cam.project(pose, p, px));
        const double f = cam.focal_px();
        EXPECT_NEAR(px.x, 0.5 * c.width_px, 1e-9);
        EXPECT_NEAR(px.y, 0.5 * c.height_px + f * std::tan(std::atan(0.4 / d) - tilt_deg * kDeg),
                    1e-9);
      }
    }
  }
}

// GIVEN zero tilt, WHEN a ground point lies to the left of the optical axis, THEN it appears
// left of centre by f * lateral / forward (pinhole), below the centre by f * h / forward.
TEST(PinholeCamera, LateralGroundPointAtZeroTilt) {
  CameraConfig c;
  c.tilt_deg = 0.0;
  c.width_px = 640;
  c.height_px = 480;
  const PinholeCamera cam(c);
  cv::Point2d px;
  ASSERT_TRUE(cam.project(Pose2D{}, cv::Point3d(4.0, 1.0, 0.0), px));
  EXPECT_NEAR(px.x, 320.0 - cam.focal_px() * 1.0 / 4.0, 1e-9);
  EXPECT_NEAR(px.y, 240.0 + cam.focal_px() * 0.4 / 4.0, 1e-9);
}

// GIVEN any pixel below the horizon, WHEN its ray is intersected with the ground and the point
// projected back, THEN the same pixel comes out (ray_robot and project are inverse).
TEST(PinholeCamera, RayAndProjectionAreInverse) {
  CameraConfig c;
  c.tilt_deg = 12.0;
  c.forward_offset_m = 0.1;
  const PinholeCamera cam(c);
  const Pose2D pose{-3.0, 4.0, 1.1};
  for (double v = cam.horizon_row_px() + 2.0; v < c.height_px; v += 17.0) {
    for (double u = 0.5; u < c.width_px; u += 23.0) {
      const cv::Vec3d d = cam.ray_robot(u, v);
      ASSERT_LT(d[2], 0.0);
      const double t = c.height_m / -d[2];
      const cv::Point3d o = cam.optical_centre(pose);
      const double cs = std::cos(pose.yaw_rad), sn = std::sin(pose.yaw_rad);
      const cv::Point3d g(o.x + t * (cs * d[0] - sn * d[1]), o.y + t * (sn * d[0] + cs * d[1]), 0.0);
      cv::Point2d px;
      ASSERT_TRUE(cam.project(pose, g, px));
      EXPECT_NEAR(px.x, u, 1e-6);
      EXPECT_NEAR(px.y, v, 1e-6);
    }
  }
}

// GIVEN zero tilt THEN the horizon is the principal point's row; tilting down raises it.
TEST(PinholeCamera, HorizonRow) {
  CameraConfig c;
  c.tilt_deg = 0.0;
  EXPECT_DOUBLE_EQ(PinholeCamera(c).horizon_row_px(), 120.0);
  c.tilt_deg = 10.0;
  const PinholeCamera tilted(c);
  EXPECT_NEAR(tilted.horizon_row_px(), 120.0 - tilted.focal_px() * std::tan(10.0 * kDeg), 1e-9);
  // A point far away at the camera's height projects onto the horizon row.
  cv::Point2d px;
  ASSERT_TRUE(tilted.project(Pose2D{}, cv::Point3d(1e6, 0.0, c.height_m), px));
  EXPECT_NEAR(px.y, tilted.horizon_row_px(), 1e-6);
}

TEST(PinholeCamera, FocalFromFieldOfView) {
  CameraConfig c;
  c.hfov_deg = 90.0;
  c.width_px = 640;
  c.height_px = 480;
  EXPECT_NEAR(PinholeCamera(c).focal_px(), 320.0, 1e-9);
}

TEST(PinholeCamera, PointsBehindAreRejected) {
  const PinholeCamera cam{CameraConfig{}};
  cv::Point2d px;
  EXPECT_FALSE(cam.project(Pose2D{}, cv::Point3d(-2.0, 0.0, 0.0), px));
  EXPECT_FALSE(cam.project(Pose2D{0, 0, M_PI}, cv::Point3d(2.0, 0.0, 0.0), px));
}

// GIVEN an invalid field WHEN validating THEN ConfigError names that field's parameter key.
TEST(CameraConfig, InvalidFieldsAreRejectedByName) {
  struct Case {
    const char* field;
    void (*spoil)(CameraConfig&);
  };
  const Case cases[] = {
      {"width_px", [](CameraConfig& c) { c.width_px = 8; }},
      {"height_px", [](CameraConfig& c) { c.height_px = 5000; }},
      {"hfov_deg", [](CameraConfig& c) { c.hfov_deg = 179.0; }},
      {"hfov_deg", [](CameraConfig& c) { c.hfov_deg = std::nan(""); }},
      {"camera_height_m", [](CameraConfig& c) { c.height_m = 0.0; }},
      {"tilt_deg", [](CameraConfig& c) { c.tilt_deg = 95.0; }},
      {"camera_forward_offset_m", [](CameraConfig& c) { c.forward_offset_m = 2.0; }},
  };
  EXPECT_NO_THROW(CameraConfig{}.validate());
  for (const Case& k : cases) {
    CameraConfig c;
    k.spoil(c);
    EXPECT_THROW(c.validate(), ConfigError) << k.field;
    EXPECT_THROW(PinholeCamera{c}, ConfigError) << k.field;
    try {
      c.validate();
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), k.field) << e.what();
    }
  }
}

// GIVEN the defaults WHEN each entry of the camera table takes a value just outside its range
// THEN validate() throws ConfigError naming that entry's key.
TEST(CameraConfig, GivenTheDefaults_WhenEachTableEntryLeavesItsRange_ThenConfigErrorNamesTheKey) {
  EXPECT_EQ(exabot::testing::expect_table_rejects_out_of_range(camera_table()), 12U);
  EXPECT_EQ(camera_table().entries().size(), 6U) << "every CameraConfig field has an entry";
}

}  // namespace
}  // namespace exabot::sim
