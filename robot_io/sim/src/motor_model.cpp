#include "exabot/robot_io/motor_model.hpp"

#include <algorithm>
#include <cmath>

namespace exabot::robot_io {

const config::ParamTable<MotorConfig>& motor_table() {
  static const auto table =
      config::ParamTable<MotorConfig>()
          .add("kp", [](auto& c) -> auto& { return c.kp; }, {"", "PID proportional gain (thesis 3.7.2)", 0.0, 1e4})
          .add("ki", [](auto& c) -> auto& { return c.ki; }, {"", "PID integral gain (thesis 3.7.2)", 0.0, 1e4})
          .add("kd", [](auto& c) -> auto& { return c.kd; }, {"", "PID derivative gain (thesis 3.7.2)", 0.0, 1e5})
          .add("pole", [](auto& c) -> auto& { return c.pole; },
               ParamInfo("", "motor model: per-period speed retention").at_least(0.0).below(1.0))
          .add("gain", [](auto& c) -> auto& { return c.gain; },
               ParamInfo("pulses/period per duty unit", "motor model: speed gained per duty unit and period")
                   .above(0.0)
                   .at_most(1.0))
          .add("duty_limit", [](auto& c) -> auto& { return c.duty_limit; },
               ParamInfo("duty units", "|PWM duty| limit").above(0.0).at_most(1e6))
          .add("setpoint_slew_pulses", [](auto& c) -> auto& { return c.setpoint_slew_pulses; },
               ParamInfo("pulses/period per period", "most change of the PID set-point per period").above(0.0).at_most(60.0))
          .add("measurement_resolution_pulses", [](auto& c) -> auto& { return c.measurement_resolution_pulses; },
               {"pulses/period", "QEI velocity measurement resolution (0 = exact)", 0.0, 1.0});
  return table;
}

void MotorConfig::validate() const { motor_table().validate(*this); }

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
