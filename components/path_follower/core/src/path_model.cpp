#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "exabot/path_follower/steps.hpp"

namespace exabot::path_follower {

namespace {

Eigen::Matrix3d to_eigen(const cv::Matx33d& m) {
  Eigen::Matrix3d e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m(r, c);
  return e;
}

// Eq. 4.4 on an Eigen matrix. The minimums T are per HSV channel while eigenvectors mix
// channels, so each eigenvalue is clamped by v^T diag(T) v: exactly T_c when v is channel c's
// axis, and a blend in between (the thesis leaves the pairing unspecified).
Eigen::Matrix3d clamp(const Eigen::Matrix3d& cov, const std::array<double, 3>& t) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov);
  Eigen::Vector3d d = solver.eigenvalues();
  const Eigen::Matrix3d& v = solver.eigenvectors();
  for (int i = 0; i < 3; ++i) {
    const double ti = v(0, i) * v(0, i) * t[0] + v(1, i) * v(1, i) * t[1] + v(2, i) * v(2, i) * t[2];
    d[i] = std::max(d[i], ti);
  }
  return v * d.asDiagonal() * v.transpose();
}

}  // namespace

cv::Matx33d clamp_eigenvalues(const cv::Matx33d& cov, const std::array<double, 3>& min_variance) {
  const Eigen::Matrix3d e = clamp(to_eigen(cov), min_variance);
  cv::Matx33d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = e(r, c);
  return out;
}

double gaussian_distance(const HsvGaussian& a, const HsvGaussian& b, const std::array<double, 3>& min_variance,
                         bool saturation_weighted_hue) {
  Eigen::Vector3d d(hue_difference_deg(a.mean[0], b.mean[0]), a.mean[1] - b.mean[1], a.mean[2] - b.mean[2]);
  if (saturation_weighted_hue) d[0] *= 0.5 * (a.mean[1] + b.mean[1]) / 255.0;
  const Eigen::Matrix3d sum = clamp(to_eigen(a.cov + b.cov), min_variance);
  // The clamped sum is symmetric positive definite when every T_i > 0; LDLT also copes with
  // T = 0 and a singular sum (an infinite distance is then reported as large).
  const Eigen::Vector3d x = sum.ldlt().solve(d);
  const double dist = d.dot(x);
  return std::isfinite(dist) ? dist : std::numeric_limits<double>::max();
}

