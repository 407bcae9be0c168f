// BRIEF (Calonder et al., ECCV 2010; thesis 6.5) over a stored pair set: each test compares two
// 9x9 box-smoothed intensities in the 48x48 patch around the keypoint. The box sums come from one
// cv::boxFilter pass over the image (exact integer sums), so a test costs two loads. A constant
// brightness offset adds the same amount to both sums and changes no bit (unless pixels saturate).
#include "detectors.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace exabot::features::detail {

PairExtractor::PairExtractor(PairSet pairs, std::string name) : pairs_(std::move(pairs)), name_(std::move(name)) {
  if (pairs_.empty() || pairs_.size() % 8 != 0) {
    throw ConfigError("pair set for '" + name_ + "'", "size " + std::to_string(pairs_.size()) +
                                                         " is not a positive multiple of 8");
  }
  for (const PairTest& t : pairs_) {
    if (std::abs(t.x1) > kPairOffsetLimit || std::abs(t.y1) > kPairOffsetLimit ||
        std::abs(t.x2) > kPairOffsetLimit || std::abs(t.y2) > kPairOffsetLimit) {
      throw ConfigError("pair set for '" + name_ + "'", "an offset exceeds +-" + std::to_string(kPairOffsetLimit));
    }
  }
}

void PairExtractor::compute(const cv::Mat& gray, std::vector<cv::KeyPoint>& kps, cv::Mat& descriptors) {
  const int bytes = descriptor_bytes();
  if (gray.empty() || gray.type() != CV_8UC1) {
    kps.clear();
    descriptors.create(0, bytes, CV_8U);
    return;
  }
  cv::boxFilter(gray, smoothed_, CV_16U, cv::Size(kBriefKernelSize, kBriefKernelSize), cv::Point(-1, -1), false,
                cv::BORDER_REPLICATE);
  const int step = static_cast<int>(smoothed_.step1());
  if (step != offsets_step_) {
    offsets_.resize(pairs_.size() * 2);
    for (std::size_t i = 0; i < pairs_.size(); ++i) {
      offsets_[2 * i] = pairs_[i].y1 * step + pairs_[i].x1;
      offsets_[2 * i + 1] = pairs_[i].y2 * step + pairs_[i].x2;
    }
    offsets_step_ = step;
  }
  // Keep keypoints whose whole patch plus smoothing kernel lies inside the image.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < kps.size(); ++i) {
    const int x = static_cast<int>(std::lround(kps[i].pt.x)), y = static_cast<int>(std::lround(kps[i].pt.y));
    if (x >= kBriefBorder && y >= kBriefBorder && x < gray.cols - kBriefBorder && y < gray.rows - kBriefBorder) {
      kps[kept++] = kps[i];
    }
  }
  kps.resize(kept);
  descriptors.create(static_cast<int>(kps.size()), bytes, CV_8U);
  const std::uint16_t* base = smoothed_.ptr<std::uint16_t>(0);
  const int* off = offsets_.data();
  for (std::size_t i = 0; i < kps.size(); ++i) {
    const int x = static_cast<int>(std::lround(kps[i].pt.x)), y = static_cast<int>(std::lround(kps[i].pt.y));
    const std::uint16_t* c = base + y * step + x;
    std::uint8_t* d = descriptors.ptr<std::uint8_t>(static_cast<int>(i));
    for (int b = 0; b < bytes; ++b) {
      const int* o = off + 16 * b;
      unsigned v = 0;
      for (int j = 0; j < 8; ++j) v |= static_cast<unsigned>(c[o[2 * j]] < c[o[2 * j + 1]]) << j;
      d[b] = static_cast<std::uint8_t>(v);
    }
  }
}

}  // namespace exabot::features::detail
