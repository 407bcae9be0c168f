// robot_io: the ExaBot's DDS face. Subscribes `cmd_vel` (geometry_msgs/Twist), sends the latest
// command to the robot at a fixed rate over UDP (PC104) or RS232, and publishes what the robot
// reports: `odom`, `exabot/telemetry`, `exabot/range/ir_0..7`, `exabot/range/sonar`,
// `exabot/bumpers`, `exabot/line_sensors`, and the safety/link events on `exabot/events`.
// Serves `~/set_sensor_power` (std_srvs/srv/SetBool): every sensor group on (true) or off
// (false), the protocol's sensor power command (opcode 0x02) for each of the 6 groups.
// With the default namespace these are the /cmd_vel, /odom, /exabot/... topics of DESIGN.md.
//
// Thin shell over RobotDriver (robot_io/drive) and HostLink (robot_io/transport): the drive's
// parameters are its table (drive_table(), declared with ctx.declare_table: a bad value is a
// ParameterError naming the key); the link's are the shell table link_table() below; the
// outputs' (rates, frame ids, beam angles) are declared one by one.
//
// Time: without use_sim_time the command tick, the acceleration limiter and the watchdogs
// (cmd_timeout_ms, telemetry_timeout_ms) run on the steady wall clock, because the link to
// the real robot is real time. With use_sim_time they follow the context clock (the tick is a
// context-clock timer and the driver is given ctx.now()), so a lock-step simulation that owns
// time sees the same command sequence on every run; while simulated time stands still no
// command is sent and no watchdog fires. The link poll is I/O readiness and stays a wall
// timer in both cases. Message stamps always use the context clock.
// Threading: everything runs on this component's executor strand (the link poll timer and the
// command tick timer), never on a DDS listener thread.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "exabot/executor/component.hpp"
#include "exabot/executor/service.hpp"
#include "exabot/robot_io/host_link.hpp"
#include "exabot/robot_io/robot_driver.hpp"
#include "exabot/executor/message_pool.hpp"
#include "exabot/executor/planar_pose.hpp"
#include "exabot/executor/twist_check.hpp"

