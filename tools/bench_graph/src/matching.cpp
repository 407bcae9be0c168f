#include "exabot/bench_graph/matching.hpp"

#include <algorithm>
#include <numeric>

#include "exabot/bench_transport/latency_stats.hpp"
#include "exabot/robot_io/kinematics.hpp"

namespace exabot::bench_graph {

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::kMatched: return "matched";
    case Outcome::kUnchanged: return "unchanged";
    case Outcome::kSuperseded: return "superseded";
    case Outcome::kUnmatched: return "unmatched";
  }
  return "unmatched";
}

Packet expected_packet(double linear_mps, double angular_radps, const robot_io::DriveConfig& config) {
  // RobotDriver::tick: TwistLimiter clamps to the speed limits and, once the acceleration limit
  // has let it reach the target, outputs the target itself; then rates, rounding, dead band.
  const double v = std::clamp(linear_mps, -config.max_linear_mps, config.max_linear_mps);
  const double w = std::clamp(angular_radps, -config.max_angular_radps, config.max_angular_radps);
  const robot_io::WheelSpeeds s =
      robot_io::quantize_wheel_rates(robot_io::twist_to_wheel_rates(v, w, config), config);
  return robot_io::encode_wheel_speeds(s, config);
}

std::vector<FrameMatch> match_frames(const std::vector<ProcessedFrame>& frames, const std::vector<Datagram>& datagrams,
                                     const MatchOptions& options) {
  // The first datagram of each run of equal packets: where a new command reached the wire.
  std::vector<const Datagram*> starts;
  for (std::size_t k = 0; k < datagrams.size(); ++k) {
    if (k == 0 || datagrams[k].bytes != datagrams[k - 1].bytes) starts.push_back(&datagrams[k]);
  }
  // The packet on the wire at time t: that of the last datagram that arrived by then.
  const auto wire_at = [&](std::int64_t t) -> const Packet* {
    const auto it = std::upper_bound(datagrams.begin(), datagrams.end(), t,
                                     [](std::int64_t x, const Datagram& d) { return x < d.arrival_ns; });
    return it == datagrams.begin() ? nullptr : &std::prev(it)->bytes;
  };
  const auto limit_ns = static_cast<std::int64_t>(options.search_limit_ms * 1e6);
  const auto slack_ns = static_cast<std::int64_t>(options.handover_slack_ms * 1e6);
  std::vector<FrameMatch> out(frames.size());
  std::size_t cursor = 0;  // run starts before it belong to earlier frames
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const ProcessedFrame& f = frames[i];
    if (i > 0 && f.expected == frames[i - 1].expected) {
      out[i].outcome = Outcome::kUnchanged;
      continue;
    }
    const ProcessedFrame* next = nullptr;  // the next frame that commands another packet
    for (std::size_t j = i + 1; j < frames.size(); ++j) {
      if (frames[j].expected != f.expected) {
        next = &frames[j];
        break;
      }
    }
    // The window in which robot_io held this frame's command.
    std::int64_t begin = f.stamp_ns;
    if (f.command_ns != 0) begin = std::max(begin, f.command_ns - slack_ns);
    std::int64_t end = f.stamp_ns + limit_ns;
    const bool bounded = next != nullptr && next->command_ns != 0;
    bool closed_by_next = false;
    if (bounded && next->command_ns + slack_ns < end) {
      end = next->command_ns + slack_ns;
      closed_by_next = true;
    }
    bool found = false;
    for (std::size_t r = cursor; r < starts.size(); ++r) {
      const Datagram& d = *starts[r];
      if (d.arrival_ns <= begin) continue;
      if (d.arrival_ns > end) break;
      if (d.bytes == f.expected) {
        out[i] = FrameMatch{Outcome::kMatched, d.arrival_ns, static_cast<double>(d.arrival_ns - f.stamp_ns) * 1e-6};
        cursor = r + 1;
        found = true;
        break;
      }
      if (!bounded && next != nullptr && d.bytes == next->expected && d.arrival_ns > next->stamp_ns) {
        closed_by_next = true;
        break;
      }
    }
    if (found) continue;
    const Packet* on_wire = wire_at(begin);
    if (on_wire != nullptr && *on_wire == f.expected) {
      out[i].outcome = Outcome::kUnchanged;  // already being sent: the command changed nothing visible
    } else {
      out[i].outcome = closed_by_next ? Outcome::kSuperseded : Outcome::kUnmatched;
    }
  }
  return out;
}

Percentiles percentiles(const std::vector<double>& values) {
  Percentiles p;
  p.count = values.size();
  if (values.empty()) return p;
  p.p50 = bench_transport::percentile(values, 0.50);
  p.p90 = bench_transport::percentile(values, 0.90);
  p.p99 = bench_transport::percentile(values, 0.99);
  p.max = *std::max_element(values.begin(), values.end());
  p.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  return p;
}

}  // namespace exabot::bench_graph
