#pragma once
// SimProbe: a test-only controller for the simulator: answers every camera frame with one
// /cmd_vel (after an optional wall-time delay, to play a slow or loaded controller) and
// records frames, path masks, /clock and /sim/ground_truth.
#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include "exabot/executor/component.hpp"

namespace exabot::sim::testing {

struct FrameRecord {
  std::int64_t stamp_ns = 0;
  std::uint32_t width = 0, height = 0, step = 0;
  std::string encoding;
  std::size_t bytes = 0;
  double mean_value = 0;    // mean of all bytes
};

struct TruthRecord {
  std::int64_t stamp_ns = 0;
  double x_m = 0, y_m = 0, yaw_rad = 0;
};

class SimProbe : public Component {
 public:
  explicit SimProbe(Context& ctx);

  std::atomic<double> linear_mps{0.0}, angular_radps{0.0};
  std::atomic<int> delay_ms{0};
  std::atomic<bool> answer{true};

  mutable std::mutex mutex;
  std::vector<FrameRecord> frames, masks;
  std::vector<TruthRecord> truth;
  std::vector<std::int64_t> clocks_ns;
  std::size_t mask_path_pixels = 0;  // in the latest mask

  std::size_t frame_count() const;
  std::int64_t last_clock_ns() const;

 private:
  Context& ctx_;
  Publisher<geometry_msgs::msg::Twist>::SharedPtr cmd_pub_;
  Subscription<sensor_msgs::msg::Image>::SharedPtr image_sub_, mask_sub_;
  Subscription<geometry_msgs::msg::PoseStamped>::SharedPtr truth_sub_;
  Subscription<rosgraph_msgs::msg::Clock>::SharedPtr clock_sub_;
};

}  // namespace exabot::sim::testing