namespace exabot::robot_io {

namespace {

using EventMsg = exabot_msgs::msg::RobotEvent;
namespace EventCodes = exabot_msgs::msg::RobotEvent_Constants;

// The link parameters (kind, UDP endpoints, serial line), a shell table over HostLinkConfig:
// the ranges here, then what only the transport can judge (a dotted address, a termios rate),
// each reported under its own key.
const config::ParamTable<HostLinkConfig>& link_table() {
  static const auto table =
      config::ParamTable<HostLinkConfig>()
          .add_enum("link", [](auto& c) -> auto& { return c.kind; },
                    std::vector<std::pair<std::string, LinkKind>>{{"udp", LinkKind::udp}, {"serial", LinkKind::serial}},
                    {"", "udp: PC104 over Ethernet; serial: the sensor PIC over RS232"})
          .add("robot_address", [](auto& c) -> auto& { return c.udp.robot_address; },
               {"", "dotted IPv4 address of the PC104 (udp)"})
          .add("robot_port", [](auto& c) -> auto& { return c.udp.robot_port; }, {"", "UDP port of the PC104 (udp)", 1, 65535})
          .add("accept_any_source_port", [](auto& c) -> auto& { return c.udp.accept_any_source_port; },
               {"", "accept telemetry from any source port of robot_address, not only robot_port (udp)"})
          .add("local_address", [](auto& c) -> auto& { return c.udp.local_address; },
               {"", "local dotted IPv4 address to bind (udp)"})
          .add("local_port", [](auto& c) -> auto& { return c.udp.local_port; },
               {"", "local UDP port, 0 = ephemeral (udp)", 0, 65535})
          .add("device", [](auto& c) -> auto& { return c.serial.device; },
               ParamInfo("", "tty device of the RS232 line (serial)").names(PathRole::kDevice))
          .add("baud", [](auto& c) -> auto& { return c.serial.baud; },
               {"Bd", "line rate, a standard termios rate (serial)", 1200, 230400})
          .add("data_bits", [](auto& c) -> auto& { return c.serial.data_bits; },
               {"bit", "data bits per character (serial)", 5, 8})
          .add_enum("parity", [](auto& c) -> auto& { return c.serial.parity; },
                    std::vector<std::pair<std::string, Parity>>{
                        {"none", Parity::none}, {"even", Parity::even}, {"odd", Parity::odd}},
                    {"", "parity bit (serial)"})
          .add("stop_bits", [](auto& c) -> auto& { return c.serial.stop_bits; }, {"bit", "stop bits (serial)", 1, 2})
          .add_enum("flow_control", [](auto& c) -> auto& { return c.serial.flow_control; },
                    std::vector<std::pair<std::string, FlowControl>>{{"none", FlowControl::none},
                                                                     {"rts_cts", FlowControl::rts_cts},
                                                                     {"xon_xoff", FlowControl::xon_xoff}},
                    {"", "flow control (serial)"})
          .check([](const HostLinkConfig& c) {
            if (c.kind == LinkKind::udp) {
              for (const auto& [key, address, port] : {std::tuple{"robot_address", c.udp.robot_address, c.udp.robot_port},
                                                       std::tuple{"local_address", c.udp.local_address, c.udp.local_port}}) {
                try {
                  parse_endpoint(address, port, key);
                } catch (const TransportError&) {
                  throw config::ConfigError(key, "'" + address + "' is not a dotted IPv4 address");
                }
              }
              return;
            }
            if (c.serial.device.empty()) throw config::ConfigError("device", "empty path");
            // The table holds data_bits and stop_bits to their ranges and the device is set:
            // what SerialConfig::validate() can still refuse is a baud that is no termios rate.
            try {
              c.serial.validate();
            } catch (const TransportError&) {
              throw config::ConfigError("baud", std::to_string(c.serial.baud) + " is not a standard termios rate");
            }
          });
  return table;
}

std::uint8_t event_code(DriverEventKind kind) {
  switch (kind) {
    case DriverEventKind::cmd_timeout: return EventCodes::CMD_TIMEOUT;
    case DriverEventKind::cmd_resumed: return EventCodes::CMD_RESUMED;
    case DriverEventKind::telemetry_lost: return EventCodes::TELEMETRY_LOST;
    case DriverEventKind::telemetry_recovered: return EventCodes::TELEMETRY_RECOVERED;
    case DriverEventKind::bumper_pressed: return EventCodes::BUMPER_BLOCKED;
    case DriverEventKind::bumper_released: return EventCodes::BUMPER_RELEASED;
    case DriverEventKind::malformed_telemetry: return EventCodes::LINK_ERROR;
  }
  return EventCodes::LINK_ERROR;
}

// REP 117: -inf = closer than min_range, +inf = nothing detected within max_range.
float range_value(const RangeReading& r) {
  switch (r.status) {
    case RangeStatus::ok: return static_cast<float>(r.range_m);
    case RangeStatus::too_close: return -std::numeric_limits<float>::infinity();
    case RangeStatus::too_far: return std::numeric_limits<float>::infinity();
  }
  return std::numeric_limits<float>::quiet_NaN();
}

std::chrono::nanoseconds period_of(double hz) {
  return std::chrono::nanoseconds(static_cast<int64_t>(std::llround(1e9 / hz)));
}

}  // namespace

class RobotIo : public Component {
 public:
  explicit RobotIo(Context& ctx) : ctx_(ctx), sim_time_(ctx.clock().use_sim_time()) {
    declare_link();
    declare_drive();
    driver_ = std::make_unique<RobotDriver>(drive_);  // validated by declare_table; no I/O
    declare_outputs();

    cmd_sub_ = ctx.create_subscription<geometry_msgs::msg::Twist>(
        "cmd_vel", QoS::default_profile(), [this](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
          // A command with a NaN or infinite field is dropped and counted (the watchdog then
          // stops the robot if no good one follows), reported at most every 5 s.
          if (!twist_check_.accept(*m, cmd_sub_->topic(), ctx_.logger())) return;
          driver_->on_cmd_vel(m->linear().x(), m->angular().z(), driver_now());
        });
    odom_pub_ = ctx.create_publisher<nav_msgs::msg::Odometry>("odom", QoS::default_profile());
    telemetry_pub_ = ctx.create_publisher<exabot_msgs::msg::Telemetry>("exabot/telemetry", QoS::sensor_data());
    for (int i = 0; i < kIrChannels; ++i) {
      ir_pubs_[static_cast<std::size_t>(i)] = ctx.create_publisher<sensor_msgs::msg::Range>(
          "exabot/range/ir_" + std::to_string(i), QoS::sensor_data());
    }
    sonar_pub_ = ctx.create_publisher<sensor_msgs::msg::Range>("exabot/range/sonar", QoS::sensor_data());
    bumpers_pub_ = ctx.create_publisher<exabot_msgs::msg::Bumpers>("exabot/bumpers", QoS::default_profile());
    line_pub_ = ctx.create_publisher<exabot_msgs::msg::LineSensors>("exabot/line_sensors", QoS::sensor_data());
    // Latched history so that a monitor started late still sees the transitions.
    events_pub_ = ctx.create_publisher<EventMsg>("exabot/events", QoS::transient_local(32));

    power_service_ = ctx.create_service<std_srvs::srv::SetBool>(
        "~/set_sensor_power",
        [this](const std_srvs::srv::SetBool_Request& rq, std_srvs::srv::SetBool_Response& rs) { set_sensor_power(rq, rs); });

    tick_timer_ = sim_time_ ? ctx.create_timer(period_of(command_rate_hz_), [this] { tick(); })
                            : ctx.create_wall_timer(period_of(command_rate_hz_), [this] { tick(); });
    poll_timer_ = ctx.create_wall_timer(std::chrono::microseconds(static_cast<int64_t>(poll_period_ms_ * 1000)),
                                        [this] { poll(); });
  }

