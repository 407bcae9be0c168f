// Configuration of the host-side drive core (robot_io). Defaults here; range, unit and
// description of every field in drive_table() (drive_config.cpp), which validate() applies.
// Facts: thesis Ch. 3 (geometry, PID period), shared/EXABOT_PROTOCOL.md; choices: PROTOCOL.md.
#pragma once

#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "exabot/config/param_table.hpp"
#include "exabot/robot_io/protocol.hpp"

namespace exabot::robot_io {

// A configuration value is invalid: the field (parameter key) and the reason. The one
// configuration error of every core; transports keep TransportError for what the OS refuses.
using ConfigError = exabot::config::ConfigError;

// Meaning of the telemetry encoder bytes (PROTOCOL.md `encoder_meaning`).
enum class EncoderMeaning : std::uint8_t {
  delta_since_last_packet,  // default: signed pulses counted since the previous telemetry packet
  wrapping_counter,         // unsigned pulse counter modulo 256; host differentiates
};

// What happens to a wheel speed below the dead band (PROTOCOL.md `dead_band_mode`).
enum class DeadBandMode : std::uint8_t {
  nearest,  // default: |v| < band/2 -> 0, band/2 <= |v| < band -> +-band
  zero,     // |v| < band -> 0
  minimum,  // 0 < |v| < band -> +-band
};

// One (raw, distance) point of the IR linearisation table.
struct IrTablePoint {
  int raw = 0;            // raw reading 0..255
  double distance_m = 0;  // distance for that reading, metres, > 0
};

// Default GP2D120 table: 1/d linear in the raw value through 39 -> 0.35 m and 157 -> 0.07 m
// (EXABOT_PROTOCOL.md: usable range 39..157 = 350..70 mm), plus the documented extremes
// 0 -> 0.80 m and 159 -> 0.06 m so that the emulator can produce out-of-range readings.
std::vector<IrTablePoint> default_ir_table();

struct DriveConfig {
  // --- geometry (thesis 3.6, 3.7.2) ---
  double meters_per_pulse = std::numbers::pi * 0.0635 / 624.0;  // 63.5 mm wheel, 624 pulses/rev
  double pid_period_s = 0.0081;  // 122.5 Hz firmware loop (thesis 3.7.2)
  double track_width_m = 0.18;   // not in the thesis: calibrate
  // --- wire format choices (PROTOCOL.md) ---
  NegativeSpeedEncoding negative_speed_encoding = NegativeSpeedEncoding::twos_complement;
  int right_wheel_sign = +1;  // motor byte sign that drives the right wheel forward
  int left_wheel_sign = -1;   // mirrored mounting: the left motor turns backwards to go forward
  EncoderMeaning encoder_meaning = EncoderMeaning::delta_since_last_packet;
  // --- limits (parameter keys max_speed_m_s, max_angular_speed_rad_s, max_accel_m_s2,
  // max_angular_accel_rad_s2: the compositions' names, kept) ---
  double max_linear_mps = 0.5;
  double max_angular_radps = 2.0;
  double max_linear_accel_mps2 = 1.0;
  double max_angular_accel_radps2 = 6.0;
  int max_wheel_pulses = 30;  // both wheels scaled together to keep the curvature
  int dead_band_pulses = 6;   // motors unreliable below ~20 % of 30
  DeadBandMode dead_band_mode = DeadBandMode::nearest;
  // --- safety ---
  double cmd_timeout_ms = 250;
  double telemetry_timeout_ms = 500;
  bool bumper_blocks_forward = true;  // a pressed bumper clamps linear speed to <= 0 until released
  // --- odometry ---
  double wheel_variance_per_m = 1e-4;
  // --- range sensors: the IR linearisation table as two lists of equal length (>= 2 points),
  // raw strictly increasing, distance strictly decreasing (default_ir_table()) ---
  std::vector<int> ir_table_raw = ir_raw_of(default_ir_table());
  std::vector<double> ir_table_distance_m = ir_distance_of(default_ir_table());
  int ir_min_valid_raw = 39;   // readings below are "too far"
  int ir_max_valid_raw = 157;  // readings above are "too close"

  void validate() const;  // drive_table().validate(*this): throws ConfigError naming the key

  // The IR table as points (ir_table_raw[i], ir_table_distance_m[i]).
  std::vector<IrTablePoint> ir_table() const;

  // Speed in m/s of one pulse per PID period (about 0.039 m/s with the defaults).
  double mps_per_pulse_rate() const noexcept { return meters_per_pulse / pid_period_s; }

  static std::vector<int> ir_raw_of(const std::vector<IrTablePoint>& points);
  static std::vector<double> ir_distance_of(const std::vector<IrTablePoint>& points);
};

// The facts of the robot both sides must agree on (geometry, wire choices, IR table): the host
// (robot_io) and the firmware emulator (sim_exabot) declare these with the same keys.
const config::ParamTable<DriveConfig>& robot_facts_table();
// Every DriveConfig field: robot_facts_table() plus limits, safety and odometry.
const config::ParamTable<DriveConfig>& drive_table();

}  // namespace exabot::robot_io
