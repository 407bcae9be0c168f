#pragma once
// sensor_msgs/Image <-> cv::Mat for component shells (like ROS's cv_bridge), in one place.
// Checks what a robotics engineer expects to be checked: encoding, size, step, data length.
#include <opencv2/core.hpp>
#include <sensor_msgs/msg/Image.h>

#include <string>

namespace exabot::image_conversion {

enum class Target { Bgr, Gray };

// Converts `msg` (rgb8, bgr8, mono8) to BGR or grey in `out` (reusing its buffer). Returns an
// empty string on success, else the reason ("encoding '32FC1' is not rgb8, bgr8 or mono8",
// "data size ... does not match ..."). Never throws.
std::string to_mat(const sensor_msgs::msg::Image& msg, Target target, cv::Mat& out);

// A view of the message's pixels without copying (rgb8/bgr8 -> CV_8UC3, mono8 -> CV_8UC1), or an
// empty Mat with `error` set. Valid while `msg` lives.
cv::Mat view(const sensor_msgs::msg::Image& msg, std::string* error = nullptr);

// Fills `msg` from a BGR (CV_8UC3) or grey (CV_8UC1) image in the given encoding (rgb8, bgr8,
// mono8). Reuses msg.data()'s capacity. Header is left to the caller.
void from_mat(const cv::Mat& image, const std::string& encoding, sensor_msgs::msg::Image& msg);

}  // namespace exabot::image_conversion
