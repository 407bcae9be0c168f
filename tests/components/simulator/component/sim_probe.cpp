#include "sim_probe.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <thread>

namespace exabot::sim::testing {

namespace {
FrameRecord record(const sensor_msgs::msg::Image& m) {
  FrameRecord r;
  r.stamp_ns = Time::from_msg(m.header().stamp()).ns;
  r.width = m.width();
  r.height = m.height();
  r.step = m.step();
  r.encoding = m.encoding();
  r.bytes = m.data().size();
  double sum = 0;
  for (std::uint8_t v : m.data()) sum += v;
  r.mean_value = m.data().empty() ? 0 : sum / static_cast<double>(m.data().size());
  return r;
}
}  // namespace

SimProbe::SimProbe(Context& ctx) : ctx_(ctx) {
  const bool want_mask = ctx.declare<bool>("subscribe_mask", false, {"", "subscribe sim/path_mask"});
  cmd_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("/cmd_vel", QoS::default_profile());
  image_sub_ = ctx.create_subscription<sensor_msgs::msg::Image>(
      "/camera/image_raw", QoS::camera(), [this](std::shared_ptr<const sensor_msgs::msg::Image> m) {
        std::size_t n = 0;
        {
          std::lock_guard<std::mutex> lock(mutex);
          frames.push_back(record(*m));
          n = frames.size();
        }
        if (!answer.load()) return;
        if (delay_ms.load() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms.load()));
        geometry_msgs::msg::Twist t;
        t.linear().x(linear_mps.load());
        // Alternating turns (5 frames left, 5 right): the trajectory depends on exactly which
        // command is applied in which frame interval, so lock-step determinism shows in it.
        t.angular().z(((n - 1) / 5) % 2 == 0 ? angular_radps.load() : -angular_radps.load());
        cmd_pub_->publish(std::move(t));
      });
  if (want_mask) {
    mask_sub_ = ctx.create_subscription<sensor_msgs::msg::Image>(
        "/sim/path_mask", QoS::camera(), [this](std::shared_ptr<const sensor_msgs::msg::Image> m) {
          std::lock_guard<std::mutex> lock(mutex);
          masks.push_back(record(*m));
          mask_path_pixels = static_cast<std::size_t>(std::count(m->data().begin(), m->data().end(), 255));
        });
  }
  truth_sub_ = ctx.create_subscription<geometry_msgs::msg::PoseStamped>(
      "/sim/ground_truth", QoS::default_profile(), [this](std::shared_ptr<const geometry_msgs::msg::PoseStamped> m) {
        std::lock_guard<std::mutex> lock(mutex);
        const auto& p = m->pose();
        truth.push_back({Time::from_msg(m->header().stamp()).ns, p.position().x(), p.position().y(),
                         2.0 * std::atan2(p.orientation().z(), p.orientation().w())});
      });
  clock_sub_ = ctx.create_subscription<rosgraph_msgs::msg::Clock>(
      "/clock", QoS::default_profile(), [this](std::shared_ptr<const rosgraph_msgs::msg::Clock> m) {
        std::lock_guard<std::mutex> lock(mutex);
        clocks_ns.push_back(Time::from_msg(m->clock()).ns);
      });
}

std::size_t SimProbe::frame_count() const {
  std::lock_guard<std::mutex> lock(mutex);
  return frames.size();
}

std::int64_t SimProbe::last_clock_ns() const {
  std::lock_guard<std::mutex> lock(mutex);
  return clocks_ns.empty() ? -1 : clocks_ns.back();
}

}  // namespace exabot::sim::testing

EXABOT_REGISTER_COMPONENT(exabot::sim::testing::SimProbe)
