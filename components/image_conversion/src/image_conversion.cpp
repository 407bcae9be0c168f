#include "exabot/image_conversion/image_conversion.hpp"

#include <opencv2/imgproc.hpp>

namespace exabot::image_conversion {

cv::Mat view(const sensor_msgs::msg::Image& m, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return cv::Mat();
  };
  const std::string& enc = m.encoding();
  int channels = enc == "rgb8" || enc == "bgr8" ? 3 : enc == "mono8" ? 1 : 0;
  if (channels == 0) return fail("encoding '" + enc + "' is not rgb8, bgr8 or mono8");
  if (m.width() == 0 || m.height() == 0) return fail("empty frame (" + std::to_string(m.width()) + "x" + std::to_string(m.height()) + ")");
  if (m.step() < m.width() * static_cast<uint32_t>(channels))
    return fail("step " + std::to_string(m.step()) + " is smaller than width * " + std::to_string(channels));
  std::size_t need = static_cast<std::size_t>(m.step()) * m.height();
  if (m.data().size() < need)
    return fail("data size " + std::to_string(m.data().size()) + " does not match " + std::to_string(m.height()) +
                " rows of step " + std::to_string(m.step()));
  if (error != nullptr) error->clear();
  return cv::Mat(static_cast<int>(m.height()), static_cast<int>(m.width()), channels == 3 ? CV_8UC3 : CV_8UC1,
                 const_cast<uint8_t*>(m.data().data()), m.step());
}

std::string to_mat(const sensor_msgs::msg::Image& m, Target target, cv::Mat& out) {
  std::string error;
  cv::Mat v = view(m, &error);
  if (v.empty()) return error;
  const std::string& enc = m.encoding();
  if (target == Target::Bgr) {
    if (enc == "rgb8") cv::cvtColor(v, out, cv::COLOR_RGB2BGR);
    else if (enc == "bgr8") v.copyTo(out);
    else cv::cvtColor(v, out, cv::COLOR_GRAY2BGR);
  } else {
    if (enc == "rgb8") cv::cvtColor(v, out, cv::COLOR_RGB2GRAY);
    else if (enc == "bgr8") cv::cvtColor(v, out, cv::COLOR_BGR2GRAY);
    else v.copyTo(out);
  }
  return "";
}

void from_mat(const cv::Mat& image, const std::string& encoding, sensor_msgs::msg::Image& msg) {
  int channels = encoding == "mono8" ? 1 : 3;
  msg.height(static_cast<uint32_t>(image.rows));
  msg.width(static_cast<uint32_t>(image.cols));
  msg.encoding(encoding);
  msg.is_bigendian(0);
  msg.step(static_cast<uint32_t>(image.cols * channels));
  msg.data().resize(static_cast<std::size_t>(image.rows) * image.cols * channels);
  cv::Mat out(image.rows, image.cols, channels == 1 ? CV_8UC1 : CV_8UC3, msg.data().data());
  if (image.channels() == 1) {
    if (channels == 1) image.copyTo(out);
    else cv::cvtColor(image, out, encoding == "rgb8" ? cv::COLOR_GRAY2RGB : cv::COLOR_GRAY2BGR);
  } else if (encoding == "rgb8") {
    cv::cvtColor(image, out, cv::COLOR_BGR2RGB);
  } else if (encoding == "bgr8") {
    image.copyTo(out);
  } else {
    cv::cvtColor(image, out, cv::COLOR_BGR2GRAY);
  }
}

}  // namespace exabot::image_conversion
