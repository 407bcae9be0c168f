// The top README's "Hybrid navigation: teach and replay a mixed route", command for command, with
// the shipped compositions: params/sim_park.yaml in one exabot_executor process,
// params/hybrid_teach.yaml in another whose stdin is a pseudo-terminal (the keys a person types:
// p .. o a path edge the path follower drives, n names the place, a turns, w .. s a landmark
// segment, m saves), then the simulator started again and params/hybrid_replay.yaml with
// mission.autostart=replay. The probe only watches (the simulated robot's true pose, the mapper's
// and the mission's status); everything that moves the robot is the shipped files' components.
//
// It passes when the replay reaches "done" after both primitives drove (the path follower, then
// the landmark navigator) and ends near the taught end. It fails when the taught route or the map
// is wrong: e.g. without the `o` the path edge never ends and the test stops waiting for place_1
// (a person typing `n` then reads "NAME_PLACE 'mark_1': a path edge is open: name the place at its
// end"); with the landmark segment's .lmk file cut short after the save, the replay's mission
// cannot load the map ("edge_1.g1.lmk: size 1000 bytes, index says ..."), the replay executor ends
// and never says "done". Both checked by hand (issue 13).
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
using exabot::testing::Recorded;

namespace {

const std::string kExecutor = EXABOT_EXECUTOR;
const std::string kMapTool = EXABOT_MAP_TOOL;

bool eventually(const std::function<bool()>& f, std::chrono::milliseconds timeout) {
  return exabot::testing::eventually_true(f, timeout);
}

// An exabot_executor in a terminal (exabot/testkit/terminal_executor.hpp).
struct TerminalExecutor : exabot::testing::TerminalExecutor {
  TerminalExecutor(const std::vector<std::string>& args, const fs::path& log)
      : exabot::testing::TerminalExecutor(EXABOT_EXECUTOR, args, log) {}
};

// Records /mission/status (the DdsProbe has no MissionStatus subscription).
class MissionStatusProbe : public exabot::Component {
 public:
  explicit MissionStatusProbe(exabot::Context& ctx) {
    auto q = exabot::QoS::default_profile();
    q.depth = 1000;  // status comes in bursts: keep it all
    sub_ = ctx.create_subscription<exabot_msgs::msg::MissionStatus>(
        "/mission/status", q, [this](std::shared_ptr<const exabot_msgs::msg::MissionStatus> m) { status.record(std::move(m)); });
  }
  Recorded<exabot_msgs::msg::MissionStatus> status;

 private:
  std::shared_ptr<void> sub_;
};

struct Pose2 {
  double x_m, y_m, yaw_rad;
};

double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }
double distance_m(const Pose2& a, const Pose2& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

std::string describe(const std::shared_ptr<const exabot_msgs::msg::MissionStatus>& m) {
  if (!m) return "no /mission/status";
  return "state '" + m->state() + "', primitive '" + m->active_primitive() + "', edge " + std::to_string(m->edge_index()) +
         " of " + std::to_string(m->edge_count()) + ", place '" + m->from_place() + "', message '" + m->message() + "'";
}

}  // namespace

EXABOT_REGISTER_TESTING_COMPONENT(MissionStatusProbe)

