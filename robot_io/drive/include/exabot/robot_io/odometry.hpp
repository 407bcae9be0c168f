// Differential-drive odometry from encoder pulses, with a covariance that grows with the
// distance each wheel travelled (wheel travel variance k * |d|, propagated through the motion
// Jacobians; Siegwart & Nourbakhsh's error model).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "exabot/robot_io/drive_config.hpp"

namespace exabot::robot_io {

struct OdometryState {
  double x_m = 0, y_m = 0, theta_rad = 0;      // pose in the odom frame (theta wrapped to (-pi, pi])
  double linear_mps = 0, angular_radps = 0;    // last measured twist in base_link
  double distance_m = 0;                       // total |path length| travelled
  std::array<double, 9> covariance{};          // row-major 3x3 over (x, y, theta): m^2, m rad, rad^2
  std::uint64_t updates = 0;                   // telemetry packets integrated
};

class Odometry {
 public:
  explicit Odometry(const DriveConfig& config) noexcept : config_(&config) {}

  // Integrates one telemetry packet's encoder bytes (raw, as on the wire). dt_s is the time
  // since the previous packet (used for the twist only; <= 0 leaves the twist unchanged).
  void update(std::uint8_t right_encoder_byte, std::uint8_t left_encoder_byte, double dt_s) noexcept;
  // Integrates forward wheel travels directly (m).
  void integrate(double right_m, double left_m, double dt_s) noexcept;
  void reset() noexcept;

  const OdometryState& state() const noexcept { return state_; }

 private:
  int delta_pulses(std::uint8_t byte, std::optional<std::uint8_t>& previous) const noexcept;

  const DriveConfig* config_;
  OdometryState state_{};
  std::optional<std::uint8_t> prev_right_, prev_left_;  // for wrapping_counter
};

}  // namespace exabot::robot_io
