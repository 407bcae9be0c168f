#include "exabot/sim/camera.hpp"

#include <cmath>
#include <string>

namespace exabot::sim {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

void require(bool ok, const char* field, const std::string& reason) {
  if (!ok) {
    throw CameraConfigError(std::string("camera.") + field + ": " + reason);
  }
}

}  // namespace

void CameraConfig::validate() const {
  require(width_px >= 16 && width_px <= 4096, "width_px",
          "must be 16..4096, got " + std::to_string(width_px));
  require(height_px >= 16 && height_px <= 4096, "height_px",
          "must be 16..4096, got " + std::to_string(height_px));
  require(std::isfinite(hfov_deg) && hfov_deg >= 10.0 && hfov_deg <= 170.0, "hfov_deg",
          "must be 10..170 degrees, got " + std::to_string(hfov_deg));
  require(std::isfinite(height_m) && height_m >= 0.05 && height_m <= 3.0, "height_m",
          "must be 0.05..3 m, got " + std::to_string(height_m));
  require(std::isfinite(tilt_deg) && tilt_deg >= -45.0 && tilt_deg <= 80.0, "tilt_deg",
          "must be -45..80 degrees, got " + std::to_string(tilt_deg));
  require(std::isfinite(forward_offset_m) && std::abs(forward_offset_m) <= 1.0,
          "forward_offset_m", "must be -1..1 m, got " + std::to_string(forward_offset_m));
}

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
