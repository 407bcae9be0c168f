// The component test at the end of the top README's "Writing a component", word for word: keep
// the two in step.
#include "exabot/testkit/harness.hpp"

TEST(CmdMux, GivenATeleopCommand_ThenItDrivesAndABadTimeoutIsRefused) {
  const exabot::testing::ComponentUnderTest mux{.name = "cmd_mux", .library = "exabot_cmd_mux_component",
                                                .cls = "exabot::cmd_mux::CmdMuxComponent"};
  exabot::testing::Harness h(mux, "{twist_pub: [/teleop/cmd_vel], twist_sub: [/cmd_vel]}");
  ASSERT_TRUE(h.wait_matched());
  h.publish("/teleop/cmd_vel", exabot::testing::twist_message(0.1, 0.5));
  EXPECT_TRUE(h.wait_for<geometry_msgs::msg::Twist>("/cmd_vel", [](auto& t) { return t.angular().z() == 0.5; }));
  EXPECT_TRUE(exabot::testing::refuses_parameter(mux, "{teleop_timeout_s: -1}"));
}
