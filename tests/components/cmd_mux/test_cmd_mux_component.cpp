// cmd_mux over DDS: priority (teleop > active primitive) and timeouts (stale -> zero).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "../../executor/test_support.hpp"
#include "exabot/executor/planar_pose.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/test_domain.hpp"

using namespace exabot;
using namespace std::chrono_literals;
using exabot::testing::eventually;

namespace {
const std::string kLib = EXABOT_CMD_MUX_LIB;

// Plays the mission's /mission/speed_scale (std_msgs/Float32, latched); the DDS probe has no
// Float32 publisher.
class SpeedScalePublisher : public Component {
 public:
  explicit SpeedScalePublisher(Context& ctx)
      : pub(ctx.create_publisher<std_msgs::msg::Float32>("/mission/speed_scale", QoS::transient_local())) {}
  void publish(float scale) {
    std_msgs::msg::Float32 m;
    m.data(scale);
    pub->publish(std::move(m));
  }
  Publisher<std_msgs::msg::Float32>::SharedPtr pub;
};

geometry_msgs::msg::Twist twist(double v, double w) {
  geometry_msgs::msg::Twist t;
  t.linear().x(v);
  t.angular().z(w);
  return t;
}
}  // namespace

EXABOT_REGISTER_TESTING_COMPONENT(SpeedScalePublisher)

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

TEST(CmdMuxComponent, GivenTheMissionsSpeedScale_ThenThePrimitiveIsScaledAndTeleopIsNot) {
  exabot::testing::claim_domain();
  Executor mux(exabot::testing::one_component("cmd_mux", kLib, "exabot::cmd_mux::CmdMuxComponent",
                                              "{teleop_timeout_s: 0.3, primitive_timeout_s: 0.4, rate_hz: 50, "
                                              "initial_primitive: path_follower}",
                                              "{cmd_vel: /cmd_vel}"));
  Executor probe_ex(exabot::testing::one_component("probe", "builtin", "exabot::testing::DdsProbe",
                                                   "{twist_pub: [/teleop/cmd_vel, /path_follower/cmd_vel], "
                                                   "twist_sub: [/cmd_vel]}"));
  Executor scale_ex(exabot::testing::one_component("scale", "builtin", "SpeedScalePublisher", "{}"));
  mux.start();
  probe_ex.start();
  scale_ex.start();
  auto& probe = exabot::testing::probe_of(probe_ex);
  auto* scale = dynamic_cast<SpeedScalePublisher*>(scale_ex.component("scale"));
  ASSERT_NE(scale, nullptr);
  ASSERT_TRUE(eventually([&] {
    return probe.twist_pub["/teleop/cmd_vel"]->subscription_count() > 0 &&
           probe.twist_pub["/path_follower/cmd_vel"]->subscription_count() > 0 &&
           scale->pub->subscription_count() > 0 && probe.publishers_of["/cmd_vel"]() > 0;
  }));
  auto& out = probe.twists["/cmd_vel"];
  auto output_is = [&](double v, double w) {
    return eventually([&] {
      auto t = out.last();
      return t && std::abs(t->linear().x() - v) < 1e-6 && std::abs(t->angular().z() - w) < 1e-6;
    }, 10000ms);
  };
  std::atomic<bool> teleop_on{false}, run{true};
  std::thread sources([&] {
    while (run) {
      if (teleop_on) probe.twist_pub["/teleop/cmd_vel"]->publish(twist(0.1, 0.5));
      probe.twist_pub["/path_follower/cmd_vel"]->publish(twist(0.4, -0.2));
      std::this_thread::sleep_for(50ms);
    }
  });
  // GIVEN no speed scale yet THEN the primitive drives at full command
  EXPECT_TRUE(output_is(0.4, -0.2));
  // WHEN the mission halves the speed THEN both components of the primitive's command halve
  scale->publish(0.5F);
  EXPECT_TRUE(output_is(0.2, -0.1));
  // WHEN teleop drives THEN it is not scaled
  teleop_on = true;
  EXPECT_TRUE(output_is(0.1, 0.5));
  teleop_on = false;
  EXPECT_TRUE(output_is(0.2, -0.1));
  // WHEN the scale is NaN or out of range THEN NaN stops and 2 is full speed
  scale->publish(std::numeric_limits<float>::quiet_NaN());
  EXPECT_TRUE(output_is(0.0, 0.0));
  scale->publish(2.0F);
  EXPECT_TRUE(output_is(0.4, -0.2));
  run = false;
  sources.join();
  scale_ex.shutdown();
  probe_ex.shutdown();
  mux.shutdown();
}

// Issue 15 (untrusted bytes): a Twist with a NaN or infinite field is dropped as if it never
// came. GIVEN the active primitive drives WHEN teleop sends only NaN / infinite commands THEN
// teleop is never selected and /cmd_vel stays finite, carrying the primitive's command.
TEST(CmdMuxComponent, GivenTeleopCommandsWithNanOrInfinity_ThenTheyAreDroppedAndThePrimitiveKeepsDriving) {
  exabot::testing::claim_domain();
  Executor mux(exabot::testing::one_component("cmd_mux", kLib, "exabot::cmd_mux::CmdMuxComponent",
                                              "{teleop_timeout_s: 0.4, primitive_timeout_s: 0.4, rate_hz: 50, "
                                              "initial_primitive: path_follower}",
                                              "{cmd_vel: /cmd_vel}"));
  Executor probe_ex(exabot::testing::one_component(
      "probe", "builtin", "exabot::testing::DdsProbe",
      "{twist_pub: [/teleop/cmd_vel, /path_follower/cmd_vel], twist_sub: [/cmd_vel], "
      "latched_string_sub: [/cmd_mux/selected]}"));
  mux.start();
  probe_ex.start();
  auto& probe = exabot::testing::probe_of(probe_ex);
  ASSERT_TRUE(eventually([&] {
    return probe.twist_pub["/teleop/cmd_vel"]->subscription_count() > 0 &&
           probe.twist_pub["/path_follower/cmd_vel"]->subscription_count() > 0 && probe.publishers_of["/cmd_vel"]() > 0;
  }));
  std::atomic<bool> run{true};
  std::thread sources([&] {
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    int i = 0;
    while (run) {
      probe.twist_pub["/path_follower/cmd_vel"]->publish(twist(0.3, 0.05));
      geometry_msgs::msg::Twist bad = twist(0.1, 0.5);
      if (i % 3 == 0) bad.linear().x(nan);
      if (i % 3 == 1) bad.angular().z(-inf);
      if (i % 3 == 2) bad.linear().y(nan);  // a field cmd_mux does not use is checked too
      probe.twist_pub["/teleop/cmd_vel"]->publish(bad);
      ++i;
      std::this_thread::sleep_for(50ms);
    }
  });
  auto& out = probe.twists["/cmd_vel"];
  ASSERT_TRUE(eventually([&] {
    auto t = out.last();
    return t && t->linear().x() == 0.3 && t->angular().z() == 0.05;
  }, 10000ms));
  std::this_thread::sleep_for(1000ms);
  run = false;
  sources.join();
  for (const auto& t : out.copy()) {
    ASSERT_TRUE(exabot::twist_problem(*t).empty()) << exabot::twist_problem(*t);
    EXPECT_NE(t->linear().x(), 0.1) << "a teleop command got through";
  }
  for (const auto& n : probe.strings["/cmd_mux/selected"].copy()) EXPECT_NE(n->data(), "teleop");
  probe_ex.shutdown();
  mux.shutdown();
}
