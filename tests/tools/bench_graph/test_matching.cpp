// The core of exabot_bench_graph: the packet a command gives (against robot_io's own
// RobotDriver) and the matching of frames to datagrams (every outcome, built in code).
#include <gtest/gtest.h>

#include <chrono>

#include "exabot/bench_graph/matching.hpp"
#include "exabot/robot_io/robot_driver.hpp"

using namespace exabot;
using namespace exabot::bench_graph;

namespace {

robot_io::DriveConfig fast_drive() {
  robot_io::DriveConfig c;
  c.dead_band_pulses = 1;
  c.dead_band_mode = robot_io::DeadBandMode::minimum;
  c.max_linear_accel_mps2 = 50.0;
  c.max_angular_accel_radps2 = 500.0;
  c.max_angular_radps = 20.0;
  return c;
}

// A distinct packet per number (right wheel n pulses, left 0).
Packet packet(int n) { return robot_io::encode_both_motors(n, 0, robot_io::NegativeSpeedEncoding::twos_complement); }

constexpr std::int64_t kMs = 1000000;

}  // namespace

TEST(ExpectedPacket, GivenACommandThenItIsThePacketRobotDriverSendsOnceTheLimiterReachedIt) {
  for (const robot_io::DriveConfig& config : {robot_io::DriveConfig{}, fast_drive()}) {
    for (double v : {0.0, 0.1, 0.3, -0.2, 0.9}) {
      for (double w : {0.0, 0.4, -1.3, 2.5, -25.0}) {
        // GIVEN robot_io's driver with telemetry, holding the command for long enough
        robot_io::RobotDriver driver(config);
        auto t = robot_io::Clock::now();
        const robot_io::TelemetryBytes telemetry = robot_io::encode_telemetry(robot_io::Telemetry{});
        driver.on_telemetry(telemetry, t);
        driver.on_cmd_vel(v, w, t);
        robot_io::CommandBytes sent{};
        for (int k = 0; k < 200; ++k) {  // 2 s of 10 ms ticks: the default limiter has arrived too
          t += std::chrono::milliseconds(10);
          driver.on_telemetry(telemetry, t);
          driver.on_cmd_vel(v, w, t);
          sent = driver.tick(t);
        }
        // THEN the expected packet is what it sends
        EXPECT_EQ(expected_packet(v, w, config), sent) << "v " << v << " w " << w;
      }
    }
  }
  // ... and commands a whole pulse apart give different packets (the method needs it).
  EXPECT_NE(expected_packet(0.2, 0.5, fast_drive()), expected_packet(0.2, -0.5, fast_drive()));
}

TEST(MatchFrames, GivenEachFramesPacketOnTheWireAfterItsStampThenEachIsMatchedToTheFirstSuchDatagram) {
  // GIVEN frames every 33 ms commanding 1, 2, 3 and datagrams every 10 ms carrying them later
  const std::vector<ProcessedFrame> frames{{100 * kMs, packet(1)}, {133 * kMs, packet(2)}, {166 * kMs, packet(3)}};
  std::vector<Datagram> wire;
  for (int t = 90; t <= 250; t += 10) {
    const int n = t < 110 ? 0 : t < 150 ? 1 : t < 180 ? 2 : 3;
    wire.push_back({t * kMs, packet(n)});
  }
  // WHEN matched
  const auto m = match_frames(frames, wire);
  // THEN each latency runs from the stamp to the first datagram of its run
  ASSERT_EQ(m.size(), 3u);
  for (const auto& x : m) EXPECT_EQ(x.outcome, Outcome::kMatched);
  EXPECT_DOUBLE_EQ(m[0].latency_ms, 10.0);
  EXPECT_DOUBLE_EQ(m[1].latency_ms, 17.0);
  EXPECT_DOUBLE_EQ(m[2].latency_ms, 14.0);
  EXPECT_EQ(m[2].datagram_ns, 180 * kMs);
}

TEST(MatchFrames, GivenAPacketOnTheWireBeforeTheStampThenItIsNotTheFramesDatagram) {
  // GIVEN packet 1 sent before the frame (an older command), then 0, then 1 again after it
  const std::vector<ProcessedFrame> frames{{100 * kMs, packet(1)}};
  const std::vector<Datagram> wire{{80 * kMs, packet(1)}, {90 * kMs, packet(0)}, {110 * kMs, packet(0)},
                                   {120 * kMs, packet(1)}};
  const auto m = match_frames(frames, wire);
  EXPECT_EQ(m[0].outcome, Outcome::kMatched);
  EXPECT_EQ(m[0].datagram_ns, 120 * kMs);
}

