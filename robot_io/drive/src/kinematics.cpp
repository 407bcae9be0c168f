#include "exabot/robot_io/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace exabot::robot_io {

WheelRates twist_to_wheel_rates(double linear_mps, double angular_radps, const DriveConfig& c) noexcept {
  const double half = 0.5 * c.track_width_m * angular_radps;
  const double scale = 1.0 / c.mps_per_pulse_rate();
  return WheelRates{(linear_mps + half) * scale, (linear_mps - half) * scale};
}

int apply_dead_band(int pulses, const DriveConfig& c) noexcept {
  const int band = c.dead_band_pulses;
  const int mag = std::abs(pulses);
  if (pulses == 0 || mag >= band) return pulses;
  const int sign = pulses > 0 ? 1 : -1;
  switch (c.dead_band_mode) {
    case DeadBandMode::zero: return 0;
    case DeadBandMode::minimum: return sign * band;
    case DeadBandMode::nearest: return 2 * mag >= band ? sign * band : 0;
  }
  return 0;
}

WheelSpeeds quantize_wheel_rates(WheelRates r, const DriveConfig& c) noexcept {
  if (!std::isfinite(r.right) || !std::isfinite(r.left)) return {};
  const double peak = std::max(std::abs(r.right), std::abs(r.left));
  if (peak > c.max_wheel_pulses) {
    const double s = c.max_wheel_pulses / peak;
    r.right *= s;
    r.left *= s;
  }
  WheelSpeeds w{static_cast<int>(std::lround(r.right)), static_cast<int>(std::lround(r.left))};
  w.right_pulses = apply_dead_band(w.right_pulses, c);
  w.left_pulses = apply_dead_band(w.left_pulses, c);
  return w;
}

CommandBytes encode_wheel_speeds(WheelSpeeds s, const DriveConfig& c) noexcept {
  return encode_both_motors(c.right_wheel_sign * s.right_pulses, c.left_wheel_sign * s.left_pulses,
                            c.negative_speed_encoding);
}

namespace {
double step_toward(double current, double target, double max_step) {
  if (target > current + max_step) return current + max_step;
  if (target < current - max_step) return current - max_step;
  return target;
}
}  // namespace

Twist2d TwistLimiter::step(Twist2d target, double dt_s) noexcept {
  const DriveConfig& c = *config_;
  if (!std::isfinite(target.linear_mps) || !std::isfinite(target.angular_radps)) target = {};
  target.linear_mps = std::clamp(target.linear_mps, -c.max_linear_mps, c.max_linear_mps);
  target.angular_radps = std::clamp(target.angular_radps, -c.max_angular_radps, c.max_angular_radps);
  dt_s = std::max(0.0, dt_s);
  current_.linear_mps = step_toward(current_.linear_mps, target.linear_mps, c.max_linear_accel_mps2 * dt_s);
  current_.angular_radps =
      step_toward(current_.angular_radps, target.angular_radps, c.max_angular_accel_radps2 * dt_s);
  return current_;
}

}  // namespace exabot::robot_io
