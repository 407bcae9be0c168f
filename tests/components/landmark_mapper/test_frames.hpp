#pragma once
// Frames of the shared data set for the component tests; the messages around them come from the
// test kit (exabot/testkit/messages.hpp, image_message.hpp).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <string>

#include "exabot/testkit/image_message.hpp"
#include "exabot/testkit/messages.hpp"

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

}  // namespace exabot::testing
