#pragma once

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <string>

namespace exabot::features::test {

inline std::string stromovka_image(const std::string& mmll) {
  return std::string(EXABOT_SHARED_DIR) + "/data/stromovka/images/" + mmll + ".png";
}

inline cv::Mat load_gray(const std::string& mmll) {
  cv::Mat g = cv::imread(stromovka_image(mmll), cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(g.empty()) << "missing " << stromovka_image(mmll);
  return g;
}

}  // namespace exabot::features::test
