// The operator page (components/foxglove_bridge/web/index.html) in a real browser against a
// running simulated mission: an exabot_executor runs operator_page_sim.yaml (the park world's
// simulated ExaBot, robot_io over UDP, the path follower, cmd_mux, the mission and the Foxglove
// bridge), headless
// Chromium loads the page from the bridge (operator_page_check.mjs over tests/web/cdp.mjs), and a
// DDS probe in this process watches /cmd_vel, /cmd_mux/selected, /teach/command and the
// simulator's /sim/ground_truth.
//   GIVEN the page connected (camera frames shown, the mission "idle")
//   WHEN "Start teach" is clicked THEN the mission teaches at "start" (on the page and on DDS)
//   WHEN "Start path edge" is clicked THEN the page shows the path follower's overlay
//   WHEN the pad's forward arrow is held THEN the simulated robot drives (cmd_mux: teleop)
//   WHEN End path edge, Name place "hall", Save map THEN the map is saved and the page's map is it
//   WHEN Go to place "start" THEN the goal reaches /mission/goal and the mission's answer the page
//   WHEN STOP is clicked (the arrow still held) THEN the mission stops, /cmd_vel is zero with
//   teleop selected, and the true pose stops changing.
// The screenshot taken while driving shows a camera picture (varied pixels where the page's <img>
// is), the page's status text shows the mission's state, and the console has no errors.
// Second case: STOP pressed while the bridge is gone (operator_page_reconnect.mjs): the mission in
// this process, the bridge alone (params/foxglove_bridge.yaml) in a child that the test ends and
// starts again on the same port; the page reconnects by itself and then sends the STOP.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../node/node_test_support.hpp"
#include "exabot/testkit/child_process.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/eventually.hpp"
#include "exabot/testkit/free_port.hpp"
#include "exabot/testkit/test_domain.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using exabot::testing::ChildOptions;
using exabot::testing::ChildProcess;

namespace {

const std::string kExecutor = EXABOT_BUILD_DIR "/bin/exabot_executor";
const std::string kNode = EXABOT_NODE_EXECUTABLE;
const fs::path kNodeWeb = EXABOT_BUILD_DIR "/node_web";
const fs::path kComposition = EXABOT_SOURCE_DIR "/tests/components/foxglove_bridge/page/operator_page_sim.yaml";

// "http://HOST:PORT/" from the bridge's log line "listening on ws://HOST:PORT ...".
std::optional<std::string> page_url(const std::string& log) {
  static const std::regex line("listening on ws://([0-9A-Za-z.\\-]+:[0-9]+)");
  std::smatch m;
  if (std::regex_search(log, m, line)) return "http://" + m[1].str() + "/";
  return std::nullopt;
}

using exabot::foxglove_bridge::node_test::summary_of;
using exabot::testing::free_tcp_port;
using exabot::testing::free_udp_port;

bool zero(const geometry_msgs::msg::Twist& t) {
  return t.linear().x() == 0.0 && t.linear().y() == 0.0 && t.angular().z() == 0.0;
}

double distance_m(const geometry_msgs::msg::PoseStamped& a, const geometry_msgs::msg::PoseStamped& b) {
  return std::hypot(a.pose().position().x() - b.pose().position().x(), a.pose().position().y() - b.pose().position().y());
}

// Records /mission/status (the DdsProbe has no MissionStatus subscription).
class MissionStatusProbe : public exabot::Component {
 public:
  explicit MissionStatusProbe(exabot::Context& ctx) {
    auto q = exabot::QoS::default_profile();
    q.depth = 1000;
    sub_ = ctx.create_subscription<exabot_msgs::msg::MissionStatus>(
        "/mission/status", q, [this](std::shared_ptr<const exabot_msgs::msg::MissionStatus> m) { status.record(std::move(m)); });
  }
  exabot::testing::Recorded<exabot_msgs::msg::MissionStatus> status;

 private:
  std::shared_ptr<void> sub_;
};

}  // namespace

EXABOT_REGISTER_TESTING_COMPONENT(MissionStatusProbe)

