#pragma once
// GraphProbe: the benchmark's observer inside the composition under test (class
// exabot::bench_graph::GraphProbe, library `builtin`: linked into exabot_bench_graph only).
// At start it makes the primitive under test active (/mission/active_primitive, transient
// local, as the mission does); it records, in arrival order on its own strand, every camera
// frame's stamp, the primitive's cmd_vel, the primitive's per-frame result (path_follower
// detection / landmark_navigator status, both stamped with the frame they come from) and
// cmd_mux's /cmd_vel, and for the landmark navigator /odom (a frame waits for the odometry
// covering its stamp). The receipt times are system time in the probe's callbacks, so they
// include the hop to the probe's strand (tens of microseconds when a thread is free). The
// events are kept in the order the strand ran them; each receipt time is read first thing.
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "exabot/executor/component.hpp"

namespace exabot::bench_graph {

enum class EventKind {
  kFrame,         // /camera/image_raw: stamp_ns
  kPrimitiveCmd,  // /<primitive>/cmd_vel: linear_mps, angular_radps
  kResult,        // the primitive's per-frame output: stamp_ns of the frame, processing_ms
  kMuxCmd,        // /cmd_vel (cmd_mux): linear_mps, angular_radps
  kOdom,          // /odom (robot_io, one per telemetry packet): stamp_ns; landmark_navigator only
};

struct ProbeEvent {
  EventKind kind = EventKind::kFrame;
  std::int64_t receipt_ns = 0;  // system time in the probe's callback
  std::int64_t stamp_ns = 0;    // kFrame, kResult
  double linear_mps = 0.0, angular_radps = 0.0;
  double processing_ms = 0.0;   // kResult: the primitive's own time for the frame
};

class GraphProbe : public Component {
 public:
  explicit GraphProbe(Context& ctx);
  void start() override;

  std::vector<ProbeEvent> events() const;
  std::size_t frames_seen() const;

 private:
  void record(const ProbeEvent& e);

  Context& ctx_;
  std::string primitive_;
  Publisher<std_msgs::msg::String>::SharedPtr active_pub_;
  Subscription<sensor_msgs::msg::Image>::SharedPtr frame_sub_;
  Subscription<geometry_msgs::msg::Twist>::SharedPtr primitive_cmd_sub_, mux_cmd_sub_;
  Subscription<exabot_msgs::msg::PathDetection>::SharedPtr detection_sub_;
  Subscription<exabot_msgs::msg::LandmarkNavStatus>::SharedPtr status_sub_;
  Subscription<nav_msgs::msg::Odometry>::SharedPtr odom_sub_;
  mutable std::mutex mutex_;
  std::vector<ProbeEvent> events_;
  std::size_t frames_ = 0;
};

}  // namespace exabot::bench_graph
