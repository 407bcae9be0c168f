// Closed loop over a pseudo-terminal pair (openpty) with the RS232 framing, injected garbage
// bytes in both directions and corrupted CRCs on telemetry frames.
#include <gtest/gtest.h>

#include <pty.h>
#include <unistd.h>

#include <random>

#include "exabot/robot_io/firmware_emulator.hpp"
#include "exabot/robot_io/robot_driver.hpp"
#include "exabot/robot_io/host_link.hpp"
#include "exabot/robot_io/serial_transport.hpp"

using namespace exabot::robot_io;
using namespace std::chrono_literals;

namespace {

// Distance 0.2 m/s for 5 s really covers: the command is rounded to whole pulses per period
// and lifted by the dead band (0.2 m/s = 5.07 pulses -> 6 with the defaults).
double expected_distance_m(const DriveConfig& c, double v_mps, double seconds) {
  const int pulses = apply_dead_band(static_cast<int>(std::lround(v_mps / c.mps_per_pulse_rate())), c);
  return pulses * c.mps_per_pulse_rate() * seconds;
}

struct PtyLoop {
  FirmwareEmulator emu;
  RobotDriver driver;
  std::optional<FramedSerialLink> robot_side;  // pty master: the sensor PIC's UART
  std::optional<FramedSerialLink> host_side;   // pty slave opened by path with termios
  std::mt19937 rng{42};
  long step_index = 0;
  int corrupt_every = 0;  // corrupt the CRC of every n-th telemetry frame (0: never)
  int garbage_every = 0;  // inject random bytes every n PID periods in both directions
  int telemetry_frames = 0, corrupted = 0;
  Clock::time_point t0 = Clock::time_point(100s);

  PtyLoop(EmulatorConfig ec, DriveConfig dc) : emu(std::move(ec)), driver(std::move(dc)) {
    int master = -1, slave = -1;
    char name[128] = {};
    if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    robot_side.emplace(SerialPort::adopt(master), kCommandSize);
    SerialConfig sc;
    sc.device = name;
    sc.baud = 115200;
    host_side.emplace(SerialPort(sc), kTelemetrySize);
    ::close(slave);  // the host keeps its own descriptor on the slave
  }

  Clock::time_point now() const {
    return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(step_index * emu.period_s()));
  }

  void inject_garbage(FramedSerialLink& link) {
    std::array<std::uint8_t, 9> junk{};
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng() & 0xFF);
    junk[0] = kFrameSync;  // make it look like the start of a frame
    std::size_t written = 0;
    link.port().write(junk, written);
  }

  void step(double v, double w) {
    const auto t = now();
    driver.on_cmd_vel(v, w, t);
    if (garbage_every > 0 && step_index % garbage_every == 0) {
      inject_garbage(*host_side);   // towards the robot
      inject_garbage(*robot_side);  // towards the host
    }
    if (step_index % 6 == 0) {
      ASSERT_EQ(host_side->send(driver.tick(t)), IoStatus::ok);
      robot_side->wait_readable(100);
      robot_side->poll([&](std::span<const std::uint8_t> p) { emu.on_command(p); });
    }
    if (emu.step()) {
      const TelemetryBytes tb = emu.telemetry();
      std::array<std::uint8_t, kMaxFrameSize> frame{};
      const std::size_t n = encode_frame(tb, frame);
      ++telemetry_frames;
      if (corrupt_every > 0 && telemetry_frames % corrupt_every == 0) {
        frame[n - 1] ^= 0x5A;
        ++corrupted;
      }
      std::size_t written = 0;
      ASSERT_EQ(robot_side->port().write(std::span<const std::uint8_t>(frame.data(), n), written), IoStatus::ok);
      host_side->wait_readable(100);
      host_side->poll([&](std::span<const std::uint8_t> p) { driver.on_telemetry(p, now()); });
    }
    ++step_index;
  }

  void run(double seconds, double v, double w) {
    const long steps = std::lround(seconds / emu.period_s());
    for (long i = 0; i < steps && !::testing::Test::HasFatalFailure(); ++i) step(v, w);
  }
};

