#pragma once
// The in-process harness of a component test: the component under test (a class of a component
// library, or one linked into the test) in an exabot::Executor of its own with the given
// parameters, and the DDS probe (dds_probe.hpp) in a second one, so that everything between the
// test and the component crosses real Fast DDS, in the DDS domain this test process claimed
// (test_domain.hpp). The test publishes inputs through the probe, waits for outputs with
// timeouts, drives simulated time step by step (use_sim_time), and checks that bad parameter
// values are refused naming their key (refuses_parameter()).
//
//   exabot::testing::Harness h({.name = "cmd_mux", .library = "exabot_cmd_mux_component",
//                               .cls = "exabot::cmd_mux::CmdMuxComponent"},
//                              "{twist_pub: [/teleop/cmd_vel], twist_sub: [/cmd_vel]}");
//   ASSERT_TRUE(h.wait_matched());
//   h.publish("/teleop/cmd_vel", exabot::testing::twist_message(0.1, 0.5));
//   auto out = h.wait_for<geometry_msgs::msg::Twist>("/cmd_vel", [](auto& t) { return t.linear().x() == 0.1; });
//
// Link exabot_testkit (CMake: exabot_add_component_test(), cmake/ExabotHelpers.cmake).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "exabot/executor/component.hpp"
#include "exabot/executor/errors.hpp"
#include "exabot/executor/executor.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/eventually.hpp"
#include "exabot/testkit/messages.hpp"
#include "exabot/testkit/test_domain.hpp"

namespace exabot::testing {

// Publishes /clock for the executor it runs in (use_sim_time), and reads that executor's clock:
// the harness steps simulated time with it. The runtime delivers /clock to its own time source
// intra-process, so a step is seen before step() returns.
class SimClock : public Component {
 public:
  explicit SimClock(Context& ctx) : ctx_(ctx), pub_(ctx.create_publisher<rosgraph_msgs::msg::Clock>("/clock")) {}
  Time now() const { return ctx_.now(); }
  void publish(int64_t time_ns) { pub_->publish(clock_message(time_ns)); }

 private:
  Context& ctx_;
  Publisher<rosgraph_msgs::msg::Clock>::SharedPtr pub_;
};

// What to load, as a composition names it.
struct ComponentUnderTest {
  std::string name;               // node name, e.g. "cmd_mux" ("~/x" topics resolve under it)
  // "exabot_cmd_mux_component" (found as exabot_executor finds it: $EXABOT_COMPONENT_PATH, then
  // the build tree), a path to the .so, or "builtin" for a class linked into the test program.
  std::string library;
  std::string cls;                // the registered class, e.g. "exabot::cmd_mux::CmdMuxComponent"
  std::string parameters = "{}";  // YAML map, as under `parameters:` in a composition
  std::string remappings = "{}";  // YAML map, as under `remappings:`
};

struct HarnessOptions {
  // The component's executor follows /clock (use_sim_time: true); the harness publishes it
  // (set_time, step, advance), starting at start_time_ns. Its timers stand still in between.
  bool use_sim_time = false;
  int64_t start_time_ns = 1'000'000'000;
  int threads = 2;                     // of the component's executor
  std::string transport = "camera";    // transport profile of both executors
};

// The composition of `cut` alone (and the SimClock "sim_clock" with use_sim_time).
inline CompositionSpec composition_of(const ComponentUnderTest& cut, const HarnessOptions& options = {}) {
  if (cut.name.empty() || cut.library.empty() || cut.cls.empty()) {
    throw std::invalid_argument("ComponentUnderTest: name, library and cls are required");
  }
  std::string y = "threads: " + std::to_string(options.threads) + "\ntransport: " + options.transport +
                  "\nuse_sim_time: " + (options.use_sim_time ? "true" : "false") + "\ncomponents:\n" +
                  "  - name: " + cut.name + "\n    plugin: {library: " + cut.library + ", class: " + cut.cls +
                  "}\n    parameters: " + cut.parameters + "\n    remappings: " + cut.remappings + "\n";
  if (options.use_sim_time) {
    y += "  - name: sim_clock\n    plugin: {library: builtin, class: exabot::testing::SimClock}\n";
  }
  return parse_composition(y, cut.name + "_under_test.yaml");
}

class Harness {
 public:
  // Claims the test domain, loads and starts the component, then the probe with
  // `probe_parameters` (its <type>_pub / <type>_sub topic lists, dds_probe.hpp). Throws what
  // loading or starting throws (ParameterError, ComponentError, ...).
  Harness(ComponentUnderTest cut, const std::string& probe_parameters = "{}", HarnessOptions options = {})
      : cut_(std::move(cut)), options_(std::move(options)) {
    claim_domain();
    component_ = std::make_unique<Executor>(composition_of(cut_, options_));
    probe_ = std::make_unique<Executor>(
        one_component("probe", "builtin", "exabot::testing::DdsProbe", probe_parameters, "{}", options_.transport));
    component_->start();
    probe_->start();
    if (options_.use_sim_time && !set_time(options_.start_time_ns)) {
      throw std::runtime_error("Harness: the component's executor never saw the first /clock");
    }
  }
  // The probe stops first, then the component (its stop() may still publish a last word).
  ~Harness() {
    if (probe_) probe_->shutdown();
    if (component_) component_->shutdown();
  }
  Harness(const Harness&) = delete;
  Harness& operator=(const Harness&) = delete;

