#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "exabot/path_follower/steps.hpp"

namespace exabot::path_follower {

void median_blur(const cv::Mat& bgr, int kernel_px, int passes, cv::Mat& out, cv::Mat& scratch) {
  if (kernel_px <= 1 || passes < 1) {
    bgr.copyTo(out);
    return;
  }
  cv::medianBlur(bgr, out, kernel_px);
  for (int i = 1; i < passes; ++i) {
    cv::medianBlur(out, scratch, kernel_px);
    cv::swap(out, scratch);
  }
}

void bgr_to_hsv(const cv::Mat& bgr, cv::Mat& hsv) { cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV); }

cv::Vec3d bgr_to_hsv_degrees(const cv::Vec3d& bgr) {
  const double b = bgr[0], g = bgr[1], r = bgr[2];
  const double v = std::max({r, g, b});
  const double delta = v - std::min({r, g, b});
  const double s = v > 0.0 ? 255.0 * delta / v : 0.0;
  double h = 0.0;
  if (delta > 0.0) {
    if (v == r) {
      h = 60.0 * (g - b) / delta;
    } else if (v == g) {
      h = 120.0 + 60.0 * (b - r) / delta;
    } else {
      h = 240.0 + 60.0 * (r - g) / delta;
    }
    if (h < 0.0) h += 360.0;
  }
  return {h, s, v};
}

}  // namespace exabot::path_follower
