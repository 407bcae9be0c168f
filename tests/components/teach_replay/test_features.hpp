#pragma once
// Real-image fixtures for the teach/replay tests: STAR + BRIEF-32 from exabot_features.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "exabot/features/features.hpp"

namespace exabot::teach_replay::testing {

struct Frame {
  cv::Mat gray;
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

inline cv::Mat load_gray(const std::string& relative) {
  const std::string path = std::string(EXABOT_SHARED_DIR) + "/data/" + relative;
  cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(img.empty()) << "cannot read " << path;
  return img;
}

inline Frame extract(const cv::Mat& gray, int max_features = 1000) {
  Frame f;
  f.gray = gray;
  static auto detector = features::make_detector("star");
  static auto extractor = features::make_extractor("brief");
  detector->detect(gray, f.keypoints, max_features);
  extractor->compute(gray, f.keypoints, f.descriptors);
  return f;
}

// The image moved right by dx_px (a point at x appears at x + dx_px); the uncovered band is
// filled by replicating the border, as a camera turned left would see new content there.
inline cv::Mat shifted(const cv::Mat& gray, double dx_px, double dy_px = 0.0) {
  cv::Mat out;
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, dx_px, 0, 1, dy_px);
  cv::warpAffine(gray, out, m, gray.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace exabot::teach_replay::testing