TEST(MatchFrames, GivenTheSamePacketAsTheFrameBeforeThenTheFrameIsUnchangedAndNotTimed) {
  const std::vector<ProcessedFrame> frames{{100 * kMs, packet(1)}, {133 * kMs, packet(1)}};
  const std::vector<Datagram> wire{{90 * kMs, packet(0)}, {110 * kMs, packet(1)}, {140 * kMs, packet(1)}};
  const auto m = match_frames(frames, wire);
  EXPECT_EQ(m[0].outcome, Outcome::kMatched);
  EXPECT_EQ(m[1].outcome, Outcome::kUnchanged);
  // The first frame too, when its packet is already on the wire at its stamp.
  EXPECT_EQ(match_frames({{120 * kMs, packet(1)}}, wire)[0].outcome, Outcome::kUnchanged);
}

TEST(MatchFrames, GivenTheNextFramesPacketFirstThenTheFrameWasSupersededAndALaterCopyIsNotTakenForIt) {
  // GIVEN frame 2's command replaced frame 1's before a tick; frame 1's packet reappears later
  // (frame 3 commands it again)
  const std::vector<ProcessedFrame> frames{
      {100 * kMs, packet(1)}, {110 * kMs, packet(2)}, {143 * kMs, packet(1)}};
  const std::vector<Datagram> wire{{90 * kMs, packet(0)}, {120 * kMs, packet(2)}, {150 * kMs, packet(1)}};
  const auto m = match_frames(frames, wire);
  EXPECT_EQ(m[0].outcome, Outcome::kSuperseded);
  EXPECT_EQ(m[1].outcome, Outcome::kMatched);
  EXPECT_EQ(m[2].outcome, Outcome::kMatched);
  EXPECT_EQ(m[2].datagram_ns, 150 * kMs);
}

TEST(MatchFrames, GivenNoDatagramWithThePacketWithinTheLimitThenTheFrameIsUnmatched) {
  const std::vector<ProcessedFrame> frames{{100 * kMs, packet(1)}};
  EXPECT_EQ(match_frames(frames, {{90 * kMs, packet(0)}})[0].outcome, Outcome::kUnmatched);
  EXPECT_EQ(match_frames(frames, {{90 * kMs, packet(0)}, {1200 * kMs, packet(1)}})[0].outcome, Outcome::kUnmatched);
  EXPECT_EQ(match_frames(frames, {{90 * kMs, packet(0)}, {1200 * kMs, packet(1)}}, MatchOptions{2000.0})[0].outcome,
            Outcome::kMatched);
}

TEST(MatchFrames, GivenCommandTimesThenOnlyADatagramWhileRobotIoHeldTheCommandIsTheFrames) {
  // GIVEN (as seen at 20 Hz ticks) frame A's command (packet 6) left cmd_mux at 470 ms and
  // frame B's (packet 4) at 475 ms, before the tick at 478 ms; packet 4 was already on the
  // wire; frame C (packet 6 again) left cmd_mux at 570 ms and went out at 578 ms
  const std::vector<ProcessedFrame> frames{{395 * kMs, packet(6), 470 * kMs},
                                           {429 * kMs, packet(4), 475 * kMs},
                                           {528 * kMs, packet(6), 570 * kMs}};
  const std::vector<Datagram> wire{{378 * kMs, packet(4)}, {428 * kMs, packet(4)}, {478 * kMs, packet(4)},
                                   {528 * kMs, packet(4)}, {578 * kMs, packet(6)}};
  // WHEN matched
  const auto m = match_frames(frames, wire);
  // THEN A was superseded (never sent), B changed nothing visible, and C owns the 578 ms datagram
  // (not A 183 ms late, which shifts every later frame by a whole cycle)
  EXPECT_EQ(m[0].outcome, Outcome::kSuperseded);
  EXPECT_EQ(m[1].outcome, Outcome::kUnchanged);
  ASSERT_EQ(m[2].outcome, Outcome::kMatched);
  EXPECT_EQ(m[2].datagram_ns, 578 * kMs);
}

TEST(MatchFrames, GivenAnEarlierCommandsDatagramAfterTheStampThenItIsNotTakenForTheFrame) {
  // GIVEN packet 1 of an older command arriving at 110 ms, after the frame's stamp but before
  // the frame's own command (packet 1 too) left cmd_mux at 130 ms; packet 0 between them
  const std::vector<ProcessedFrame> frames{{100 * kMs, packet(1), 130 * kMs}};
  const std::vector<Datagram> wire{{90 * kMs, packet(0)}, {110 * kMs, packet(1)}, {120 * kMs, packet(0)},
                                   {140 * kMs, packet(1)}};
  const auto m = match_frames(frames, wire);
  ASSERT_EQ(m[0].outcome, Outcome::kMatched);
  EXPECT_EQ(m[0].datagram_ns, 140 * kMs);
}

TEST(Percentiles, GivenValuesThenNearestRankPercentilesAndEmptyGivesZero) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  const Percentiles p = percentiles(v);
  EXPECT_EQ(p.count, 100u);
  EXPECT_EQ(p.p50, 50);
  EXPECT_EQ(p.p90, 90);
  EXPECT_EQ(p.p99, 99);
  EXPECT_EQ(p.max, 100);
  EXPECT_DOUBLE_EQ(p.mean, 50.5);
  EXPECT_EQ(percentiles({}).count, 0u);
}
