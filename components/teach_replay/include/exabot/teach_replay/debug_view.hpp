#pragma once
// Debug overlay like thesis Fig. 5.2: current features (green), predicted map landmarks
// (red), correspondences (yellow lines) and the histogram of differences with its mode
// (bottom strip). Plain OpenCV drawing; not used by the cores.

#include <vector>

#include <opencv2/core.hpp>

#include "exabot/teach_replay/replayer.hpp"

namespace exabot::teach_replay {

// image: the frame (CV_8UC1 or CV_8UC3); keypoints: its channel-0 features (correspondences of
// further descriptor channels are not drawn). Returns a new BGR image, the frame on top and a
// histogram strip of histogram_height_px below it.
cv::Mat draw_debug(const cv::Mat& image, const std::vector<cv::KeyPoint>& keypoints,
                   const SegmentReplayer& replayer, const ReplayResult& result,
                   int histogram_height_px = 120);

}  // namespace exabot::teach_replay
