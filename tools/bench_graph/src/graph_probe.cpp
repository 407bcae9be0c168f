#include "graph_probe.hpp"

#include <numeric>

namespace exabot::bench_graph {

GraphProbe::GraphProbe(Context& ctx) : ctx_(ctx) {
  primitive_ = ctx.declare<std::string>(
      "primitive", "path_follower",
      ParamInfo("", "the primitive made active and observed").one_of({"path_follower", "landmark_navigator"}));
  events_.reserve(1 << 16);
  active_pub_ = ctx.create_publisher<std_msgs::msg::String>("/mission/active_primitive", QoS::transient_local());
  frame_sub_ = ctx.create_subscription<sensor_msgs::msg::Image>(
      "/camera/image_raw", QoS::camera(), [this](std::shared_ptr<const sensor_msgs::msg::Image> m) {
        ProbeEvent e;
        e.receipt_ns = system_now().ns;
        e.kind = EventKind::kFrame;
        e.stamp_ns = Time::from_msg(m->header().stamp()).ns;
        record(e);
      });
  const auto twist = [this](EventKind kind) {
    return [this, kind](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
      ProbeEvent e;
      e.receipt_ns = system_now().ns;
      e.kind = kind;
      e.linear_mps = m->linear().x();
      e.angular_radps = m->angular().z();
      record(e);
    };
  };
  primitive_cmd_sub_ = ctx.create_subscription<geometry_msgs::msg::Twist>("/" + primitive_ + "/cmd_vel",
                                                                          QoS::default_profile(),
                                                                          twist(EventKind::kPrimitiveCmd));
  mux_cmd_sub_ = ctx.create_subscription<geometry_msgs::msg::Twist>("/cmd_vel", QoS::default_profile(),
                                                                    twist(EventKind::kMuxCmd));
  if (primitive_ == "path_follower") {
    detection_sub_ = ctx.create_subscription<exabot_msgs::msg::PathDetection>(
        "/path_follower/detection", QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::PathDetection> m) {
          ProbeEvent e;
          e.receipt_ns = system_now().ns;
          e.kind = EventKind::kResult;
          e.stamp_ns = Time::from_msg(m->header().stamp()).ns;
          e.processing_ms = std::accumulate(m->step_ms().begin(), m->step_ms().end(), 0.0);
          record(e);
        });
  } else {
    status_sub_ = ctx.create_subscription<exabot_msgs::msg::LandmarkNavStatus>(
        "/landmark_navigator/status", QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::LandmarkNavStatus> m) {
          // A status of a processed frame carries the frame's frame_id; a phase change caused
          // by odometry carries none.
          if (m->header().frame_id().empty()) return;
          ProbeEvent e;
          e.receipt_ns = system_now().ns;
          e.kind = EventKind::kResult;
          e.stamp_ns = Time::from_msg(m->header().stamp()).ns;
          e.processing_ms = m->processing_ms();
          record(e);
        });
    odom_sub_ = ctx.create_subscription<nav_msgs::msg::Odometry>(
        "/odom", QoS::default_profile(), [this](std::shared_ptr<const nav_msgs::msg::Odometry> m) {
          ProbeEvent e;
          e.receipt_ns = system_now().ns;
          e.kind = EventKind::kOdom;
          e.stamp_ns = Time::from_msg(m->header().stamp()).ns;
          record(e);
        });
  }
}

void GraphProbe::start() {
  std_msgs::msg::String m;
  m.data(primitive_);
  active_pub_->publish(std::move(m));
}

void GraphProbe::record(const ProbeEvent& e) {
  std::lock_guard<std::mutex> lock(mutex_);
  events_.push_back(e);
  if (e.kind == EventKind::kFrame) ++frames_;
}

std::vector<ProbeEvent> GraphProbe::events() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return events_;
}

std::size_t GraphProbe::frames_seen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_;
}

}  // namespace exabot::bench_graph

EXABOT_REGISTER_TESTING_COMPONENT(exabot::bench_graph::GraphProbe)
