#pragma once
// Components used by the executor tests (library exabot_test_components, loaded by the real
// executor from the build tree).
#include <atomic>
#include <mutex>
#include <vector>

#include "exabot/executor/component.hpp"

namespace exabot::testing {

// Publishes a Twist on `cmd_vel` and a small Image on `image_raw` every period; remembers the
// address of each Image it published.
class Talker : public Component {
 public:
  explicit Talker(Context& ctx);
  void start() override;
  void stop() override;

  std::mutex mutex;
  std::vector<const void*> published_images;
  std::atomic<int> published{0};
  std::atomic<bool> started{false};
  std::atomic<bool> stopped{false};

 private:
  void tick();
  Context& ctx_;
  int64_t count_;
  int64_t width_, height_;
  double linear_;
  bool wait_for_subscribers_ = false;
  Publisher<geometry_msgs::msg::Twist>::SharedPtr twist_pub_;
  Publisher<sensor_msgs::msg::Image>::SharedPtr image_pub_;
  Timer::SharedPtr timer_;
};

// Subscribes `cmd_vel` and `image_raw`; remembers what arrived (and the addresses).
class Listener : public Component {
 public:
  explicit Listener(Context& ctx);
  void stop() override;

  std::mutex mutex;
  std::vector<const void*> image_addresses;
  std::vector<std::shared_ptr<const sensor_msgs::msg::Image>> images;
  std::vector<geometry_msgs::msg::Twist> twists;
  std::atomic<int> concurrent{0};
  std::atomic<int> max_concurrent{0};
  std::atomic<bool> stopped{false};
  std::string result_file;

 private:
  Context& ctx_;
  Subscription<geometry_msgs::msg::Twist>::SharedPtr twist_sub_;
  Subscription<sensor_msgs::msg::Image>::SharedPtr image_sub_;
};

// Declares one parameter of each type with ranges and choices (parameter validation tests).
class ParamProbe : public Component {
 public:
  explicit ParamProbe(Context& ctx);
  double gain;
  int64_t count;
  bool enabled;
  std::string mode;
  std::vector<double> weights;
};

// Declares one parameter of each path role, all empty by default (path resolution and --check).
class PathProbe : public Component {
 public:
  explicit PathProbe(Context& ctx);
  std::string input_dir, input_file, output, device, source;
  std::vector<std::string> input_files;
};

// Fails in start() (a missing device), so that start errors can be tested.
class FailingStart : public Component {
 public:
  explicit FailingStart(Context& ctx) : ctx_(ctx) {}
  void start() override;

 private:
  Context& ctx_;
};

// Counts timer ticks on the context clock (simulated time tests).
// Reports a failed job (Context::report_failure) in stop(): the executor's exit status is 1 although
// the run ended normally (as the mission does when its last SAVE_MAP failed).
class FailingStop : public Component {
 public:
  explicit FailingStop(Context& ctx) : ctx_(ctx) {}
  void stop() override { ctx_.report_failure("the map was not saved"); }

 private:
  Context& ctx_;
};

class Ticker : public Component {
 public:
  explicit Ticker(Context& ctx);
  std::atomic<int> ticks{0};
  std::atomic<int64_t> last_tick_ns{0};

 private:
  Context& ctx_;
  Timer::SharedPtr timer_;
};

// Publishes rosgraph_msgs/Clock on /clock: simulated time starts at start_s and advances
// step_s per wall-clock period_ms (a fast simulator).
class ClockSource : public Component {
 public:
  explicit ClockSource(Context& ctx);
  std::atomic<int64_t> sim_ns{0};

 private:
  Publisher<rosgraph_msgs::msg::Clock>::SharedPtr pub_;
  Timer::SharedPtr timer_;
  int64_t step_ns_;
};

}  // namespace exabot::testing
