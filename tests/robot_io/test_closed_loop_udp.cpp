// Closed loop over real UDP sockets on loopback: RobotDriver <-> FirmwareEmulator.
// Lock-step on simulated time (no 5 s of wall time): each PID period the emulator steps; the
// driver ticks at ~20 Hz; every datagram really travels through the kernel.
#include <gtest/gtest.h>

#include <csignal>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "exabot/robot_io/firmware_ports.hpp"
#include "exabot/robot_io/robot_driver.hpp"
#include "exabot/robot_io/udp_transport.hpp"

using namespace exabot::robot_io;
using namespace std::chrono_literals;

namespace {

// Distance 0.2 m/s for 5 s really covers: the command is rounded to whole pulses per period
// and lifted by the dead band (0.2 m/s = 5.07 pulses -> 6 with the defaults).
double expected_distance_m(const DriveConfig& c, double v_mps, double seconds) {
  const int pulses = apply_dead_band(static_cast<int>(std::lround(v_mps / c.mps_per_pulse_rate())), c);
  return pulses * c.mps_per_pulse_rate() * seconds;
}

struct UdpLoop {
  FirmwareEmulator emu;
  UdpFirmwarePort robot_port{"127.0.0.1", 0};
  UdpRobotLink link;
  RobotDriver driver;
  Clock::time_point t0 = Clock::time_point(100s);
  long step_index = 0;
  int tick_every = 6;  // PID periods between driver ticks (48.6 ms, ~20 Hz)
  int last_right_target = 0;

  explicit UdpLoop(EmulatorConfig ec = {}, DriveConfig dc = {})
      : emu(std::move(ec)),
        link(UdpLinkConfig{"127.0.0.1", robot_port.port(), "127.0.0.1", 0}),
        driver(std::move(dc)) {}

  Clock::time_point now() const {
    return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(step_index * emu.period_s()));
  }

  // One PID period. cmd: publish this twist now (nullptr: publish nothing).
  void step(const std::pair<double, double>* cmd) {
    const auto t = now();
    if (cmd != nullptr) driver.on_cmd_vel(cmd->first, cmd->second, t);
    if (step_index % tick_every == 0) {
      ASSERT_EQ(link.send(driver.tick(t)), IoStatus::ok);
      ASSERT_TRUE(robot_port.wait_readable(200));
      robot_port.poll(emu);
    }
    if (emu.step()) {
      if (robot_port.send(emu.telemetry())) {
        ASSERT_TRUE(link.wait_readable(200));
        std::array<std::uint8_t, 64> buf{};
        std::size_t n = 0;
        while (link.receive(buf, n) == IoStatus::ok) {
          driver.on_telemetry(std::span<const std::uint8_t>(buf.data(), n), now());
        }
      }
    }
    ++step_index;
  }

  void run(double seconds, std::optional<std::pair<double, double>> cmd) {
    const long steps = std::lround(seconds / emu.period_s());
    for (long i = 0; i < steps && !::testing::Test::HasFatalFailure(); ++i) step(cmd ? &*cmd : nullptr);
  }
};

}  // namespace

TEST(ClosedLoopUdp, GivenNoOdometryError_WhenDriving02MpsFor5s_ThenOdometryWithin2PercentOfTruth) {
  UdpLoop loop;
  loop.run(5.0, std::pair{0.2, 0.0});
  loop.run(1.0, std::pair{0.0, 0.0});  // stop and let the last packets arrive
  const double truth = loop.emu.true_pose().distance_m;
  const double odom = loop.driver.odometry().distance_m;
  RecordProperty("true_distance_m", std::to_string(truth));
  RecordProperty("odom_distance_m", std::to_string(odom));
  EXPECT_NEAR(truth, expected_distance_m(loop.driver.config(), 0.2, 5.0), 0.05);
  EXPECT_NEAR(odom, truth, 0.02 * truth);
  EXPECT_NEAR(loop.driver.odometry().x_m, loop.emu.true_pose().x_m, 0.02 * truth);
  EXPECT_NEAR(loop.driver.odometry().y_m, 0.0, 0.01);
  EXPECT_EQ(loop.emu.command_counters().rejected(), 0u);
  EXPECT_EQ(loop.driver.telemetry_counters().rejected(), 0u);
  EXPECT_GT(loop.driver.odometry().covariance[0], 0.0);
}

