#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "exabot/path_follower/steps.hpp"

namespace exabot::path_follower {

HorizonResult detect_horizon(const cv::Mat& intensity, const HorizonConfig& config, HorizonScratch& scratch) {
  HorizonResult result;
  CV_Assert(intensity.type() == CV_8UC1);
  const int rows = intensity.rows;
  if (!config.enabled || rows < 2 * config.stripe_count) return result;

  // |dI/dy| (thesis 4.4: the horizon is where intensity changes most along Y).
  cv::Sobel(intensity, scratch.sobel, CV_16S, 0, 1, 3);
  cv::convertScaleAbs(scratch.sobel, scratch.magnitude);
  cv::threshold(scratch.magnitude, scratch.binary, 0, 1, cv::THRESH_BINARY | cv::THRESH_OTSU);
  // Erosion with a horizontal line (ours; the thesis does not give the shape): it removes
  // speckle and vertical thin lines but keeps a sharp horizontal edge, whose Sobel response is
  // only two rows high and would vanish under a square kernel. The length scales with the
  // width so that the step behaves alike at 320 and 640 px.
  const int side = std::max(1, static_cast<int>(config.erosion_size_px * intensity.cols / 320.0 + 0.5));
  if (side > 1) {
    cv::erode(scratch.binary, scratch.eroded, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, 1)));
  } else {
    scratch.binary.copyTo(scratch.eroded);
  }
  cv::reduce(scratch.eroded, scratch.row_counts, 1, cv::REDUCE_SUM, CV_32S);
  const auto* counts = scratch.row_counts.ptr<std::int32_t>();

  // Stripes span the whole frame (thesis), but only stripes starting in the searched upper
  // part compete: the path in front of the robot is never above the horizon.
  const int stripe_h = rows / config.stripe_count;
  const int search_limit = static_cast<int>(config.search_fraction * rows);
  int best = -1;
  for (int pass = 0; pass < 2; ++pass) {
    const int offset = pass == 0 ? 0 : stripe_h / 2;
    for (int top = offset; top + stripe_h <= rows && top < std::max(search_limit, 1); top += stripe_h) {
      int sum = 0;
      for (int r = top; r < top + stripe_h; ++r) sum += counts[r];
      if (sum > best) {
        best = sum;
        result.stripe_top = top;
        result.stripe_bottom = top + stripe_h;
        result.foreground_px = sum;
      }
    }
  }
  if (best <= 0) return HorizonResult{};  // no edge at all: search the whole frame
  result.row = result.stripe_top + static_cast<int>(config.row_in_stripe * stripe_h);
  return result;
}

}  // namespace exabot::path_follower
