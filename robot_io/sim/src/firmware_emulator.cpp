#include "exabot/robot_io/firmware_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace exabot::robot_io {

namespace {
double wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }

const config::ParamTable<OdometryErrors>& odometry_errors_table() {
  static const auto table =
      config::ParamTable<OdometryErrors>()
          .add("right_wheel_scale", [](auto& c) -> auto& { return c.right_wheel_scale; },
               {"", "true / nominal right wheel diameter (odometry error)", 0.5, 1.5})
          .add("left_wheel_scale", [](auto& c) -> auto& { return c.left_wheel_scale; },
               {"", "true / nominal left wheel diameter (odometry error)", 0.5, 1.5})
          .add("track_width_scale", [](auto& c) -> auto& { return c.track_width_scale; },
               {"", "true / nominal track width (odometry error)", 0.5, 1.5})
          .add("slip_stddev", [](auto& c) -> auto& { return c.slip_stddev; },
               {"", "relative random slip per PID period and wheel", 0.0, 0.5})
          .add("slip_seed", [](auto& c) -> auto& { return c.seed; }, {"", "random slip seed", 0, 9.0e18});
  return table;
}
}  // namespace

const config::ParamTable<EmulatorConfig>& emulator_model_table() {
  static const auto table =
      config::ParamTable<EmulatorConfig>()
          .include("", odometry_errors_table(), [](auto& c) -> auto& { return c.errors; })
          .add("telemetry_period_s", [](auto& c) -> auto& { return c.telemetry_period_s; },
               {"s", "telemetry interval (~10 Hz on the robot)", 0.03, 1.0})
          .include("", robot_facts_table(), [](auto& c) -> auto& { return c.drive; })
          .add("robot_radius_m", [](auto& c) -> auto& { return c.robot_radius_m; },
               ParamInfo("m", "bumper/collision radius (half the 229x203 mm diagonal)").above(0.0).at_most(1.0))
          .add("bumper_reach_m", [](auto& c) -> auto& { return c.bumper_reach_m; },
               {"m", "contact distance beyond the radius that presses a bumper", 0.0, 0.1})
          .add("sonar_beam_half_angle_rad", [](auto& c) -> auto& { return c.sonar_beam_half_angle_rad; },
               {"rad", "sonar rays at 0 and +-this angle (SRF05 cone ~30 deg)", 0.0, 1.0})
          .include("motor.", motor_table(), [](auto& c) -> auto& { return c.motor; });
  return table;
}

const config::ParamTable<EmulatorConfig>& emulator_table() {
  static const auto table =
      config::ParamTable<EmulatorConfig>()
          .add("start_x_m", [](auto& c) -> auto& { return c.start_x_m; }, {"m", "initial true x", -1e6, 1e6})
          .add("start_y_m", [](auto& c) -> auto& { return c.start_y_m; }, {"m", "initial true y", -1e6, 1e6})
          .add("start_theta_rad", [](auto& c) -> auto& { return c.start_theta_rad; },
               {"rad", "initial true heading", -10.0, 10.0})
          .include("", emulator_model_table(), [](auto& c) -> auto& { return c; });
  return table;
}

void EmulatorConfig::validate() const { emulator_table().validate(*this); }

namespace {
EmulatorConfig validated(EmulatorConfig c) {
  c.validate();
  return c;
}
}  // namespace

FirmwareEmulator::FirmwareEmulator(EmulatorConfig config)
    : config_(validated(std::move(config))),
      right_(config_.motor),
      left_(config_.motor),
      ir_(config_.drive),
      rng_(config_.errors.seed) {
  pose_.x_m = config_.start_x_m;
  pose_.y_m = config_.start_y_m;
  pose_.theta_rad = wrap(config_.start_theta_rad);
  power_.fill(true);  // assumption: the sensor PIC powers every group after reset
  steps_per_telemetry_ =
      std::max(1, static_cast<int>(std::lround(config_.telemetry_period_s / config_.drive.pid_period_s)));
}

DecodeStatus FirmwareEmulator::on_command(std::span<const std::uint8_t> bytes) noexcept {
  Command cmd;
  const DecodeStatus status = decode_command(bytes, config_.drive.negative_speed_encoding, cmd);
  counters_.count(status);
  if (status != DecodeStatus::ok) return status;
  switch (cmd.opcode) {
    case Opcode::right_motor: right_.set_target(cmd.right_pulses); break;
    case Opcode::left_motor: left_.set_target(cmd.left_pulses); break;
    case Opcode::both_motors:
      right_.set_target(cmd.right_pulses);
      left_.set_target(cmd.left_pulses);
      break;
    case Opcode::sensor_power: power_[static_cast<std::size_t>(cmd.group)] = cmd.power_on; break;
  }
  return status;
}

