// Heading (horizontal displacement) estimation from matched features, thesis 6.10.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace exabot::features {

struct HistogramVoteResult {
  bool ok = false;               // false: h_max <= h_sec + e (or no data): report failure
  float displacement_px = 0.0f;  // mean of the differences in the winning bin (valid if ok)
  int h_max = 0;                 // count of the highest bin
  int h_sec = 0;                 // count of the second highest bin of the same histogram
};

// Thesis 6.10.3. dx_px: horizontal differences d_i (train x - query x). For each offset
// o = 0..bin_width_px-1 a histogram of bins of width bin_width_px over d_i + o is built; the
// histogram holding the highest bin wins (ties: smallest offset). If h_max > h_sec + e the
// displacement is the mean of the d_i in that bin, else failure. bin_width_px in [1, 512],
// e >= 0; invalid arguments give ok = false (per-frame path, does not throw).
HistogramVoteResult histogram_vote(const std::vector<float>& dx_px, int bin_width_px = 20, int e = 2);

struct EpipolarConfig {
  double focal_px = 2000.0;         // pinhole focal length; > 0 (stromovka: ~35 px per degree)
  double cx_px = -1.0, cy_px = -1.0;  // principal point; < 0 = image centre
  double ransac_threshold_px = 1.0; // max distance to the epipolar line; > 0
  double ransac_confidence = 0.99;  // (0, 1)
  int min_matches = 8;              // >= 8
  void validate() const;            // throws ConfigError
};

struct EpipolarResult {
  bool ok = false;
  double yaw_rad = 0.0;          // rotation about the camera's vertical axis, 2nd view vs 1st
  double displacement_px = 0.0;  // focal_px * tan(yaw): the equivalent horizontal shift
  int inliers = 0;
};

// Thesis 6.10.2: RANSAC fundamental matrix (OpenCV), E = K^T F K, SVD into the four (R, t)
// candidates, cheirality (most triangulated points in front of both cameras), yaw from R.
// p1[i] in image 1 corresponds to p2[i] in image 2. Returns ok = false on failure.
EpipolarResult epipolar_heading(const std::vector<cv::Point2f>& p1, const std::vector<cv::Point2f>& p2,
                                const cv::Size& image_size, const EpipolarConfig& config = {});

}  // namespace exabot::features
