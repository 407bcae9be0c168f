#include <opencv2/imgproc.hpp>

#include "exabot/path_follower/steps.hpp"

namespace exabot::path_follower {

bool largest_perimeter_contour(const cv::Mat& mask, std::vector<cv::Point>& contour) {
  CV_Assert(mask.type() == CV_8UC1);
  contour.clear();
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  double best = -1.0;
  int best_i = -1;
  for (int i = 0; i < static_cast<int>(contours.size()); ++i) {
    const double perimeter = cv::arcLength(contours[i], true);
    if (perimeter > best) {
      best = perimeter;
      best_i = i;
    }
  }
  if (best_i < 0) return false;
  contour.swap(contours[best_i]);
  return true;
}

void open_mask(cv::Mat& mask, int diameter_px) {
  if (diameter_px < 2) return;
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(diameter_px, diameter_px));
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, disc, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
}

void fill_contour(const std::vector<cv::Point>& contour, cv::Size size, cv::Mat& mask) {
  mask.create(size, CV_8UC1);
  mask.setTo(0);
  if (contour.empty()) return;
  const std::vector<std::vector<cv::Point>> one{contour};
  cv::drawContours(mask, one, 0, cv::Scalar(255), cv::FILLED);
}

}  // namespace exabot::path_follower