  void start() override {
    try {
      link_ = open_host_link(link_config_);
    } catch (const TransportError& e) {
      throw ComponentError("component '" + ctx_.name() + "': " + describe_link(), e.what());
    }
    for (const auto& p : driver_->startup_packets()) send(p);
    publish_event(EventCodes::SENSORS_ON, "sensor power on (6 groups) via " + describe_link());
    EXABOT_INFO(ctx_.logger(), "driving the ExaBot via " << describe_link() << ", commands at " << command_rate_hz_
                                                        << " Hz, cmd_timeout " << drive_.cmd_timeout_ms << " ms");
  }

  void stop() override {
    if (!link_) return;
    for (const auto& p : driver_->shutdown_packets()) send(p);
    publish_event(EventCodes::STOPPED, "zero speed sent on shutdown");
    publish_event(EventCodes::SENSORS_OFF, "sensor power off (6 groups)");
    link_.reset();
  }

 private:
  // ---- parameters ----------------------------------------------------------------------------

  void declare_link() { link_config_ = ctx_.declare_table(link_table()); }

  void declare_drive() { drive_ = ctx_.declare_table(drive_table()); }

  void declare_outputs() {
    command_rate_hz_ = ctx_.declare<double>("command_rate_hz", 20.0,
                                            {"Hz", "rate at which the latest command is sent (never queued)", 1, 100});
    poll_period_ms_ = ctx_.declare<double>("poll_period_ms", 5.0, {"ms", "period of the link poll", 1, 100});
    odom_frame_ = ctx_.declare<std::string>("odom_frame_id", "odom", {"", "header.frame_id of /odom"});
    base_frame_ = ctx_.declare<std::string>("base_frame_id", "base_link", {"", "child_frame_id of /odom"});
    ir_frame_prefix_ = ctx_.declare<std::string>("ir_frame_prefix", "ir_", {"", "IR range frame ids: prefix + channel 0..7"});
    for (int i = 0; i < kIrChannels; ++i) ir_frames_[static_cast<std::size_t>(i)] = ir_frame_prefix_ + std::to_string(i);
    sonar_frame_ = ctx_.declare<std::string>("sonar_frame_id", "sonar", {"", "header.frame_id of the sonar range"});
    ir_fov_rad_ = ctx_.declare<double>("ir_field_of_view_rad", 0.1, {"rad", "full beam angle of the GP2D120", 0, 3.2});
    sonar_fov_rad_ = ctx_.declare<double>("sonar_field_of_view_rad", 0.52,
                                          {"rad", "full beam angle of the SRF05 (~30 deg)", 0, 3.2});
    line_tick_s_ = ctx_.declare<double>(
        "line_tick_s", 0.1, {"s", "time of one count of the line followers' 'time since seen' byte (undocumented)", 0, 10});
  }

  std::string describe_link() const {
    if (link_config_.kind == LinkKind::udp) {
      return "udp " + link_config_.udp.robot_address + ":" + std::to_string(link_config_.udp.robot_port);
    }
    return "serial " + link_config_.serial.device + " at " + std::to_string(link_config_.serial.baud) + " Bd";
  }

