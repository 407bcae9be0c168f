#include "bench_camera.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace exabot::bench_bridge {

BenchCamera::BenchCamera(Context& ctx) {
  width_ = ctx.declare<int64_t>("width", 640, {"px", "frame width", 1, 8192});
  height_ = ctx.declare<int64_t>("height", 480, {"px", "frame height", 1, 8192});
  const double rate_hz = ctx.declare<double>("rate_hz", 30.0, {"Hz", "frames per second", 0.1, 1000.0});
  const auto image = ctx.declare<std::string>(
      "image", "", ParamInfo("", "picture every frame shows, resized (empty: a synthetic gradient)"));
  cv::Mat rgb;
  if (!image.empty()) {
    const cv::Mat bgr = cv::imread(image, cv::IMREAD_COLOR);
    if (bgr.empty()) throw std::runtime_error("BenchCamera: image: cannot read '" + image + "'");
    cv::Mat sized;
    cv::resize(bgr, sized, cv::Size(static_cast<int>(width_), static_cast<int>(height_)), 0, 0, cv::INTER_AREA);
    cv::cvtColor(sized, rgb, cv::COLOR_BGR2RGB);
  } else {
    rgb.create(static_cast<int>(height_), static_cast<int>(width_), CV_8UC3);
    for (int y = 0; y < rgb.rows; ++y)
      for (int x = 0; x < rgb.cols; ++x) rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(x & 0xff, y & 0xff, (x + y) & 0xff);
  }
  base_.assign(rgb.data, rgb.data + rgb.total() * 3);
  publisher_ = ctx.create_publisher<sensor_msgs::msg::Image>("image", QoS::camera());
  timer_ = ctx.create_wall_timer(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz)), [this] { publish_one(); });
}

void BenchCamera::publish_one() {
  // A message no subscriber holds any more: no allocation in the steady state.
  std::shared_ptr<sensor_msgs::msg::Image> msg;
  for (auto& m : pool_) {
    if (m.use_count() == 1) {
      msg = m;
      break;
    }
  }
  if (!msg) {
    msg = std::make_shared<sensor_msgs::msg::Image>();
    if (pool_.size() < 8) pool_.push_back(msg);
  }
  const uint64_t seq = seq_.load(std::memory_order_relaxed);
  auto& data = msg->data();
  data = base_;
  for (std::size_t b = 0; b < 8 && b < data.size(); ++b) data[b] = static_cast<uint8_t>(seq >> (8 * b));
  data.back() = static_cast<uint8_t>(seq & 0xff);
  msg->height(static_cast<uint32_t>(height_));
  msg->width(static_cast<uint32_t>(width_));
  msg->encoding("rgb8");
  msg->is_bigendian(0);
  msg->step(static_cast<uint32_t>(width_ * 3));
  msg->header().frame_id(std::to_string(seq));
  msg->header().stamp(system_now().to_msg());
  publisher_->publish(std::shared_ptr<const sensor_msgs::msg::Image>(msg));
  seq_.store(seq + 1, std::memory_order_release);
}

}  // namespace exabot::bench_bridge

EXABOT_REGISTER_TESTING_COMPONENT(exabot::bench_bridge::BenchCamera)
