#include "probe_component.hpp"

#include <cmath>

namespace exabot::robot_io::testing {

namespace {
double yaw_of(const geometry_msgs::msg::Quaternion& q) {
  return 2.0 * std::atan2(q.z(), q.w());
}
}  // namespace

Probe::Probe(Context& ctx) : ctx_(ctx) {
  cmd_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("/cmd_vel");
  odom_sub_ = ctx.create_subscription<nav_msgs::msg::Odometry>(
      "/odom", QoS::default_profile(), [this](std::shared_ptr<const nav_msgs::msg::Odometry> m) {
        std::lock_guard<std::mutex> lock(mutex);
        const auto& p = m->pose().pose();
        odom.push_back({p.position().x(), p.position().y(), yaw_of(p.orientation()), std::chrono::steady_clock::now()});
        odom_cov_xx.push_back(m->pose().covariance()[0]);
      });
  truth_sub_ = ctx.create_subscription<geometry_msgs::msg::PoseStamped>(
      "/sim/ground_truth", QoS::default_profile(), [this](std::shared_ptr<const geometry_msgs::msg::PoseStamped> m) {
        std::lock_guard<std::mutex> lock(mutex);
        const auto& p = m->pose();
        truth.push_back({p.position().x(), p.position().y(), yaw_of(p.orientation()), std::chrono::steady_clock::now()});
      });
  events_sub_ = ctx.create_subscription<exabot_msgs::msg::RobotEvent>(
      "/exabot/events", QoS::transient_local(32), [this](std::shared_ptr<const exabot_msgs::msg::RobotEvent> m) {
        std::lock_guard<std::mutex> lock(mutex);
        events.push_back({m->code(), m->text(), std::chrono::steady_clock::now()});
      });
  telemetry_sub_ = ctx.create_subscription<exabot_msgs::msg::Telemetry>(
      "/exabot/telemetry", QoS::sensor_data(), [this](std::shared_ptr<const exabot_msgs::msg::Telemetry> m) {
        std::lock_guard<std::mutex> lock(mutex);
        ++telemetry;
        last_packets_received = m->packets_received();
      });
  bumpers_sub_ = ctx.create_subscription<exabot_msgs::msg::Bumpers>(
      "/exabot/bumpers", QoS::default_profile(), [this](std::shared_ptr<const exabot_msgs::msg::Bumpers> m) {
        std::lock_guard<std::mutex> lock(mutex);
        ++bumpers;
        any_bumper_pressed = any_bumper_pressed || m->left_pressed() || m->right_pressed();
      });
  line_sub_ = ctx.create_subscription<exabot_msgs::msg::LineSensors>(
      "/exabot/line_sensors", QoS::sensor_data(), [this](std::shared_ptr<const exabot_msgs::msg::LineSensors>) {
        std::lock_guard<std::mutex> lock(mutex);
        ++line_sensors;
      });
  sonar_sub_ = ctx.create_subscription<sensor_msgs::msg::Range>(
      "/exabot/range/sonar", QoS::sensor_data(), [this](std::shared_ptr<const sensor_msgs::msg::Range> m) {
        std::lock_guard<std::mutex> lock(mutex);
        ++sonar;
        last_sonar_m = m->range();
      });
  ir0_sub_ = ctx.create_subscription<sensor_msgs::msg::Range>(
      "/exabot/range/ir_0", QoS::sensor_data(), [this](std::shared_ptr<const sensor_msgs::msg::Range> m) {
        std::lock_guard<std::mutex> lock(mutex);
        ++ir0;
        last_ir0_m = m->range();
      });
  timer_ = ctx.create_wall_timer(std::chrono::milliseconds(50), [this] {
    if (!publishing.load()) return;
    geometry_msgs::msg::Twist t;
    t.linear().x(linear_mps.load());
    t.angular().z(angular_radps.load());
    cmd_pub_->publish(t);
    last_cmd_sent_ns.store(std::chrono::steady_clock::now().time_since_epoch().count());
  });
}

int Probe::count_events(std::uint8_t code) const {
  std::lock_guard<std::mutex> lock(mutex);
  int n = 0;
  for (const auto& e : events) n += e.code == code ? 1 : 0;
  return n;
}

PoseRecord Probe::last_odom() const {
  std::lock_guard<std::mutex> lock(mutex);
  return odom.empty() ? PoseRecord{} : odom.back();
}

PoseRecord Probe::last_truth() const {
  std::lock_guard<std::mutex> lock(mutex);
  return truth.empty() ? PoseRecord{} : truth.back();
}

std::size_t Probe::odom_count() const {
  std::lock_guard<std::mutex> lock(mutex);
  return odom.size();
}

FastClock::FastClock(Context& ctx) {
  const double speed = ctx.declare<double>("speed", 2.0, {"", "simulated seconds per wall second", 0.1, 100});
  constexpr int64_t kPeriodNs = 2'000'000;  // 2 ms wall per /clock sample
  step_ns_ = static_cast<int64_t>(speed * kPeriodNs);
  const double stop_after_s = ctx.declare<double>("stop_after_s", 0.0, {"s", "simulated time stands still after this; 0 = never", 0, 1e6});
  if (stop_after_s > 0) stop_at_ns_ = sim_ns_ + static_cast<int64_t>(stop_after_s * 1e9);
  pub_ = ctx.create_publisher<rosgraph_msgs::msg::Clock>("/clock");
  timer_ = ctx.create_wall_timer(std::chrono::nanoseconds(kPeriodNs), [this] {
    rosgraph_msgs::msg::Clock c;
    c.clock(Time{sim_ns_}.to_msg());
    pub_->publish(c);
    if (stop_at_ns_ > 0 && sim_ns_ + step_ns_ > stop_at_ns_) {
      stopped = true;
      return;
    }
    sim_ns_ += step_ns_;
  });
}

}  // namespace exabot::robot_io::testing

EXABOT_REGISTER_TESTING_COMPONENT(exabot::robot_io::testing::Probe)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::robot_io::testing::FastClock)
