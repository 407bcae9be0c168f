// The Foxglove bridge with the reference client from npm (issue 14): the simulated robot
// (simulator camera, robot_io's /odom), cmd_mux and the bridge in one exabot_executor process
// (foxglove_sim.yaml); `node foxglove_client_test.mjs` (FoxgloveClient of @foxglove/ws-protocol,
// the CDR codec of @foxglove/rosmsg2-serialization) lists the channels, decodes the camera and
// /odom and checks their contents, and publishes a Twist on /teleop/cmd_vel; this test's DDS
// reader must see that Twist on /cmd_vel, forwarded by cmd_mux.
#include <gtest/gtest.h>

#include <cmath>

#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/test_domain.hpp"
#include <cstdio>

#include "node_test_support.hpp"

using namespace std::chrono_literals;
namespace nt = exabot::foxglove_bridge::node_test;

TEST(FoxgloveBridgeNodeClient,
     GivenTheSimulatedRobotAndTheBridge_WhenTheReferenceClientSubscribesAndPublishes_ThenItDecodesCameraAndOdomAndItsTwistReachesCmdVel) {
  exabot::testing::claim_domain();
  const auto dir = nt::test_dir("foxglove_node_client");
  // GIVEN this test's DDS reader of /cmd_vel (another participant: everything crosses DDS)
  exabot::Executor probe_ex(exabot::testing::one_component("probe", "builtin", "exabot::testing::DdsProbe",
                                                           "{twist_sub: [/cmd_vel]}"));
  probe_ex.start();
  auto& cmd_vel = exabot::testing::probe_of(probe_ex).twists["/cmd_vel"];
  // AND the simulated robot, cmd_mux and the bridge in an executor
  const int robot_port = nt::free_udp_port();
  auto robot = nt::start_executor(nt::kCompositions / "foxglove_sim.yaml",
                                  {"simulator.port=" + std::to_string(robot_port),
                                   "robot_io.robot_port=" + std::to_string(robot_port)},
                                  dir / "executor.log");
  const auto url = nt::wait_for_bridge(robot);
  ASSERT_TRUE(url) << "the bridge never logged its address\n" << robot.output_tail();

  // WHEN the reference client connects, subscribes and publishes linear.x = 0.123
  constexpr double kLinearX = 0.123;
  auto client = nt::start_node("foxglove_client_test.mjs",
                               {*url, "--linear-x", std::to_string(kLinearX), "--publish-s", "3", "--timeout-s", "20"},
                               dir);
  const int code = client.wait(40s);
  const auto summary = nt::summary_of(client.out());

  // THEN every check of the client passed (channels, schemas, decoded contents)
  EXPECT_EQ(code, 0) << "client summary: " << summary.dump(2) << "\nclient stderr:\n" << client.err()
                     << "\nexecutor:\n" << robot.output_tail();
  ASSERT_TRUE(summary.is_object()) << "no JSON summary from the client:\n" << client.out() << client.err();
  EXPECT_TRUE(summary.value("ok", false)) << summary.dump(2);
  EXPECT_GT(summary["teleop"].value("published", 0), 0) << summary.dump(2);
  ASSERT_TRUE(summary["camera"].is_object()) << summary.dump(2);
  EXPECT_EQ(summary["camera"].value("width", 0), 320);
  EXPECT_EQ(summary["camera"].value("height", 0), 240);
  EXPECT_EQ(summary["camera"].value("encoding", std::string()), "rgb8");
  ASSERT_TRUE(summary["odom"].is_object()) << summary.dump(2);
  EXPECT_EQ(summary["odom"].value("frame_id", std::string()), "odom");

  // AND the Parameters panel's calls (issue 17): every node's parameters listed as /node.param,
  // a set answered and announced as an update, an out-of-range set refused.
  std::fprintf(stderr, "parameters: %s\n", summary["parameters"].dump().c_str());
  ASSERT_TRUE(summary["parameters"].is_object()) << summary.dump(2);
  EXPECT_GT(summary["parameters"].value("listed", 0), 10);
  EXPECT_EQ(summary["parameters"].value("answer", 0.0), 0.45);
  EXPECT_EQ(summary["parameters"].value("update", 0.0), 0.45);
  EXPECT_EQ(summary["parameters"].value("after_refusal", 0.0), 0.45);
  EXPECT_TRUE(summary["parameters"]["refused"].is_string()) << summary.dump(2);

  // AND the Twist it published on /teleop/cmd_vel came out of cmd_mux on /cmd_vel
  const auto carries_it = [&] {
    for (const auto& m : cmd_vel.copy()) {
      if (std::abs(m->linear().x() - kLinearX) < 1e-9) return true;
    }
    return false;
  };
  EXPECT_TRUE(exabot::testing::eventually(carries_it, 5s))
      << cmd_vel.size() << " messages on /cmd_vel, none with linear.x " << kLinearX << "\nexecutor:\n"
      << robot.output_tail();

  EXPECT_EQ(robot.terminate(10s), 0) << robot.output_tail();
  probe_ex.shutdown();
  if (!HasFailure()) std::filesystem::remove_all(dir);  // kept for a failure's post-mortem
}
