// The top README's "Teach and replay in the simulator", command for command, with the shipped
// compositions: params/sim_park.yaml in one exabot_executor process, params/teach.yaml in another
// whose stdin is a pseudo-terminal (the keys a person types), then the simulator started again and
// params/replay.yaml. The probe only watches (the simulated robot's true pose, the mapper's and the
// navigator's status); everything that moves the robot is the shipped files' components.
//
// It fails when the replay does not reach the taught end: e.g. with the thesis' turn gain 1.5/s
// (replay.yaml before issue 12) the navigator stalls in the turn between the two segments
// (0.045 rad/s at the tolerance is 0 wheel pulses) and never says done; with that gain and
// min_turn_speed_radps set, the replay executor refuses to start.
#include <gtest/gtest.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "exabot/testkit/child_process.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/terminal_executor.hpp"
#include "exabot/testkit/test_domain.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using exabot::testing::ChildOptions;
using exabot::testing::ChildProcess;

namespace {

const std::string kExecutor = EXABOT_EXECUTOR;

bool eventually(const std::function<bool()>& f, std::chrono::milliseconds timeout) {
  return exabot::testing::eventually_true(f, timeout);
}

// An exabot_executor in a terminal (exabot/testkit/terminal_executor.hpp).
struct TerminalExecutor : exabot::testing::TerminalExecutor {
  TerminalExecutor(const std::vector<std::string>& args, const fs::path& log)
      : exabot::testing::TerminalExecutor(EXABOT_EXECUTOR, args, log) {}
};

struct Pose2 {
  double x_m, y_m, yaw_rad;
};

double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

}  // namespace

TEST(Walkthrough, GivenTheShippedCompositions_WhenARouteIsTaughtByKeyboardAndReplayed_ThenTheReplayEndsAtTheTaughtEnd) {
  exabot::testing::claim_domain();  // ROS_DOMAIN_ID for this process and its children
  ASSERT_EQ(::chdir(EXABOT_SOURCE_DIR), 0) << "the README's commands run in the repository root";
  const fs::path tmp = fs::temp_directory_path() / ("exabot_walkthrough_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const std::string map_arg = "landmark_mapper.map_path=" + (tmp / "park_map").string();

  exabot::Executor probe_ex(exabot::testing::one_component(
      "probe", "builtin", "exabot::testing::DdsProbe",
      "{pose_sub: [/sim/ground_truth], teach_status_sub: [/landmark_mapper/status], "
      "nav_status_sub: [/landmark_navigator/status]}"));
  probe_ex.start();
  auto& probe = exabot::testing::probe_of(probe_ex);
  auto& truth = probe.poses["/sim/ground_truth"];
  const auto pose_now = [&]() -> std::optional<Pose2> {
    const auto m = truth.last();
    if (!m) return std::nullopt;
    const auto& q = m->pose().orientation();
    return Pose2{m->pose().position().x(), m->pose().position().y(), 2.0 * std::atan2(q.z(), q.w())};
  };
  const auto sim_log = [&](int k) { return ChildOptions{{}, (tmp / ("sim" + std::to_string(k) + ".log")).string(),
                                                        (tmp / ("sim" + std::to_string(k) + ".log")).string()}; };

  // --- Teach: terminal 1 the simulator, terminal 2 params/teach.yaml driven with the keyboard.
  std::optional<Pose2> start, taught_end;
  {
    ChildProcess sim({kExecutor, "params/sim_park.yaml"}, sim_log(1));
    ASSERT_TRUE(eventually([&] { return truth.size() > 0; }, 30s)) << "no ground truth\n" << sim.output_tail();
    TerminalExecutor teach({"params/teach.yaml", "--set", map_arg}, tmp / "teach.log");
    ASSERT_TRUE(eventually([&] { return teach.raw() && probe.publishers_of["/landmark_mapper/status"]() > 0; }, 30s))
        << teach.output();
    std::this_thread::sleep_for(1s);  // the teach components discover the simulator's topics
    start = pose_now();
    ASSERT_TRUE(start);
    const auto drive = [&](char key, std::chrono::milliseconds for_time) {
      teach.type(key);
      std::this_thread::sleep_for(for_time);
    };
    drive('w', 10s);  // 2 m north along the path: segment 1
    drive('s', 1s);
    teach.type('d');  // turn right in place until the robot faces east
    ASSERT_TRUE(eventually([&] { return std::abs(angle_diff(pose_now()->yaw_rad, start->yaw_rad - M_PI / 2)) < 0.05; }, 15s))
        << "the teach turn did not reach east: yaw " << pose_now()->yaw_rad;
    drive('w', 10s);  // 2 m east: segment 2
    drive('s', 2s);
    taught_end = pose_now();
    const std::size_t before_save = probe.teach_status["/landmark_mapper/status"].size();
    teach.type('m');
    ASSERT_TRUE(eventually([&] {
      const auto all = probe.teach_status["/landmark_mapper/status"].copy();
      for (std::size_t i = before_save; i < all.size(); ++i) {
        if (all[i]->event() == "saved") return true;
      }
      return false;
    }, 20s)) << teach.output();
    EXPECT_EQ(teach.interrupt(), 0) << teach.output();
    sim.signal(SIGINT);
    EXPECT_EQ(sim.wait(20s), 0) << sim.output_tail();
  }
  const double taught_m = std::hypot(taught_end->x_m - start->x_m, taught_end->y_m - start->y_m);
  ASSERT_GT(taught_m, 2.0) << "the taught route ends too near its start";

  // --- Replay: the simulator again (the robot and its odometry back at the start), then
  // params/replay.yaml in terminal 2.
  ChildProcess sim({kExecutor, "params/sim_park.yaml"}, sim_log(2));
  const std::size_t poses_before = truth.size();
  ASSERT_TRUE(eventually([&] { return truth.size() > poses_before; }, 30s)) << sim.output_tail();
  TerminalExecutor replay({"params/replay.yaml", "--set", "landmark_navigator.map_path=" + (tmp / "park_map").string()},
                          tmp / "replay.log");
  auto& status = probe.nav_status["/landmark_navigator/status"];
  const auto state_is = [&](const std::string& s) {
    const auto m = status.last();
    return m && m->state() == s;
  };
  const bool done = eventually([&] { return state_is("done") || state_is("failed") || !replay.running(); }, 120s);
  const auto last = status.last();
  ASSERT_TRUE(done && state_is("done"))
      << "the replay did not reach the end of the route: state "
      << (last ? last->state() + ", segment " + std::to_string(last->segment_index()) + " of " +
                     std::to_string(last->segment_count())
               : std::string("none"))
      << "\n" << replay.output();
  std::this_thread::sleep_for(1s);  // standing still
  const Pose2 end = *pose_now();
  const double error_m = std::hypot(end.x_m - taught_end->x_m, end.y_m - taught_end->y_m);
  std::printf("walkthrough: taught %.2f m from the start, replay ended %.3f m from the taught end\n", taught_m, error_m);
  EXPECT_LT(error_m, 0.5) << "replay end (" << end.x_m << ", " << end.y_m << ") vs taught end (" << taught_end->x_m
                          << ", " << taught_end->y_m << ")";
  EXPECT_EQ(replay.interrupt(), 0) << replay.output();
  sim.signal(SIGINT);
  EXPECT_EQ(sim.wait(20s), 0) << sim.output_tail();
  probe_ex.shutdown();
  fs::remove_all(tmp);
}