TEST(ClosedLoopUdp, GivenUnequalWheels_WhenDrivingStraight_ThenOdometryDivergesFromTruth) {
  // The same loop must be able to fail: with a 3 % larger right wheel the encoders no longer
  // tell the true path.
  EmulatorConfig ec;
  ec.errors.right_wheel_scale = 1.03;
  UdpLoop loop(ec);
  loop.run(5.0, std::pair{0.2, 0.0});
  loop.run(1.0, std::pair{0.0, 0.0});
  const double dx = loop.driver.odometry().x_m - loop.emu.true_pose().x_m;
  const double dy = loop.driver.odometry().y_m - loop.emu.true_pose().y_m;
  EXPECT_GT(std::hypot(dx, dy), 0.02 * loop.emu.true_pose().distance_m);
}

TEST(ClosedLoopUdp, GivenCommandsStop_WhenTimeoutPasses_ThenZeroSpeedPacketsReachTheRobot) {
  UdpLoop loop;
  loop.run(2.0, std::pair{0.3, 0.0});
  ASSERT_GT(loop.emu.motor(0).target(), 0);
  const double stop_at = loop.emu.sim_time_s();
  double zero_at = -1;
  for (int i = 0; i < 200 && zero_at < 0; ++i) {
    loop.step(nullptr);
    if (loop.emu.motor(0).target() == 0 && loop.emu.motor(1).target() == 0) zero_at = loop.emu.sim_time_s();
  }
  ASSERT_GE(zero_at, 0) << "robot never received a zero-speed packet";
  RecordProperty("zero_speed_after_s", std::to_string(zero_at - stop_at));
  // cmd_timeout_ms plus one driver tick period (48.6 ms).
  EXPECT_LE(zero_at - stop_at, loop.driver.config().cmd_timeout_ms / 1000.0 + 0.0486 + 0.0081);
  DriverEvent e;
  ASSERT_TRUE(loop.driver.pop_event(e));
  EXPECT_EQ(e.kind, DriverEventKind::cmd_timeout);
  loop.run(1.0, std::nullopt);
  EXPECT_NEAR(loop.emu.motor(0).speed(), 0.0, 0.5);  // firmware brakes to rest
  EXPECT_FALSE(loop.driver.pop_event(e));  // reported once, not per packet
}

// Issue 15: telemetry from any port of the robot's address was accepted. Now only the robot's
// endpoint is, unless accept_any_source_port; the rest is counted and its source kept.
TEST(ClosedLoopUdp, GivenForeignSenders_WhenDatagramsArrive_ThenOnlyTheRobotEndpointIsAccepted) {
  UdpSocket robot("127.0.0.2", 0);
  UdpLinkConfig config{"127.0.0.2", robot.local_port(), "127.0.0.1", 0};
  UdpRobotLink link(config);
  const UdpEndpoint to{0x7F000001, link.local_port()};
  const TelemetryBytes t = encode_telemetry(Telemetry{});
  std::array<std::uint8_t, 64> buf{};
  std::size_t n = 0;
  // another host
  UdpSocket stranger("127.0.0.1", 0);
  ASSERT_EQ(stranger.send_to(t, to), IoStatus::ok);
  ASSERT_TRUE(link.wait_readable(500));
  EXPECT_EQ(link.receive(buf, n), IoStatus::rejected_source);
  EXPECT_EQ(link.rejected_source_count(), 1u);
  EXPECT_EQ(link.last_rejected_source(), (UdpEndpoint{0x7F000001, stranger.local_port()}));
  // the robot's address, another port
  UdpSocket other_port("127.0.0.2", 0);
  ASSERT_EQ(other_port.send_to(t, to), IoStatus::ok);
  ASSERT_TRUE(link.wait_readable(500));
  EXPECT_EQ(link.receive(buf, n), IoStatus::rejected_source);
  EXPECT_EQ(link.rejected_source_count(), 2u);
  EXPECT_EQ(link.last_rejected_source().port, other_port.local_port());
  // the robot's endpoint
  ASSERT_EQ(robot.send_to(t, to), IoStatus::ok);
  ASSERT_TRUE(link.wait_readable(500));
  EXPECT_EQ(link.receive(buf, n), IoStatus::ok);
  EXPECT_EQ(n, kTelemetrySize);
  // with accept_any_source_port the other port of the robot's address is accepted too
  config.accept_any_source_port = true;
  UdpRobotLink relaxed(config);
  ASSERT_EQ(other_port.send_to(t, UdpEndpoint{0x7F000001, relaxed.local_port()}), IoStatus::ok);
  ASSERT_TRUE(relaxed.wait_readable(500));
  EXPECT_EQ(relaxed.receive(buf, n), IoStatus::ok);
  EXPECT_EQ(relaxed.rejected_source_count(), 0u);
}

