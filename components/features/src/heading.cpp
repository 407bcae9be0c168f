// Heading estimation from matches: histogram voting (thesis 6.10.3) and the epipolar method
// (thesis 6.10.2).
#include "exabot/features/heading.hpp"

#include "exabot/features/features.hpp"

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>

namespace exabot::features {

HistogramVoteResult histogram_vote(const std::vector<float>& dx_px, int bin_width_px, int e) {
  HistogramVoteResult result;
  if (dx_px.empty() || bin_width_px < 1 || bin_width_px > 512 || e < 0) return result;
  float lo = dx_px[0], hi = dx_px[0];
  for (float d : dx_px) {
    if (!std::isfinite(d)) return result;  // NaN or inf: no meaningful vote
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  if (!std::isfinite(lo) || !std::isfinite(hi)) return result;
  const double base = std::floor(lo) - bin_width_px;  // all d_i + o - base >= 0
  const int bins = static_cast<int>((hi - base + bin_width_px) / bin_width_px) + 2;
  std::vector<int> hist(bins);
  int best_count = -1, best_offset = 0, best_bin = 0, best_second = 0;
  for (int o = 0; o < bin_width_px; ++o) {
    std::fill(hist.begin(), hist.end(), 0);
    for (float d : dx_px) hist[static_cast<int>((d + o - base) / bin_width_px)]++;
    int top = -1, top_bin = 0, second = 0;
    for (int b = 0; b < bins; ++b) {
      if (hist[b] > top) {
        second = std::max(second, top);
        top = hist[b];
        top_bin = b;
      } else {
        second = std::max(second, hist[b]);
      }
    }
    if (top > best_count) {
      best_count = top;
      best_offset = o;
      best_bin = top_bin;
      best_second = second;
    }
  }
  result.h_max = best_count;
  result.h_sec = best_second;
  double sum = 0.0;
  int n = 0;
  for (float d : dx_px) {
    if (static_cast<int>((d + best_offset - base) / bin_width_px) == best_bin) {
      sum += d;
      ++n;
    }
  }
  result.displacement_px = n > 0 ? static_cast<float>(sum / n) : 0.0f;
  result.ok = n > 0 && result.h_max > result.h_sec + e;
  return result;
}

void EpipolarConfig::validate() const {
  if (!(focal_px > 0)) throw ConfigError("EpipolarConfig.focal_px", "must be > 0");
  if (!(ransac_threshold_px > 0)) throw ConfigError("EpipolarConfig.ransac_threshold_px", "must be > 0");
  if (!(ransac_confidence > 0 && ransac_confidence < 1))
    throw ConfigError("EpipolarConfig.ransac_confidence", "must be in (0, 1)");
  if (min_matches < 8) throw ConfigError("EpipolarConfig.min_matches", "must be >= 8");
}

namespace {

// Linear triangulation of normalised points with P1 = [I | 0], P2 = [R | t]; returns true when
// the point has positive depth in both cameras.
bool in_front(const cv::Matx33d& R, const cv::Vec3d& t, const cv::Point2d& a, const cv::Point2d& b) {
  cv::Matx44d A;
  const cv::Matx34d P1(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0);
  const cv::Matx34d P2(R(0, 0), R(0, 1), R(0, 2), t[0], R(1, 0), R(1, 1), R(1, 2), t[1], R(2, 0), R(2, 1),
                       R(2, 2), t[2]);
  for (int c = 0; c < 4; ++c) {
    A(0, c) = a.x * P1(2, c) - P1(0, c);
    A(1, c) = a.y * P1(2, c) - P1(1, c);
    A(2, c) = b.x * P2(2, c) - P2(0, c);
    A(3, c) = b.y * P2(2, c) - P2(1, c);
  }
  cv::Mat w, u, vt;
  cv::SVD::compute(cv::Mat(A), w, u, vt, cv::SVD::FULL_UV);
  cv::Vec4d X(vt.at<double>(3, 0), vt.at<double>(3, 1), vt.at<double>(3, 2), vt.at<double>(3, 3));
  if (std::fabs(X[3]) < 1e-12) return false;
  const cv::Vec3d p(X[0] / X[3], X[1] / X[3], X[2] / X[3]);
  const cv::Vec3d q = R * p + t;
  return p[2] > 0 && q[2] > 0;
}

}  // namespace

EpipolarResult epipolar_heading(const std::vector<cv::Point2f>& p1, const std::vector<cv::Point2f>& p2,
                                const cv::Size& image_size, const EpipolarConfig& config) {
  EpipolarResult result;
  if (p1.size() != p2.size() || static_cast<int>(p1.size()) < std::max(8, config.min_matches)) return result;
  if (!(config.focal_px > 0)) return result;
  const double cx = config.cx_px >= 0 ? config.cx_px : image_size.width / 2.0;
  const double cy = config.cy_px >= 0 ? config.cy_px : image_size.height / 2.0;
  std::vector<std::uint8_t> inlier_mask;
  cv::Mat F = cv::findFundamentalMat(p1, p2, cv::FM_RANSAC, config.ransac_threshold_px, config.ransac_confidence,
                                     inlier_mask);
  if (F.rows != 3 || F.cols != 3) return result;
  const cv::Matx33d K(config.focal_px, 0, cx, 0, config.focal_px, cy, 0, 0, 1);
  const cv::Matx33d E = K.t() * cv::Matx33d(F) * K;
  cv::Mat w, u, vt;
  cv::SVD::compute(cv::Mat(E), w, u, vt, cv::SVD::FULL_UV);
  cv::Matx33d U(u), Vt(vt);
  if (cv::determinant(U) < 0) U = -U;
  if (cv::determinant(Vt) < 0) Vt = -Vt;
  const cv::Matx33d W(0, -1, 0, 1, 0, 0, 0, 0, 1);
  const cv::Matx33d Ra = U * W * Vt, Rb = U * W.t() * Vt;
  const cv::Vec3d tu(U(0, 2), U(1, 2), U(2, 2));
  const cv::Matx33d Rs[4] = {Ra, Ra, Rb, Rb};
  const cv::Vec3d ts[4] = {tu, -tu, tu, -tu};
  int best = -1, best_count = -1;
  std::vector<cv::Point2d> n1, n2;
  for (std::size_t i = 0; i < p1.size(); ++i) {
    if (!inlier_mask.empty() && !inlier_mask[i]) continue;
    n1.emplace_back((p1[i].x - cx) / config.focal_px, (p1[i].y - cy) / config.focal_px);
    n2.emplace_back((p2[i].x - cx) / config.focal_px, (p2[i].y - cy) / config.focal_px);
  }
  result.inliers = static_cast<int>(n1.size());
  if (result.inliers < 8) return result;
  for (int c = 0; c < 4; ++c) {
    int count = 0;
    for (std::size_t i = 0; i < n1.size(); ++i) count += in_front(Rs[c], ts[c], n1[i], n2[i]);
    if (count > best_count) {
      best_count = count;
      best = c;
    }
  }
  const cv::Matx33d& R = Rs[best];
  // x2 = R x1 (+t): a rotation by yaw about the vertical (y) axis moves distant points
  // horizontally by about focal * tan(yaw). Yaw about y from R: atan2(R02, R22).
  result.yaw_rad = std::atan2(R(0, 2), R(2, 2));
  result.displacement_px = config.focal_px * std::tan(result.yaw_rad);
  result.ok = best_count > 0;
  return result;
}

}  // namespace exabot::features