EmulatorConfig counter_emulator() {
  EmulatorConfig ec;
  ec.drive.encoder_meaning = EncoderMeaning::wrapping_counter;
  // A mod-256 counter survives lost packets only while < 128 pulses separate two accepted ones:
  // at 20 Hz and 6 pulses/period that is 37 pulses per packet, three losses in a row tolerated.
  ec.telemetry_period_s = 0.05;
  return ec;
}
DriveConfig counter_driver() {
  DriveConfig dc;
  dc.encoder_meaning = EncoderMeaning::wrapping_counter;
  return dc;
}

}  // namespace

TEST(ClosedLoopSerial, GivenCleanPty_WhenDriving02MpsFor5s_ThenOdometryWithin2PercentOfTruth) {
  PtyLoop loop{EmulatorConfig{}, DriveConfig{}};
  loop.run(5.0, 0.2, 0.0);
  loop.run(1.0, 0.0, 0.0);
  const double truth = loop.emu.true_pose().distance_m;
  EXPECT_NEAR(truth, expected_distance_m(loop.driver.config(), 0.2, 5.0), 0.05);
  EXPECT_NEAR(loop.driver.odometry().distance_m, truth, 0.02 * truth);
  EXPECT_EQ(loop.host_side->deframer().counters().rejected(), 0u);
  EXPECT_EQ(loop.robot_side->deframer().counters().rejected(), 0u);
}

TEST(ClosedLoopSerial, GivenGarbageAndCorruptCrcs_WhenDrivingWithWrappingCounter_ThenFramesDroppedOdometryStillWithin2Percent) {
  // With a wrapping counter a lost telemetry frame costs no distance (the next one carries the
  // count), so the loop tolerates the corruption.
  PtyLoop loop{counter_emulator(), counter_driver()};
  loop.corrupt_every = 5;
  loop.garbage_every = 17;
  loop.run(5.0, 0.2, 0.0);
  loop.run(1.0, 0.0, 0.0);
  const double truth = loop.emu.true_pose().distance_m;
  const auto& host = loop.host_side->deframer().counters();
  const auto& robot = loop.robot_side->deframer().counters();
  EXPECT_NEAR(truth, expected_distance_m(loop.driver.config(), 0.2, 5.0), 0.05);
  EXPECT_NEAR(loop.driver.odometry().distance_m, truth, 0.02 * truth);
  EXPECT_GE(host[DecodeStatus::bad_crc], static_cast<std::uint64_t>(loop.corrupted));
  EXPECT_GT(host[DecodeStatus::bad_sync], 0u);
  EXPECT_GT(robot[DecodeStatus::bad_sync] + robot[DecodeStatus::bad_length_field] + robot[DecodeStatus::bad_crc], 0u);
  // Every uncorrupted telemetry frame got through despite the garbage.
  EXPECT_GE(host.by_status[0], static_cast<std::uint64_t>(loop.telemetry_frames - loop.corrupted));
  EXPECT_EQ(loop.driver.telemetry_counters().rejected(), 0u);  // CRC-checked payloads are well-formed
}

TEST(ClosedLoopSerial, GivenCorruptCrcsWithDeltaEncoders_WhenDriving_ThenDroppedFramesLoseDistance) {
  // The documented weakness of the default "delta since last packet" meaning on a lossy link.
  PtyLoop loop{EmulatorConfig{}, DriveConfig{}};
  loop.corrupt_every = 5;
  loop.run(5.0, 0.2, 0.0);
  loop.run(1.0, 0.0, 0.0);
  const double truth = loop.emu.true_pose().distance_m;
  EXPECT_LT(loop.driver.odometry().distance_m, 0.9 * truth);
}

