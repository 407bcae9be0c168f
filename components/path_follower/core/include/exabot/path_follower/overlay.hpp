// The path follower's debug overlay (thesis Fig. 4.5, readable at a glance): the frame with the
// path region tinted, the ROI, the horizon, the contour, the middle line and the steering
// target, and a corner box (dark, translucent) with a colour legend and the numbers of the
// frame. Plain OpenCV drawing, kept apart from the algorithm sources; the shell calls it only
// while someone subscribes to ~/debug_image.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "exabot/path_follower/path_detector.hpp"

namespace exabot::path_follower {

// What the shell adds to the detector's result: the command in robot units and the frame time.
struct OverlayNumbers {
  bool robot_units = true;       // false: linear/angular are the normalised commands (no shell)
  double linear_mps = 0.0;       // command sent on cmd_vel, m/s (normalised [0, 1] if !robot_units)
  double angular_radps = 0.0;    // rad/s, positive = turn left (normalised [-1, 1] if !robot_units)
  double frame_ms = 0.0;         // the detector's time for this frame (PathResult::total_ms)
};

// The numbers of a shell with these maximum speeds (path_follower's max_linear_m_s and
// max_angular_rad_s): the command the shell publishes for `result`.
OverlayNumbers overlay_numbers(const PathResult& result, double max_linear_m_s, double max_angular_rad_s);

// The text lines of the corner box, top to bottom (pure: tests read the strings):
//   "ok  conf 0.82"            status (" seed" while seeded) and confidence [0, 1]
//   "steer +0.31 rad/s"        angular command (or "steer +0.39 norm")
//   "speed 0.24 m/s"           linear command (or "speed 0.80 norm")
//   "frame 4.1 ms"             detector time
std::vector<std::string> overlay_lines(const PathResult& result, const OverlayNumbers& numbers);

// The legend entries after the numbers (colour key of the drawing), in this order.
inline constexpr std::array<const char*, 4> kOverlayLegend = {"path", "ROI", "middle", "target"};

// Where the corner box and its text go on an image of `image` size: the font scale grows with
// the image height (0.35 at 240 rows, the smallest that stays legible, up to 2), so a 320x240
// frame and a 1280x960 frame read alike.
struct OverlayLayout {
  double font_scale = 0.35;
  int thickness = 1;
  int line_height_px = 12;
  cv::Rect box;                           // the translucent box, inside the image
  std::vector<cv::Point> text_origins;    // baseline-left of each line of `lines`
  std::vector<cv::Rect> swatches;         // one colour square per kOverlayLegend entry
  std::vector<cv::Point> legend_origins;  // the legend names, after their swatches
};
OverlayLayout overlay_layout(cv::Size image, const std::vector<std::string>& lines);

// Draws the overlay of `result` on `bgr` (CV_8UC3 or CV_8UC1) into `out`. `out` is (re)created
// as CV_8UC3 of bgr's size only when it is not already that: a Mat over a message's buffer is
// drawn in place (no allocation, no copy besides the frame's own). Returns false, leaving `out`
// untouched, for an empty or unsupported `bgr`.
bool draw_overlay(const cv::Mat& bgr, const PathResult& result, const OverlayNumbers& numbers, cv::Mat& out);

// Colours of the overlay (BGR).
inline const cv::Scalar kPathTint(255, 128, 0);   // blended 30 % over the path region
inline const cv::Scalar kRoiColour(0, 255, 0);
inline const cv::Scalar kMiddleColour(0, 255, 255);
inline const cv::Scalar kTargetColour(255, 0, 255);

}  // namespace exabot::path_follower
