#pragma once
// Which UDP datagram carried which camera frame's command (middleware-free).
//
// The ExaBot's 4-byte motor command carries no stamp, so a frame is recognised by the command it
// causes: the tool knows, for every frame the primitive processed, the exact packet its command
// gives (expected_packet(): robot_io's clamp, kinematics, rounding and dead band with the same
// DriveConfig) and looks for the first datagram after the frame's stamp that carries it. The
// frame sets are made so that consecutive frames command different packets (tools/bench_graph/
// README.md, "Method"); a frame whose packet equals the one before cannot be seen on the wire and
// is reported as `unchanged`, not timed.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "exabot/robot_io/drive_config.hpp"
#include "exabot/robot_io/protocol.hpp"

namespace exabot::bench_graph {

using Packet = robot_io::CommandBytes;

// One datagram robot_io sent, as the robot received it.
struct Datagram {
  std::int64_t arrival_ns = 0;  // system time (CLOCK_REALTIME) of its arrival at the robot's socket
  Packet bytes{};
};

// One frame the primitive produced a command for, in stamp order.
struct ProcessedFrame {
  std::int64_t stamp_ns = 0;  // header.stamp: system time set by image_source at publication
  Packet expected{};          // the packet robot_io sends once it holds this frame's command
  // When its command left cmd_mux (system time; the probe's receipt of /cmd_vel, which robot_io
  // receives at the same moment up to a thread hop); 0 = not seen.
  std::int64_t command_ns = 0;
};

enum class Outcome {
  kMatched,     // a datagram with the frame's packet arrived while robot_io held its command
  kUnchanged,   // its packet was already on the wire, or equals the previous frame's: not visible
  kSuperseded,  // robot_io got the next frame's command before it sent this one
  kUnmatched,   // no datagram with its packet within the search limit (or before the record ends)
};
const char* to_string(Outcome outcome);

struct FrameMatch {
  Outcome outcome = Outcome::kUnmatched;
  std::int64_t datagram_ns = 0;  // arrival of the matched datagram (kMatched)
  double latency_ms = 0.0;       // datagram_ns - stamp_ns (kMatched)
};

struct MatchOptions {
  double search_limit_ms = 1000.0;  // no datagram later than this after the stamp is a frame's
  // How much later than the probe robot_io may get a /cmd_vel (both are its subscribers; which
  // runs first is up to the executor threads). Far below the 33 ms between two commands.
  double handover_slack_ms = 5.0;
};

// The 0x03 packet robot_io's RobotDriver sends for a command (linear m/s, angular rad/s) once
// its acceleration limiter has reached it: clamped to the speed limits, wheel rates rounded,
// scaled into max_wheel_pulses, dead band, wheel signs.
Packet expected_packet(double linear_mps, double angular_radps, const robot_io::DriveConfig& config);

// Matches every frame to the datagrams (both in time order). Only the first datagram of each run
// of equal datagrams counts: it is where a new command reached the wire. Frame i's datagram is
// the first run start carrying its packet after its stamp and while robot_io held its command:
// after the command left cmd_mux, and before the next frame with another packet had its command
// leave cmd_mux (each +- handover_slack_ms), and never before a run start used by an earlier
// frame. Without command times, the next frame's packet appearing after that frame's stamp ends
// the search. A frame whose packet equals the previous frame's, or was on the wire when its
// window opened and stayed there, is kUnchanged; a window closed by the next command is
// kSuperseded; nothing within search_limit_ms is kUnmatched. One FrameMatch per frame.
std::vector<FrameMatch> match_frames(const std::vector<ProcessedFrame>& frames, const std::vector<Datagram>& datagrams,
                                     const MatchOptions& options = {});

// p50 / p90 / p99 / max / mean of a sample (nearest rank); all 0 with count 0 when empty.
struct Percentiles {
  std::size_t count = 0;
  double p50 = 0, p90 = 0, p99 = 0, max = 0, mean = 0;
};
Percentiles percentiles(const std::vector<double>& values);

}  // namespace exabot::bench_graph
