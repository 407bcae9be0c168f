#include "exabot/robot_io/robot_driver.hpp"

#include <algorithm>
#include <utility>

namespace exabot::robot_io {

std::string_view to_string(DriverEventKind kind) noexcept {
  switch (kind) {
    case DriverEventKind::cmd_timeout: return "cmd_timeout";
    case DriverEventKind::cmd_resumed: return "cmd_resumed";
    case DriverEventKind::telemetry_lost: return "telemetry_lost";
    case DriverEventKind::telemetry_recovered: return "telemetry_recovered";
    case DriverEventKind::bumper_pressed: return "bumper_pressed";
    case DriverEventKind::bumper_released: return "bumper_released";
    case DriverEventKind::malformed_telemetry: return "malformed_telemetry";
  }
  return "unknown";
}

void EventQueue::push(const DriverEvent& event) noexcept {
  if (size_ == kCapacity) {
    head_ = (head_ + 1) % kCapacity;
    --size_;
    ++dropped_;
  }
  items_[(head_ + size_) % kCapacity] = event;
  ++size_;
}

bool EventQueue::pop(DriverEvent& out) noexcept {
  if (size_ == 0) return false;
  out = items_[head_];
  head_ = (head_ + 1) % kCapacity;
  --size_;
  return true;
}

namespace {
DriveConfig validated(DriveConfig c) {
  c.validate();
  return c;
}
double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
}  // namespace

RobotDriver::RobotDriver(DriveConfig config)
    : config_(validated(std::move(config))), odometry_(config_), limiter_(config_), ir_(config_) {}

void RobotDriver::emit(DriverEventKind kind, Clock::time_point now, DecodeStatus reason) noexcept {
  events_.push(DriverEvent{kind, now, reason});
}

void RobotDriver::on_cmd_vel(double linear_mps, double angular_radps, Clock::time_point now) noexcept {
  requested_ = Twist2d{linear_mps, angular_radps};
  have_cmd_ = true;
  last_cmd_ = now;
  if (cmd_timed_out_) {
    cmd_timed_out_ = false;
    emit(DriverEventKind::cmd_resumed, now);
  }
}

void RobotDriver::supervise(Clock::time_point now) noexcept {
  if (!started_) {
    started_ = true;
    start_ = now;
  }
  if (have_cmd_ && !cmd_timed_out_ && ms_between(last_cmd_, now) > config_.cmd_timeout_ms) {
    cmd_timed_out_ = true;
    emit(DriverEventKind::cmd_timeout, now);
  }
  const Clock::time_point reference = have_telemetry_ ? last_telemetry_ : start_;
  if (!telemetry_lost_ && ms_between(reference, now) > config_.telemetry_timeout_ms) {
    telemetry_lost_ = true;
    emit(DriverEventKind::telemetry_lost, now);
  }
}

CommandBytes RobotDriver::tick(Clock::time_point now) noexcept {
  supervise(now);
  const double dt_s = have_tick_ ? std::chrono::duration<double>(now - last_tick_).count() : 0.0;
  have_tick_ = true;
  last_tick_ = now;

  const bool link_ok = have_telemetry_ && !telemetry_lost_;
  Twist2d target = (have_cmd_ && !cmd_timed_out_ && link_ok) ? requested_ : Twist2d{};
  if (!have_cmd_ || cmd_timed_out_ || !link_ok) {
    limiter_.reset();  // safety stop: immediate, the firmware PID brakes the motors
  }
  if (forward_blocked()) {
    target.linear_mps = std::min(target.linear_mps, 0.0);
    if (limiter_.current().linear_mps > 0) limiter_.reset({0.0, limiter_.current().angular_radps});
  }
  const Twist2d out = limiter_.step(target, std::min(dt_s, 0.5));
  last_speeds_ = quantize_wheel_rates(twist_to_wheel_rates(out.linear_mps, out.angular_radps, config_), config_);
  if (forward_blocked()) {
    // Curvature rounding must not reintroduce a forward component.
    if (last_speeds_.right_pulses + last_speeds_.left_pulses > 0) {
      last_speeds_ = WheelSpeeds{};
    }
  }
  return encode_wheel_speeds(last_speeds_, config_);
}

TelemetryUpdate RobotDriver::on_telemetry(std::span<const std::uint8_t> bytes, Clock::time_point now) noexcept {
  TelemetryUpdate result;
  supervise(now);
  result.status = decode_telemetry(bytes, result.telemetry);
  counters_.count(result.status);
  if (result.status != DecodeStatus::ok) {
    if (!last_packet_bad_) emit(DriverEventKind::malformed_telemetry, now, result.status);
    last_packet_bad_ = true;
    result.odometry = odometry_.state();
    return result;
  }
  last_packet_bad_ = false;
  const double dt_s = have_telemetry_ ? std::chrono::duration<double>(now - last_telemetry_).count() : 0.0;
  have_telemetry_ = true;
  last_telemetry_ = now;
  if (telemetry_lost_) {
    telemetry_lost_ = false;
    emit(DriverEventKind::telemetry_recovered, now);
  }
  odometry_.update(result.telemetry.right_encoder, result.telemetry.left_encoder, dt_s);
  const bool pressed = result.telemetry.any_bumper_pressed();
  if (pressed != bumper_pressed_) {
    bumper_pressed_ = pressed;
    emit(pressed ? DriverEventKind::bumper_pressed : DriverEventKind::bumper_released, now);
  }
  result.odometry = odometry_.state();
  return result;
}

std::array<CommandBytes, kSensorGroupCount> RobotDriver::startup_packets() const noexcept {
  std::array<CommandBytes, kSensorGroupCount> out{};
  for (int g = 0; g < kSensorGroupCount; ++g) {
    out[static_cast<std::size_t>(g)] = encode_sensor_power(static_cast<SensorGroup>(g), true);
  }
  return out;
}

std::array<CommandBytes, kSensorGroupCount + 1> RobotDriver::shutdown_packets() const noexcept {
  std::array<CommandBytes, kSensorGroupCount + 1> out{};
  out[0] = stop_packet();
  for (int g = 0; g < kSensorGroupCount; ++g) {
    out[static_cast<std::size_t>(g) + 1] = encode_sensor_power(static_cast<SensorGroup>(g), false);
  }
  return out;
}

CommandBytes RobotDriver::stop_packet() const noexcept {
  return encode_both_motors(0, 0, config_.negative_speed_encoding);
}

RangeReading RobotDriver::ir_range(const Telemetry& t, int channel) const noexcept {
  if (channel < 0 || channel >= kIrChannels) return {RangeStatus::too_far, ir_.max_range_m()};
  return ir_.range(t.ir_raw[static_cast<std::size_t>(channel)]);
}

}  // namespace exabot::robot_io
