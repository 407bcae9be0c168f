#include <algorithm>
#include <cmath>

#include "exabot/path_follower/steps.hpp"

namespace exabot::path_follower {

void middle_points(const cv::Mat& mask, int row_step, int y_offset, std::vector<cv::Point2f>& points) {
  CV_Assert(mask.type() == CV_8UC1 && row_step >= 1);
  points.clear();
  for (int y = 0; y < mask.rows; y += row_step) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
    int left = -1, right = -1;
    for (int x = 0; x < mask.cols; ++x) {
      if (row[x]) {
        left = x;
        break;
      }
    }
    if (left < 0) continue;
    for (int x = mask.cols - 1; x >= left; --x) {
      if (row[x]) {
        right = x;
        break;
      }
    }
    points.emplace_back(0.5f * static_cast<float>(left + right), static_cast<float>(y + y_offset));
  }
}

ControlCommand control_law(const std::vector<cv::Point2f>& points, cv::Size frame, const ControlConfig& config) {
  ControlCommand cmd;
  if (points.empty() || frame.width <= 0 || frame.height <= 0) return cmd;
  const double half_w = 0.5 * frame.width;
  // Middle points are sampled every row_step rows; n counts rows they stand for.
  const double rows_per_point = config.row_step_px;
  double offset_sum = 0.0;
  for (const cv::Point2f& p : points) offset_sum += (p.x - half_w) / half_w;
  const double angular = -config.alpha * offset_sum * rows_per_point / frame.height;
  cmd.angular = std::clamp(angular, -1.0, 1.0);
  const double n_fraction = static_cast<double>(points.size()) * rows_per_point / frame.height;
  cmd.linear = std::clamp(config.beta * n_fraction - std::abs(cmd.angular), 0.0, 1.0);
  return cmd;
}

}  // namespace exabot::path_follower
