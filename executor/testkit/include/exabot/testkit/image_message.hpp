#pragma once
// A sensor_msgs/Image from an OpenCV image, as a camera driver would publish it (the test links
// OpenCV core).
#include <opencv2/core.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>

#include "exabot/executor/messages.hpp"
#include "exabot/executor/time.hpp"

namespace exabot::testing {

// `bgr`: 8-bit, 3 channels (encoding bgr8), stamped `stamp_ns`, frame "camera".
inline sensor_msgs::msg::Image image_message(const cv::Mat& bgr, int64_t stamp_ns) {
  if (bgr.type() != CV_8UC3 || !bgr.isContinuous()) {
    throw std::invalid_argument("image_message: expected a continuous 8-bit 3-channel (bgr8) image");
  }
  sensor_msgs::msg::Image m;
  m.header().stamp(Time{stamp_ns}.to_msg());
  m.header().frame_id("camera");
  m.height(static_cast<uint32_t>(bgr.rows));
  m.width(static_cast<uint32_t>(bgr.cols));
  m.encoding("bgr8");
  m.step(static_cast<uint32_t>(bgr.cols * 3));
  m.data().assign(bgr.data, bgr.data + bgr.total() * 3);
  return m;
}

}  // namespace exabot::testing
