// Ratio-test matching (thesis 6.9). Binary rows: own brute force with 64-bit popcount (compiled
// for POPCNT with a generic fallback chosen at load time); float rows: OpenCV's BFMatcher.
#include "exabot/features/matching.hpp"

#include <opencv2/features2d.hpp>

#include <climits>
#include <cmath>
#include <cstring>

namespace exabot::features {
namespace {

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define EXABOT_POPCNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define EXABOT_POPCNT_CLONES
#endif

struct Best2 {
  int best = INT_MAX, second = INT_MAX, best_idx = -1;
};

// Two nearest train rows of every query row; train rows with allowed[j] == 0 are skipped.
EXABOT_POPCNT_CLONES void hamming_knn2(const std::uint8_t* q, int nq, std::size_t q_step, const std::uint8_t* t,
                                       int nt, std::size_t t_step, int bytes, const float* qy, const float* ty,
                                       float max_dy, Best2* out) {
  const int words = bytes / 8;
  for (int i = 0; i < nq; ++i) {
    const std::uint8_t* a = q + i * q_step;
    std::uint64_t aw[16];
    const bool fast = words * 8 == bytes && words <= 16;
    if (fast) std::memcpy(aw, a, bytes);
    Best2 b;
    for (int j = 0; j < nt; ++j) {
      if (max_dy >= 0.0f && std::fabs(qy[i] - ty[j]) > max_dy) continue;
      const std::uint8_t* c = t + j * t_step;
      int d = 0;
      if (fast) {
        for (int w = 0; w < words; ++w) {
          std::uint64_t cw;
          std::memcpy(&cw, c + 8 * w, 8);
          d += __builtin_popcountll(aw[w] ^ cw);
        }
      } else {
        for (int k = 0; k < bytes; ++k) d += __builtin_popcount(static_cast<unsigned>(a[k] ^ c[k]));
      }
      if (d < b.best) {
        b.second = b.best;
        b.best = d;
        b.best_idx = j;
      } else if (d < b.second) {
        b.second = d;
      }
    }
    out[i] = b;
  }
}

}  // namespace

EXABOT_POPCNT_CLONES int hamming_distance(const std::uint8_t* a, const std::uint8_t* b, int bytes) {
  int d = 0, k = 0;
  for (; k + 8 <= bytes; k += 8) {
    std::uint64_t x, y;
    std::memcpy(&x, a + k, 8);
    std::memcpy(&y, b + k, 8);
    d += __builtin_popcountll(x ^ y);
  }
  for (; k < bytes; ++k) d += __builtin_popcount(static_cast<unsigned>(a[k] ^ b[k]));
  return d;
}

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
    std::vector<Best2> fwd(query.rows);
    hamming_knn2(query.data, query.rows, query.step, train.data, train.rows, train.step, query.cols, qy.data(),
                 ty.data(), max_dy, fwd.data());
    std::vector<Best2> bwd;
    if (options.cross_check) {
      bwd.resize(train.rows);
      hamming_knn2(train.data, train.rows, train.step, query.data, query.rows, query.step, query.cols, ty.data(),
                   qy.data(), max_dy, bwd.data());
    }
    for (int i = 0; i < query.rows; ++i) {
      const Best2& b = fwd[i];
      if (b.best_idx < 0) continue;
      const bool pass = b.second == INT_MAX ? ratio >= 1.0f
                                            : static_cast<float>(b.best) < ratio * static_cast<float>(b.second);
      if (!pass) continue;
      if (options.cross_check && bwd[b.best_idx].best_idx != i) continue;
      matches.emplace_back(i, b.best_idx, static_cast<float>(b.best));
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
