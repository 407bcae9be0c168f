// robot_io over RS232 (pseudo-terminals), with real Fast DDS participants: the closed loop with
// the standalone emulator program (--pty) and robot_io from params/exabot_serial.yaml in its own
// process; and the sim_exabot component on a pty with a wall in front: the bumper blocks forward
// motion until released.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <sstream>

#include "component_test_support.hpp"

using namespace exabot;
using namespace exabot::robot_io;
using namespace exabot::robot_io::testing;
using namespace std::chrono_literals;
using exabot::testing::Child;
using exabot::testing::eventually;
namespace Codes = exabot_msgs::msg::RobotEvent_Constants;

namespace {

const std::string kSerialComposition = std::string(EXABOT_SOURCE_DIR) + "/params/exabot_serial.yaml";

// "pty: /dev/pts/N" from the emulator program's stdout, or "".
std::string pty_path(const Child& sim) {
  std::istringstream in(sim.out());
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("pty: ", 0) == 0) return line.substr(5);
  }
  return "";
}

// The last "truth T X Y THETA DIST" line of the emulator program.
bool last_truth(const Child& sim, double& x_m, double& y_m, double& theta_rad) {
  std::istringstream in(sim.out());
  std::string line;
  bool found = false;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string tag;
    double t = 0, x = 0, y = 0, th = 0;
    if (f >> tag >> t >> x >> y >> th && tag == "truth") {
      x_m = x, y_m = y, theta_rad = th;
      found = true;
    }
  }
  return found;
}

}  // namespace

// GIVEN the emulator program on a pseudo-terminal and robot_io (params/exabot_serial.yaml) in
// its own process with device = that pty
// WHEN the probe publishes /cmd_vel 0.2 m/s for 3 s
// THEN /odom's distance is within 2 % of the emulator's true distance.
TEST(RobotIoComponentSerial, GivenPtyClosedLoop_WhenDriving_ThenOdomWithin2PercentOfTruth) {
  exabot::testing::claim_domain();
  Child sim = Child::spawn({EXABOT_SIM_ROBOT, "--pty", "--print-truth"});
  ASSERT_TRUE(eventually([&] { return !pty_path(sim).empty(); }, 5000ms)) << sim.err();
  const std::string pty = pty_path(sim);

  Executor ex(parse_composition(composition(probe_entry()), "probe.yaml"));
  ex.start();
  Probe* probe = probe_of(ex);
  Child robot_io = Child::spawn({EXABOT_EXECUTOR, kSerialComposition, "--set", "robot_io.device=" + pty},
                                {exabot::testing::claim_domain().env()});
  ASSERT_TRUE(eventually([&] { return probe->odom_count() >= 5; }, 15000ms)) << robot_io.err();
  const PoseRecord odom0 = probe->last_odom();
  double x0 = 0, y0 = 0, th0 = 0;
  ASSERT_TRUE(last_truth(sim, x0, y0, th0));

  probe->linear_mps = 0.2;
  probe->publishing = true;
  std::this_thread::sleep_for(3s);
  probe->linear_mps = 0.0;
  std::this_thread::sleep_for(300ms);
  probe->publishing = false;
  std::this_thread::sleep_for(1200ms);

  double x1 = 0, y1 = 0, th1 = 0;
  ASSERT_TRUE(last_truth(sim, x1, y1, th1));
  const double true_m = std::hypot(x1 - x0, y1 - y0);
  const double odom_m = planar_distance(odom0, probe->last_odom());
  std::fprintf(stderr, "closed loop rs232: true %.4f m, odom %.4f m, error %.3f %%\n", true_m, odom_m,
               100.0 * std::abs(odom_m - true_m) / true_m);
  EXPECT_GT(true_m, 0.5);
  EXPECT_NEAR(odom_m, true_m, 0.02 * true_m);
  EXPECT_EQ(probe->count_events(Codes::TELEMETRY_LOST), 0) << "a clean pty loses nothing";

  robot_io.signal(SIGTERM);
  EXPECT_EQ(robot_io.wait(10000ms), 0) << robot_io.err();
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(5000ms), 0) << sim.err();
  ex.shutdown();
}

// GIVEN the sim_exabot component on a pty (reached through its pty_link) with a wall 0.6 m
// ahead, and robot_io on that device, all in one executor
// WHEN /cmd_vel keeps asking for 0.2 m/s forward
// THEN the bumper closes, BUMPER_BLOCKED is published once and the wheels stop (odometry
// stands still although the command goes on); reversing releases it (BUMPER_RELEASED once).
TEST(RobotIoComponentSerial, GivenWallAhead_WhenDrivingIntoIt_ThenBumperBlocksForwardUntilReleased) {
  exabot::testing::claim_domain();
  const std::string world = exabot::testing::write_file(
      "wall.yaml", "obstacles:\n  - {type: segment, x0: 0.6, y0: -1.0, x1: 0.6, y1: 1.0}\n");
  const std::string link = exabot::testing::temp_dir() + "/exabot_sim_pty";
  Executor ex(parse_composition(
      composition(sim_entry("{transport: pty, pty_link: " + link + ", world: " + world + "}") +
                  robot_io_entry("{link: serial, device: " + link + "}") + probe_entry()),
      "bumper.yaml"));
  ex.start();
  Probe* probe = probe_of(ex);
  ASSERT_TRUE(eventually([&] { return probe->odom_count() >= 3; }, 10000ms));

  probe->linear_mps = 0.2;
  probe->publishing = true;
  ASSERT_TRUE(eventually([&] { return probe->count_events(Codes::BUMPER_BLOCKED) >= 1; }, 5000ms))
      << "truth x " << probe->last_truth().x_m;
  std::this_thread::sleep_for(500ms);  // PID brakes
  const PoseRecord blocked = probe->last_odom();
  std::this_thread::sleep_for(1500ms);  // /cmd_vel still asks for 0.2 m/s
  const PoseRecord later = probe->last_odom();
  std::fprintf(stderr, "bumper: blocked at odom x %.3f m, 1.5 s later %.3f m; truth x %.3f m\n", blocked.x_m, later.x_m,
               probe->last_truth().x_m);
  EXPECT_NEAR(later.x_m, blocked.x_m, 0.005) << "forward motion blocked while pressed";
  EXPECT_LT(probe->last_truth().x_m, 0.6 - 0.15 + 0.01) << "the robot's front stays at the wall";
  EXPECT_EQ(probe->count_events(Codes::BUMPER_BLOCKED), 1) << "once, not per packet";
  {
    std::lock_guard<std::mutex> lock(probe->mutex);
    EXPECT_TRUE(probe->any_bumper_pressed);
    EXPECT_LT(probe->last_sonar_m, 0.3) << "the sonar sees the wall";
  }

  probe->linear_mps = -0.2;  // reverse stays allowed
  EXPECT_TRUE(eventually([&] { return probe->count_events(Codes::BUMPER_RELEASED) == 1; }, 10000ms));
  EXPECT_TRUE(eventually([&] { return probe->last_odom().x_m < later.x_m - 0.03; }, 10000ms));
  probe->publishing = false;
  ex.shutdown();
}
