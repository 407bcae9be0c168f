#include "exabot/robot_io/drive_config.hpp"

#include <cmath>
#include <sstream>

namespace exabot::robot_io {

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& reason) {
  throw ConfigError("robot_io." + field + ": " + reason);
}

void check_range(const std::string& field, double value, double lo, double hi, bool lo_open) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (!ok) {
    std::ostringstream s;
    s << value << " outside " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
    fail(field, s.str());
  }
}

}  // namespace

std::vector<IrTablePoint> default_ir_table() {
  std::vector<IrTablePoint> table;
  table.push_back({0, 0.80});
  // 1/d is linear in raw through (39, 1/0.35) and (157, 1/0.07).
  constexpr double kInvFar = 1.0 / 0.35, kInvNear = 1.0 / 0.07;
  for (int raw : {39, 55, 70, 85, 100, 115, 130, 145, 157}) {
    const double inv = kInvFar + (raw - 39) * (kInvNear - kInvFar) / (157 - 39);
    table.push_back({raw, 1.0 / inv});
  }
  table.push_back({159, 0.06});
  return table;
}

void DriveConfig::validate() const {
  check_range("meters_per_pulse", meters_per_pulse, 0, 0.01, true);
  check_range("pid_period_s", pid_period_s, 0, 0.1, true);
  check_range("track_width_m", track_width_m, 0.05, 1.0, false);
  if (right_wheel_sign != 1 && right_wheel_sign != -1) fail("right_wheel_sign", "must be +1 or -1");
  if (left_wheel_sign != 1 && left_wheel_sign != -1) fail("left_wheel_sign", "must be +1 or -1");
  check_range("max_linear_mps", max_linear_mps, 0, 1.4, true);
  check_range("max_angular_radps", max_angular_radps, 0, 20, true);
  check_range("max_linear_accel_mps2", max_linear_accel_mps2, 0, 50, true);
  check_range("max_angular_accel_radps2", max_angular_accel_radps2, 0, 500, true);
  if (max_wheel_pulses < 1 || max_wheel_pulses > kMaxSpeedPulses) {
    fail("max_wheel_pulses", std::to_string(max_wheel_pulses) + " outside 1..30");
  }
  if (dead_band_pulses < 0 || dead_band_pulses > max_wheel_pulses) {
    fail("dead_band_pulses", std::to_string(dead_band_pulses) + " outside 0..max_wheel_pulses");
  }
  check_range("cmd_timeout_ms", cmd_timeout_ms, 0, 60000, true);
  check_range("telemetry_timeout_ms", telemetry_timeout_ms, 0, 60000, true);
  check_range("wheel_variance_per_m", wheel_variance_per_m, 0, 1, false);
  if (ir_table.size() < 2 || ir_table.size() > 64) fail("ir_table", "needs 2..64 points");
  for (std::size_t i = 0; i < ir_table.size(); ++i) {
    const auto& p = ir_table[i];
    if (p.raw < 0 || p.raw > 255) fail("ir_table", "raw value " + std::to_string(p.raw) + " outside 0..255");
    if (!(p.distance_m > 0) || !std::isfinite(p.distance_m)) fail("ir_table", "distances must be > 0");
    if (i > 0 && (p.raw <= ir_table[i - 1].raw || p.distance_m >= ir_table[i - 1].distance_m)) {
      fail("ir_table", "raw must increase and distance decrease strictly (point " + std::to_string(i) + ")");
    }
  }
  if (ir_min_valid_raw < ir_table.front().raw || ir_min_valid_raw > 255) {
    fail("ir_min_valid_raw", std::to_string(ir_min_valid_raw) + " outside the table");
  }
  if (ir_max_valid_raw < ir_min_valid_raw || ir_max_valid_raw > ir_table.back().raw) {
    fail("ir_max_valid_raw", std::to_string(ir_max_valid_raw) + " outside ir_min_valid_raw..last table raw");
  }
}

}  // namespace exabot::robot_io