  // ---- I/O (executor strand) -----------------------------------------------------------------

  // The driver's time: the context clock (as a steady time point of the same nanoseconds)
  // with use_sim_time, the steady wall clock otherwise (see the file comment).
  Clock::time_point driver_now() const {
    if (!sim_time_) return Clock::now();
    return Clock::time_point(std::chrono::duration_cast<Clock::duration>(std::chrono::nanoseconds(ctx_.now().ns)));
  }

  void send(const CommandBytes& packet) {
    const IoStatus s = link_->send(packet);
    const bool ok = s == IoStatus::ok;
    if (!ok && send_ok_) {
      publish_event(EventCodes::LINK_ERROR, "send failed: " + std::string(to_string(s)));
    } else if (ok && !send_ok_) {
      ctx_.logger().info("send works again");
    }
    send_ok_ = ok;
  }

  // ~/set_sensor_power: the sensor power command for every group. UDP and RS232 carry no
  // acknowledgement, so success means "sent" (a failed send is a LINK_ERROR event, as always).
  void set_sensor_power(const std_srvs::srv::SetBool_Request& rq, std_srvs::srv::SetBool_Response& rs) {
    if (!link_) {
      rs.success(false);
      rs.message("the link to the robot is not open (component not started)");
      return;
    }
    for (int g = 0; g < kSensorGroupCount; ++g) send(encode_sensor_power(static_cast<SensorGroup>(g), rq.data()));
    const std::string text = std::string("sensor power ") + (rq.data() ? "on" : "off") + " (" +
                             std::to_string(kSensorGroupCount) + " groups, asked over ~/set_sensor_power)";
    publish_event(rq.data() ? EventCodes::SENSORS_ON : EventCodes::SENSORS_OFF, text);
    rs.success(send_ok_);
    rs.message(send_ok_ ? text : "sending failed: see the LINK_ERROR event on exabot/events");
  }

  void tick() {
    if (!link_) return;
    send(driver_->tick(driver_now()));
    drain_events();
    report_rejected_sources();
  }

  // Datagrams from other sources than the robot (another host, another port) are dropped by the
  // link; they are reported as a LINK_ERROR event with the counts, at most once per period, so
  // a flood neither fills the log nor goes unseen.
  void report_rejected_sources() {
    const std::uint64_t n = link_->rejected_source_count();
    if (n == rejected_reported_) return;
    const Clock::time_point now = driver_now();
    if (rejected_reported_at_ && now - *rejected_reported_at_ < kRejectedReportPeriod) return;
    publish_event(EventCodes::LINK_ERROR, "dropped " + std::to_string(n - rejected_reported_) +
                                              " datagram(s) from other sources than the robot (" + std::to_string(n) +
                                              " since start; latest from " + link_->last_rejected_source() + ")");
    rejected_reported_ = n;
    rejected_reported_at_ = now;
  }

  void poll() {
    if (!link_) return;
    link_->poll_each([this](std::span<const std::uint8_t> bytes) { on_payload(bytes); });
    drain_events();
  }

  void on_payload(std::span<const std::uint8_t> bytes) {
    const TelemetryUpdate u = driver_->on_telemetry(bytes, driver_now());
    if (u.status != DecodeStatus::ok) return;  // counted; the first after a good one is an event
    const auto stamp = ctx_.now().to_msg();
    publish_odometry(u.odometry, stamp);
    publish_telemetry(u.telemetry, stamp);
    publish_ranges(u.telemetry, stamp);
    publish_contacts(u.telemetry, stamp);
  }

  void publish_odometry(const OdometryState& o, const builtin_interfaces::msg::Time& stamp) {
    auto m = odom_pool_.take();
    m->header().stamp(stamp);
    m->header().frame_id(odom_frame_);
    m->child_frame_id(base_frame_);
    set_planar_pose(m->pose().pose(), o.x_m, o.y_m, o.theta_rad);
    // 6x6 over (x, y, z, roll, pitch, yaw); planar motion: only x, y, yaw are uncertain.
    auto& c = m->pose().covariance();
    c.fill(0.0);
    constexpr std::array<std::size_t, 3> idx = {0, 1, 5};
    for (std::size_t r = 0; r < 3; ++r) {
      for (std::size_t k = 0; k < 3; ++k) c[idx[r] * 6 + idx[k]] = o.covariance[r * 3 + k];
    }
    m->twist().twist().linear().x(o.linear_mps);
    m->twist().twist().linear().y(0.0);
    m->twist().twist().linear().z(0.0);
    m->twist().twist().angular().x(0.0);
    m->twist().twist().angular().y(0.0);
    m->twist().twist().angular().z(o.angular_radps);
    m->twist().covariance().fill(0.0);  // twist uncertainty not modelled
    odom_pub_->publish(std::shared_ptr<const nav_msgs::msg::Odometry>(m));
  }

