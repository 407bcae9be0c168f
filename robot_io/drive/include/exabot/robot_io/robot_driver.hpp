// RobotDriver: the middleware-free core of the robot_io component.
//
//   on_cmd_vel(v, w, now)        latest command (m/s, rad/s); never queued
//   tick(now) -> CommandBytes    the 0x03 packet to send now (call at a fixed rate, e.g. 20 Hz)
//   on_telemetry(bytes, now)     decode + odometry + bumper/link supervision
//   pop_event(e)                 cmd_timeout, telemetry_lost, bumper_pressed, ... once each
//   startup_packets()/shutdown_packets()  sensor power on; stop + sensor power off
//
// No allocation and no exceptions after construction. Time is passed in, so tests may run on
// simulated time. Safety stops (timeouts, bumper) bypass the acceleration limit.
#pragma once

#include <array>
#include <span>

#include "exabot/robot_io/driver_events.hpp"
#include "exabot/robot_io/kinematics.hpp"
#include "exabot/robot_io/odometry.hpp"
#include "exabot/robot_io/protocol.hpp"
#include "exabot/robot_io/range_conversion.hpp"

namespace exabot::robot_io {

struct TelemetryUpdate {
  DecodeStatus status = DecodeStatus::ok;  // not ok: packet rejected, nothing else changed
  Telemetry telemetry{};                   // decoded raw values (valid when status == ok)
  OdometryState odometry{};                // after integrating this packet
};

class RobotDriver {
 public:
  explicit RobotDriver(DriveConfig config);  // validates; throws ConfigError

  void on_cmd_vel(double linear_mps, double angular_radps, Clock::time_point now) noexcept;
  CommandBytes tick(Clock::time_point now) noexcept;
  TelemetryUpdate on_telemetry(std::span<const std::uint8_t> bytes, Clock::time_point now) noexcept;

  bool pop_event(DriverEvent& out) noexcept { return events_.pop(out); }
  const EventQueue& events() const noexcept { return events_; }

  // Power every sensor group on (6 packets) / zero speed then every group off (7 packets).
  std::array<CommandBytes, kSensorGroupCount> startup_packets() const noexcept;
  std::array<CommandBytes, kSensorGroupCount + 1> shutdown_packets() const noexcept;
  CommandBytes stop_packet() const noexcept;

  // Conversions for the sensor_msgs/Range publishers.
  RangeReading ir_range(const Telemetry& t, int channel) const noexcept;
  RangeReading sonar(const Telemetry& t) const noexcept { return sonar_range(t.sonar_raw); }
  // Usable IR range for sensor_msgs/Range min_range/max_range (m); sonar: kSonarMinRangeM..kSonarMaxRangeM.
  double ir_min_range_m() const noexcept { return ir_.min_range_m(); }
  double ir_max_range_m() const noexcept { return ir_.max_range_m(); }

  const DriveConfig& config() const noexcept { return config_; }
  const OdometryState& odometry() const noexcept { return odometry_.state(); }
  const DecodeCounters& telemetry_counters() const noexcept { return counters_; }
  bool cmd_timed_out() const noexcept { return cmd_timed_out_; }
  bool telemetry_lost() const noexcept { return telemetry_lost_; }
  bool forward_blocked() const noexcept { return bumper_pressed_ && config_.bumper_blocks_forward; }
  WheelSpeeds last_wheel_speeds() const noexcept { return last_speeds_; }
  Twist2d commanded_twist() const noexcept { return limiter_.current(); }

 private:
  void emit(DriverEventKind kind, Clock::time_point now, DecodeStatus reason = DecodeStatus::ok) noexcept;
  void supervise(Clock::time_point now) noexcept;

  DriveConfig config_;
  Odometry odometry_;
  TwistLimiter limiter_;
  IrLinearizer ir_;
  EventQueue events_;
  DecodeCounters counters_;

  Twist2d requested_{};
  bool have_cmd_ = false;
  Clock::time_point last_cmd_{};
  bool cmd_timed_out_ = false;

  bool started_ = false;
  Clock::time_point start_{};
  bool have_telemetry_ = false;
  Clock::time_point last_telemetry_{};
  bool telemetry_lost_ = false;
  bool last_packet_bad_ = false;

  bool bumper_pressed_ = false;
  bool have_tick_ = false;
  Clock::time_point last_tick_{};
  WheelSpeeds last_speeds_{};
};

}  // namespace exabot::robot_io
