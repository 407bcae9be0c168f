// Issue 15: a stalled reader must not stall the camera. Found when tried as a new user would:
// params/image_folder.yaml plus two executors each running one path_follower; one of them
// stopped with SIGSTOP for 25 s (longer than the 20 s participant lease), then killed. With the
// shared-memory transport in the `camera` profile, from then on a new participant on the host
// found no writer at all for over a minute (the stopped process's SHM port rings were full).
// The `camera` profile now carries frames by data sharing and the rest over UDPv4 (runtime.cpp).
//
// GIVEN image_folder.yaml (10 Hz) and two follower executors (their /cmd_vel remapped apart)
// WHEN follower 1 is stopped for 25 s and then killed
// THEN the camera keeps reaching this test's participant and follower 2 keeps steering, during
// the stop and after the kill (no gap of 2 s or more, at least 30 % of the rate before), and a participant created after the kill discovers the camera
// writer and receives frames within a few seconds.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>

#include "exabot/testkit/child_process.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/test_domain.hpp"

using namespace std::chrono_literals;
using exabot::testing::ChildOptions;
using exabot::testing::ChildProcess;

namespace {

using Clock = std::chrono::steady_clock;

std::string follower_yaml(int index) {
  const std::string path = ::testing::TempDir() + "stall_follower_" + std::to_string(index) + ".yaml";
  std::ofstream(path) << "name: follower_" << index << "\nthreads: 2\ntransport: camera\ncomponents:\n"
                      << "  - name: path_follower_" << index << "\n"
                      << "    plugin: {library: exabot_path_follower_component, class: exabot::path_follower::PathFollower}\n"
                      << "    remappings: {image_raw: /camera/image_raw, cmd_vel: /cmd_vel_" << index << "}\n";
  return path;
}

struct Window {
  std::size_t count = 0;
  double max_gap_s = 0;
};

// Arrivals of `topic` in [from, to): their number and the largest gap (from `from` to the first
// arrival, between arrivals, and from the last to `to`).
template <class Msg>
Window window(exabot::testing::Recorded<Msg>& rec, Clock::time_point from, Clock::time_point to) {
  std::lock_guard<std::mutex> lock(rec.mutex);
  Window w;
  Clock::time_point previous = from;
  for (const auto& t : rec.arrivals) {
    if (t < from || t >= to) continue;
    ++w.count;
    w.max_gap_s = std::max(w.max_gap_s, std::chrono::duration<double>(t - previous).count());
    previous = t;
  }
  w.max_gap_s = std::max(w.max_gap_s, std::chrono::duration<double>(to - previous).count());
  return w;
}

}  // namespace

TEST(StalledReader, GivenAFollowerStoppedThenKilled_ThenTheOtherKeepsItsRateAndANewParticipantGetsFrames) {
  const auto& domain = exabot::testing::claim_domain();
  const std::string executor = EXABOT_EXECUTOR;
  const std::string logs = ::testing::TempDir();
  const auto options = [&](const std::string& name) {
    ChildOptions o;
    o.env = {domain.env()};
    o.stdout_path = logs + "stall_" + name + ".log";
    o.stderr_path = o.stdout_path;
    o.stdin_path = "/dev/null";
    return o;
  };
  ChildProcess source({executor, std::string(EXABOT_SOURCE_DIR) + "/params/image_folder.yaml"}, options("source"));
  ChildProcess f1({executor, follower_yaml(1)}, options("f1"));
  ChildProcess f2({executor, follower_yaml(2)}, options("f2"));

  exabot::Executor watcher(exabot::testing::one_component(
      "probe", "builtin", "exabot::testing::DdsProbe", "{twist_sub: [/cmd_vel_2], image_sub: [/camera/image_raw]}"));
  watcher.start();
  auto& probe = exabot::testing::probe_of(watcher);
  auto& cmd = probe.recorded<geometry_msgs::msg::Twist>("/cmd_vel_2");
  auto& camera = probe.recorded<sensor_msgs::msg::Image>("/camera/image_raw");
  ASSERT_TRUE(cmd.wait_for(20, 30s)) << "follower 2 never steered:\n" << f2.output_tail();

  std::this_thread::sleep_for(3s);
  const auto stop_at = Clock::now();
  f1.signal(SIGSTOP);
  std::this_thread::sleep_for(25s);
  const auto kill_at = Clock::now();
  f1.signal(SIGKILL);
  std::this_thread::sleep_for(5s);
  const auto end_at = Clock::now();
  // Two readers of the camera in other processes than follower 1: this test's participant (a
  // light reader: the camera's delivery itself) and follower 2 (its /cmd_vel: the whole chain).
  // On this shared 2-core machine follower 2's rate follows the CPU left to it (its detector
  // takes most of a core), so the bounds are loose; the failure they catch is a stop (the
  // issue's 0 Hz, and no writer for a newcomer).
  const auto report = [&](const char* what, auto& rec) {
    const Window before = window(rec, stop_at - 3s, stop_at);
    const Window stopped = window(rec, stop_at, kill_at);
    const Window after = window(rec, kill_at, end_at);
    const double hz_before = before.count / 3.0, hz_stopped = stopped.count / 25.0, hz_after = after.count / 5.0;
    std::fprintf(stderr, "%s: before %.1f Hz, during the stop %.1f Hz (max gap %.2f s), after the kill %.1f Hz (max gap %.2f s)\n",
                 what, hz_before, hz_stopped, stopped.max_gap_s, hz_after, after.max_gap_s);
    EXPECT_GT(hz_before, 3.0) << what << ": the set-up did not run (10 Hz camera)";
    EXPECT_LT(stopped.max_gap_s, 2.0) << what;
    EXPECT_LT(after.max_gap_s, 2.0) << what;
    EXPECT_GE(hz_stopped, 0.3 * hz_before) << what;
    EXPECT_GE(hz_after, 0.3 * hz_before) << what;
  };
  report("camera at this test's reader", camera);
  report("follower 2 /cmd_vel_2", cmd);

  // A participant that joins now must find the camera writer and get frames.
  const auto join_at = Clock::now();
  exabot::Executor newcomer(exabot::testing::one_component(
      "newcomer", "builtin", "exabot::testing::DdsProbe", "{image_sub: [/camera/image_raw]}"));
  newcomer.start();
  auto& frames = exabot::testing::probe_of(newcomer, "newcomer").recorded<sensor_msgs::msg::Image>("/camera/image_raw");
  const bool got = frames.wait_for(5, 10s);
  std::fprintf(stderr, "new participant: %zu frames %.2f s after joining\n", frames.size(),
               std::chrono::duration<double>(Clock::now() - join_at).count());
  EXPECT_TRUE(got) << "a participant created after the stall got " << frames.size() << " frames in 10 s";
  newcomer.shutdown();
  watcher.shutdown();
  f2.signal(SIGINT);
  source.signal(SIGINT);
  EXPECT_EQ(f2.wait(10s), 0) << f2.output_tail();
  EXPECT_EQ(source.wait(10s), 0) << source.output_tail();
}