TEST(UdpTransport, GivenBadAddresses_WhenConfigured_ThenTransportErrorNamesField) {
  EXPECT_THROW(UdpRobotLink(UdpLinkConfig{"not-an-ip", 7654, "0.0.0.0", 0}), TransportError);
  EXPECT_THROW(UdpRobotLink(UdpLinkConfig{"127.0.0.1", 0, "0.0.0.0", 0}), TransportError);
  try {
    UdpLinkConfig{"127.0.0.1", 70000, "0.0.0.0", 0}.validate();
    ADD_FAILURE();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("robot_port"), std::string::npos);
  }
}

namespace {

// The simulated robot in a child process (so it can really be killed), real time.
pid_t spawn_robot(std::uint16_t port) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    try {
      FirmwareEmulator emu{EmulatorConfig{}};
      UdpFirmwarePort robot("127.0.0.1", port);
      std::atomic<bool> stop{false};
      run_firmware(emu, robot, stop, 1.0, 20.0);
    } catch (...) {
      ::_exit(2);
    }
    ::_exit(0);
  }
  return pid;
}

// Runs the host side in real time for `seconds` at ~20 Hz, publishing a forward command.
void host_run(RobotDriver& driver, UdpRobotLink& link, double seconds) {
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  auto next_tick = Clock::now();
  while (Clock::now() < end) {
    const auto now = Clock::now();
    if (now >= next_tick) {
      driver.on_cmd_vel(0.2, 0.0, now);
      link.send(driver.tick(now));
      next_tick += 50ms;
    }
    if (link.wait_readable(10)) {
      std::array<std::uint8_t, 64> buf{};
      std::size_t n = 0;
      while (link.receive(buf, n) == IoStatus::ok) driver.on_telemetry(std::span<const std::uint8_t>(buf.data(), n), Clock::now());
    }
  }
}

std::vector<DriverEventKind> drain(RobotDriver& d) {
  std::vector<DriverEventKind> out;
  DriverEvent e;
  while (d.pop_event(e)) out.push_back(e.kind);
  return out;
}

}  // namespace

TEST(ClosedLoopUdp, GivenSimulatorKilledAndRestarted_WhenRunning_ThenLossReportedOnceAndRecovered) {
  std::uint16_t port = 0;
  {
    UdpSocket probe("127.0.0.1", 0);  // find a free port, then release it for the child
    port = probe.local_port();
  }
  pid_t robot = spawn_robot(port);
  ASSERT_GT(robot, 0);
  RobotDriver driver{DriveConfig{}};
  UdpRobotLink link(UdpLinkConfig{"127.0.0.1", port, "127.0.0.1", 0});
  host_run(driver, link, 0.8);
  EXPECT_FALSE(driver.telemetry_lost());
  EXPECT_GT(driver.odometry().updates, 3u);
  EXPECT_GT(driver.last_wheel_speeds().right_pulses, 0);
  drain(driver);

  ::kill(robot, SIGKILL);
  ::waitpid(robot, nullptr, 0);
  host_run(driver, link, 0.9);
  EXPECT_TRUE(driver.telemetry_lost());
  EXPECT_EQ(driver.last_wheel_speeds(), WheelSpeeds{});  // stopped, still running
  EXPECT_EQ(drain(driver), std::vector<DriverEventKind>{DriverEventKind::telemetry_lost});

  robot = spawn_robot(port);
  ASSERT_GT(robot, 0);
  host_run(driver, link, 0.8);
  EXPECT_FALSE(driver.telemetry_lost());
  EXPECT_GT(driver.last_wheel_speeds().right_pulses, 0);
  EXPECT_EQ(drain(driver), std::vector<DriverEventKind>{DriverEventKind::telemetry_recovered});
  ::kill(robot, SIGKILL);
  ::waitpid(robot, nullptr, 0);
}
