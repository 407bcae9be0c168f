#include "exabot/teach_replay/debug_view.hpp"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace exabot::teach_replay {

cv::Mat draw_debug(const cv::Mat& image, const std::vector<cv::KeyPoint>& keypoints, const SegmentReplayer& replayer,
                   const ReplayResult& result, int histogram_height_px) {
  cv::Mat frame;
  if (image.channels() == 1) {
    cv::cvtColor(image, frame, cv::COLOR_GRAY2BGR);
  } else {
    frame = image.clone();
  }
  const int h = std::max(histogram_height_px, 40);
  cv::Mat canvas(frame.rows + h, std::max(frame.cols, 1), CV_8UC3, cv::Scalar(0, 0, 0));
  frame.copyTo(canvas(cv::Rect(0, 0, frame.cols, frame.rows)));

  const cv::Scalar green(0, 255, 0), red(0, 0, 255), yellow(0, 255, 255), white(255, 255, 255);
  for (const cv::KeyPoint& k : keypoints) cv::circle(canvas, k.pt, 3, green, 1, cv::LINE_AA);
  for (const cv::Point2f& p : replayer.predictions()) cv::circle(canvas, p, 2, red, cv::FILLED, cv::LINE_AA);
  for (const Correspondence& c : replayer.correspondences()) {
    if (c.channel == 0 && c.feature < keypoints.size()) cv::line(canvas, c.predicted_px, keypoints[c.feature].pt, yellow, 1, cv::LINE_AA);
  }

  // Histogram strip: one bar per bin, the highest in yellow, the mode as a red tick.
  const auto& bins = replayer.histogram().bins();
  const int strip_top = frame.rows;
  const int bar_area = h - 20;
  const int max_votes = std::max(1, *std::max_element(bins.begin(), bins.end()));
  const double bar_w = static_cast<double>(canvas.cols) / static_cast<double>(bins.size());
  for (std::size_t b = 0; b < bins.size(); ++b) {
    const int bar_h = bins[b] * bar_area / max_votes;
    const cv::Point top_left(static_cast<int>(b * bar_w) + 1, strip_top + h - bar_h);
    const cv::Point bottom_right(static_cast<int>((b + 1) * bar_w) - 1, strip_top + h - 1);
    const bool peak = static_cast<int>(b) == result.mode.peak_bin;
    cv::rectangle(canvas, top_left, bottom_right, peak ? yellow : white, cv::FILLED);
  }
  if (result.mode.valid) {
    const float half_range = replayer.histogram().bin_width_px() * static_cast<float>(bins.size()) / 2.0F;
    const int x = static_cast<int>((result.mode.mode_px + half_range) / (2.0F * half_range) * canvas.cols);
    cv::line(canvas, {x, strip_top}, {x, strip_top + h - 1}, red, 2);
  }
  char text[160];
  std::snprintf(text, sizeof text, "%s  mode %.1f px  conf %.2f  matched %d/%d of %d%s", to_string(result.status),
                result.mode.mode_px, result.mode.confidence, result.matched_landmarks, result.processed_landmarks,
                result.active_landmarks, result.cut_short ? "  CUT SHORT" : "");
  cv::putText(canvas, text, {5, strip_top + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45, green, 1, cv::LINE_AA);
  return canvas;
}

}  // namespace exabot::teach_replay
