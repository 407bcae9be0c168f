// Descriptor matching with Lowe's ratio test (thesis 6.9: accept if best < 0.8 * second best).
#pragma once

#include <opencv2/core.hpp>

#include "exabot/features/hamming.hpp"  // hamming_distance, best_two

#include <cstdint>
#include <vector>

namespace exabot::features {

struct MatchOptions {
  bool cross_check = false;  // keep only mutual nearest neighbours
  // Reject pairs whose keypoints differ vertically by more than this (pixels); < 0 = no limit.
  // Needs query_kps and train_kps passed to match_ratio.
  float max_vertical_difference_px = -1.0f;
};

// For every query row: nearest and second-nearest train rows; a match (queryIdx, trainIdx,
// distance) is returned when best < ratio * second (no match with fewer than 2 train rows,
// unless ratio >= 1). norm: cv::NORM_HAMMING for CV_8U rows, cv::NORM_L2 for CV_32F rows.
// Keypoints are needed only for the vertical limit (may be null otherwise).
std::vector<cv::DMatch> match_ratio(const cv::Mat& query, const cv::Mat& train, int norm,
                                    float ratio = 0.8f, const MatchOptions& options = {},
                                    const std::vector<cv::KeyPoint>* query_kps = nullptr,
                                    const std::vector<cv::KeyPoint>* train_kps = nullptr);

}  // namespace exabot::features
