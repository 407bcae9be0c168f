#pragma once
// A test component that plays the rest of the system over real Fast DDS: it publishes and
// records the topics named in its parameters. Each test runs it in an Executor of its own (its
// own participant), so everything between the probe and the component under test crosses DDS.
// Include this header in exactly one .cpp of a test program (it registers the class).
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "exabot/executor/component.hpp"
#include "exabot/executor/executor.hpp"

namespace exabot::testing {

template <class Msg>
struct Recorded {
  std::mutex mutex;
  std::vector<std::shared_ptr<const Msg>> messages;
  std::vector<std::chrono::steady_clock::time_point> arrivals;
  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return messages.size();
  }
  std::shared_ptr<const Msg> last() {
    std::lock_guard<std::mutex> lock(mutex);
    return messages.empty() ? nullptr : messages.back();
  }
  std::vector<std::shared_ptr<const Msg>> copy() {
    std::lock_guard<std::mutex> lock(mutex);
    return messages;
  }
};

class DdsProbe : public Component {
 public:
  explicit DdsProbe(Context& ctx) {
    using S = std::vector<std::string>;
    for (const auto& t : ctx.declare<S>("twist_pub", {})) twist_pub[t] = ctx.create_publisher<geometry_msgs::msg::Twist>(t);
    for (const auto& t : ctx.declare<S>("string_pub", {})) string_pub[t] = ctx.create_publisher<std_msgs::msg::String>(t);
    for (const auto& t : ctx.declare<S>("latched_string_pub", {})) {
      string_pub[t] = ctx.create_publisher<std_msgs::msg::String>(t, QoS::transient_local());
    }
    for (const auto& t : ctx.declare<S>("image_pub", {})) image_pub[t] = ctx.create_publisher<sensor_msgs::msg::Image>(t, QoS::camera());
    for (const auto& t : ctx.declare<S>("odom_pub", {})) odom_pub[t] = ctx.create_publisher<nav_msgs::msg::Odometry>(t);
    for (const auto& t : ctx.declare<S>("teach_pub", {})) teach_pub[t] = ctx.create_publisher<exabot_msgs::msg::TeachCommand>(t);
    for (const auto& t : ctx.declare<S>("twist_sub", {})) subscribe(ctx, t, twists[t], QoS::default_profile());
    for (const auto& t : ctx.declare<S>("string_sub", {})) subscribe(ctx, t, strings[t], QoS::default_profile());
    for (const auto& t : ctx.declare<S>("latched_string_sub", {})) subscribe(ctx, t, strings[t], QoS::transient_local(10));
    for (const auto& t : ctx.declare<S>("teach_sub", {})) subscribe(ctx, t, teach[t], QoS::default_profile());
    for (const auto& t : ctx.declare<S>("nav_status_sub", {})) {
      auto q = QoS::default_profile();
      q.depth = 1000;
      subscribe(ctx, t, nav_status[t], q);
    }
    for (const auto& t : ctx.declare<S>("teach_status_sub", {})) {
      auto q = QoS::default_profile();
      q.depth = 1000;
      subscribe(ctx, t, teach_status[t], q);
    }
    for (const auto& t : ctx.declare<S>("image_sub", {})) subscribe(ctx, t, images[t], QoS::camera());
  }

  std::map<std::string, Publisher<geometry_msgs::msg::Twist>::SharedPtr> twist_pub;
  std::map<std::string, Publisher<std_msgs::msg::String>::SharedPtr> string_pub;
  std::map<std::string, Publisher<sensor_msgs::msg::Image>::SharedPtr> image_pub;
  std::map<std::string, Publisher<nav_msgs::msg::Odometry>::SharedPtr> odom_pub;
  std::map<std::string, Publisher<exabot_msgs::msg::TeachCommand>::SharedPtr> teach_pub;
  std::map<std::string, Recorded<geometry_msgs::msg::Twist>> twists;
  std::map<std::string, Recorded<std_msgs::msg::String>> strings;
  std::map<std::string, Recorded<exabot_msgs::msg::TeachCommand>> teach;
  std::map<std::string, Recorded<exabot_msgs::msg::LandmarkNavStatus>> nav_status;
  std::map<std::string, Recorded<exabot_msgs::msg::LandmarkTeachStatus>> teach_status;
  std::map<std::string, Recorded<sensor_msgs::msg::Image>> images;
  // Matched writers of each subscribed topic (wait for > 0 before relying on volatile topics).
  std::map<std::string, std::function<std::size_t()>> publishers_of;

 private:
  template <class Msg>
  void subscribe(Context& ctx, const std::string& topic, Recorded<Msg>& rec, QoS qos) {
    auto sub = ctx.create_subscription<Msg>(topic, qos, [&rec](std::shared_ptr<const Msg> m) {
      std::lock_guard<std::mutex> lock(rec.mutex);
      rec.messages.push_back(std::move(m));
      rec.arrivals.push_back(std::chrono::steady_clock::now());
    });
    publishers_of[topic] = [sub] { return sub->publisher_count(); };
    subs_.push_back(sub);
  }
  std::vector<std::shared_ptr<void>> subs_;
};

// "[a, b]" for a composition's parameter list.
inline std::string yaml_list(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  return s + "]";
}

// A composition of one component; `library` must be a real file (the probe's is the component
// library under test: loading it again is harmless, the class is found in this program).
inline CompositionSpec one_component(const std::string& name, const std::string& library, const std::string& cls,
                                     const std::string& params_yaml, const std::string& remaps_yaml = "{}") {
  return parse_composition("threads: 2\ntransport: camera\ncomponents:\n  - name: " + name + "\n    plugin: {library: " +
                               library + ", class: " + cls + "}\n    parameters: " + params_yaml +
                               "\n    remappings: " + remaps_yaml + "\n",
                           name + ".yaml");
}

}  // namespace exabot::testing

EXABOT_REGISTER_COMPONENT(exabot::testing::DdsProbe)
