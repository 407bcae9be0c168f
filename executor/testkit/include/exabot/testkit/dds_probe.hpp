#pragma once
// The DDS probe of the tests: a component that plays the rest of the system over real Fast DDS.
// Its parameters name the topics it publishes and records, per message type:
//   <type>_pub: [topics]   a publisher each (default QoS; `image`: camera QoS)
//   <type>_sub: [topics]   a recording subscription each (same QoS as the publisher side)
//   latched_string_pub / latched_string_sub: transient-local std_msgs/String
// with <type> one of twist, string, image, odom, teach, nav_status, teach_status,
// path_detection, pose, clock (the member maps below, keyed by topic).
// A test runs it in an Executor of its own (its own participant, so that everything between the
// probe and the component under test crosses DDS) or beside the components in one executor.
// Use it as class `exabot::testing::DdsProbe` from library `builtin` (one_component() below), or
// through the harness (harness.hpp), which runs it beside the component under test.
// Including this header registers the class (in each .cpp that includes it: a later
// registration replaces an earlier one with the same factory).
#include <chrono>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "exabot/executor/component.hpp"
#include "exabot/executor/executor.hpp"

namespace exabot::testing {

// The messages of one subscribed topic, in arrival order, with their arrival times.
template <class Msg>
struct Recorded {
  using Reply = std::function<void(const Msg&, std::size_t index)>;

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
  // True once at least `count` messages arrived, false when `timeout` passed first.
  bool wait_for(std::size_t count, std::chrono::milliseconds timeout = std::chrono::milliseconds(10000)) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (size() < count) {
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }
  // Called in the subscription's callback after each message is recorded, with its index (a
  // controller answering every frame). Set it before the executor starts.
  void on_message(Reply reply) {
    std::lock_guard<std::mutex> lock(mutex);
    reply_ = std::move(reply);
  }

  void record(std::shared_ptr<const Msg> m) {
    Reply reply;
    std::size_t index = 0;
    {
      std::lock_guard<std::mutex> lock(mutex);
      index = messages.size();
      messages.push_back(m);
      arrivals.push_back(std::chrono::steady_clock::now());
      reply = reply_;
    }
    if (reply) reply(*m, index);
  }

 private:
  Reply reply_;
};

class DdsProbe : public Component {
 public:
  explicit DdsProbe(Context& ctx) {
    add<geometry_msgs::msg::Twist>(ctx, "twist", twist_pub, twists);
    add<std_msgs::msg::String>(ctx, "string", string_pub, strings);
    add<std_msgs::msg::String>(ctx, "latched_string", string_pub, strings, QoS::transient_local(), QoS::transient_local(10));
    add<sensor_msgs::msg::Image>(ctx, "image", image_pub, images, QoS::camera(), QoS::camera());
    add<nav_msgs::msg::Odometry>(ctx, "odom", odom_pub, odoms);
    add<exabot_msgs::msg::TeachCommand>(ctx, "teach", teach_pub, teach);
    add<exabot_msgs::msg::LandmarkNavStatus>(ctx, "nav_status", nav_status_pub, nav_status, deep(), deep());
    add<exabot_msgs::msg::LandmarkTeachStatus>(ctx, "teach_status", teach_status_pub, teach_status, deep(), deep());
    add<exabot_msgs::msg::PathDetection>(ctx, "path_detection", path_detection_pub, path_detections);
    add<geometry_msgs::msg::PoseStamped>(ctx, "pose", pose_pub, poses);
    add<rosgraph_msgs::msg::Clock>(ctx, "clock", clock_pub, clocks, deep(), deep());
  }

  template <class Msg>
  using Publishers = std::map<std::string, typename Publisher<Msg>::SharedPtr>;
  template <class Msg>
  using Records = std::map<std::string, Recorded<Msg>>;

  Publishers<geometry_msgs::msg::Twist> twist_pub;
  Publishers<std_msgs::msg::String> string_pub;
  Publishers<sensor_msgs::msg::Image> image_pub;
  Publishers<nav_msgs::msg::Odometry> odom_pub;
  Publishers<exabot_msgs::msg::TeachCommand> teach_pub;
  Publishers<exabot_msgs::msg::LandmarkNavStatus> nav_status_pub;
  Publishers<exabot_msgs::msg::LandmarkTeachStatus> teach_status_pub;
  Publishers<exabot_msgs::msg::PathDetection> path_detection_pub;
  Publishers<geometry_msgs::msg::PoseStamped> pose_pub;
  Publishers<rosgraph_msgs::msg::Clock> clock_pub;
  Records<geometry_msgs::msg::Twist> twists;
  Records<std_msgs::msg::String> strings;
  Records<sensor_msgs::msg::Image> images;
  Records<nav_msgs::msg::Odometry> odoms;
  Records<exabot_msgs::msg::TeachCommand> teach;
  Records<exabot_msgs::msg::LandmarkNavStatus> nav_status;
  Records<exabot_msgs::msg::LandmarkTeachStatus> teach_status;
  Records<exabot_msgs::msg::PathDetection> path_detections;
  Records<geometry_msgs::msg::PoseStamped> poses;
  Records<rosgraph_msgs::msg::Clock> clocks;
  // The publisher of `topic` / the record of `topic` by message type (one of the maps above);
  // throws std::invalid_argument when the probe has none (a typo would otherwise publish into
  // nothing or wait forever).
  template <class Msg>
  const typename Publisher<Msg>::SharedPtr& publisher(const std::string& topic) {
    auto& pubs = members<Msg>().first;
    const auto it = pubs.find(topic);
    if (it == pubs.end()) throw std::invalid_argument("DdsProbe: no publisher of this type on '" + topic + "'");
    return it->second;
  }
  template <class Msg>
  Recorded<Msg>& recorded(const std::string& topic) {
    auto& recs = members<Msg>().second;
    const auto it = recs.find(topic);
    if (it == recs.end()) throw std::invalid_argument("DdsProbe: no subscription of this type on '" + topic + "'");
    return it->second;
  }

