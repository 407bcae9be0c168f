// One ExaBot motor as the firmware sees it: the thesis' velocity-form PID (Algorithm 1, 3.7.2)
// driving a first-order DC-motor model, advanced once per PID period (8.1 ms).
//
// Units: speeds in encoder pulses per PID period, PWM duty in "duty units" (signed, limited
// to +-duty_limit). The model constants are ours (the thesis gives no motor model); they are
// chosen so that the thesis gains Kp 8, Ki 4, Kd 400 settle 5..30 pulses/period in < 100 periods
// as in Fig. 3.10 (see README "PID settling" for the measured numbers).
#pragma once

#include <cstdint>

#include "exabot/robot_io/drive_config.hpp"

namespace exabot::robot_io {

// Ranges and units: motor_table() (motor_model.cpp).
struct MotorConfig {
  double kp = 8.0;    // thesis 3.7.2
  double ki = 4.0;
  double kd = 400.0;
  // speed(k+1) = pole * speed(k) + gain * duty(k): time constant -8.1 ms / ln(0.92) ~ 97 ms.
  double pole = 0.92;
  double gain = 0.0036;
  double duty_limit = 1000;  // top speed gain*limit/(1-pole) = 45 pulses/period
  // The set-point seen by the PID ramps by at most this much per period: a step of 30 would
  // otherwise kick the output by Kd*30 and wind the double integration up into saturation.
  double setpoint_slew_pulses = 1.0;
  // QEI velocity-mode resolution (timer capture of the pulse period, finer than one count).
  double measurement_resolution_pulses = 1.0 / 16.0;
  void validate() const;  // motor_table().validate(*this): throws ConfigError naming the key
};

const config::ParamTable<MotorConfig>& motor_table();

class MotorPid {
 public:
  explicit MotorPid(const MotorConfig& config) noexcept : config_(&config) {}

  void set_target(int pulses) noexcept { target_ = pulses; }
  int target() const noexcept { return target_; }
  // One PID period: measure, update duty, advance the motor. Returns the pulses the shaft
  // turned during this period (fractional; the encoder counts its integer part).
  double step() noexcept;

  double speed() const noexcept { return speed_; }          // true speed, pulses/period
  double measured() const noexcept { return measured_; }    // what the PID saw last period
  double duty() const noexcept { return duty_; }
  void reset() noexcept;

 private:
  const MotorConfig* config_;
  int target_ = 0;
  double ramped_target_ = 0;
  double speed_ = 0, measured_ = 0, duty_ = 0;
  double integral_ = 0, previous_error_ = 0;
};

// Step response measurement (thesis Fig. 3.10): runs a fresh motor at `from` until steady, then
// steps to `to`; returns the first period after which the true speed stays within
// max(0.5, 5 % of |to|) pulses/period for the rest of max_periods, or -1 if it never settles.
int settling_periods(const MotorConfig& config, int from, int to, int max_periods = 400);

}  // namespace exabot::robot_io