bool FirmwareEmulator::step() noexcept {
  const DriveConfig& d = config_.drive;
  const OdometryErrors& e = config_.errors;
  const std::array<double, 2> shaft = {right_.step(), left_.step()};  // motor pulses this period
  for (std::size_t i = 0; i < 2; ++i) {
    shaft_position_[i] += shaft[i];
    counted_[i] = static_cast<std::int64_t>(std::floor(shaft_position_[i]));
  }
  // Ground travel of each caterpillar (forward positive): true wheel size and slip.
  double dr = d.right_wheel_sign * shaft[0] * d.meters_per_pulse * e.right_wheel_scale;
  double dl = d.left_wheel_sign * shaft[1] * d.meters_per_pulse * e.left_wheel_scale;
  if (e.slip_stddev > 0) {
    dr *= 1.0 + e.slip_stddev * slip_(rng_);
    dl *= 1.0 + e.slip_stddev * slip_(rng_);
  }
  const double track = d.track_width_m * e.track_width_scale;
  const double ds = 0.5 * (dr + dl);
  const double dth = (dr - dl) / track;
  const double a = pose_.theta_rad + 0.5 * dth;
  const double nx = pose_.x_m + ds * std::cos(a), ny = pose_.y_m + ds * std::sin(a);
  // A robot in contact cannot drive into the obstacle: the translation is refused, the
  // caterpillars slip (the encoders still count, as on the real robot).
  const double before = config_.world.clearance(pose_.x_m, pose_.y_m);
  const double after = config_.world.clearance(nx, ny);
  if (!(after < config_.robot_radius_m && after < before)) {
    pose_.x_m = nx;
    pose_.y_m = ny;
    pose_.distance_m += std::abs(ds);
  }
  pose_.theta_rad = wrap(pose_.theta_rad + dth);
  pose_.time_s += d.pid_period_s;
  if (++steps_since_telemetry_ >= steps_per_telemetry_) {
    steps_since_telemetry_ = 0;
    return true;
  }
  return false;
}

bool FirmwareEmulator::bumper_pressed(int index) const noexcept {
  double dir = 0;
  const double c = config_.world.clearance(pose_.x_m, pose_.y_m, &dir);
  if (!(c < config_.robot_radius_m + config_.bumper_reach_m)) return false;
  const double rel = wrap(dir - pose_.theta_rad);
  constexpr double kOverlap = 0.1;  // rad: dead ahead presses both
  if (index == 0) return rel >= -std::numbers::pi / 2 && rel <= kOverlap;
  return rel >= -kOverlap && rel <= std::numbers::pi / 2;
}

double FirmwareEmulator::sense_ir(int channel) const noexcept {
  const double bearing = pose_.theta_rad + kIrBearingsRad[static_cast<std::size_t>(channel)];
  const double r = config_.robot_radius_m;
  const double x = pose_.x_m + r * std::cos(bearing), y = pose_.y_m + r * std::sin(bearing);
  return config_.world.ray_distance(x, y, bearing, 1.0);
}

double FirmwareEmulator::sense_sonar() const noexcept {
  const double r = config_.robot_radius_m;
  const double x = pose_.x_m + r * std::cos(pose_.theta_rad), y = pose_.y_m + r * std::sin(pose_.theta_rad);
  double best = kSonarMaxRangeM + 1.0;
  for (double off : {-config_.sonar_beam_half_angle_rad, 0.0, config_.sonar_beam_half_angle_rad}) {
    best = std::min(best, config_.world.ray_distance(x, y, pose_.theta_rad + off, kSonarMaxRangeM + 1.0));
  }
  return best;
}

TelemetryBytes FirmwareEmulator::telemetry() noexcept {
  Telemetry t;
  std::array<std::uint8_t, 2> enc{};
  for (std::size_t i = 0; i < 2; ++i) {
    if (config_.drive.encoder_meaning == EncoderMeaning::wrapping_counter) {
      enc[i] = static_cast<std::uint8_t>(counted_[i] & 0xFF);
      reported_[i] = counted_[i];
    } else {
      // Saturating delta; the overflow is carried into the next packet, never lost.
      const std::int64_t pending = counted_[i] - reported_[i];
      const int sent = static_cast<int>(std::clamp<std::int64_t>(pending, -128, 127));
      enc[i] = encode_encoder_delta(sent);
      reported_[i] += sent;
    }
  }
  t.right_encoder = enc[0];
  t.left_encoder = enc[1];
  for (int ch = 0; ch < kIrChannels; ++ch) {
    const auto group = static_cast<std::size_t>(ch < 3 ? 0 : (ch < 6 ? 1 : 2));
    t.ir_raw[static_cast<std::size_t>(ch)] = power_[group] ? ir_.raw_for_distance(sense_ir(ch)) : 0;
  }
  if (power_[static_cast<std::size_t>(SensorGroup::sonar)]) {
    const double d = sense_sonar();
    t.sonar_raw = d > kSonarMaxRangeM ? 0 : sonar_raw_for_distance(d);  // 0 = no echo
  }
  t.line = {255, 255};  // the map has no lines: "never seen"
  if (power_[static_cast<std::size_t>(SensorGroup::bumpers)]) {
    t.bumper = {static_cast<std::uint8_t>(bumper_pressed(0) ? 255 : 0),
                static_cast<std::uint8_t>(bumper_pressed(1) ? 255 : 0)};
  }
  if (hook_) hook_(pose_);
  return encode_telemetry(t);
}

}  // namespace exabot::robot_io