TEST(HybridWalkthrough, GivenTheShippedHybridCompositions_WhenAPathEdgeAndALandmarkSegmentAreTaughtByKeyboard_ThenTheReplayEndsAtTheTaughtEnd) {
  exabot::testing::claim_domain();  // ROS_DOMAIN_ID for this process and its children
  ASSERT_EQ(::chdir(EXABOT_SOURCE_DIR), 0) << "the README's commands run in the repository root";
  const fs::path tmp = fs::temp_directory_path() / ("exabot_hybrid_walkthrough_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const fs::path map_dir = tmp / "hybrid_map";
  const std::string map_arg = "mission.map_path=" + map_dir.string();

  exabot::Executor probe_ex(exabot::parse_composition(
      "threads: 2\ntransport: camera\ncomponents:\n"
      "  - name: probe\n    plugin: {library: builtin, class: exabot::testing::DdsProbe}\n"
      "    parameters: {pose_sub: [/sim/ground_truth], teach_status_sub: [/landmark_mapper/status]}\n"
      "  - name: mission_probe\n    plugin: {library: builtin, class: MissionStatusProbe}\n",
      "probe.yaml"));
  probe_ex.start();
  auto& probe = exabot::testing::probe_of(probe_ex);
  auto& status = dynamic_cast<MissionStatusProbe*>(probe_ex.component("mission_probe"))->status;
  auto& truth = probe.poses["/sim/ground_truth"];
  const auto pose_now = [&]() -> std::optional<Pose2> {
    const auto m = truth.last();
    if (!m) return std::nullopt;
    const auto& q = m->pose().orientation();
    return Pose2{m->pose().position().x(), m->pose().position().y(), 2.0 * std::atan2(q.z(), q.w())};
  };
  const auto status_is = [&](const std::function<bool(const exabot_msgs::msg::MissionStatus&)>& f) {
    const auto m = status.last();
    return m && f(*m);
  };
  const auto sim_log = [&](int k) { return ChildOptions{{}, (tmp / ("sim" + std::to_string(k) + ".log")).string(),
                                                        (tmp / ("sim" + std::to_string(k) + ".log")).string()}; };

  // --- Teach: terminal 1 the simulator, terminal 2 params/hybrid_teach.yaml (teaching starts at
  // place "start" by itself), driven with the keyboard.
  std::optional<Pose2> start, taught_end;
  {
    ChildProcess sim({kExecutor, "params/sim_park.yaml"}, sim_log(1));
    ASSERT_TRUE(eventually([&] { return truth.size() > 0; }, 30s)) << "no ground truth\n" << sim.output_tail();
    TerminalExecutor teach({"params/hybrid_teach.yaml", "--set", map_arg}, tmp / "teach.log");
    ASSERT_TRUE(eventually([&] { return teach.raw() && status_is([](const auto& s) { return s.state() == "teaching"; }); }, 30s))
        << describe(status.last()) << "\n" << teach.output();
    // The teach components discover the simulator's topics: the mapper of this process reports
    // "idle" only for a frame that odometry covers, so then /odom and the camera both arrive here
    // (a fixed wait was too short under load: the mission refused `p` with "no /odom received yet").
    auto& mapper_status = probe.teach_status["/landmark_mapper/status"];
    const std::size_t mapper_before = mapper_status.size();
    ASSERT_TRUE(eventually([&] {
      const auto all = mapper_status.copy();
      for (std::size_t i = mapper_before; i < all.size(); ++i)
        if (all[i]->event() == "idle") return true;
      return false;
    }, 30s)) << "the teach process gets no camera frames with odometry\n" << teach.output();
    std::this_thread::sleep_for(500ms);  // the mission's /odom subscription matched with the mapper's
    start = pose_now();
    ASSERT_TRUE(start);
    const auto teaching_at = [&](const std::string& place, std::uint32_t edges) {
      return eventually([&] { return status_is([&](const auto& s) { return s.from_place() == place && s.edge_count() == edges; }); }, 10s);
    };

    // p: the path follower drives north along the loop; o after about 3 m.
    teach.type('p');
    ASSERT_TRUE(eventually([&] { return status_is([](const auto& s) { return s.active_primitive() == "path_follower"; }); }, 10s))
        << describe(status.last()) << "\n" << teach.output();
    ASSERT_TRUE(eventually([&] { return distance_m(*pose_now(), *start) > 3.0; }, 30s))
        << "the path follower did not drive 3 m: " << distance_m(*pose_now(), *start) << " m\n" << teach.output();
    teach.type('o');
    ASSERT_TRUE(teaching_at("place_1", 1)) << describe(status.last()) << "\n" << teach.output();
    teach.type('n');
    ASSERT_TRUE(teaching_at("mark_1", 1)) << describe(status.last()) << "\n" << teach.output();
    std::this_thread::sleep_for(1s);  // standing still after the path follower's last command

    // a: turn left in place by about 0.6 rad, s; w .. s: a landmark segment of about 1.5 m.
    const Pose2 path_end = *pose_now();
    teach.type('a');
    ASSERT_TRUE(eventually([&] { return angle_diff(pose_now()->yaw_rad, path_end.yaw_rad) > 0.6; }, 15s))
        << "the teach turn did not reach 0.6 rad: yaw " << pose_now()->yaw_rad;
    teach.type('s');
    std::this_thread::sleep_for(1s);
    const Pose2 segment_start = *pose_now();
    teach.type('w');
    ASSERT_TRUE(eventually([&] { return distance_m(*pose_now(), segment_start) > 1.5; }, 30s)) << teach.output();
    teach.type('s');
    ASSERT_TRUE(teaching_at("place_2", 2)) << describe(status.last()) << "\n" << teach.output();
    std::this_thread::sleep_for(2s);  // standing still
    taught_end = pose_now();

    // m: the mapper saves its segment, the mission merges it with the path edge.
    teach.type('m');
    ASSERT_TRUE(eventually([&] { return status_is([](const auto& s) { return s.message().rfind("map saved to", 0) == 0; }); }, 20s))
        << describe(status.last()) << "\n" << teach.output();
    EXPECT_EQ(teach.interrupt(), 0) << teach.output();
    sim.signal(SIGINT);
    EXPECT_EQ(sim.wait(20s), 0) << sim.output_tail();
  }
  const double taught_m = distance_m(*taught_end, *start);
  ASSERT_GT(taught_m, 3.0) << "the taught route ends too near its start";

  // exabot_map info: one path edge start -> mark_1, one landmark segment mark_1 -> place_2.
  {
    ChildProcess info({kMapTool, "info", map_dir.string()}, ChildOptions{{}, (tmp / "info.log").string(), (tmp / "info.log").string()});
    ASSERT_EQ(info.wait(20s), 0) << info.output_tail();
    const std::string text = info.output_tail();
    EXPECT_NE(text.find("start -> mark_1  path_following"), std::string::npos) << text;
    EXPECT_NE(text.find("mark_1 -> place_2  landmark_segment"), std::string::npos) << text;
  }

  // --- Replay: the simulator again (the robot and its odometry back at the start), then
  // params/hybrid_replay.yaml with autostart=replay in terminal 2.
  ChildProcess sim({kExecutor, "params/sim_park.yaml"}, sim_log(2));
  const std::size_t poses_before = truth.size();
  ASSERT_TRUE(eventually([&] { return truth.size() > poses_before; }, 30s)) << sim.output_tail();
  const std::size_t status_before = status.size();
  TerminalExecutor replay({"params/hybrid_replay.yaml", "--set", map_arg, "--set", "mission.autostart=replay"},
                          tmp / "replay.log");
  const auto finished = [&] {
    return status_is([](const auto& s) {
      return s.state() == "done" || s.state() == "failed" || s.state() == "lost" || s.state() == "stopped";
    });
  };
  const bool ended = eventually([&] { return (status.size() > status_before && finished()) || !replay.running(); }, 90s);
  ASSERT_TRUE(ended && status.size() > status_before && status_is([](const auto& s) { return s.state() == "done"; }))
      << "the replay did not reach the end of the route: "
      << (status.size() > status_before ? describe(status.last()) : "no /mission/status from the replay")
      << (replay.running() ? "" : " (the replay executor ended)") << "\n" << replay.output();
  bool path_drove = false, landmarks_drove = false;
  const auto all = status.copy();
  for (std::size_t i = status_before; i < all.size(); ++i) {
    path_drove = path_drove || all[i]->active_primitive() == "path_follower";
    landmarks_drove = landmarks_drove || all[i]->active_primitive() == "landmark_navigator";
  }
  EXPECT_TRUE(path_drove && landmarks_drove) << "both primitives drive a hybrid route";
  std::this_thread::sleep_for(1s);  // standing still
  const Pose2 end = *pose_now();
  const double error_m = distance_m(end, *taught_end);
  std::printf("hybrid walkthrough: taught %.2f m from the start, replay ended %.3f m from the taught end\n", taught_m,
              error_m);
  EXPECT_LT(error_m, 0.3) << "replay end (" << end.x_m << ", " << end.y_m << ") vs taught end (" << taught_end->x_m
                          << ", " << taught_end->y_m << ")";
  EXPECT_EQ(replay.interrupt(), 0) << replay.output();
  sim.signal(SIGINT);
  EXPECT_EQ(sim.wait(20s), 0) << sim.output_tail();
  probe_ex.shutdown();
  fs::remove_all(tmp);
}