  void publish_telemetry(const Telemetry& t, const builtin_interfaces::msg::Time& stamp) {
    auto m = telemetry_pool_.take();
    m->header().stamp(stamp);
    m->header().frame_id(base_frame_);
    m->right_encoder_valid(true);  // rejected otherwise (valid flag != 240)
    m->right_encoder_pulses(static_cast<int8_t>(t.right_encoder));
    m->left_encoder_valid(true);
    m->left_encoder_pulses(static_cast<int8_t>(t.left_encoder));
    for (std::size_t i = 0; i < t.ir_raw.size(); ++i) m->ir_raw()[i] = t.ir_raw[i];
    m->sonar_echo_raw(t.sonar_raw);
    m->line_left_raw(t.line[0]);
    m->line_right_raw(t.line[1]);
    // PROTOCOL.md: byte 16 is the right-front bumper, byte 17 the left-front one.
    m->bumper_right_raw(t.bumper[0]);
    m->bumper_left_raw(t.bumper[1]);
    const DecodeCounters& counters = driver_->telemetry_counters();
    m->packets_received(static_cast<uint32_t>(counters[DecodeStatus::ok]));
    m->packets_rejected(static_cast<uint32_t>(counters.rejected()));
    telemetry_pub_->publish(std::shared_ptr<const exabot_msgs::msg::Telemetry>(m));
  }

  void publish_ranges(const Telemetry& t, const builtin_interfaces::msg::Time& stamp) {
    for (int i = 0; i < kIrChannels; ++i) {
      auto m = ir_pools_[static_cast<std::size_t>(i)].take();
      m->header().stamp(stamp);
      m->header().frame_id(ir_frames_[static_cast<std::size_t>(i)]);
      m->radiation_type(sensor_msgs::msg::Range_Constants::INFRARED);
      m->field_of_view(static_cast<float>(ir_fov_rad_));
      m->min_range(static_cast<float>(driver_->ir_min_range_m()));
      m->max_range(static_cast<float>(driver_->ir_max_range_m()));
      m->range(range_value(driver_->ir_range(t, i)));
      ir_pubs_[static_cast<std::size_t>(i)]->publish(std::shared_ptr<const sensor_msgs::msg::Range>(m));
    }
    auto m = sonar_pool_.take();
    m->header().stamp(stamp);
    m->header().frame_id(sonar_frame_);
    m->radiation_type(sensor_msgs::msg::Range_Constants::ULTRASOUND);
    m->field_of_view(static_cast<float>(sonar_fov_rad_));
    m->min_range(static_cast<float>(kSonarMinRangeM));
    m->max_range(static_cast<float>(kSonarMaxRangeM));
    m->range(range_value(driver_->sonar(t)));
    sonar_pub_->publish(std::shared_ptr<const sensor_msgs::msg::Range>(m));
  }

  void publish_contacts(const Telemetry& t, const builtin_interfaces::msg::Time& stamp) {
    auto b = bumpers_pool_.take();
    b->header().stamp(stamp);
    b->header().frame_id(base_frame_);
    b->right_pressed(t.bumper_pressed(0));
    b->left_pressed(t.bumper_pressed(1));
    bumpers_pub_->publish(std::shared_ptr<const exabot_msgs::msg::Bumpers>(b));

    auto l = line_pool_.take();
    l->header().stamp(stamp);
    l->header().frame_id(base_frame_);
    auto since = [this](std::uint8_t raw) {
      // 1 = on the line now, 2..255 = counts since seen, 255 (and 0, undocumented) = never.
      if (raw == 1) return 0.0f;
      if (raw == 0 || raw == 255) return -1.0f;
      return static_cast<float>((raw - 1) * line_tick_s_);
    };
    l->left_on_line(t.line[0] == 1);
    l->right_on_line(t.line[1] == 1);
    l->left_since_seen_s(since(t.line[0]));
    l->right_since_seen_s(since(t.line[1]));
    line_pub_->publish(std::shared_ptr<const exabot_msgs::msg::LineSensors>(l));
  }

