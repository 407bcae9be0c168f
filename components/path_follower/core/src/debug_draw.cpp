// The Fig. 4.5 overlay. Plain OpenCV drawing, kept apart from the algorithm sources.
#include <algorithm>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "exabot/path_follower/path_detector.hpp"

namespace exabot::path_follower {

cv::Mat draw_debug(const cv::Mat& bgr, const PathResult& result) {
  cv::Mat out;
  if (bgr.empty()) return out;
  if (bgr.type() == CV_8UC3) {
    out = bgr.clone();
  } else if (bgr.type() == CV_8UC1) {
    cv::cvtColor(bgr, out, cv::COLOR_GRAY2BGR);
  } else {
    return out;
  }
  const double scale = std::max(1.0, out.cols / 320.0);
  const int thick = std::max(1, static_cast<int>(scale + 0.5));
  const cv::Scalar green(0, 255, 0), yellow(0, 255, 255), blue(255, 0, 0), white(255, 255, 255), red(0, 0, 255);
  if (!result.path_mask.empty() && result.path_mask.size() == out.size()) {
    cv::Mat tint(out.size(), CV_8UC3, cv::Scalar(255, 128, 0));
    cv::Mat blended;
    cv::addWeighted(out, 0.7, tint, 0.3, 0.0, blended);
    blended.copyTo(out, result.path_mask);
  }
  cv::line(out, {0, result.horizon_row}, {out.cols - 1, result.horizon_row}, yellow, thick);
  if (!result.contour.empty()) {
    const std::vector<std::vector<cv::Point>> one{result.contour};
    cv::drawContours(out, one, 0, blue, 2 * thick);
  }
  const int step = std::max<int>(1, static_cast<int>(result.middle_points.size()) / 40);
  for (std::size_t i = 0; i < result.middle_points.size(); i += step) {
    cv::circle(out, result.middle_points[i], thick + 1, yellow, cv::FILLED);
  }
  cv::rectangle(out, result.roi, green, thick);
  // Speed bars: linear 0..1 (top), angular -1..1 around the centre of the lower bar.
  const int bar_w = static_cast<int>(100 * scale), bar_h = static_cast<int>(8 * scale);
  const int x0 = static_cast<int>(5 * scale), y0 = static_cast<int>(5 * scale);
  cv::rectangle(out, cv::Rect(x0, y0, bar_w, bar_h), white, 1);
  cv::rectangle(out, cv::Rect(x0, y0, static_cast<int>(bar_w * std::clamp(result.linear, 0.0, 1.0)), bar_h),
                green, cv::FILLED);
  const int y1 = y0 + bar_h + static_cast<int>(4 * scale);
  cv::rectangle(out, cv::Rect(x0, y1, bar_w, bar_h), white, 1);
  const int centre = x0 + bar_w / 2;
  const int len = static_cast<int>(0.5 * bar_w * std::clamp(result.angular, -1.0, 1.0));
  // Positive angular = turn left: the bar grows to the left.
  cv::rectangle(out, cv::Rect(std::min(centre, centre - len), y1, std::abs(len) + 1, bar_h), yellow, cv::FILLED);
  char text[96];
  std::snprintf(text, sizeof(text), "%s%s conf %.2f", to_string(result.status), result.seeded ? " (seed)" : "",
                result.confidence);
  cv::putText(out, text, {x0, y1 + bar_h + static_cast<int>(14 * scale)}, cv::FONT_HERSHEY_SIMPLEX, 0.4 * scale,
              result.found ? white : red, thick);
  return out;
}

}  // namespace exabot::path_follower
