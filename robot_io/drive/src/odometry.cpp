#include "exabot/robot_io/odometry.hpp"

#include <cmath>

namespace exabot::robot_io {

int Odometry::delta_pulses(std::uint8_t byte, std::optional<std::uint8_t>& previous) const noexcept {
  if (config_->encoder_meaning == EncoderMeaning::delta_since_last_packet) {
    return decode_encoder_delta(byte);
  }
  // Wrapping counter: the shortest signed difference modulo 256 (|delta| < 128 per packet).
  int delta = 0;
  if (previous) delta = decode_encoder_delta(static_cast<std::uint8_t>(byte - *previous));
  previous = byte;
  return delta;
}

void Odometry::update(std::uint8_t right_byte, std::uint8_t left_byte, double dt_s) noexcept {
  const int right = config_->right_wheel_sign * delta_pulses(right_byte, prev_right_);
  const int left = config_->left_wheel_sign * delta_pulses(left_byte, prev_left_);
  integrate(right * config_->meters_per_pulse, left * config_->meters_per_pulse, dt_s);
}

void Odometry::integrate(double dr, double dl, double dt_s) noexcept {
  const double b = config_->track_width_m;
  const double ds = 0.5 * (dr + dl);
  const double dth = (dr - dl) / b;
  const double a = state_.theta_rad + 0.5 * dth;
  const double ca = std::cos(a), sa = std::sin(a);

  // Covariance: P' = Fp P Fp^T + Fu Q Fu^T, Q = diag(k|dr|, k|dl|).
  const double fp[9] = {1, 0, -ds * sa, 0, 1, ds * ca, 0, 0, 1};
  const double fu[6] = {0.5 * ca - ds / (2 * b) * sa, 0.5 * ca + ds / (2 * b) * sa,
                        0.5 * sa + ds / (2 * b) * ca, 0.5 * sa - ds / (2 * b) * ca,
                        1.0 / b, -1.0 / b};
  const double q[2] = {config_->wheel_variance_per_m * std::abs(dr), config_->wheel_variance_per_m * std::abs(dl)};
  const auto& p = state_.covariance;
  double fpp[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += fp[i * 3 + k] * p[static_cast<std::size_t>(k * 3 + j)];
      fpp[i * 3 + j] = s;
    }
  std::array<double, 9> np{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += fpp[i * 3 + k] * fp[j * 3 + k];
      for (int k = 0; k < 2; ++k) s += fu[i * 2 + k] * q[k] * fu[j * 2 + k];
      np[static_cast<std::size_t>(i * 3 + j)] = s;
    }
  state_.covariance = np;

  state_.x_m += ds * ca;
  state_.y_m += ds * sa;
  state_.theta_rad = std::remainder(state_.theta_rad + dth, 2 * std::numbers::pi);
  state_.distance_m += std::abs(ds);
  if (dt_s > 0) {
    state_.linear_mps = ds / dt_s;
    state_.angular_radps = dth / dt_s;
  }
  ++state_.updates;
}

void Odometry::reset() noexcept {
  state_ = {};
  prev_right_.reset();
  prev_left_.reset();
}

}  // namespace exabot::robot_io
