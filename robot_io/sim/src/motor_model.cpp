#include "exabot/robot_io/motor_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace exabot::robot_io {

namespace {
void check(const char* field, double value, double lo, double hi, bool lo_open, bool hi_open) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && (hi_open ? value < hi : value <= hi);
  if (!ok) {
    std::ostringstream s;
    s << "motor." << field << ": " << value << " outside " << (lo_open ? "(" : "[") << lo << ", " << hi
      << (hi_open ? ")" : "]");
    throw ConfigError(s.str());
  }
}
}  // namespace

void MotorConfig::validate() const {
  check("kp", kp, 0, 1e4, false, false);
  check("ki", ki, 0, 1e4, false, false);
  check("kd", kd, 0, 1e5, false, false);
  check("pole", pole, 0, 1, false, true);
  check("gain", gain, 0, 1, true, false);
  check("duty_limit", duty_limit, 0, 1e6, true, false);
  check("setpoint_slew_pulses", setpoint_slew_pulses, 0, 60, true, false);
  check("measurement_resolution_pulses", measurement_resolution_pulses, 0, 1, false, false);
}

double MotorPid::step() noexcept {
  const MotorConfig& c = *config_;
  const double slew = c.setpoint_slew_pulses;
  ramped_target_ = std::clamp(static_cast<double>(target_), ramped_target_ - slew, ramped_target_ + slew);
  const double q = c.measurement_resolution_pulses;
  measured_ = q > 0 ? std::round(speed_ / q) * q : speed_;
  // Algorithm 1 (thesis 3.7.2): output = previous_output + Kp e + Ki sum(e) + Kd (e - e_prev).
  const double error = ramped_target_ - measured_;
  const double integral = integral_ + error;
  double duty = duty_ + c.kp * error + c.ki * integral + c.kd * (error - previous_error_);
  if (std::abs(duty) > c.duty_limit) {
    duty = std::clamp(duty, -c.duty_limit, c.duty_limit);  // saturated: stop integrating (anti-windup)
  } else {
    integral_ = integral;
  }
  previous_error_ = error;
  duty_ = duty;
  speed_ = c.pole * speed_ + c.gain * duty_;
  return speed_;
}

void MotorPid::reset() noexcept {
  target_ = 0;
  ramped_target_ = speed_ = measured_ = duty_ = integral_ = previous_error_ = 0;
}

int settling_periods(const MotorConfig& config, int from, int to, int max_periods) {
  MotorPid pid(config);
  pid.set_target(from);
  for (int i = 0; i < 1000; ++i) pid.step();
  pid.set_target(to);
  const double tol = std::max(0.5, 0.05 * std::abs(to));
  int settled_at = 0;
  for (int k = 0; k < max_periods; ++k) {
    if (std::abs(pid.step() - to) > tol) settled_at = k + 1;
  }
  return settled_at >= max_periods ? -1 : settled_at;
}

}  // namespace exabot::robot_io
