// cmd_mux over DDS: priority (teleop > active primitive) and timeouts (stale -> zero).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "../../executor/test_support.hpp"
#include "../../support/dds_probe.hpp"
#include "../../support/test_domain.hpp"

using namespace exabot;
using namespace std::chrono_literals;
using exabot::testing::eventually;

namespace {
const std::string kLib = EXABOT_CMD_MUX_LIB;

geometry_msgs::msg::Twist twist(double v, double w) {
  geometry_msgs::msg::Twist t;
  t.linear().x(v);
  t.angular().z(w);
  return t;
}
}  // namespace

TEST(CmdMuxComponent, GivenTeleopAndPrimitives_ThenTeleopWinsTheActivePrimitiveFollowsAndStaleGivesZero) {
  exabot::testing::claim_domain();
  Executor mux(exabot::testing::one_component("cmd_mux", kLib, "exabot::cmd_mux::CmdMuxComponent",
                                              "{teleop_timeout_s: 0.4, primitive_timeout_s: 0.4, rate_hz: 50, "
                                              "initial_primitive: landmark_navigator}",
                                              "{cmd_vel: /cmd_vel}"));
  Executor probe_ex(exabot::testing::one_component(
      "probe", "builtin", "exabot::testing::DdsProbe",
      "{twist_pub: [/teleop/cmd_vel, /landmark_navigator/cmd_vel, /path_follower/cmd_vel], "
      "latched_string_pub: [/mission/active_primitive], twist_sub: [/cmd_vel], latched_string_sub: [/cmd_mux/selected]}"));
  mux.start();
  probe_ex.start();
  auto& probe = exabot::testing::probe_of(probe_ex);
  ASSERT_TRUE(eventually([&] {
    return probe.twist_pub["/teleop/cmd_vel"]->subscription_count() > 0 &&
           probe.twist_pub["/landmark_navigator/cmd_vel"]->subscription_count() > 0 &&
           probe.twist_pub["/path_follower/cmd_vel"]->subscription_count() > 0 &&
           probe.string_pub["/mission/active_primitive"]->subscription_count() > 0 &&
           probe.publishers_of["/cmd_vel"]() > 0;
  }));
  auto& out = probe.twists["/cmd_vel"];
  auto output_is = [&](double v, double w) {
    return eventually([&] {
      auto t = out.last();
      return t && t->linear().x() == v && t->angular().z() == w;
    }, 10000ms);
  };
  // Sources publish at 20 Hz from a thread of the test, as real ones would.
  std::atomic<bool> teleop_on{false}, nav_on{false}, path_on{false}, run{true};
  std::thread sources([&] {
    while (run) {
      if (teleop_on) probe.twist_pub["/teleop/cmd_vel"]->publish(twist(0.1, 0.5));
      if (nav_on) probe.twist_pub["/landmark_navigator/cmd_vel"]->publish(twist(0.2, -0.1));
      if (path_on) probe.twist_pub["/path_follower/cmd_vel"]->publish(twist(0.3, 0.05));
      std::this_thread::sleep_for(50ms);
    }
  });

  // GIVEN nothing publishes THEN zero
  EXPECT_TRUE(output_is(0.0, 0.0));
  // WHEN the initial primitive (landmark_navigator) and path_follower publish THEN the active one drives
  nav_on = true;
  path_on = true;
  EXPECT_TRUE(output_is(0.2, -0.1));
  // WHEN teleop publishes THEN it wins
  teleop_on = true;
  EXPECT_TRUE(output_is(0.1, 0.5));
  // WHEN the mission switches to path_follower while teleop is on THEN teleop still wins...
  std_msgs::msg::String active;
  active.data("path_follower");
  probe.string_pub["/mission/active_primitive"]->publish(active);
  std::this_thread::sleep_for(200ms);
  EXPECT_TRUE(output_is(0.1, 0.5));
  // ... and when teleop goes silent, after its timeout, path_follower drives
  teleop_on = false;
  const auto silent = std::chrono::steady_clock::now();
  EXPECT_TRUE(output_is(0.3, 0.05));
  const double handover_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - silent).count();
  EXPECT_GT(handover_s, 0.2) << "teleop keeps priority for about teleop_timeout_s after its last command";
  // WHEN the active primitive goes silent THEN zero after its timeout, though another one publishes
  path_on = false;
  EXPECT_TRUE(output_is(0.0, 0.0));
  std::this_thread::sleep_for(150ms);
  EXPECT_TRUE(output_is(0.0, 0.0)) << "landmark_navigator is not active";
  // AND the selection was announced
  auto names = probe.strings["/cmd_mux/selected"].copy();
  std::vector<std::string> seen;
  for (const auto& n : names) seen.push_back(n->data());
  EXPECT_NE(std::find(seen.begin(), seen.end(), "teleop"), seen.end());
  EXPECT_NE(std::find(seen.begin(), seen.end(), "path_follower"), seen.end());
  EXPECT_EQ(seen.back(), "none");
  run = false;
  sources.join();
  probe_ex.shutdown();
  mux.shutdown();
}

TEST(CmdMuxComponent, GivenAnUnknownInitialPrimitive_ThenLoadingFails) {
  exabot::testing::claim_domain();
  Executor ex(exabot::testing::one_component("cmd_mux", kLib, "exabot::cmd_mux::CmdMuxComponent",
                                             "{initial_primitive: bogus}"));
  EXPECT_THROW(ex.load(), ParameterError);
}
