#pragma once
// Messages built from the shared data set for the component tests.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "exabot/executor/messages.hpp"
#include "exabot/executor/time.hpp"

namespace exabot::testing {

// season_pair frame `index` of `season` ("season_00"), resized by `scale`, as a BGR image.
inline cv::Mat season_frame(const std::string& season, int index, double scale) {
  char name[32];
  std::snprintf(name, sizeof(name), "%09d.jpg", index);
  const std::string path = std::string(EXABOT_SHARED_DIR) + "/data/season_pair/" + season + "/" + name;
  cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (!img.empty() && scale != 1.0) cv::resize(img, img, cv::Size(), scale, scale, cv::INTER_AREA);
  return img;
}

inline sensor_msgs::msg::Image image_message(const cv::Mat& bgr, int64_t stamp_ns) {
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

inline nav_msgs::msg::Odometry odom_message(int64_t stamp_ns, double x_m, double y_m, double yaw_rad) {
  nav_msgs::msg::Odometry m;
  m.header().stamp(Time{stamp_ns}.to_msg());
  m.header().frame_id("odom");
  m.child_frame_id("base_link");
  m.pose().pose().position().x(x_m);
  m.pose().pose().position().y(y_m);
  m.pose().pose().orientation().z(std::sin(yaw_rad / 2.0));
  m.pose().pose().orientation().w(std::cos(yaw_rad / 2.0));
  return m;
}

inline exabot_msgs::msg::TeachCommand teach_message(uint8_t command, const std::string& argument = "") {
  exabot_msgs::msg::TeachCommand m;
  m.command(command);
  m.argument(argument);
  return m;
}

}  // namespace exabot::testing