TEST(SerialTransport, GivenBadSettings_WhenOpened_ThenTransportErrorNamesSetting) {
  SerialConfig c;
  c.device = "/nonexistent/ttyXYZ";
  EXPECT_THROW(SerialPort{c}, TransportError);
  c.baud = 12345;
  try {
    c.validate();
    ADD_FAILURE();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("baud"), std::string::npos);
  }
  c.baud = 9600;
  c.stop_bits = 3;
  EXPECT_THROW(c.validate(), TransportError);
  EXPECT_EQ(parse_parity("even"), Parity::even);
  EXPECT_THROW(parse_parity("mark"), TransportError);
  EXPECT_EQ(parse_flow_control("rts_cts"), FlowControl::rts_cts);
  EXPECT_THROW(parse_flow_control("dtr"), TransportError);
}

TEST(SerialTransport, GivenPtyWith8N2AndEvenParity_WhenConfigured_ThenBytesPassUnchanged) {
  int master = -1, slave = -1;
  char name[128] = {};
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  SerialConfig c;
  c.device = name;
  c.baud = 9600;
  c.stop_bits = 2;
  c.parity = Parity::even;
  SerialPort host(c);
  SerialPort robot = SerialPort::adopt(master);
  ::close(slave);
  const std::array<std::uint8_t, 5> bytes = {0x00, 0xA5, 0x11, 0x13, 0xFF};  // includes XON/XOFF codes
  std::size_t written = 0;
  ASSERT_EQ(host.write(bytes, written), IoStatus::ok);
  ASSERT_TRUE(robot.wait_readable(500));
  std::array<std::uint8_t, 16> got{};
  std::size_t n = 0;
  ASSERT_EQ(robot.read(got, n), IoStatus::ok);
  ASSERT_EQ(n, bytes.size());
  EXPECT_TRUE(std::equal(bytes.begin(), bytes.end(), got.begin()));
}

TEST(HostLink, GivenSerialAndUdpConfigs_WhenOpenedByFactory_ThenCommandsAndTelemetryFlowBothWays) {
  // Serial: pty pair, the emulator side on the master.
  int master = -1, slave = -1;
  char name[128] = {};
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  FramedSerialLink robot(SerialPort::adopt(master), kCommandSize);
  HostLinkConfig sc;
  sc.kind = parse_link_kind("serial");
  sc.serial.device = name;
  auto serial = open_host_link(sc);
  ::close(slave);
  ASSERT_EQ(serial->send(encode_both_motors(3, -3, NegativeSpeedEncoding::twos_complement)), IoStatus::ok);
  ASSERT_TRUE(robot.wait_readable(500));
  int commands = 0;
  robot.poll([&](std::span<const std::uint8_t> p) { commands += p[0] == 0x03 && p[1] == 3 ? 1 : 0; });
  EXPECT_EQ(commands, 1);
  ASSERT_EQ(robot.send(encode_telemetry(Telemetry{})), IoStatus::ok);
  ASSERT_TRUE(serial->wait_readable(500));
  std::size_t got = 0;
  EXPECT_EQ(serial->poll_each([&](std::span<const std::uint8_t> p) { got = p.size(); }), 1);
  EXPECT_EQ(got, kTelemetrySize);

  // UDP: loopback, the robot answers the sender.
  UdpSocket robot_udp("127.0.0.1", 0);
  HostLinkConfig uc;
  uc.udp = UdpLinkConfig{"127.0.0.1", robot_udp.local_port(), "127.0.0.1", 0};
  auto udp = open_host_link(uc);
  ASSERT_EQ(udp->send(encode_both_motors(0, 0, NegativeSpeedEncoding::twos_complement)), IoStatus::ok);
  ASSERT_TRUE(robot_udp.wait_readable(500));
  std::array<std::uint8_t, 16> buf{};
  std::size_t n = 0;
  UdpEndpoint sender;
  ASSERT_EQ(robot_udp.receive(buf, n, sender), IoStatus::ok);
  ASSERT_EQ(robot_udp.send_to(encode_telemetry(Telemetry{}), sender), IoStatus::ok);
  ASSERT_TRUE(udp->wait_readable(500));
  got = 0;
  EXPECT_EQ(udp->poll_each([&](std::span<const std::uint8_t> p) { got = p.size(); }), 1);
  EXPECT_EQ(got, kTelemetrySize);
  EXPECT_THROW(parse_link_kind("can"), TransportError);
}
