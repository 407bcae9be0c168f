#pragma once
// Probe: a test-only component that plays the rest of the system around robot_io: publishes
// /cmd_vel at 20 Hz while told to, and records /odom, /sim/ground_truth, /exabot/events and the
// sensor topics.
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include "exabot/executor/component.hpp"

namespace exabot::robot_io::testing {

struct EventRecord {
  std::uint8_t code = 0;
  std::string text;
  std::chrono::steady_clock::time_point received;
};

struct PoseRecord {
  double x_m = 0, y_m = 0, yaw_rad = 0;
  std::chrono::steady_clock::time_point received;
};

class Probe : public Component {
 public:
  explicit Probe(Context& ctx);

  // /cmd_vel output: published every 50 ms while `publishing` is set.
  std::atomic<bool> publishing{false};
  std::atomic<double> linear_mps{0.0}, angular_radps{0.0};
  std::atomic<std::chrono::steady_clock::time_point::rep> last_cmd_sent_ns{0};

  mutable std::mutex mutex;
  std::vector<PoseRecord> odom, truth;
  std::vector<double> odom_cov_xx;  // pose covariance (0,0) of each /odom
  std::vector<EventRecord> events;
  int telemetry = 0, bumpers = 0, line_sensors = 0, sonar = 0, ir0 = 0;
  bool any_bumper_pressed = false;
  float last_sonar_m = 0, last_ir0_m = 0;
  std::uint32_t last_packets_received = 0;

  int count_events(std::uint8_t code) const;
  PoseRecord last_odom() const;
  PoseRecord last_truth() const;
  std::size_t odom_count() const;

 private:
  Context& ctx_;
  Publisher<geometry_msgs::msg::Twist>::SharedPtr cmd_pub_;
  Subscription<nav_msgs::msg::Odometry>::SharedPtr odom_sub_;
  Subscription<geometry_msgs::msg::PoseStamped>::SharedPtr truth_sub_;
  Subscription<exabot_msgs::msg::RobotEvent>::SharedPtr events_sub_;
  Subscription<exabot_msgs::msg::Telemetry>::SharedPtr telemetry_sub_;
  Subscription<exabot_msgs::msg::Bumpers>::SharedPtr bumpers_sub_;
  Subscription<exabot_msgs::msg::LineSensors>::SharedPtr line_sub_;
  Subscription<sensor_msgs::msg::Range>::SharedPtr sonar_sub_, ir0_sub_;
  Timer::SharedPtr timer_;
};

// FastClock: publishes /clock running `speed` simulated seconds per wall second (from 100 s);
// with `stop_after_s` > 0 simulated time stands still after that many simulated seconds (the
// same value keeps being published) and `stopped` is set.
class FastClock : public Component {
 public:
  explicit FastClock(Context& ctx);
  std::atomic<bool> stopped{false};

 private:
  int64_t stop_at_ns_ = 0;  // 0 = never
  Publisher<rosgraph_msgs::msg::Clock>::SharedPtr pub_;
  Timer::SharedPtr timer_;
  int64_t sim_ns_ = 100'000'000'000;
  int64_t step_ns_ = 0;
};

}  // namespace exabot::robot_io::testing