TEST(OperatorPage, GivenASimulatedMission_WhenStopIsPressedInThePage_ThenTheRobotStops) {
  exabot::testing::claim_domain();
  const fs::path dir = fs::temp_directory_path() / ("exabot_operator_page_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int udp_port = free_udp_port();

  // The probe: its own executor and participant, everything it sees crossed DDS.
  exabot::Executor probe_ex(exabot::testing::one_component(
      "probe", "builtin", "exabot::testing::DdsProbe",
      "{twist_sub: [/cmd_vel], pose_sub: [/sim/ground_truth], teach_sub: [/teach/command], "
      "string_sub: [/mission/goal], latched_string_sub: [/cmd_mux/selected]}"));
  probe_ex.start();
  auto& probe = exabot::testing::probe_of(probe_ex);

  const fs::path log = dir / "executor.log";
  ChildProcess robot({kExecutor, kComposition.string(), "--set", "simulator.port=" + std::to_string(udp_port), "--set",
                      "robot_io.robot_port=" + std::to_string(udp_port), "--set",
                      "mission.map_path=" + (dir / "map").string()},
                     ChildOptions{{}, log.string(), log.string(), "/dev/null"});
  std::optional<std::string> url;
  exabot::testing::eventually([&] {
    url = page_url(robot.out());
    return url.has_value() || !robot.running();
  }, 30000ms, 50ms);
  ASSERT_TRUE(url) << "the bridge never said where it listens; executor log:\n" << robot.out();
  auto& truth = probe.recorded<geometry_msgs::msg::PoseStamped>("/sim/ground_truth");
  ASSERT_TRUE(truth.wait_for(5, 20000ms)) << "no /sim/ground_truth from the simulator; executor log:\n" << robot.out();

  // WHEN the page is driven in Chromium (it ends after STOP and the phone-width check).
  const fs::path desktop_png = dir / "operator_page.png", phone_png = dir / "operator_page_phone.png";
  ChildProcess browser({kNode, (kNodeWeb / "operator_page_check.mjs").string(), *url, desktop_png.string(), phone_png.string()},
                       ChildOptions{{}, (dir / "page.out").string(), (dir / "page.err").string(), "/dev/null"});
  const int browser_rc = browser.wait(90s);
  const nlohmann::json page = summary_of(browser.out());
  const std::string page_log = "\npage stdout:\n" + browser.out() + "\npage stderr:\n" + browser.err();
  ASSERT_TRUE(page.is_object()) << "operator_page_check.mjs printed no summary (exit " << browser_rc << ")" << page_log;
  EXPECT_EQ(browser_rc, 0) << page.dump(2) << page_log;
  EXPECT_TRUE(page.value("ok", false)) << page.dump(2);

  // THEN the page's view: the mission's states as the page showed them, no console errors.
  EXPECT_EQ(page.value("state_before", ""), "idle");
  EXPECT_EQ(page.value("state_teaching", ""), "teaching");
  EXPECT_EQ(page.value("state_after_stop", ""), "stopped");
  EXPECT_NE(page.value("status_text", "").find("teaching"), std::string::npos)
      << "the status panel's text while driving: " << page.value("status_text", "");
  EXPECT_EQ(page.value("camera_topic", ""), "/camera/image_raw/compressed") << "no primitive active: the plain camera";
  EXPECT_EQ(page.value("overlay_topic", ""), "/path_follower/debug_image/compressed") << "on a path edge: its overlay";
  EXPECT_EQ(page.value("map_path", ""), (dir / "map").string()) << "the page's map is the saved one";
  EXPECT_TRUE(fs::exists(dir / "map" / "map.yaml")) << "Save map in the page saved the mission's map";
  EXPECT_EQ(page.value("goal_places", nlohmann::json::array()), nlohmann::json::array({"hall", "start"}));
  EXPECT_EQ(page.value("goal_message", "").rfind("goal 'start': ", 0), 0U)
      << "the mission's answer to the goal (still teaching), shown on the page: " << page.value("goal_message", "");
  ASSERT_TRUE(page.contains("errors")) << page.dump(2);
  EXPECT_TRUE(page["errors"].empty()) << page["errors"].dump(2);

  // THEN the screenshot shows a camera picture where the page's <img> is: varied pixels, not a
  // flat box (the park's grass, path and sky).
  const cv::Mat shot = cv::imread(desktop_png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(shot.empty()) << "no screenshot at " << desktop_png;
  ASSERT_TRUE(page.contains("camera_rect")) << page.dump(2);
  const auto& r = page["camera_rect"];
  const cv::Rect camera = cv::Rect(r.value("x", 0), r.value("y", 0), r.value("width", 0), r.value("height", 0)) &
                          cv::Rect(0, 0, shot.cols, shot.rows);
  ASSERT_GT(camera.area(), 100 * 100) << "camera area " << r.dump();
  cv::Mat gray;
  cv::cvtColor(shot(camera), gray, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(gray, mean, stddev);
  int levels = 0;
  {
    std::vector<int> hist(256, 0);
    for (int y = 0; y < gray.rows; ++y)
      for (int x = 0; x < gray.cols; ++x) ++hist[gray.at<uint8_t>(y, x)];
    for (int h : hist) levels += h > 0 ? 1 : 0;
  }
  EXPECT_GT(stddev[0], 8.0) << "the camera area is nearly flat (mean " << mean[0] << ")";
  EXPECT_GT(levels, 40) << "grey levels in the camera area";
  // ...and the rest of the page is not just black (the panels' text and borders).
  cv::Mat whole;
  cv::cvtColor(shot, whole, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(whole > 150), 500) << "bright pixels of the page's text";

  // THEN on DDS: the page's commands in order (START_TEACH, START_PATH_EDGE, END_PATH_EDGE,
  // NAME_PLACE hall, SAVE_MAP, then its STOP) and its goal.
  const auto commands = probe.recorded<exabot_msgs::msg::TeachCommand>("/teach/command").copy();
  std::vector<uint8_t> kinds;
  for (const auto& c : commands) kinds.push_back(c->command());
  auto& teach = probe.recorded<exabot_msgs::msg::TeachCommand>("/teach/command");
  std::optional<Clock::time_point> stop_at;
  {
    std::lock_guard<std::mutex> lock(teach.mutex);
    for (std::size_t i = 0; i < teach.messages.size(); ++i) {
      if (teach.messages[i]->command() == exabot_msgs::msg::TeachCommand_Constants::STOP && !stop_at) stop_at = teach.arrivals[i];
    }
  }
  namespace TC = exabot_msgs::msg::TeachCommand_Constants;
  ASSERT_GE(kinds.size(), 6U);
  EXPECT_EQ(std::vector<uint8_t>(kinds.begin(), kinds.begin() + 6),
            (std::vector<uint8_t>{TC::START_TEACH, TC::START_PATH_EDGE, TC::END_PATH_EDGE, TC::NAME_PLACE, TC::SAVE_MAP, TC::STOP}));
  EXPECT_EQ(commands[3]->argument(), "hall");
  const auto goal = probe.recorded<std_msgs::msg::String>("/mission/goal").last();
  ASSERT_TRUE(goal) << "no /mission/goal from the page";
  EXPECT_EQ(goal->data(), "start");
  ASSERT_TRUE(stop_at) << "no STOP from the page on /teach/command";

  // The robot drove before the STOP: a forward /cmd_vel out of cmd_mux, and the true pose moved.
  auto& cmd = probe.recorded<geometry_msgs::msg::Twist>("/cmd_vel");
  std::vector<std::pair<Clock::time_point, std::shared_ptr<const geometry_msgs::msg::Twist>>> twists;
  auto snapshot_twists = [&] {
    std::lock_guard<std::mutex> lock(cmd.mutex);
    twists.clear();
    for (std::size_t i = 0; i < cmd.messages.size(); ++i) twists.emplace_back(cmd.arrivals[i], cmd.messages[i]);
  };
  snapshot_twists();
  // The drive right before the STOP: the last run of forward /cmd_vel, ending at most 0.5 s before
  // the STOP arrived (the page's first zero Twist may arrive a little before its STOP command).
  std::optional<Clock::time_point> drive_at, drive_end, run_start;
  for (const auto& [t, m] : twists) {
    if (t >= *stop_at + 300ms) break;
    if (m->linear().x() > 0.1) {
      if (!run_start) run_start = t;
      drive_at = run_start;
      drive_end = t;
    } else {
      run_start.reset();
    }
  }
  ASSERT_TRUE(drive_at && *drive_end >= *stop_at - 500ms)
      << "no forward /cmd_vel right before the STOP (" << twists.size() << " twists)";
  auto pose_at = [&](Clock::time_point when) -> std::shared_ptr<const geometry_msgs::msg::PoseStamped> {
    std::lock_guard<std::mutex> lock(truth.mutex);
    for (std::size_t i = 0; i < truth.messages.size(); ++i) {
      if (truth.arrivals[i] >= when) return truth.messages[i];
    }
    return nullptr;
  };
  const auto at_drive = pose_at(*drive_at), at_stop = pose_at(*drive_end);
  ASSERT_TRUE(at_drive && at_stop);
  EXPECT_GT(distance_m(*at_drive, *at_stop), 0.1) << "the page's pad drove the simulated robot";

  // After the STOP: every /cmd_vel half a second on is zero, the last ones while teleop is
  // selected; the true pose a second after the STOP equals the one two seconds later.
  ASSERT_TRUE(exabot::testing::eventually([&] { return pose_at(*stop_at + 3s) != nullptr; }, 15000ms))
      << "no ground truth 3 s after the STOP";
  snapshot_twists();
  std::size_t after = 0, moving = 0;
  std::string first_moving;
  for (const auto& [t, m] : twists) {
    if (t < *stop_at + 500ms) continue;
    ++after;
    if (!zero(*m) && moving++ == 0) {
      first_moving = "linear " + std::to_string(m->linear().x()) + ", angular " + std::to_string(m->angular().z());
    }
  }
  EXPECT_GT(after, 0U) << "no /cmd_vel after the STOP";
  EXPECT_EQ(moving, 0U) << "of " << after << " /cmd_vel from 0.5 s after the STOP, the first non-zero: " << first_moving;
  bool zero_from_teleop = false;
  {
    auto& selected = probe.recorded<std_msgs::msg::String>("/cmd_mux/selected");
    std::lock_guard<std::mutex> lock(selected.mutex);
    for (const auto& [t, m] : twists) {
      if (t < *stop_at || !zero(*m)) continue;
      std::string source;
      for (std::size_t i = 0; i < selected.messages.size() && selected.arrivals[i] <= t; ++i) source = selected.messages[i]->data();
      if (source == "teleop") zero_from_teleop = true;
    }
  }
  EXPECT_TRUE(zero_from_teleop) << "no zero /cmd_vel from cmd_mux while teleop was selected after the STOP";
  const auto settled = pose_at(*stop_at + 1s), later = pose_at(*stop_at + 3s);
  ASSERT_TRUE(settled && later);
  std::cout << "operator page: drove " << distance_m(*at_drive, *at_stop) << " m before STOP, moved "
            << distance_m(*settled, *later) << " m from 1 s to 3 s after it; " << after << " /cmd_vel after it; "
            << "camera area grey stddev " << stddev[0] << ", " << levels << " levels; screenshot " << desktop_png << "\n";
  EXPECT_LT(distance_m(*settled, *later), 0.005) << "the true pose still changes after the STOP";
  EXPECT_LT(std::abs(settled->pose().orientation().z() - later->pose().orientation().z()), 0.002);

  robot.signal(SIGINT);
  robot.wait(15s);
  probe_ex.shutdown();
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(OperatorPage, GivenTheBridgeGone_WhenStopIsPressed_ThenThePageReconnectsAndSendsIt) {
  exabot::testing::claim_domain();
  const fs::path dir = fs::temp_directory_path() / ("exabot_operator_page_reconnect_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int port = free_tcp_port();
  exabot::Executor mission(exabot::parse_composition(
      "threads: 2\ntransport: camera\ncomponents:\n  - name: mission\n"
      "    plugin: {library: exabot_mission_component, class: exabot::mission::Mission}\n"
      "    parameters: {map_path: " + (dir / "map").string() + ", teach_input_timeout_s: 60.0}\n",
      "mission.yaml"));
  mission.start();
  // The mission's own status (its reader of /teach/command is the one that matters: a reader of
  // this test could match the new bridge's writer later than the mission's and miss the STOP).
  exabot::Executor probe_ex(exabot::testing::one_component("status", "builtin", "MissionStatusProbe", "{}"));
  probe_ex.start();
  auto* status_probe = dynamic_cast<MissionStatusProbe*>(probe_ex.component("status"));
  ASSERT_NE(status_probe, nullptr);
  auto state = [&] {
    const auto s = status_probe->status.last();
    return s ? s->state() + " '" + s->message() + "'" : std::string("(none)");
  };
  const fs::path composition = EXABOT_SOURCE_DIR "/params/foxglove_bridge.yaml";
  auto start_bridge = [&](const std::string& log) {
    auto child = std::make_unique<ChildProcess>(
        std::vector<std::string>{kExecutor, composition.string(), "--set", "foxglove_bridge.port=" + std::to_string(port)},
        ChildOptions{{}, (dir / log).string(), (dir / log).string(), "/dev/null"});
    std::optional<std::string> url;
    exabot::testing::eventually([&] {
      url = page_url(child->out());
      return url.has_value() || !child->running();
    }, 30000ms, 50ms);
    return std::make_pair(std::move(child), url);
  };
  auto [bridge, url] = start_bridge("bridge1.log");
  ASSERT_TRUE(url) << "the bridge never said where it listens:\n" << bridge->out();

  ChildProcess browser({kNode, (kNodeWeb / "operator_page_reconnect.mjs").string(), *url},
                       ChildOptions{{}, (dir / "page.out").string(), (dir / "page.err").string(), "/dev/null"});
  const auto said = [&](const std::string& phase) {
    return exabot::testing::eventually([&] {
      return browser.out().find("phase: " + phase) != std::string::npos || !browser.running();
    }, 40000ms, 20ms) && browser.out().find("phase: " + phase) != std::string::npos;
  };
  ASSERT_TRUE(said("teaching")) << browser.out() << browser.err();
  // WHEN the bridge ends (the page loses its connection) and STOP is pressed meanwhile.
  bridge->signal(SIGINT);
  EXPECT_EQ(bridge->wait(15s), 0) << bridge->out();
  ASSERT_TRUE(said("stop_pressed")) << browser.out() << browser.err();
  EXPECT_EQ(state(), "teaching ''") << "the STOP cannot have reached the mission without a bridge";
  // THEN, the bridge started again on the same port, the page reconnects and the STOP arrives.
  auto [bridge2, url2] = start_bridge("bridge2.log");
  ASSERT_TRUE(url2) << bridge2->out();
  EXPECT_EQ(*url2, *url);
  const int rc = browser.wait(60s);
  const nlohmann::json page = summary_of(browser.out());
  ASSERT_TRUE(page.is_object()) << "no summary (exit " << rc << ")\n" << browser.out() << browser.err();
  EXPECT_EQ(rc, 0) << page.dump(2) << browser.err();
  EXPECT_EQ(page.value("stops_sent_while_disconnected", -1), 0) << "the STOP waits for the connection";
  EXPECT_NE(page.value("conn_text_disconnected", "").find("disconnected"), std::string::npos) << page.dump(2);
  EXPECT_EQ(page.value("state_after", ""), "stopped");
  EXPECT_EQ(page.value("message_after", ""), "teaching stopped");
  EXPECT_TRUE(exabot::testing::eventually([&] { return state() == "stopped 'teaching stopped'"; }))
      << "the mission after the reconnect: " << state();
  bridge2->signal(SIGINT);
  bridge2->wait(15s);
  probe_ex.shutdown();
  mission.shutdown();
  if (!HasFailure()) fs::remove_all(dir);
}
