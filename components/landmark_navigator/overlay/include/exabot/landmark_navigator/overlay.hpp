// The landmark navigator's debug overlay (thesis Fig. 5.2, readable at a glance): the frame
// with its features, the predicted landmark positions and a displacement line per match, a
// strip below with the histogram of displacements (peak bin highlighted, mode marked and
// labelled, zero marked), and a corner box (dark, translucent) with a colour legend and the
// numbers of the frame. Plain OpenCV drawing, no DDS; the shell calls it only while someone
// subscribes to ~/debug_image.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "exabot/teach_replay/replayer.hpp"

namespace exabot::landmark_navigator {

// The numbers of one processed frame (what LandmarkNavStatus carries).
struct OverlayNumbers {
  std::string state = "following";   // LandmarkNavStatus::state
  int segment = 0;                   // 0-based index, shown 1-based
  int segment_count = 0;
  double distance_m = 0.0;           // along the segment
  double segment_length_m = 0.0;
  double omega_radps = 0.0;          // angular command, positive = turn left
  float confidence = 0.0F;           // LandmarkNavStatus::confidence, [0, 1]
  bool mode_valid = false;
  float mode_px = 0.0F;
  int matched = 0;                   // landmarks that passed the ratio test
  int processed = 0;                 // landmarks matched before the deadline
  int active = 0;                    // landmarks expected at this distance
  bool cut_short = false;            // the frame deadline stopped matching
  double frame_ms = 0.0;             // extraction + matching
};

// The numbers of `result` (navigator output fields beside it).
OverlayNumbers overlay_numbers(const teach_replay::ReplayResult& result, const std::string& state, int segment,
                               int segment_count, double distance_m, double segment_length_m, double omega_radps,
                               float confidence, double frame_ms);

// The text lines of the corner box, top to bottom (pure: tests read the strings):
//   "mode +12.3 px"  (or "mode none")
//   "matches 41/80 of 95"   (" CUT" when the deadline cut matching short)
//   "conf 0.62"
//   "omega +0.12 rad/s"
//   "seg 2/5 1.20/3.00 m"
//   "frame 23.4 ms"
std::vector<std::string> overlay_lines(const OverlayNumbers& numbers);

// The legend entries after the numbers (colour key of the drawing), in this order.
inline constexpr std::array<const char*, 3> kOverlayLegend = {"feature", "landmark", "match"};

// Where the corner box and its text go on a frame of `frame` size (the histogram strip is
// below the frame): the font scale grows with the frame height (0.35 at 240 rows, up to 2).
struct OverlayLayout {
  double font_scale = 0.35;
  int thickness = 1;
  int line_height_px = 12;
  cv::Rect box;                           // the translucent box, inside the frame
  std::vector<cv::Point> text_origins;    // baseline-left of each line
  std::vector<cv::Rect> swatches;         // one colour square per kOverlayLegend entry
  std::vector<cv::Point> legend_origins;
};
OverlayLayout overlay_layout(cv::Size frame, const std::vector<std::string>& lines);

// Size of the overlay of a frame of `frame` size: the frame on top of a histogram strip of
// max(histogram_height_px, 40) rows.
cv::Size overlay_size(cv::Size frame, int histogram_height_px);

// Draws into `out` (CV_8UC3 of overlay_size; (re)created only when it is not already that, so
// a Mat over a message's buffer is drawn in place). image: the frame, CV_8UC1 or CV_8UC3;
// keypoints: its channel-0 features (matches of further channels are not drawn); replayer:
// the predictions, correspondences and histogram of the frame just processed. Returns false,
// leaving `out` untouched, for an empty or unsupported `image`.
bool draw_overlay(const cv::Mat& image, const std::vector<cv::KeyPoint>& keypoints,
                  const teach_replay::SegmentReplayer& replayer, const teach_replay::ReplayResult& result,
                  const OverlayNumbers& numbers, int histogram_height_px, cv::Mat& out);

// Colours (BGR).
inline const cv::Scalar kFeatureColour(0, 255, 0);
inline const cv::Scalar kLandmarkColour(0, 0, 255);
inline const cv::Scalar kMatchColour(0, 255, 255);
inline const cv::Scalar kModeColour(255, 0, 255);

}  // namespace exabot::landmark_navigator
