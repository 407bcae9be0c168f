#include "exabot/sim/camera.hpp"

#include <cmath>

namespace exabot::sim {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

const config::ParamTable<CameraConfig>& camera_table() {
  static const auto table =
      config::ParamTable<CameraConfig>()
          .add("width_px", [](auto& c) -> auto& { return c.width_px; }, {"px", "image width", 16, 4096})
          .add("height_px", [](auto& c) -> auto& { return c.height_px; }, {"px", "image height", 16, 4096})
          .add("hfov_deg", [](auto& c) -> auto& { return c.hfov_deg; },
               {"deg", "horizontal field of view (thesis 4.9: 3.5 mm lens, 1/3\" chip)", 10.0, 170.0})
          .add("camera_height_m", [](auto& c) -> auto& { return c.height_m; },
               {"m", "optical centre above the ground (ExaBot: 0.4)", 0.05, 3.0})
          .add("tilt_deg", [](auto& c) -> auto& { return c.tilt_deg; },
               {"deg", "camera pitch down from horizontal (positive looks down)", -45.0, 80.0})
          .add("camera_forward_offset_m", [](auto& c) -> auto& { return c.forward_offset_m; },
               {"m", "optical centre ahead of the robot centre", -1.0, 1.0});
  return table;
}

void CameraConfig::validate() const { camera_table().validate(*this); }

PinholeCamera::PinholeCamera(const CameraConfig& config) : config_(config) {
  config_.validate();
  focal_px_ = 0.5 * config_.width_px / std::tan(0.5 * config_.hfov_deg * kDegToRad);
  const double tilt = config_.tilt_deg * kDegToRad;
  // Pitching down by `tilt` turns the forward axis towards -z; right stays horizontal.
  forward_ = cv::Vec3d(std::cos(tilt), 0.0, -std::sin(tilt));
  right_ = cv::Vec3d(0.0, -1.0, 0.0);
  down_ = cv::Vec3d(-std::sin(tilt), 0.0, -std::cos(tilt));
}

cv::Vec3d PinholeCamera::ray_robot(double u_px, double v_px) const {
  const double a = (u_px - cx_px()) / focal_px_;
  const double b = (v_px - cy_px()) / focal_px_;
  return forward_ + a * right_ + b * down_;
}

cv::Point3d PinholeCamera::optical_centre(const Pose2D& pose) const {
  return {pose.x_m + config_.forward_offset_m * std::cos(pose.yaw_rad),
          pose.y_m + config_.forward_offset_m * std::sin(pose.yaw_rad), config_.height_m};
}

bool PinholeCamera::project(const Pose2D& pose, const cv::Point3d& world_m,
                            cv::Point2d& pixel) const {
  const cv::Point3d c = optical_centre(pose);
  const double dx = world_m.x - c.x;
  const double dy = world_m.y - c.y;
  const double cs = std::cos(pose.yaw_rad);
  const double sn = std::sin(pose.yaw_rad);
  // World offset into the robot frame (rotate by -yaw).
  const cv::Vec3d p(cs * dx + sn * dy, -sn * dx + cs * dy, world_m.z - c.z);
  const double z = p.dot(forward_);
  if (z <= 1e-9) {
    return false;
  }
  pixel.x = cx_px() + focal_px_ * p.dot(right_) / z;
  pixel.y = cy_px() + focal_px_ * p.dot(down_) / z;
  return true;
}

double PinholeCamera::horizon_row_px() const {
  return cy_px() - focal_px_ * std::tan(config_.tilt_deg * kDegToRad);
}

}  // namespace exabot::sim
