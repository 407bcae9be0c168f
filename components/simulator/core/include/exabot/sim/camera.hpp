#pragma once
// Pinhole camera mounted on the simulated ExaBot (thesis 4.9: a 320x240 firewire camera looking
// along the direction of motion). No lens distortion: the thesis' images were undistorted.
//
// Frames: robot frame x forward, y left, z up (origin on the ground below the robot centre);
// camera frame x right, y down, z forward. Pixel (col, row) index i covers [i, i+1); the
// principal point is the image centre (width/2, height/2) in those continuous coordinates.

#include <opencv2/core.hpp>

#include "exabot/config/param_table.hpp"

namespace exabot::sim {

// The one configuration error of every core (field = the parameter key, reason).
using ConfigError = exabot::config::ConfigError;

// Ranges, units and descriptions: camera_table() (camera.cpp).
struct CameraConfig {
  int width_px = 320;             // 320x240 as in the thesis; 640x480 also used
  int height_px = 240;
  double hfov_deg = 65.0;         // horizontal field of view (3.5 mm lens, 1/3" chip)
  double height_m = 0.4;          // optical centre above the ground (ExaBot: 0.4)
  double tilt_deg = 10.0;         // pitch down from horizontal (positive looks down)
  double forward_offset_m = 0.0;  // optical centre ahead of the robot centre

  // camera_table().validate(*this): throws ConfigError naming the key.
  void validate() const;
};

// Keys are the simulator component's parameter names: the field names, except height_m and
// forward_offset_m, which are camera_height_m and camera_forward_offset_m (in the simulator's
// flat parameter list "height_m" would not say whose height).
const config::ParamTable<CameraConfig>& camera_table();

// Robot pose in the world frame.
struct Pose2D {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;  // heading, counter-clockwise from world x
};

class PinholeCamera {
 public:
  explicit PinholeCamera(const CameraConfig& config);  // validates

  const CameraConfig& config() const { return config_; }
  double focal_px() const { return focal_px_; }
  double cx_px() const { return 0.5 * config_.width_px; }
  double cy_px() const { return 0.5 * config_.height_px; }

  // Direction (robot frame, not normalised: camera-frame z component is 1) of the ray through
  // continuous image point (u, v).
  cv::Vec3d ray_robot(double u_px, double v_px) const;

  // Projects a world point seen from `pose`. Returns false when the point is behind the camera
  // (or on its plane); otherwise writes continuous pixel coordinates (may be outside the image).
  bool project(const Pose2D& pose, const cv::Point3d& world_m, cv::Point2d& pixel) const;

  // Camera optical centre in the world frame for a robot pose.
  cv::Point3d optical_centre(const Pose2D& pose) const;

  // Continuous row of the horizon (rays parallel to the ground): cy - f tan(tilt).
  double horizon_row_px() const;

 private:
  CameraConfig config_;
  double focal_px_;
  cv::Vec3d forward_, right_, down_;  // camera axes in the robot frame
};

}  // namespace exabot::sim