  // Matched writers of each subscribed topic (wait for > 0 before relying on volatile topics).
  std::map<std::string, std::function<std::size_t()>> publishers_of;
  // Matched readers of each published topic.
  std::map<std::string, std::function<std::size_t()>> subscribers_of;

  // True when each of `topics` (a topic the probe publishes or subscribes) has a matched reader
  // or writer; every topic of the probe when `topics` is empty. Throws std::invalid_argument
  // for a topic the probe neither publishes nor subscribes (a typo would otherwise wait forever).
  bool matched(const std::vector<std::string>& topics = {}) const {
    bool all = true;
    if (topics.empty()) {
      for (const auto& [t, count] : subscribers_of) all = all && count() > 0;
      for (const auto& [t, count] : publishers_of) all = all && count() > 0;
      return all;
    }
    for (const auto& t : topics) {
      const auto pub = subscribers_of.find(t);
      const auto sub = publishers_of.find(t);
      if (pub == subscribers_of.end() && sub == publishers_of.end()) {
        throw std::invalid_argument("DdsProbe::matched: the probe neither publishes nor subscribes '" + t + "'");
      }
      if (pub != subscribers_of.end()) all = all && pub->second() > 0;
      if (sub != publishers_of.end()) all = all && sub->second() > 0;
    }
    return all;
  }

 private:
  template <class Msg>
  std::pair<Publishers<Msg>&, Records<Msg>&> members() {
    if constexpr (std::is_same_v<Msg, geometry_msgs::msg::Twist>) return {twist_pub, twists};
    else if constexpr (std::is_same_v<Msg, std_msgs::msg::String>) return {string_pub, strings};
    else if constexpr (std::is_same_v<Msg, sensor_msgs::msg::Image>) return {image_pub, images};
    else if constexpr (std::is_same_v<Msg, nav_msgs::msg::Odometry>) return {odom_pub, odoms};
    else if constexpr (std::is_same_v<Msg, exabot_msgs::msg::TeachCommand>) return {teach_pub, teach};
    else if constexpr (std::is_same_v<Msg, exabot_msgs::msg::LandmarkNavStatus>) return {nav_status_pub, nav_status};
    else if constexpr (std::is_same_v<Msg, exabot_msgs::msg::LandmarkTeachStatus>) return {teach_status_pub, teach_status};
    else if constexpr (std::is_same_v<Msg, exabot_msgs::msg::PathDetection>) return {path_detection_pub, path_detections};
    else if constexpr (std::is_same_v<Msg, geometry_msgs::msg::PoseStamped>) return {pose_pub, poses};
    else if constexpr (std::is_same_v<Msg, rosgraph_msgs::msg::Clock>) return {clock_pub, clocks};
    else static_assert(sizeof(Msg) == 0, "DdsProbe has no publishers or subscriptions of this message type");
  }

  // Status and clock topics come in bursts: keep them all.
  static QoS deep() {
    auto q = QoS::default_profile();
    q.depth = 1000;
    return q;
  }

  template <class Msg>
  void add(Context& ctx, const std::string& type, Publishers<Msg>& pubs, Records<Msg>& recs,
           QoS pub_qos = QoS::default_profile(), QoS sub_qos = QoS::default_profile()) {
    using S = std::vector<std::string>;
    for (const auto& t : ctx.declare<S>(type + "_pub", {})) {
      auto pub = ctx.create_publisher<Msg>(t, pub_qos);
      pubs[t] = pub;
      subscribers_of[t] = [pub] { return pub->subscription_count(); };
    }
    for (const auto& t : ctx.declare<S>(type + "_sub", {})) {
      Recorded<Msg>& rec = recs[t];
      auto sub = ctx.create_subscription<Msg>(t, sub_qos, [&rec](std::shared_ptr<const Msg> m) { rec.record(std::move(m)); });
      publishers_of[t] = [sub] { return sub->publisher_count(); };
      subs_.push_back(sub);
    }
  }
  std::vector<std::shared_ptr<void>> subs_;
};

// "[a, b]" for a composition's parameter list.
inline std::string yaml_list(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  return s + "]";
}

// A composition of one component (`library` "builtin" for a class linked into the test, such as
// the probe).
inline CompositionSpec one_component(const std::string& name, const std::string& library, const std::string& cls,
                                     const std::string& params_yaml, const std::string& remaps_yaml = "{}",
                                     const std::string& transport = "camera") {
  return parse_composition("threads: 2\ntransport: " + transport + "\ncomponents:\n  - name: " + name +
                               "\n    plugin: {library: " +
                               library + ", class: " + cls + "}\n    parameters: " + params_yaml +
                               "\n    remappings: " + remaps_yaml + "\n",
                           name + ".yaml");
}

// The probe of an executor that runs one, by component name.
inline DdsProbe& probe_of(const Executor& ex, const std::string& name = "probe") {
  auto* p = dynamic_cast<DdsProbe*>(ex.component(name));
  if (p == nullptr) throw std::runtime_error("no DdsProbe named '" + name + "' in the executor");
  return *p;
}

}  // namespace exabot::testing

EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::DdsProbe)
