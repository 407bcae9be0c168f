// FirmwareEmulator: a simulated ExaBot behind the same wire protocol as the real one.
// Per motor the thesis PID on a DC-motor model every PID period; the true pose integrated with
// configurable systematic odometry errors and seeded random slip; telemetry every
// telemetry_period_s; IR, sonar and bumpers against a SimWorld. Transport-free: feed it command
// bytes, call step() once per PID period, send telemetry() when step() says it is due.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <random>
#include <span>

#include "exabot/robot_io/drive_config.hpp"
#include "exabot/robot_io/motor_model.hpp"
#include "exabot/robot_io/protocol.hpp"
#include "exabot/robot_io/range_conversion.hpp"
#include "exabot/robot_io/sim_world.hpp"

namespace exabot::robot_io {

// Systematic and random odometry errors of the simulated robot (Borenstein's UMBmark classes).
// Ranges and units of these and EmulatorConfig: emulator_table() (firmware_emulator.cpp).
struct OdometryErrors {
  double right_wheel_scale = 1.0;  // true / nominal effective wheel diameter, right
  double left_wheel_scale = 1.0;   // true / nominal effective wheel diameter, left
  double track_width_scale = 1.0;  // true / nominal track width
  double slip_stddev = 0.0;        // relative per-period travel noise per wheel
  std::uint64_t seed = 1;          // random slip seed
};

// True pose of the simulated robot (what /sim/ground_truth will publish).
struct TruePose {
  double time_s = 0;                       // simulated time since start
  double x_m = 0, y_m = 0, theta_rad = 0;  // world frame
  double distance_m = 0;                   // path length travelled
};

struct EmulatorConfig {
  // Geometry, wire choices and IR table shared with the host (nominal values): only the fields
  // of robot_facts_table() are used and validated; the host's limits are not the firmware's.
  DriveConfig drive;
  MotorConfig motor;
  OdometryErrors errors;
  double telemetry_period_s = 0.1;  // ~10 Hz on the real robot
  double robot_radius_m = 0.15;     // bumper/collision radius: half the 229x203 mm diagonal
  double bumper_reach_m = 0.005;    // contact distance beyond the radius that presses a bumper
  double sonar_beam_half_angle_rad = 0.26;  // rays at 0 and +-this angle (SRF05 cone ~ 30 deg)
  double start_x_m = 0, start_y_m = 0, start_theta_rad = 0;  // initial true pose
  SimWorld world;  // loaded by the shell from a file, not a parameter
  void validate() const;  // emulator_table().validate(*this): throws ConfigError naming the key
};

// Keys: the start pose, then emulator_model_table().
const config::ParamTable<EmulatorConfig>& emulator_table();
// Everything but the start pose (for a shell that places the robot itself, e.g. the simulator):
// the odometry errors (right_wheel_scale, left_wheel_scale, track_width_scale, slip_stddev,
// slip_seed = errors.seed: no prefix, the compositions' names), telemetry_period_s, the robot
// facts (robot_facts_table(), the same keys as robot_io's), the contact geometry, and the
// motor model as "motor.<field>".
const config::ParamTable<EmulatorConfig>& emulator_model_table();

// IR ring layout (AN0..AN7): bearing in base_link, rad, sensors on the robot_radius circle.
inline constexpr std::array<double, kIrChannels> kIrBearingsRad = {
    0.0, 0.7853981633974483, 1.5707963267948966, 2.356194490192345,
    3.141592653589793, -2.356194490192345, -1.5707963267948966, -0.7853981633974483};

class FirmwareEmulator {
 public:
  explicit FirmwareEmulator(EmulatorConfig config);  // validates; throws ConfigError

  // Applies one command packet; returns the decoder's status (counted).
  DecodeStatus on_command(std::span<const std::uint8_t> bytes) noexcept;
  // Advances one PID period. Returns true when a telemetry packet is due.
  bool step() noexcept;
  // Builds the telemetry packet (encoder deltas since the previous call) and calls the
  // ground-truth hook.
  TelemetryBytes telemetry() noexcept;

  void set_ground_truth_hook(std::function<void(const TruePose&)> hook) { hook_ = std::move(hook); }
  const TruePose& true_pose() const noexcept { return pose_; }
  double sim_time_s() const noexcept { return pose_.time_s; }
  double period_s() const noexcept { return config_.drive.pid_period_s; }
  const MotorPid& motor(int index) const noexcept { return index == 0 ? right_ : left_; }  // 0 right, 1 left
  bool sensor_powered(SensorGroup group) const noexcept { return power_[static_cast<std::size_t>(group)]; }
  const DecodeCounters& command_counters() const noexcept { return counters_; }
  const EmulatorConfig& config() const noexcept { return config_; }
  bool bumper_pressed(int index) const noexcept;  // 0 right-front, 1 left-front

 private:
  double sense_ir(int channel) const noexcept;
  double sense_sonar() const noexcept;

  EmulatorConfig config_;
  MotorPid right_, left_;
  IrLinearizer ir_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> slip_{0.0, 1.0};
  TruePose pose_;
  std::array<bool, kSensorGroupCount> power_{};
  DecodeCounters counters_;
  // Encoder accounting in motor pulses (signed, motor direction).
  std::array<double, 2> shaft_position_{};   // fractional shaft travel since start
  std::array<std::int64_t, 2> counted_{};    // integer pulses counted since start
  std::array<std::int64_t, 2> reported_{};   // pulses already reported in telemetry
  int steps_since_telemetry_ = 0;
  int steps_per_telemetry_ = 12;
  std::function<void(const TruePose&)> hook_;
};

}  // namespace exabot::robot_io