  DdsProbe& probe() const { return probe_of(*probe_); }
  Executor& executor() const { return *component_; }
  // The component object (in-process tests may look inside); throws when it is not a T.
  template <class T = Component>
  T& component() const {
    auto* c = dynamic_cast<T*>(component_->component(cut_.name));
    if (c == nullptr) throw std::runtime_error("Harness: component '" + cut_.name + "' is not of the asked type");
    return *c;
  }

  // True once each of `topics` (all of the probe's when empty) has a matched reader or writer on
  // the component's side, false after `timeout`. Then waits `settle` more: the probe sees its
  // readers matched first, while the component's writers learn of them a little later
  // (discovery runs per direction), and volatile samples sent before that are lost.
  bool wait_matched(const std::vector<std::string>& topics = {},
                    std::chrono::milliseconds timeout = std::chrono::milliseconds(10000),
                    std::chrono::milliseconds settle = std::chrono::milliseconds(300)) const {
    DdsProbe& p = probe();
    if (!eventually([&] { return p.matched(topics); }, timeout)) return false;
    std::this_thread::sleep_for(settle);
    return true;
  }

  // Publishes `msg` on `topic` (one of the probe's <type>_pub topics).
  template <class Msg>
  void publish(const std::string& topic, const Msg& msg) const {
    probe().publisher<Msg>(topic)->publish(msg);
  }
  // The messages recorded on `topic` (one of the probe's <type>_sub topics).
  template <class Msg>
  Recorded<Msg>& recorded(const std::string& topic) const {
    return probe().recorded<Msg>(topic);
  }
  // The first message on `topic` (recorded so far or arriving within `timeout`) for which
  // `pred` holds; nullptr when none did.
  template <class Msg, class Pred>
  std::shared_ptr<const Msg> wait_for(const std::string& topic, Pred pred,
                                      std::chrono::milliseconds timeout = std::chrono::milliseconds(10000)) const {
    Recorded<Msg>& rec = recorded<Msg>(topic);
    std::shared_ptr<const Msg> found;
    std::size_t checked = 0;
    eventually([&] {
      const auto all = rec.copy();
      for (; checked < all.size(); ++checked) {
        if (pred(*all[checked])) {
          found = all[checked];
          return true;
        }
      }
      return false;
    }, timeout);
    return found;
  }

  // ---- simulated time (HarnessOptions::use_sim_time)
  // The component executor's clock.
  Time now() const { return sim_clock().now(); }
  // Publishes /clock = `time_ns` until the component's executor shows it; false after `timeout`.
  // Timers due by then run after this returns, on the executor's threads: wait for what they
  // produce (wait_for) before the next step when a test goes in lock-step.
  bool set_time(int64_t time_ns, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) const {
    SimClock& clock = sim_clock();
    return eventually([&] {
      if (clock.now().ns == time_ns) return true;
      clock.publish(time_ns);
      return false;
    }, timeout, std::chrono::milliseconds(1));
  }
  // One step of `dt` from now().
  bool step(std::chrono::nanoseconds dt) const { return set_time(now().ns + dt.count()); }
  // Steps of `dt` until `total` has passed; `after_each(k)` (k = 1, 2, ...) runs after each step,
  // e.g. to publish the input of that instant and wait for the component's answer.
  bool advance(std::chrono::nanoseconds total, std::chrono::nanoseconds dt,
               const std::function<void(int)>& after_each = {}) const {
    if (dt.count() <= 0) throw std::invalid_argument("Harness::advance: dt must be positive");
    int k = 0;
    for (std::chrono::nanoseconds done{0}; done < total; done += dt) {
      if (!step(dt)) return false;
      if (after_each) after_each(++k);
    }
    return true;
  }

 private:
  SimClock& sim_clock() const {
    if (!options_.use_sim_time) throw std::logic_error("Harness: simulated time needs HarnessOptions::use_sim_time");
    auto* c = dynamic_cast<SimClock*>(component_->component("sim_clock"));
    if (c == nullptr) throw std::runtime_error("Harness: no sim_clock in the component's executor");
    return *c;
  }

  ComponentUnderTest cut_;
  HarnessOptions options_;
  std::unique_ptr<Executor> component_;
  std::unique_ptr<Executor> probe_;
};

// Whether the component refuses `parameters` (a YAML map replacing cut.parameters) with a
// ParameterError naming `key` (default: the first key of `parameters`). The values are checked
// when the component is loaded (its constructor declares them); with `at_start`, start() runs
// too (a component that checks a combination when it starts). Use as
//   EXPECT_TRUE(refuses_parameter(cut, "{ratio: 1.5}"));
inline ::testing::AssertionResult refuses_parameter(ComponentUnderTest cut, const std::string& parameters,
                                                    std::string key = "", bool at_start = false) {
  claim_domain();
  if (key.empty()) {
    const YAML::Node p = YAML::Load(parameters);
    if (!p.IsMap() || p.size() == 0) return ::testing::AssertionFailure() << "no key in " << parameters;
    key = p.begin()->first.as<std::string>();
  }
  cut.parameters = parameters;
  try {
    Executor ex(composition_of(cut));
    if (at_start) {
      ex.start();
    } else {
      ex.load();
    }
    return ::testing::AssertionFailure() << cut.name << ": " << parameters << " was accepted";
  } catch (const ParameterError& e) {
    if (e.key() != key) {
      return ::testing::AssertionFailure() << parameters << ": refused naming '" << e.key() << "', not '" << key
                                           << "': " << e.what();
    }
    return ::testing::AssertionSuccess() << e.what();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << parameters << ": refused, but not with a ParameterError: " << e.what();
  }
}

}  // namespace exabot::testing

EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::SimClock)