  // Each driver event is published and logged once (the driver reports transitions only).
  void drain_events() {
    DriverEvent e;
    while (driver_->pop_event(e)) {
      std::string text(to_string(e.kind));
      switch (e.kind) {
        case DriverEventKind::cmd_timeout:
          text += ": no cmd_vel within " + std::to_string(static_cast<int>(drive_.cmd_timeout_ms)) + " ms, zero speed";
          break;
        case DriverEventKind::telemetry_lost:
          text += ": no telemetry within " + std::to_string(static_cast<int>(drive_.telemetry_timeout_ms)) +
                  " ms, zero speed";
          break;
        case DriverEventKind::bumper_pressed:
          text += drive_.bumper_blocks_forward ? ": forward motion blocked" : ": (not blocking)";
          break;
        case DriverEventKind::malformed_telemetry:
          text += ": " + std::string(to_string(e.reason));
          break;
        default:
          break;
      }
      publish_event(event_code(e.kind), text);
    }
  }

  void publish_event(std::uint8_t code, const std::string& text) {
    const bool warn = code == EventCodes::CMD_TIMEOUT || code == EventCodes::TELEMETRY_LOST ||
                      code == EventCodes::BUMPER_BLOCKED || code == EventCodes::LINK_ERROR;
    ctx_.logger().log(warn ? LogLevel::Warn : LogLevel::Info, text);
    EventMsg m;
    m.header().stamp(ctx_.now().to_msg());
    m.header().frame_id(base_frame_);
    m.code(code);
    m.text(text);
    events_pub_->publish(std::move(m));
  }

  Context& ctx_;
  const bool sim_time_;  // the composition's use_sim_time: tick and watchdogs on the context clock
  HostLinkConfig link_config_;
  DriveConfig drive_;
  std::unique_ptr<RobotDriver> driver_;
  std::unique_ptr<HostLink> link_;
  bool send_ok_ = true;

  double command_rate_hz_ = 20, poll_period_ms_ = 5;
  std::string odom_frame_, base_frame_, ir_frame_prefix_, sonar_frame_;
  double ir_fov_rad_ = 0.1, sonar_fov_rad_ = 0.52, line_tick_s_ = 0.1;
  std::array<std::string, kIrChannels> ir_frames_;

  Subscription<geometry_msgs::msg::Twist>::SharedPtr cmd_sub_;
  Publisher<nav_msgs::msg::Odometry>::SharedPtr odom_pub_;
  Publisher<exabot_msgs::msg::Telemetry>::SharedPtr telemetry_pub_;
  std::array<Publisher<sensor_msgs::msg::Range>::SharedPtr, kIrChannels> ir_pubs_;
  Publisher<sensor_msgs::msg::Range>::SharedPtr sonar_pub_;
  Publisher<exabot_msgs::msg::Bumpers>::SharedPtr bumpers_pub_;
  Publisher<exabot_msgs::msg::LineSensors>::SharedPtr line_pub_;
  Publisher<EventMsg>::SharedPtr events_pub_;
  Timer::SharedPtr tick_timer_, poll_timer_;
  Service<std_srvs::srv::SetBool>::SharedPtr power_service_;

  MessagePool<nav_msgs::msg::Odometry> odom_pool_;
  TwistCheck twist_check_;  // /cmd_vel messages with a NaN or infinite field
  static constexpr std::chrono::seconds kRejectedReportPeriod{5};
  std::uint64_t rejected_reported_ = 0;                   // rejected datagrams already reported
  std::optional<Clock::time_point> rejected_reported_at_;  // when they were
  MessagePool<exabot_msgs::msg::Telemetry> telemetry_pool_;
  std::array<MessagePool<sensor_msgs::msg::Range>, kIrChannels> ir_pools_;
  MessagePool<sensor_msgs::msg::Range> sonar_pool_;
  MessagePool<exabot_msgs::msg::Bumpers> bumpers_pool_;
  MessagePool<exabot_msgs::msg::LineSensors> line_pool_;
};

}  // namespace exabot::robot_io

EXABOT_REGISTER_COMPONENT(exabot::robot_io::RobotIo)