HsvGaussian merge_gaussians(const HsvGaussian& a, const HsvGaussian& b) {
  HsvGaussian m;
  m.pixel_count = a.pixel_count + b.pixel_count;
  if (m.pixel_count <= 0.0) return a;
  const double wa = a.pixel_count / m.pixel_count, wb = b.pixel_count / m.pixel_count;
  double h = a.mean[0] + wb * hue_difference_deg(b.mean[0], a.mean[0]);
  if (h < 0.0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  m.mean = {h, wa * a.mean[1] + wb * b.mean[1], wa * a.mean[2] + wb * b.mean[2]};
  m.cov = a.cov * wa + b.cov * wb;
  return m;
}

cv::Rect roi_rect(cv::Size frame, const PathModelConfig& config) {
  const int w = std::max(1, static_cast<int>(std::lround(config.roi_width_fraction * frame.width)));
  const int h = std::max(1, static_cast<int>(std::lround(config.roi_height_fraction * frame.height)));
  const int margin = static_cast<int>(std::lround(config.roi_bottom_margin_fraction * frame.height));
  const cv::Rect roi((frame.width - w) / 2, frame.height - margin - h, w, h);
  return roi & cv::Rect(0, 0, frame.width, frame.height);
}

void build_path_mixture(const std::vector<HsvGaussian>& segments, const cv::Mat& labels, const cv::Rect& roi_in,
                        const PathModelConfig& config, std::vector<MixtureElement>& mixture,
                        PathModelScratch& scratch) {
  CV_Assert(labels.type() == CV_32SC1);
  const int count = static_cast<int>(segments.size());
  mixture.clear();
  scratch.roi_pixels.assign(count, 0);
  scratch.element_of.assign(count, -1);
  const cv::Rect roi = roi_in & cv::Rect(0, 0, labels.cols, labels.rows);
  if (roi.area() == 0) return;
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    const std::int32_t* lab = labels.ptr<std::int32_t>(y);
    for (int x = roi.x; x < roi.x + roi.width; ++x) ++scratch.roi_pixels[lab[x]];
  }
  const double roi_area = roi.area();
  for (int i = 0; i < count; ++i) {
    if (scratch.roi_pixels[i] == 0) continue;
    scratch.element_of[i] = static_cast<int>(mixture.size());
    mixture.push_back({segments[i], scratch.roi_pixels[i] / roi_area, false});
  }

  // Pairwise merging (eq. 4.3 under the grouping minimums), globally nearest pair first.
  // Distances are cached and only the merged element's row is recomputed.
  const int m = static_cast<int>(mixture.size());
  std::vector<double>& dist = scratch.distance;
  dist.assign(static_cast<std::size_t>(m) * m, std::numeric_limits<double>::max());
  std::vector<std::uint8_t>& alive = scratch.alive;
  alive.assign(m, 1);
  std::vector<std::int32_t>& merged_into = scratch.merged_into;
  merged_into.resize(m);
  for (int i = 0; i < m; ++i) merged_into[i] = i;
  auto distance = [&](int i, int j) {
    return gaussian_distance(mixture[i].model, mixture[j].model, config.group_min_variance,
                             config.saturation_weighted_hue);
  };
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j) dist[i * m + j] = distance(i, j);
  for (;;) {
    double best = config.group_threshold;
    int bi = -1, bj = -1;
    for (int i = 0; i < m; ++i) {
      if (!alive[i]) continue;
      for (int j = i + 1; j < m; ++j) {
        if (alive[j] && dist[i * m + j] <= best) {
          best = dist[i * m + j];
          bi = i;
          bj = j;
        }
      }
    }
    if (bi < 0) break;
    mixture[bi].model = merge_gaussians(mixture[bi].model, mixture[bj].model);
    mixture[bi].roi_coverage += mixture[bj].roi_coverage;
    alive[bj] = 0;
    merged_into[bj] = bi;
    for (int k = 0; k < m; ++k) {
      if (!alive[k] || k == bi) continue;
      const double d = distance(bi, k);
      if (k < bi) {
        dist[k * m + bi] = d;
      } else {
        dist[bi * m + k] = d;
      }
    }
  }

  // Compact the surviving elements and apply the coverage rule.
  std::vector<std::int32_t>& new_index = scratch.new_index;
  new_index.assign(m, -1);
  int kept_any = 0, out = 0, best_cover = -1;
  for (int i = 0; i < m; ++i) {
    if (!alive[i]) continue;
    new_index[i] = out;
    mixture[out] = mixture[i];
    mixture[out].kept = mixture[out].roi_coverage > config.coverage_fraction;
    kept_any += mixture[out].kept ? 1 : 0;
    if (best_cover < 0 || mixture[out].roi_coverage > mixture[best_cover].roi_coverage) best_cover = out;
    ++out;
  }
  mixture.resize(out);
  if (kept_any == 0 && config.keep_best_if_none_covers && best_cover >= 0) mixture[best_cover].kept = true;
  for (int i = 0; i < count; ++i) {
    int e = scratch.element_of[i];
    if (e < 0) continue;
    while (merged_into[e] != e) e = merged_into[e];
    scratch.element_of[i] = new_index[e];
  }
}

void classify_segments(const std::vector<HsvGaussian>& segments, const std::vector<MixtureElement>& mixture,
                       const PathModelScratch& model_scratch, const PathModelConfig& config,
                       std::vector<std::uint8_t>& is_path) {
  const int count = static_cast<int>(segments.size());
  is_path.assign(count, 0);
  for (int i = 0; i < count; ++i) {
    const int e = i < static_cast<int>(model_scratch.element_of.size()) ? model_scratch.element_of[i] : -1;
    if (e >= 0 && mixture[e].kept) {
      is_path[i] = 1;
      continue;
    }
    if (segments[i].pixel_count <= 0.0) continue;
    for (const MixtureElement& element : mixture) {
      if (!element.kept) continue;
      if (gaussian_distance(segments[i], element.model, config.classify_min_variance,
                            config.saturation_weighted_hue) <= config.classify_threshold) {
        is_path[i] = 1;
        break;
      }
    }
  }
}

void classify_segments_against(const std::vector<HsvGaussian>& segments, const std::vector<HsvGaussian>& models,
                               const PathModelConfig& config, std::vector<std::uint8_t>& is_path) {
  const int count = static_cast<int>(segments.size());
  is_path.assign(count, 0);
  for (int i = 0; i < count; ++i) {
    if (segments[i].pixel_count <= 0.0) continue;
    for (const HsvGaussian& model : models) {
      if (gaussian_distance(segments[i], model, config.classify_min_variance, config.saturation_weighted_hue) <=
          config.classify_threshold) {
        is_path[i] = 1;
        break;
      }
    }
  }
}

void paint_mask(const cv::Mat& labels, const std::vector<std::uint8_t>& is_path, cv::Mat& mask) {
  CV_Assert(labels.type() == CV_32SC1);
  mask.create(labels.size(), CV_8UC1);
  for (int y = 0; y < labels.rows; ++y) {
    const std::int32_t* lab = labels.ptr<std::int32_t>(y);
    std::uint8_t* out = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x) out[x] = is_path[lab[x]] ? 255 : 0;
  }
}

}  // namespace exabot::path_follower
