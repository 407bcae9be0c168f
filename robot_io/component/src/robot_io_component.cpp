// robot_io: the ExaBot's DDS face. Subscribes `cmd_vel` (geometry_msgs/Twist), sends the latest
// command to the robot at a fixed rate over UDP (PC104) or RS232, and publishes what the robot
// reports: `odom`, `exabot/telemetry`, `exabot/range/ir_0..7`, `exabot/range/sonar`,
// `exabot/bumpers`, `exabot/line_sensors`, and the safety/link events on `exabot/events`.
// With the default namespace these are the /cmd_vel, /odom, /exabot/... topics of DESIGN.md.
//
// Thin shell over RobotDriver (robot_io/drive) and HostLink (robot_io/transport): parameters are
// declared here once with the DriveConfig defaults, DriveConfig::validate() judges them, and
// its ConfigError becomes a ParameterError naming the key.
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
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "exabot/executor/component.hpp"
#include "exabot/robot_io/host_link.hpp"
#include "exabot/robot_io/robot_driver.hpp"
#include "exabot/executor/message_pool.hpp"
#include "exabot/executor/planar_pose.hpp"

namespace exabot::robot_io {

namespace {

using EventMsg = exabot_msgs::msg::RobotEvent;
namespace EventCodes = exabot_msgs::msg::RobotEvent_Constants;

// DriveConfig field (as ConfigError names it) -> our parameter key, where they differ.
const std::map<std::string, std::string>& field_to_key() {
  static const std::map<std::string, std::string> m = {
      {"max_linear_mps", "max_speed_m_s"},
      {"max_angular_radps", "max_angular_speed_rad_s"},
      {"max_linear_accel_mps2", "max_accel_m_s2"},
      {"max_angular_accel_radps2", "max_angular_accel_rad_s2"},
      {"ir_table", "ir_table_raw"},
  };
  return m;
}

// "robot_io.<field>: reason" -> (key, reason).
std::pair<std::string, std::string> split_config_error(const std::string& what) {
  std::string text = what;
  const std::string prefix = "robot_io.";
  if (text.rfind(prefix, 0) == 0) text = text.substr(prefix.size());
  const auto colon = text.find(": ");
  if (colon == std::string::npos) return {"?", what};
  std::string field = text.substr(0, colon);
  const auto it = field_to_key().find(field);
  if (it != field_to_key().end()) field = it->second;
  return {field, text.substr(colon + 2)};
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
    driver_ = std::make_unique<RobotDriver>(checked(drive_));  // validated above; no I/O
    declare_outputs();

    cmd_sub_ = ctx.create_subscription<geometry_msgs::msg::Twist>(
        "cmd_vel", QoS::default_profile(), [this](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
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

  void declare_link() {
    const std::string kind = ctx_.declare<std::string>(
        "link", "udp", ParamInfo("", "udp: PC104 over Ethernet; serial: the sensor PIC over RS232").one_of({"udp", "serial"}));
    link_config_.kind = kind == "serial" ? LinkKind::serial : LinkKind::udp;
    UdpLinkConfig& u = link_config_.udp;
    u.robot_address = ctx_.declare<std::string>("robot_address", u.robot_address, {"", "dotted IPv4 address of the PC104 (udp)"});
    u.robot_port = ctx_.declare<int>("robot_port", u.robot_port, {"", "UDP port of the PC104 (udp)", 1, 65535});
    u.local_address = ctx_.declare<std::string>("local_address", u.local_address, {"", "local dotted IPv4 address to bind (udp)"});
    u.local_port = ctx_.declare<int>("local_port", u.local_port, {"", "local UDP port, 0 = ephemeral (udp)", 0, 65535});
    SerialConfig& s = link_config_.serial;
    s.device = ctx_.declare<std::string>("device", s.device, {"", "tty device of the RS232 line (serial)"});
    s.baud = ctx_.declare<int>("baud", s.baud, {"Bd", "line rate, a standard termios rate (serial)", 1200, 230400});
    s.data_bits = ctx_.declare<int>("data_bits", s.data_bits, {"bit", "data bits per character (serial)", 5, 8});
    s.parity = parse_parity(ctx_.declare<std::string>(
        "parity", "none", ParamInfo("", "parity bit (serial)").one_of({"none", "even", "odd"})));
    s.stop_bits = ctx_.declare<int>("stop_bits", s.stop_bits, {"bit", "stop bits (serial)", 1, 2});
    s.flow_control = parse_flow_control(ctx_.declare<std::string>(
        "flow_control", "none", ParamInfo("", "flow control (serial)").one_of({"none", "rts_cts", "xon_xoff"})));
    try {
      if (link_config_.kind == LinkKind::udp) {
        parse_endpoint(u.robot_address, u.robot_port, "robot_address");
        parse_endpoint(u.local_address, u.local_port, "local_address");
      }
      link_config_.validate();
    } catch (const TransportError& e) {
      const std::string what = e.what();
      const std::string key = what.substr(0, what.find(':'));
      throw ParameterError(ctx_.name(), key.rfind("serial ", 0) == 0 ? key.substr(7) : key, what);
    }
  }

  void declare_drive() {
    DriveConfig& d = drive_;
    d.meters_per_pulse = ctx_.declare<double>("meters_per_pulse", d.meters_per_pulse,
                                              {"m", "caterpillar travel per encoder pulse (thesis 3.6)", 0, 0.01});
    d.pid_period_s = ctx_.declare<double>("pid_period_s", d.pid_period_s, {"s", "firmware PID period (thesis 3.7.2)", 0, 0.1});
    d.track_width_m = ctx_.declare<double>("track_width_m", d.track_width_m,
                                           {"m", "distance between the caterpillar centres (calibrate)", 0.05, 1.0});
    d.negative_speed_encoding =
        ctx_.declare<std::string>("negative_speed_encoding", "twos_complement",
                                  ParamInfo("", "how a negative motor speed is written (PROTOCOL.md)")
                                      .one_of({"twos_complement", "ones_complement"})) == "ones_complement"
            ? NegativeSpeedEncoding::ones_complement
            : NegativeSpeedEncoding::twos_complement;
    d.right_wheel_sign = ctx_.declare<int>("right_wheel_sign", d.right_wheel_sign,
                                           {"", "motor byte sign that drives the right wheel forward (+1 or -1)", -1, 1});
    d.left_wheel_sign = ctx_.declare<int>("left_wheel_sign", d.left_wheel_sign,
                                          {"", "motor byte sign that drives the left wheel forward (+1 or -1)", -1, 1});
    d.encoder_meaning =
        ctx_.declare<std::string>("encoder_meaning", "delta_since_last_packet",
                                  ParamInfo("", "telemetry encoder bytes: pulses since the previous packet, or a mod-256 counter")
                                      .one_of({"delta_since_last_packet", "wrapping_counter"})) == "wrapping_counter"
            ? EncoderMeaning::wrapping_counter
            : EncoderMeaning::delta_since_last_packet;
    d.max_linear_mps = ctx_.declare<double>("max_speed_m_s", d.max_linear_mps, {"m/s", "|linear| speed limit", 0, 1.4});
    d.max_angular_radps =
        ctx_.declare<double>("max_angular_speed_rad_s", d.max_angular_radps, {"rad/s", "|angular| speed limit", 0, 20});
    d.max_linear_accel_mps2 =
        ctx_.declare<double>("max_accel_m_s2", d.max_linear_accel_mps2, {"m/s^2", "linear acceleration limit", 0, 50});
    d.max_angular_accel_radps2 = ctx_.declare<double>("max_angular_accel_rad_s2", d.max_angular_accel_radps2,
                                                      {"rad/s^2", "angular acceleration limit", 0, 500});
    d.max_wheel_pulses = ctx_.declare<int>("max_wheel_pulses", d.max_wheel_pulses,
                                           {"pulses/period", "per-wheel speed limit; both wheels scaled together", 1, 30});
    d.dead_band_pulses = ctx_.declare<int>("dead_band_pulses", d.dead_band_pulses,
                                           {"pulses/period", "wheel speeds below this are unreliable on the motors", 0, 30});
    const std::string mode = ctx_.declare<std::string>(
        "dead_band_mode", "nearest",
        ParamInfo("", "below the dead band: nearest of 0/band, zero, or lift to the minimum").one_of({"nearest", "zero", "minimum"}));
    d.dead_band_mode = mode == "zero" ? DeadBandMode::zero : mode == "minimum" ? DeadBandMode::minimum : DeadBandMode::nearest;
    d.cmd_timeout_ms = ctx_.declare<double>("cmd_timeout_ms", d.cmd_timeout_ms,
                                            {"ms", "no /cmd_vel for this long -> zero speed", 0, 60000});
    d.telemetry_timeout_ms = ctx_.declare<double>("telemetry_timeout_ms", d.telemetry_timeout_ms,
                                                  {"ms", "no valid telemetry for this long -> zero speed", 0, 60000});
    d.bumper_blocks_forward = ctx_.declare<bool>("bumper_blocks_forward", d.bumper_blocks_forward,
                                                 {"", "a pressed bumper blocks forward motion until released"});
    d.wheel_variance_per_m = ctx_.declare<double>("wheel_variance_per_m", d.wheel_variance_per_m,
                                                  {"m^2/m", "odometry: variance of each wheel's travel per metre", 0, 1});
    std::vector<int64_t> raw;
    std::vector<double> dist;
    for (const auto& p : d.ir_table) {
      raw.push_back(p.raw);
      dist.push_back(p.distance_m);
    }
    raw = ctx_.declare<std::vector<int64_t>>("ir_table_raw", raw,
                                             {"", "IR linearisation table: raw readings, strictly increasing", 0, 255});
    dist = ctx_.declare<std::vector<double>>("ir_table_distance_m", dist,
                                             {"m", "IR linearisation table: distance of each raw reading, strictly decreasing", 0, 10});
    if (raw.size() != dist.size()) {
      throw ParameterError(ctx_.name(), "ir_table_distance_m",
                           std::to_string(dist.size()) + " distances for " + std::to_string(raw.size()) + " raw values");
    }
    d.ir_table.clear();
    for (std::size_t i = 0; i < raw.size(); ++i) d.ir_table.push_back({static_cast<int>(raw[i]), dist[i]});
    d.ir_min_valid_raw = ctx_.declare<int>("ir_min_valid_raw", d.ir_min_valid_raw,
                                           {"", "IR readings below are reported as nothing detected (+inf)", 0, 255});
    d.ir_max_valid_raw = ctx_.declare<int>("ir_max_valid_raw", d.ir_max_valid_raw,
                                           {"", "IR readings above are reported as too close (-inf)", 0, 255});
  }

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

  DriveConfig checked(const DriveConfig& d) {
    try {
      d.validate();
    } catch (const ConfigError& e) {
      const auto [key, reason] = split_config_error(e.what());
      throw ParameterError(ctx_.name(), key, reason);
    }
    return d;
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

  void tick() {
    if (!link_) return;
    send(driver_->tick(driver_now()));
    drain_events();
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

  MessagePool<nav_msgs::msg::Odometry> odom_pool_;
  MessagePool<exabot_msgs::msg::Telemetry> telemetry_pool_;
  std::array<MessagePool<sensor_msgs::msg::Range>, kIrChannels> ir_pools_;
  MessagePool<sensor_msgs::msg::Range> sonar_pool_;
  MessagePool<exabot_msgs::msg::Bumpers> bumpers_pool_;
  MessagePool<exabot_msgs::msg::LineSensors> line_pool_;
};

}  // namespace exabot::robot_io

EXABOT_REGISTER_COMPONENT(exabot::robot_io::RobotIo)
