#pragma once
// The benchmark's camera (class exabot::bench_bridge::BenchCamera, registered "builtin" in the
// tool): publishes `image` (sensor_msgs/Image, QoS::camera(), like image_source) at `rate_hz`
// from the first frame of a real image (a copy of every byte per frame, as a driver would),
// header.frame_id = the sequence number, which is also written into the first 8 pixel bytes and,
// as its low byte, into the last one (the integrity check of bench_transport's FrameReceiver);
// header.stamp = system time just before publish().
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "exabot/executor/component.hpp"

namespace exabot::bench_bridge {

class BenchCamera : public Component {
 public:
  explicit BenchCamera(Context& ctx);
  // Frames published so far (= the next sequence number); read from any thread.
  uint64_t published() const { return seq_.load(std::memory_order_acquire); }

 private:
  void publish_one();

  int64_t width_ = 0, height_ = 0;
  std::vector<uint8_t> base_;  // width x height x 3 rgb8
  Publisher<sensor_msgs::msg::Image>::SharedPtr publisher_;
  Timer::SharedPtr timer_;
  std::vector<std::shared_ptr<sensor_msgs::msg::Image>> pool_;
  std::atomic<uint64_t> seq_{0};
};

}  // namespace exabot::bench_bridge
