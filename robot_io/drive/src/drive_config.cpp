#include "exabot/robot_io/drive_config.hpp"

#include <cmath>

namespace exabot::robot_io {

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

std::vector<int> DriveConfig::ir_raw_of(const std::vector<IrTablePoint>& points) {
  std::vector<int> raw;
  for (const auto& p : points) raw.push_back(p.raw);
  return raw;
}

std::vector<double> DriveConfig::ir_distance_of(const std::vector<IrTablePoint>& points) {
  std::vector<double> distance;
  for (const auto& p : points) distance.push_back(p.distance_m);
  return distance;
}

std::vector<IrTablePoint> DriveConfig::ir_table() const {
  std::vector<IrTablePoint> points;
  for (std::size_t i = 0; i < ir_table_raw.size() && i < ir_table_distance_m.size(); ++i) {
    points.push_back({ir_table_raw[i], ir_table_distance_m[i]});
  }
  return points;
}

namespace {

using config::ParamTable;

void check_ir_table(const DriveConfig& c) {
  const auto& raw = c.ir_table_raw;
  const auto& dist = c.ir_table_distance_m;
  if (raw.size() < 2 || raw.size() > 64) {
    throw ConfigError("ir_table_raw", "needs 2..64 points, got " + std::to_string(raw.size()));
  }
  if (dist.size() != raw.size()) {
    throw ConfigError("ir_table_distance_m",
                      std::to_string(dist.size()) + " distances for " + std::to_string(raw.size()) + " raw values");
  }
  for (std::size_t i = 1; i < raw.size(); ++i) {
    if (raw[i] <= raw[i - 1]) {
      throw ConfigError("ir_table_raw", "must increase strictly (point " + std::to_string(i) + ")");
    }
    if (dist[i] >= dist[i - 1]) {
      throw ConfigError("ir_table_distance_m", "must decrease strictly (point " + std::to_string(i) + ")");
    }
  }
  if (c.ir_min_valid_raw < raw.front()) {
    throw ConfigError("ir_min_valid_raw", std::to_string(c.ir_min_valid_raw) + " is below the table's first raw value " +
                                              std::to_string(raw.front()));
  }
  if (c.ir_max_valid_raw < c.ir_min_valid_raw || c.ir_max_valid_raw > raw.back()) {
    throw ConfigError("ir_max_valid_raw", std::to_string(c.ir_max_valid_raw) +
                                              " outside ir_min_valid_raw..the table's last raw value " +
                                              std::to_string(raw.back()));
  }
}

void check_sign(const std::string& key, int sign) {
  if (sign != 1 && sign != -1) throw ConfigError(key, "must be +1 or -1, got " + std::to_string(sign));
}

}  // namespace

const ParamTable<DriveConfig>& robot_facts_table() {
  static const auto table =
      ParamTable<DriveConfig>()
          .add("meters_per_pulse", [](auto& c) -> auto& { return c.meters_per_pulse; },
               ParamInfo("m", "caterpillar travel per encoder pulse (thesis 3.6)").above(0.0).at_most(0.01))
          .add("pid_period_s", [](auto& c) -> auto& { return c.pid_period_s; },
               ParamInfo("s", "firmware PID period (thesis 3.7.2)").above(0.0).at_most(0.1))
          .add("track_width_m", [](auto& c) -> auto& { return c.track_width_m; },
               {"m", "distance between the caterpillar centres (calibrate)", 0.05, 1.0})
          .add_enum("negative_speed_encoding", [](auto& c) -> auto& { return c.negative_speed_encoding; },
                    std::vector<std::pair<std::string, NegativeSpeedEncoding>>{
                        {"twos_complement", NegativeSpeedEncoding::twos_complement},
                        {"ones_complement", NegativeSpeedEncoding::ones_complement}},
                    {"", "how a negative motor speed is written (PROTOCOL.md); must match on both sides"})
          .add("right_wheel_sign", [](auto& c) -> auto& { return c.right_wheel_sign; },
               {"", "motor byte sign that drives the right wheel forward (+1 or -1)", -1, 1})
          .add("left_wheel_sign", [](auto& c) -> auto& { return c.left_wheel_sign; },
               {"", "motor byte sign that drives the left wheel forward (+1 or -1)", -1, 1})
          .add_enum("encoder_meaning", [](auto& c) -> auto& { return c.encoder_meaning; },
                    std::vector<std::pair<std::string, EncoderMeaning>>{
                        {"delta_since_last_packet", EncoderMeaning::delta_since_last_packet},
                        {"wrapping_counter", EncoderMeaning::wrapping_counter}},
                    {"", "telemetry encoder bytes: pulses since the previous packet, or a mod-256 counter"})
          .add("ir_table_raw", [](auto& c) -> auto& { return c.ir_table_raw; },
               {"", "IR linearisation table (GP2D120): raw readings, strictly increasing, 2..64 points", 0, 255})
          .add("ir_table_distance_m", [](auto& c) -> auto& { return c.ir_table_distance_m; },
               ParamInfo("m", "IR linearisation table: distance of each raw reading, strictly decreasing")
                   .above(0.0)
                   .at_most(10.0))
          .add("ir_min_valid_raw", [](auto& c) -> auto& { return c.ir_min_valid_raw; },
               {"", "IR readings below are reported as nothing detected (+inf); >= the first table raw", 0, 255})
          .add("ir_max_valid_raw", [](auto& c) -> auto& { return c.ir_max_valid_raw; },
               {"", "IR readings above are reported as too close (-inf); <= the last table raw", 0, 255})
          .check([](const DriveConfig& c) {
            check_sign("right_wheel_sign", c.right_wheel_sign);
            check_sign("left_wheel_sign", c.left_wheel_sign);
            check_ir_table(c);
          });
  return table;
}

const ParamTable<DriveConfig>& drive_table() {
  static const auto table =
      ParamTable<DriveConfig>()
          .include("", robot_facts_table(), [](auto& c) -> auto& { return c; })
          .add("max_speed_m_s", [](auto& c) -> auto& { return c.max_linear_mps; },
               ParamInfo("m/s", "|linear| speed limit").above(0.0).at_most(1.4))
          .add("max_angular_speed_rad_s", [](auto& c) -> auto& { return c.max_angular_radps; },
               ParamInfo("rad/s", "|angular| speed limit").above(0.0).at_most(20.0))
          .add("max_accel_m_s2", [](auto& c) -> auto& { return c.max_linear_accel_mps2; },
               ParamInfo("m/s^2", "linear acceleration limit").above(0.0).at_most(50.0))
          .add("max_angular_accel_rad_s2", [](auto& c) -> auto& { return c.max_angular_accel_radps2; },
               ParamInfo("rad/s^2", "angular acceleration limit").above(0.0).at_most(500.0))
          .add("max_wheel_pulses", [](auto& c) -> auto& { return c.max_wheel_pulses; },
               {"pulses/period", "per-wheel speed limit; both wheels scaled together", 1, kMaxSpeedPulses})
          .add("dead_band_pulses", [](auto& c) -> auto& { return c.dead_band_pulses; },
               {"pulses/period", "wheel speeds below this are unreliable on the motors; <= max_wheel_pulses", 0,
                kMaxSpeedPulses})
          .add_enum("dead_band_mode", [](auto& c) -> auto& { return c.dead_band_mode; },
                    std::vector<std::pair<std::string, DeadBandMode>>{{"nearest", DeadBandMode::nearest},
                                                                      {"zero", DeadBandMode::zero},
                                                                      {"minimum", DeadBandMode::minimum}},
                    {"", "below the dead band: nearest of 0/band, zero, or lift to the minimum"})
          .add("cmd_timeout_ms", [](auto& c) -> auto& { return c.cmd_timeout_ms; },
               ParamInfo("ms", "no cmd_vel for this long -> zero speed").above(0.0).at_most(60000.0))
          .add("telemetry_timeout_ms", [](auto& c) -> auto& { return c.telemetry_timeout_ms; },
               ParamInfo("ms", "no valid telemetry for this long -> zero speed").above(0.0).at_most(60000.0))
          .add("bumper_blocks_forward", [](auto& c) -> auto& { return c.bumper_blocks_forward; },
               {"", "a pressed bumper blocks forward motion until released"})
          .add("wheel_variance_per_m", [](auto& c) -> auto& { return c.wheel_variance_per_m; },
               {"m^2/m", "odometry: variance of each wheel's travel per metre travelled", 0.0, 1.0})
          .check([](const DriveConfig& c) {
            if (c.dead_band_pulses > c.max_wheel_pulses) {
              throw ConfigError("dead_band_pulses", std::to_string(c.dead_band_pulses) + " is above max_wheel_pulses " +
                                                        std::to_string(c.max_wheel_pulses));
            }
          });
  return table;
}

void DriveConfig::validate() const { drive_table().validate(*this); }

}  // namespace exabot::robot_io
