// Ratio-test matching (thesis 6.9). Binary rows: the best-two kernel of hamming.hpp (the one
// the teach_replay core uses); float rows: OpenCV's BFMatcher.
#include "exabot/features/matching.hpp"

#include <opencv2/features2d.hpp>

#include <cmath>
#include <cstring>

namespace exabot::features {
namespace {

// A contiguous copy when the rows are not (best_two() scans rows of `cols` bytes).
cv::Mat contiguous(const cv::Mat& m) { return m.isContinuous() ? m : m.clone(); }

}  // namespace

std::vector<cv::DMatch> match_ratio(const cv::Mat& query, const cv::Mat& train, int norm, float ratio,
                                    const MatchOptions& options, const std::vector<cv::KeyPoint>* query_kps,
                                    const std::vector<cv::KeyPoint>* train_kps) {
  std::vector<cv::DMatch> matches;
  if (query.empty() || train.empty() || query.cols != train.cols || query.type() != train.type()) return matches;
  const bool use_dy = options.max_vertical_difference_px >= 0.0f && query_kps && train_kps &&
                      query_kps->size() == static_cast<std::size_t>(query.rows) &&
                      train_kps->size() == static_cast<std::size_t>(train.rows);
  std::vector<float> qy, ty;
  if (use_dy) {
    for (const auto& k : *query_kps) qy.push_back(k.pt.y);
    for (const auto& k : *train_kps) ty.push_back(k.pt.y);
  }
  const float max_dy = use_dy ? options.max_vertical_difference_px : -1.0f;

  if (norm == cv::NORM_HAMMING && query.type() == CV_8U) {
    const cv::Mat q = contiguous(query), t = contiguous(train);
    const auto bytes = static_cast<std::size_t>(query.cols);
    std::vector<std::uint8_t> excluded;  // the vertical limit, per query row
    // Two nearest rows of `to` for row i of `from`, with the vertical limit when it is on.
    auto nearest = [&](const cv::Mat& from, const std::vector<float>& from_y, const cv::Mat& to,
                       const std::vector<float>& to_y, int i) {
      if (max_dy >= 0.0f) {
        excluded.resize(static_cast<std::size_t>(to.rows));
        for (int j = 0; j < to.rows; ++j) excluded[j] = std::fabs(from_y[i] - to_y[j]) > max_dy ? 1 : 0;
      }
      return best_two(from.ptr<std::uint8_t>(i), to.data, static_cast<std::size_t>(to.rows),
                      max_dy >= 0.0f ? excluded.data() : nullptr, bytes);
    };
    std::vector<int> back;
    if (options.cross_check) {
      back.resize(static_cast<std::size_t>(train.rows));
      for (int j = 0; j < train.rows; ++j) back[j] = nearest(t, ty, q, qy, j).best_index;
    }
    const int none = no_distance(bytes);
    for (int i = 0; i < query.rows; ++i) {
      const BestTwo b = nearest(q, qy, t, ty, i);
      if (b.best_index < 0) continue;
      const bool pass = b.second_distance == none
                            ? ratio >= 1.0f
                            : static_cast<float>(b.best_distance) < ratio * static_cast<float>(b.second_distance);
      if (!pass) continue;
      if (options.cross_check && back[b.best_index] != i) continue;
      matches.emplace_back(i, b.best_index, static_cast<float>(b.best_distance));
    }
    return matches;
  }

  // Float descriptors (L2): OpenCV brute force; the vertical limit is a mask.
  cv::BFMatcher matcher(norm == cv::NORM_HAMMING ? cv::NORM_HAMMING : cv::NORM_L2);
  cv::Mat mask;
  if (use_dy) {
    mask.create(query.rows, train.rows, CV_8U);
    for (int i = 0; i < query.rows; ++i) {
      for (int j = 0; j < train.rows; ++j) mask.at<std::uint8_t>(i, j) = std::fabs(qy[i] - ty[j]) <= max_dy;
    }
  }
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(query, train, knn, 2, mask);
  std::vector<int> back;
  if (options.cross_check) {
    std::vector<std::vector<cv::DMatch>> rev;
    matcher.knnMatch(train, query, rev, 1, use_dy ? cv::Mat(mask.t()) : cv::Mat());
    back.assign(train.rows, -1);
    for (const auto& r : rev) {
      if (!r.empty()) back[r[0].queryIdx] = r[0].trainIdx;
    }
  }
  for (const auto& k : knn) {
    if (k.empty()) continue;
    const bool pass = k.size() < 2 ? ratio >= 1.0f : k[0].distance < ratio * k[1].distance;
    if (!pass) continue;
    if (options.cross_check && back[k[0].trainIdx] != k[0].queryIdx) continue;
    matches.push_back(k[0]);
  }
  return matches;
}

}  // namespace exabot::features
