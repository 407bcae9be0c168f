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

bool keep_regions_touching(cv::Mat& mask, const cv::Rect& roi_in, cv::Mat& components) {
  CV_Assert(mask.type() == CV_8UC1);
  const cv::Rect roi = roi_in & cv::Rect(0, 0, mask.cols, mask.rows);
  if (roi.area() == 0) return false;
  const int n = cv::connectedComponents(mask, components, 8, CV_32S);
  std::vector<std::uint8_t> touches(static_cast<std::size_t>(n), 0);
  bool any = false;
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    const std::int32_t* lab = components.ptr<std::int32_t>(y);
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      if (lab[x] > 0) {
        touches[lab[x]] = 1;
        any = true;
      }
    }
  }
  if (!any) return false;
  for (int y = 0; y < mask.rows; ++y) {
    const std::int32_t* lab = components.ptr<std::int32_t>(y);
    std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) m[x] = touches[lab[x]] ? 255 : 0;
  }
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
