// robot_io and sim_exabot as components over UDP loopback, with real Fast DDS participants:
// closed loop across two processes (the params/exabot_udp.yaml composition), the cmd_vel
// watchdog measured at the wire, telemetry loss and recovery when the simulator dies and comes
// back, and configuration errors naming their key; ~/set_sensor_power on the wire.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <future>

#include "component_test_support.hpp"
#include "exabot/executor/service.hpp"
#include "exabot/testkit/service_call.hpp"

using namespace exabot;
using namespace exabot::robot_io;
using namespace exabot::robot_io::testing;
using namespace std::chrono_literals;
using exabot::testing::Child;
using exabot::testing::eventually;
namespace Codes = exabot_msgs::msg::RobotEvent_Constants;

namespace {

const std::string kUdpComposition = std::string(EXABOT_SOURCE_DIR) + "/params/exabot_udp.yaml";

double ms_between(SteadyClock::time_point a, SteadyClock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

// GIVEN robot_io in its own process (params/exabot_udp.yaml pointed at loopback) and the
// simulated ExaBot (no odometry error) plus a probe in this process
// WHEN the probe publishes /cmd_vel 0.2 m/s for 5 s
// THEN the distance on /odom is within 2 % of the true distance on /sim/ground_truth, and every
// sensor topic is published.
TEST(RobotIoComponentUdp, GivenNoOdometryError_WhenDriving5sAt02_ThenOdomWithin2PercentOfTruth) {
  exabot::testing::claim_domain();
  const int port = free_udp_port();
  Executor ex(parse_composition(
      composition(sim_entry("{bind_address: 127.0.0.1, port: " + std::to_string(port) + "}") + probe_entry()), "sim.yaml"));
  ex.start();
  Probe* probe = probe_of(ex);
  ASSERT_NE(probe, nullptr);
  Child robot_io = Child::spawn({EXABOT_EXECUTOR, kUdpComposition, "--set", "robot_io.robot_address=127.0.0.1", "--set",
                                 "robot_io.robot_port=" + std::to_string(port)},
                                {exabot::testing::claim_domain().env()});
  ASSERT_TRUE(eventually([&] { return probe->odom_count() >= 5 && probe->last_truth().received.time_since_epoch().count() != 0; },
                         15000ms))
      << "no /odom from the robot_io process; its stderr:\n" << robot_io.err();
  const PoseRecord odom0 = probe->last_odom();
  const PoseRecord truth0 = probe->last_truth();

  probe->linear_mps = 0.2;
  probe->publishing = true;
  std::this_thread::sleep_for(5s);
  probe->linear_mps = 0.0;
  std::this_thread::sleep_for(300ms);
  probe->publishing = false;
  std::this_thread::sleep_for(1200ms);  // PID brakes; last telemetry and truth arrive

  const double odom_m = planar_distance(odom0, probe->last_odom());
  const double true_m = planar_distance(truth0, probe->last_truth());
  std::fprintf(stderr, "closed loop udp: true %.4f m, odom %.4f m, error %.3f %%\n", true_m, odom_m,
               100.0 * std::abs(odom_m - true_m) / true_m);
  // 0.2 m/s is lifted to the dead band's 6 pulses = 0.237 m/s: about 1.19 m minus the ramp.
  EXPECT_GT(true_m, 0.9);
  EXPECT_LT(true_m, 1.4);
  EXPECT_NEAR(odom_m, true_m, 0.02 * true_m);
  EXPECT_NEAR(probe->last_odom().yaw_rad, probe->last_truth().yaw_rad, 0.02);

  {
    std::lock_guard<std::mutex> lock(probe->mutex);
    EXPECT_GT(probe->telemetry, 40) << "~10 Hz telemetry for > 6 s";
    EXPECT_GT(probe->sonar, 40);
    EXPECT_GT(probe->ir0, 40);
    EXPECT_GT(probe->bumpers, 40);
    EXPECT_GT(probe->line_sensors, 40);
    EXPECT_FALSE(probe->any_bumper_pressed) << "open space";
    EXPECT_TRUE(std::isinf(probe->last_sonar_m) && probe->last_sonar_m > 0) << "no echo in open space: +inf (REP 117)";
    // Covariance grows with the distance travelled.
    ASSERT_GE(probe->odom_cov_xx.size(), 2u);
    EXPECT_GT(probe->odom_cov_xx.back(), probe->odom_cov_xx.front() + 1e-6);
  }
  // (SENSORS_ON is checked in-process below: the runtime writes to DDS only while a remote
  // reader is matched, so the transient_local history does not reach a later process.)

  robot_io.signal(SIGTERM);
  EXPECT_EQ(robot_io.wait(10000ms), 0) << robot_io.err();
  ex.shutdown();
}

// GIVEN robot_io in this process driving a recording robot on loopback
// WHEN /cmd_vel stops
// THEN a zero-speed packet reaches the robot within cmd_timeout_ms + one command period, no
// non-zero packet follows, CMD_TIMEOUT is published once; on shutdown the robot is stopped
// and every sensor group powered off (after having been powered on at start).
TEST(RobotIoComponentUdp, GivenCmdVelStops_ThenZeroSpeedOnTheWireWithinTimeoutAndEventOnce) {
  exabot::testing::claim_domain();
  WireRecorderRobot robot;
  Executor ex(parse_composition(
      composition(robot_io_entry("{robot_address: 127.0.0.1, robot_port: " + std::to_string(robot.port()) + "}") +
                  probe_entry()),
      "watchdog.yaml"));
  ex.start();
  Probe* probe = probe_of(ex);
  ASSERT_TRUE(eventually([&] { return probe->odom_count() >= 3; }, 10000ms));

  probe->linear_mps = 0.2;
  probe->publishing = true;
  ASSERT_TRUE(eventually([&] {
    const auto p = robot.packets();
    return !p.empty() && p.back().command.opcode == Opcode::both_motors && p.back().command.right_pulses == 6;
  }, 10000ms)) << "0.2 m/s should arrive as 6 pulses (dead band) on the right motor";
  std::this_thread::sleep_for(500ms);
  probe->publishing = false;
  std::this_thread::sleep_for(20ms);  // let a timer tick in flight finish
  const SteadyClock::time_point last_cmd{SteadyClock::duration(probe->last_cmd_sent_ns.load())};
  std::this_thread::sleep_for(1000ms);

  const auto packets = robot.packets();
  const WirePacket* first_zero = nullptr;
  int nonzero_after = 0;
  for (const auto& p : packets) {
    if (p.received < last_cmd || p.command.opcode != Opcode::both_motors) continue;
    const bool zero = p.command.right_pulses == 0 && p.command.left_pulses == 0;
    if (zero && !first_zero) first_zero = &p;
    if (!zero && first_zero) ++nonzero_after;
  }
  ASSERT_NE(first_zero, nullptr) << "no zero-speed packet after /cmd_vel stopped";
  const double latency_ms = ms_between(last_cmd, first_zero->received);
  std::fprintf(stderr, "watchdog: zero speed on the wire %.1f ms after the last /cmd_vel\n", latency_ms);
  EXPECT_GE(latency_ms, 240.0) << "stopped before the 250 ms timeout";
  EXPECT_LE(latency_ms, 250.0 + 50.0 + 60.0) << "timeout + one 20 Hz tick + scheduling slack";
  EXPECT_EQ(nonzero_after, 0) << "commands are never queued or replayed";
  EXPECT_EQ(probe->count_events(Codes::SENSORS_ON), 1);
  EXPECT_TRUE(eventually([&] { return probe->count_events(Codes::CMD_TIMEOUT) >= 1; }, 10000ms));
  EXPECT_EQ(probe->count_events(Codes::CMD_TIMEOUT), 1) << "once, not per tick";

  probe->publishing = true;
  EXPECT_TRUE(eventually([&] { return probe->count_events(Codes::CMD_RESUMED) == 1; }, 10000ms));
  probe->publishing = false;
  const std::size_t before_shutdown = robot.packets().size();
  ex.shutdown();
  std::this_thread::sleep_for(100ms);
  robot.halt();

  const auto all = robot.packets();
  ASSERT_GE(all.size(), before_shutdown + 7);
  // Start: six sensor-on packets, one per group, before any motion command.
  for (int i = 0; i < kSensorGroupCount; ++i) {
    EXPECT_EQ(all[static_cast<std::size_t>(i)].command.opcode, Opcode::sensor_power) << i;
    EXPECT_TRUE(all[static_cast<std::size_t>(i)].command.power_on) << i;
  }
  // Shutdown: zero speed, then every group off.
  const std::size_t n = all.size();
  EXPECT_EQ(all[n - 7].command.opcode, Opcode::both_motors);
  EXPECT_EQ(all[n - 7].command.right_pulses, 0);
  EXPECT_EQ(all[n - 7].command.left_pulses, 0);
  for (int g = 0; g < kSensorGroupCount; ++g) {
    EXPECT_FALSE(robot.emulator().sensor_powered(static_cast<SensorGroup>(g))) << "group " << g;
  }
  EXPECT_EQ(robot.emulator().motor(0).target(), 0);
  EXPECT_EQ(robot.emulator().motor(1).target(), 0);
}

// GIVEN robot_io driving the standalone simulator program
// WHEN the simulator is killed, THEN TELEMETRY_LOST is published once and robot_io keeps
// running; WHEN it is restarted, THEN TELEMETRY_RECOVERED is published once and /odom resumes.
TEST(RobotIoComponentUdp, GivenSimulatorKilledAndRestarted_ThenTelemetryLostOnceThenRecovered) {
  exabot::testing::claim_domain();
  const int port = free_udp_port();
  const std::vector<std::string> sim_argv = {EXABOT_SIM_ROBOT, "--udp", std::to_string(port), "--bind", "127.0.0.1"};
  auto sim = spawn_owned(sim_argv);
  Executor ex(parse_composition(
      composition(robot_io_entry("{robot_address: 127.0.0.1, robot_port: " + std::to_string(port) + "}") + probe_entry()),
      "loss.yaml"));
  ex.start();
  Probe* probe = probe_of(ex);
  probe->publishing = true;  // zero twist, keeps the command watchdog quiet
  ASSERT_TRUE(eventually([&] { return probe->odom_count() >= 5; }, 10000ms)) << sim->err();

  const auto killed = SteadyClock::now();
  sim->signal(SIGKILL);
  sim->wait(5000ms);
  ASSERT_TRUE(eventually([&] { return probe->count_events(Codes::TELEMETRY_LOST) >= 1; }, 10000ms));
  double lost_ms = 0;
  {
    std::lock_guard<std::mutex> lock(probe->mutex);
    for (const auto& e : probe->events) {
      if (e.code == Codes::TELEMETRY_LOST) lost_ms = ms_between(killed, e.received);
    }
  }
  std::fprintf(stderr, "telemetry loss reported %.0f ms after the kill\n", lost_ms);
  EXPECT_LE(lost_ms, 500.0 + 100.0 + 50.0 + 100.0) << "telemetry_timeout + one telemetry period + one tick + slack";
  const std::size_t odom_while_lost = probe->odom_count();
  std::this_thread::sleep_for(800ms);
  EXPECT_EQ(probe->count_events(Codes::TELEMETRY_LOST), 1) << "once, not per tick";
  EXPECT_EQ(probe->odom_count(), odom_while_lost);
  EXPECT_NE(ex.component("robot_io"), nullptr);

  sim = spawn_owned(sim_argv);
  EXPECT_TRUE(eventually([&] { return probe->count_events(Codes::TELEMETRY_RECOVERED) == 1; }, 5000ms)) << sim->err();
  EXPECT_TRUE(eventually([&] { return probe->odom_count() >= odom_while_lost + 5; }, 10000ms));
  EXPECT_EQ(probe->count_events(Codes::TELEMETRY_LOST), 1);
  probe->publishing = false;
  ex.shutdown();
}

// GIVEN invalid robot_io / sim_exabot parameters
// THEN load() (or start(), for devices and files) throws an error naming the key.
TEST(RobotIoComponentUdp, GivenInvalidParameters_ThenTheErrorNamesTheKey) {
  exabot::testing::claim_domain();
  struct Case {
    std::string params, key;
  };
  const std::vector<Case> robot_cases = {
      {"{track_width_m: 2.0}", "track_width_m"},            // declared range
      {"{ir_max_valid_raw: 170}", "ir_max_valid_raw"},      // DriveConfig::validate (beyond the table)
      {"{right_wheel_sign: 0}", "right_wheel_sign"},        // validate: +1 or -1
      {"{max_speed_m_s: 0.0}", "max_speed_m_s"},            // validate: (0, 1.4], named by our key
      {"{robot_address: not.an.address}", "robot_address"}, // link configuration
      {"{ir_table_raw: [10, 5], ir_table_distance_m: [0.3, 0.1]}", "ir_table_raw"},
      {"{ir_table_raw: [10, 50], ir_table_distance_m: [0.3]}", "ir_table_distance_m"},
      {"{link: can}", "link"},
      {"{link: serial, baud: 1234}", "baud"},              // SerialConfig::validate: not a termios rate
  };
  for (const auto& c : robot_cases) {
    Executor ex(parse_composition(composition(robot_io_entry(c.params)), "bad.yaml"));
    try {
      ex.load();
      ADD_FAILURE() << c.params << " was accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.key(), c.key) << c.params << ": " << e.what();
    }
  }
  {
    Executor ex(parse_composition(composition(sim_entry("{right_wheel_scale: 1.7}")), "bad.yaml"));
    EXPECT_THROW(ex.load(), ParameterError);
  }
  {  // a missing device is found when starting, not when configuring (exabot_executor --check)
    Executor ex(parse_composition(composition(robot_io_entry("{link: serial, device: /nonexistent/ttyX}")), "bad.yaml"));
    EXPECT_NO_THROW(ex.load());
    EXPECT_THROW(ex.start(), ComponentError);
    ex.shutdown();
  }
  {
    Executor ex(parse_composition(composition(sim_entry("{world: /nonexistent/world.yaml, port: 0}")), "bad.yaml"));
    EXPECT_NO_THROW(ex.load());
    EXPECT_THROW(ex.start(), ComponentError);
    ex.shutdown();
  }
}

// GIVEN the simulated robot with a right wheel 3 % larger than nominal (a systematic odometry
// error) driven by robot_io in one executor
// WHEN driving 0.2 m/s for 3 s
// THEN /odom's position error exceeds 2 % of the distance: the 2 % check above can fail.
TEST(RobotIoComponentUdp, GivenRightWheel3PercentLarger_WhenDriving_ThenOdomErrorExceeds2Percent) {
  exabot::testing::claim_domain();
  const int port = free_udp_port();
  Executor ex(parse_composition(
      composition(sim_entry("{bind_address: 127.0.0.1, right_wheel_scale: 1.03, port: " + std::to_string(port) + "}") +
                  robot_io_entry("{robot_address: 127.0.0.1, robot_port: " + std::to_string(port) + "}") + probe_entry()),
      "error.yaml"));
  ex.start();
  Probe* probe = probe_of(ex);
  ASSERT_TRUE(eventually([&] { return probe->odom_count() >= 3; }, 10000ms));
  probe->linear_mps = 0.2;
  probe->publishing = true;
  std::this_thread::sleep_for(3s);
  probe->publishing = false;
  std::this_thread::sleep_for(1000ms);
  const PoseRecord odom = probe->last_odom(), truth = probe->last_truth();
  const double true_m = std::hypot(truth.x_m, truth.y_m);
  const double position_error_m = std::hypot(odom.x_m - truth.x_m, odom.y_m - truth.y_m);
  std::fprintf(stderr, "right wheel +3 %%: true %.3f m, odom-truth %.4f m (%.2f %%)\n", true_m, position_error_m,
               100 * position_error_m / true_m);
  EXPECT_GT(true_m, 0.5);
  EXPECT_GT(position_error_m, 0.02 * true_m);
  ex.shutdown();
}

// GIVEN sim_exabot in an executor with use_sim_time and /clock running at 2x the wall clock
// THEN the emulator follows /clock: twice the telemetry packets per wall second (~20 instead
// of ~10).
TEST(RobotIoComponentUdp, GivenUseSimTimeAt2x_ThenTheEmulatorFollowsClock) {
  exabot::testing::claim_domain();
  const int port = free_udp_port();
  Executor sim(parse_composition("use_sim_time: true\n" +
                                     composition(sim_entry("{bind_address: 127.0.0.1, port: " + std::to_string(port) + "}")),
                                 "sim.yaml"));
  Executor host(parse_composition(
      composition(robot_io_entry("{robot_address: 127.0.0.1, robot_port: " + std::to_string(port) + "}") + probe_entry() +
                  component_entry("clock", EXABOT_PROBE_LIB, "exabot::robot_io::testing::FastClock", "{speed: 2.0}")),
      "host.yaml"));
  sim.start();
  host.start();
  Probe* probe = probe_of(host);
  ASSERT_TRUE(eventually([&] { return probe->odom_count() >= 5; }, 10000ms));
  int before = 0;
  {
    std::lock_guard<std::mutex> lock(probe->mutex);
    before = probe->telemetry;
  }
  std::this_thread::sleep_for(2s);
  int packets = 0;
  {
    std::lock_guard<std::mutex> lock(probe->mutex);
    packets = probe->telemetry - before;
  }
  std::fprintf(stderr, "use_sim_time at 2x: %d telemetry packets in 2 s wall\n", packets);
  EXPECT_GE(packets, 32);
  EXPECT_LE(packets, 48);
  host.shutdown();
  sim.shutdown();
}

// GIVEN robot_io with use_sim_time (20 Hz commands, 200 ms cmd_timeout) driving a recording
// robot in real time, /cmd_vel at 0.2 m/s, and /clock running 1 s of simulated time, then
// standing still (the same value keeps coming)
// WHEN simulated time stands still for 1 s of wall time, and /cmd_vel stops for 0.6 s of it
// THEN no motor command goes on the wire and no CMD_TIMEOUT is raised: the command tick and the
// watchdogs follow the context clock (on the wall clock: ~20 commands and a timeout); while
// the clock ran, 0.2 m/s reached the wire as 6 pulses.
TEST(RobotIoComponentUdp, GivenUseSimTime_WhenSimulatedTimeStandsStill_ThenNoCommandsAndNoTimeout) {
  exabot::testing::claim_domain();
  WireRecorderRobot robot;
  Executor ex(parse_composition(
      "use_sim_time: true\n" +
          composition(robot_io_entry("{robot_address: 127.0.0.1, robot_port: " + std::to_string(robot.port()) +
                                     ", command_rate_hz: 20, cmd_timeout_ms: 200, telemetry_timeout_ms: 60000}") +
                      probe_entry() +
                      component_entry("clock", EXABOT_PROBE_LIB, "exabot::robot_io::testing::FastClock",
                                      "{speed: 1.0, stop_after_s: 1.0}")),
      "sim_time.yaml"));
  ex.load();
  Probe* probe = probe_of(ex);
  auto* clock = dynamic_cast<FastClock*>(ex.component("clock"));
  ASSERT_NE(probe, nullptr);
  ASSERT_NE(clock, nullptr);
  probe->linear_mps = 0.2;
  probe->publishing = true;
  ex.start();
  auto motor_packets = [&] {
    int n = 0;
    for (const auto& p : robot.packets()) n += p.command.opcode == Opcode::both_motors ? 1 : 0;
    return n;
  };
  ASSERT_TRUE(eventually([&] { return clock->stopped.load(); }, 20000ms));
  std::this_thread::sleep_for(100ms);  // a tick triggered by the last advancing /clock
  const int while_running = motor_packets();
  bool six_pulses = false;
  for (const auto& p : robot.packets()) six_pulses = six_pulses || (p.command.opcode == Opcode::both_motors && p.command.right_pulses == 6);
  std::this_thread::sleep_for(400ms);
  probe->publishing = false;
  std::this_thread::sleep_for(600ms);
  const int after = motor_packets();
  std::fprintf(stderr, "use_sim_time: %d motor commands while 1 s of simulated time ran, %d more while it stood\n",
               while_running, after - while_running);
  EXPECT_TRUE(six_pulses) << "0.2 m/s should arrive as 6 pulses while simulated time runs";
  EXPECT_GE(while_running, 15) << "20 Hz over 1 s of simulated time";
  EXPECT_LE(while_running, 22) << "20 Hz over 1 s of simulated time";
  EXPECT_EQ(after, while_running) << "no command tick while simulated time stands still";
  EXPECT_EQ(probe->count_events(Codes::CMD_TIMEOUT), 0) << "200 ms of wall time without /cmd_vel is no simulated time";
  ex.shutdown();
}

namespace exabot::robot_io::testing {
// A client of robot_io's ~/set_sensor_power, as `ros2 service call` would be.
class PowerCaller : public Component {
 public:
  explicit PowerCaller(Context& ctx) : client(ctx.create_client<std_srvs::srv::SetBool>("/robot_io/set_sensor_power")) {}
  Client<std_srvs::srv::SetBool>::SharedPtr client;
};
}  // namespace exabot::robot_io::testing
EXABOT_REGISTER_TESTING_COMPONENT(exabot::robot_io::testing::PowerCaller)

namespace {
std::shared_ptr<const std_srvs::srv::SetBool_Response> set_power(Client<std_srvs::srv::SetBool>& client, bool on) {
  std_srvs::srv::SetBool_Request rq;
  rq.data(on);
  return exabot::testing::call_service(client, rq);
}

// The sensor power packets on the wire since packet `from`: (group, on) in order.
std::vector<std::pair<int, bool>> power_packets(const WireRecorderRobot& robot, std::size_t from) {
  std::vector<std::pair<int, bool>> out;
  const auto all = robot.packets();
  for (std::size_t i = from; i < all.size(); ++i) {
    if (all[i].command.opcode != Opcode::sensor_power) continue;
    out.emplace_back(static_cast<int>(all[i].command.group), all[i].command.power_on);
  }
  return out;
}
}  // namespace

// GIVEN robot_io driving a recording robot WHEN ~/set_sensor_power false, then true THEN every
// group's sensor power command goes on the wire (off, then on), the answer says so, and each
// change is a SENSORS_OFF / SENSORS_ON event.
TEST(RobotIoComponentUdp, GivenSetSensorPower_ThenEveryGroupIsSwitchedOnTheWire) {
  exabot::testing::claim_domain();
  WireRecorderRobot robot;
  Executor ex(parse_composition(
      composition(robot_io_entry("{robot_address: 127.0.0.1, robot_port: " + std::to_string(robot.port()) + "}") +
                  probe_entry() + component_entry("caller", "builtin", "exabot::robot_io::testing::PowerCaller")),
      "power.yaml"));
  ex.start();
  Probe* probe = probe_of(ex);
  auto* caller = dynamic_cast<exabot::robot_io::testing::PowerCaller*>(ex.component("caller"));
  ASSERT_TRUE(probe && caller);
  ASSERT_TRUE(caller->client->wait_for_service(10s));
  EXPECT_EQ(caller->client->service_name(), "/robot_io/set_sensor_power");
  ASSERT_TRUE(eventually([&] { return power_packets(robot, 0).size() == kSensorGroupCount; }, 10000ms))
      << "the six sensor-on packets of start";

  std::size_t from = robot.packets().size();
  auto off = set_power(*caller->client, false);
  ASSERT_NE(off, nullptr) << "no answer";
  EXPECT_TRUE(off->success()) << off->message();
  EXPECT_NE(off->message().find("sensor power off"), std::string::npos) << off->message();
  std::vector<std::pair<int, bool>> expected;
  for (int g = 0; g < kSensorGroupCount; ++g) expected.emplace_back(g, false);
  ASSERT_TRUE(eventually([&] { return power_packets(robot, from).size() >= expected.size(); }, 10000ms));
  EXPECT_EQ(power_packets(robot, from), expected);
  EXPECT_TRUE(eventually([&] { return probe->count_events(Codes::SENSORS_OFF) == 1; }, 10000ms));

  from = robot.packets().size();
  auto on = set_power(*caller->client, true);
  ASSERT_NE(on, nullptr) << "no answer";
  EXPECT_TRUE(on->success()) << on->message();
  for (auto& e : expected) e.second = true;
  ASSERT_TRUE(eventually([&] { return power_packets(robot, from).size() >= expected.size(); }, 10000ms));
  EXPECT_EQ(power_packets(robot, from), expected);
  EXPECT_TRUE(eventually([&] { return probe->count_events(Codes::SENSORS_ON) == 2; }, 10000ms)) << "start, then the call";
  ex.shutdown();
  robot.halt();
  for (int g = 0; g < kSensorGroupCount; ++g) {
    EXPECT_FALSE(robot.emulator().sensor_powered(static_cast<SensorGroup>(g))) << "off again at shutdown, group " << g;
  }
}

// Issue 15 (untrusted bytes): datagrams from another source than the robot were dropped without
// a word. GIVEN robot_io bound to a known local port WHEN a stranger sends it 20 telemetry-sized
// datagrams THEN one LINK_ERROR event reports them with the count and the stranger's endpoint
// (rate limited: not one per datagram), and the robot's own telemetry still gives /odom.
TEST(RobotIoComponentUdp, GivenDatagramsFromAStranger_ThenOneLinkErrorEventCountsAndNamesThem) {
  exabot::testing::claim_domain();
  WireRecorderRobot robot;
  const int local_port = free_udp_port();
  Executor ex(parse_composition(
      composition(robot_io_entry("{robot_address: 127.0.0.1, robot_port: " + std::to_string(robot.port()) +
                                 ", local_port: " + std::to_string(local_port) + "}") +
                  probe_entry()),
      "stranger.yaml"));
  ex.start();
  Probe* probe = probe_of(ex);
  ASSERT_TRUE(eventually([&] { return probe->odom_count() >= 3; }, 10000ms));
  UdpSocket stranger("127.0.0.1", 0);
  const TelemetryBytes t = encode_telemetry(Telemetry{});
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(stranger.send_to(t, UdpEndpoint{0x7F000001, static_cast<std::uint16_t>(local_port)}), IoStatus::ok);
  }
  // The burst may straddle one poll of the link: then a second event follows after the 5 s
  // period with the rest. Either way the last one counts all 20 since the start.
  const auto last_link_error = [&] {
    std::lock_guard<std::mutex> lock(probe->mutex);
    std::string text;
    for (const auto& e : probe->events) {
      if (e.code == Codes::LINK_ERROR) text = e.text;
    }
    return text;
  };
  ASSERT_TRUE(eventually([&] { return last_link_error().find("(20 since start") != std::string::npos; }, 12000ms))
      << last_link_error();
  const std::string text = last_link_error();
  EXPECT_LE(probe->count_events(Codes::LINK_ERROR), 2) << "rate limited: not one event per datagram";
  EXPECT_NE(text.find("datagram(s) from other sources than the robot"), std::string::npos) << text;
  EXPECT_NE(text.find("latest from 127.0.0.1:" + std::to_string(stranger.local_port())), std::string::npos) << text;
  const int odom_before = probe->odom_count();
  EXPECT_TRUE(eventually([&] { return probe->odom_count() > odom_before + 2; }, 5000ms)) << "telemetry still accepted";
  ex.shutdown();
  robot.halt();
}
