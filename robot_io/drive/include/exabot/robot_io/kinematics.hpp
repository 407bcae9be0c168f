// Twist (m/s, rad/s, base_link) <-> wheel speeds in pulses per PID period; differential drive.
#pragma once

#include "exabot/robot_io/drive_config.hpp"

namespace exabot::robot_io {

// Forward speeds of the two caterpillars (before the mirrored-mounting sign).
struct WheelSpeeds {
  int right_pulses = 0;  // pulses per PID period, forward positive
  int left_pulses = 0;
  bool operator==(const WheelSpeeds&) const = default;
};

// Unrounded wheel speeds in pulses/period for a twist: v_r,l = v +- w * track / 2.
struct WheelRates {
  double right = 0;
  double left = 0;
};
WheelRates twist_to_wheel_rates(double linear_mps, double angular_radps, const DriveConfig& config) noexcept;

// Rounds, scales both wheels down together when one exceeds max_wheel_pulses (keeps curvature),
// then applies the dead band to each wheel.
WheelSpeeds quantize_wheel_rates(WheelRates rates, const DriveConfig& config) noexcept;

// Applies the dead band of `config` to one wheel speed.
int apply_dead_band(int pulses, const DriveConfig& config) noexcept;

// The 0x03 packet for forward wheel speeds (applies the per-wheel signs).
CommandBytes encode_wheel_speeds(WheelSpeeds speeds, const DriveConfig& config) noexcept;

// Twist of a pair of wheel travels (m) over dt_s.
struct Twist2d {
  double linear_mps = 0;
  double angular_radps = 0;
};

// Limits |v|, |w| and their rate of change; state is the last output.
class TwistLimiter {
 public:
  explicit TwistLimiter(const DriveConfig& config) noexcept : config_(&config) {}
  // Moves the output toward `target` (clamped to the speed limits) by at most accel * dt_s.
  Twist2d step(Twist2d target, double dt_s) noexcept;
  // Sets the output immediately (safety stops bypass the acceleration limit).
  void reset(Twist2d value = {}) noexcept { current_ = value; }
  Twist2d current() const noexcept { return current_; }

 private:
  const DriveConfig* config_;
  Twist2d current_{};
};

}  // namespace exabot::robot_io
