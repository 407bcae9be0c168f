// Internal: concrete detectors and extractors behind make_detector / make_extractor.
#pragma once

#include "exabot/features/features.hpp"

#include <opencv2/features2d.hpp>

#include <cstdint>
#include <vector>

namespace exabot::features::detail {

class StarDetector final : public Detector {
 public:
  explicit StarDetector(const DetectorConfig& config);
  void detect(const cv::Mat& gray, std::vector<cv::KeyPoint>& out, int max_features) override;
  std::string name() const override { return "star"; }
  // Star sum (upright square + both half-diamonds, see star.cpp) of radius n at (cx, cy) from the
  // integral images of the last detect() call; for tests. Requires n + 1 <= cy < rows - n - 1 and
  // n <= cx < cols - n - 1.
  int star_sum(int cx, int cy, int n) const;
  int scale_count() const { return scale_count_; }

 private:
  struct Candidate {
    float response;
    int index;
  };
  void compute_integrals(const cv::Mat& gray);
  void compute_responses(const cv::Mat& gray);
  bool is_line(int x, int y, int k) const;

  DetectorConfig config_;
  int scale_count_ = 0;
  int border_ = 0;
  cv::Mat integral_;                 // CV_32S (rows+1) x (cols+1)
  std::vector<int> tilted_;          // 45-degree cone sums, rows x t_step_
  std::vector<int> zero_row_;        // rows -1 and -2 of tilted_
  int t_step_ = 0, t_pad_ = 0;
  std::vector<int> sums_;            // star sums of one row, per radius
  cv::Mat best_, best_abs_, best_k_, dilated_; // per pixel: signed response, |response|, scale index
  std::vector<Candidate> candidates_;
};

// Upright SURF (Bay et al., CVIU 2008): Fast-Hessian detector.
class UsurfDetector final : public Detector {
 public:
  explicit UsurfDetector(const DetectorConfig& config);
  void detect(const cv::Mat& gray, std::vector<cv::KeyPoint>& out, int max_features) override;
  std::string name() const override { return "usurf"; }

 private:
  DetectorConfig config_;
  cv::Mat integral_;
};

// Upright SURF 64-float descriptor.
class UsurfExtractor final : public Extractor {
 public:
  void compute(const cv::Mat& gray, std::vector<cv::KeyPoint>& kps, cv::Mat& descriptors) override;
  int norm_type() const override { return cv::NORM_L2; }
  int descriptor_bytes() const override { return 64 * 4; }
  std::string name() const override { return "usurf"; }

 private:
  cv::Mat integral_;
};

// BRIEF over a pair set (BRIEF itself, its 16/64-byte variants, GRIEF).
class PairExtractor final : public Extractor {
 public:
  PairExtractor(PairSet pairs, std::string name);
  void compute(const cv::Mat& gray, std::vector<cv::KeyPoint>& kps, cv::Mat& descriptors) override;
  int norm_type() const override { return cv::NORM_HAMMING; }
  int descriptor_bytes() const override { return static_cast<int>(pairs_.size() / 8); }
  std::string name() const override { return name_; }

 private:
  PairSet pairs_;
  std::string name_;
  cv::Mat smoothed_;                // CV_16U 9x9 box sums
  std::vector<int> offsets_;        // per test: offset of p1 and p2 in smoothed_ elements
  int offsets_step_ = -1;
};

// OpenCV Feature2D adapters (SIFT, ORB, BRISK, FAST).
class OpenCvDetector final : public Detector {
 public:
  OpenCvDetector(std::string name, const DetectorConfig& config);
  void detect(const cv::Mat& gray, std::vector<cv::KeyPoint>& out, int max_features) override;
  std::string name() const override { return name_; }

 private:
  std::string name_;
  DetectorConfig config_;
  cv::Ptr<cv::Feature2D> impl_;
  int impl_features_ = -1;
};

class OpenCvExtractor final : public Extractor {
 public:
  explicit OpenCvExtractor(std::string name);
  void compute(const cv::Mat& gray, std::vector<cv::KeyPoint>& kps, cv::Mat& descriptors) override;
  int norm_type() const override { return impl_->defaultNorm(); }
  int descriptor_bytes() const override;
  std::string name() const override { return name_; }

 private:
  std::string name_;
  cv::Ptr<cv::Feature2D> impl_;
};

}  // namespace exabot::features::detail
