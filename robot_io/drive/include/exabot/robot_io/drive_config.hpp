// Configuration of the host-side drive core (robot_io). Every field: default, unit, valid range.
// Facts: thesis Ch. 3 (geometry, PID period), shared/EXABOT_PROTOCOL.md; choices: PROTOCOL.md.
#pragma once

#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "exabot/robot_io/protocol.hpp"

namespace exabot::robot_io {

// A configuration value is invalid; the message names the field and the reason.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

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
  double meters_per_pulse = std::numbers::pi * 0.0635 / 624.0;  // m per encoder pulse, (0, 0.01]; 63.5 mm wheel, 624 pulses/rev
  double pid_period_s = 0.0081;    // firmware PID period, s, (0, 0.1]; 122.5 Hz loop (thesis 3.7.2)
  double track_width_m = 0.18;     // distance between caterpillar centres, m, [0.05, 1]; not in the thesis: calibrate
  // --- wire format choices (PROTOCOL.md) ---
  NegativeSpeedEncoding negative_speed_encoding = NegativeSpeedEncoding::twos_complement;
  int right_wheel_sign = +1;  // motor byte sign that drives the right wheel forward, +1 or -1
  int left_wheel_sign = -1;   // mirrored mounting: the left motor turns backwards to go forward, +1 or -1
  EncoderMeaning encoder_meaning = EncoderMeaning::delta_since_last_packet;
  // --- limits ---
  double max_linear_mps = 0.5;            // |linear| limit, m/s, (0, 1.4]
  double max_angular_radps = 2.0;         // |angular| limit, rad/s, (0, 20]
  double max_linear_accel_mps2 = 1.0;     // linear acceleration limit, m/s^2, (0, 50]
  double max_angular_accel_radps2 = 6.0;  // angular acceleration limit, rad/s^2, (0, 500]
  int max_wheel_pulses = 30;              // per-wheel speed limit, pulses/period, 1..30 (both scaled to keep curvature)
  int dead_band_pulses = 6;               // motors unreliable below ~20 % of 30, pulses/period, 0..30
  DeadBandMode dead_band_mode = DeadBandMode::nearest;
  // --- safety ---
  double cmd_timeout_ms = 250;        // no cmd_vel for this long -> zero speed, ms, (0, 60000]
  double telemetry_timeout_ms = 500;  // no valid telemetry for this long -> zero speed, ms, (0, 60000]
  bool bumper_blocks_forward = true;  // a pressed bumper clamps linear speed to <= 0 until released
  // --- odometry ---
  double wheel_variance_per_m = 1e-4;  // variance of each wheel's travel per metre travelled, m^2/m, [0, 1]
  // --- range sensors ---
  std::vector<IrTablePoint> ir_table = default_ir_table();  // raw strictly increasing, distance strictly decreasing, >= 2 points
  int ir_min_valid_raw = 39;   // readings below are "too far", 0..255
  int ir_max_valid_raw = 157;  // readings above are "too close", ir_min_valid_raw..255

  void validate() const;  // throws ConfigError naming the field

  // Speed in m/s of one pulse per PID period (about 0.039 m/s with the defaults).
  double mps_per_pulse_rate() const noexcept { return meters_per_pulse / pid_period_s; }
};

}  // namespace exabot::robot_io
