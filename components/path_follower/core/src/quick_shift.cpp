// Ours, written from Vedaldi & Soatto (ECCV 2008) and thesis 4.5.2 / Algorithm 3.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "exabot/path_follower/steps.hpp"

namespace exabot::path_follower {

int segment_quick_shift(const cv::Mat& bgr, const SegmentationConfig& config, cv::Mat& labels) {
  CV_Assert(bgr.type() == CV_8UC3);
  cv::Mat small;
  const int step = config.graph_grid_step;
  const cv::Mat& img = [&]() -> const cv::Mat& {
    if (step <= 1) return bgr;
    cv::resize(bgr, small, cv::Size((bgr.cols + step - 1) / step, (bgr.rows + step - 1) / step), 0, 0,
               cv::INTER_AREA);
    return small;
  }();
  const int w = img.cols, h = img.rows, n = w * h;
  labels.create(bgr.size(), CV_32SC1);
  if (n == 0) return 0;

  const float sigma = static_cast<float>(config.quickshift_sigma);
  const float ratio2 = static_cast<float>(config.quickshift_ratio * config.quickshift_ratio);
  const float inv_two_sigma2 = 1.0f / (2.0f * sigma * sigma);
  const float tau2 = static_cast<float>(config.quickshift_tau * config.quickshift_tau);
  const int density_radius = static_cast<int>(std::ceil(3.0 * sigma));
  const int link_radius = static_cast<int>(std::ceil(config.quickshift_tau));

  auto colour_d2 = [&](int x0, int y0, int x1, int y1) {
    const std::uint8_t* a = img.ptr<std::uint8_t>(y0) + 3 * x0;
    const std::uint8_t* b = img.ptr<std::uint8_t>(y1) + 3 * x1;
    const float d0 = float(a[0]) - float(b[0]), d1 = float(a[1]) - float(b[1]), d2 = float(a[2]) - float(b[2]);
    return ratio2 * (d0 * d0 + d1 * d1 + d2 * d2);
  };

  // Parzen density (Algorithm 3, COMPUTEDENSITY). The kernel is truncated at 3 sigma in the
  // joint position+colour space (the spatial window already truncates position there), which
  // skips the exp() for most neighbours in textured areas.
  const float cutoff2 = 9.0f * sigma * sigma;
  std::vector<float> density(n, 0.0f);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float e = 0.0f;
      const int y0 = std::max(0, y - density_radius), y1 = std::min(h - 1, y + density_radius);
      const int x0 = std::max(0, x - density_radius), x1 = std::min(w - 1, x + density_radius);
      for (int v = y0; v <= y1; ++v) {
        for (int u = x0; u <= x1; ++u) {
          const float d2 = float((u - x) * (u - x) + (v - y) * (v - y)) + colour_d2(x, y, u, v);
          if (d2 < cutoff2) e += std::exp(-d2 * inv_two_sigma2);
        }
      }
      density[y * w + x] = e;
    }
  }

  // Links to the nearest higher-density pixel within tau (LINKNEIGHBORS). Ties in density are
  // broken by pixel index so that flat regions still form trees instead of cycles.
  std::vector<std::int32_t> parent(n);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int p = y * w + x;
      float best = std::numeric_limits<float>::max();
      int best_q = p;
      const int y0 = std::max(0, y - link_radius), y1 = std::min(h - 1, y + link_radius);
      const int x0 = std::max(0, x - link_radius), x1 = std::min(w - 1, x + link_radius);
      for (int v = y0; v <= y1; ++v) {
        for (int u = x0; u <= x1; ++u) {
          const int q = v * w + u;
          const bool higher = density[q] > density[p] || (density[q] == density[p] && q > p);
          if (!higher) continue;
          const float d2 = float((u - x) * (u - x) + (v - y) * (v - y)) + colour_d2(x, y, u, v);
          if (d2 < tau2 && d2 < best) {
            best = d2;
            best_q = q;
          }
        }
      }
      parent[p] = best_q;
    }
  }

  // Roots (pixels without a parent) are the modes; every tree is one segment.
  std::vector<std::int32_t> root_label(n, -1);
  std::vector<std::int32_t> label_of(n, -1);
  int count = 0;
  for (int p = 0; p < n; ++p) {
    int r = p;
    while (parent[r] != r && label_of[r] < 0) r = parent[r];
    int lab;
    if (label_of[r] >= 0) {
      lab = label_of[r];
    } else {
      if (root_label[r] < 0) root_label[r] = count++;
      lab = root_label[r];
    }
    for (int q = p; label_of[q] < 0; q = parent[q]) {
      label_of[q] = lab;
      if (parent[q] == q) break;
    }
  }
  cv::Mat small_labels(h, w, CV_32SC1, label_of.data());
  if (step > 1) {
    cv::resize(small_labels, labels, bgr.size(), 0, 0, cv::INTER_NEAREST);
  } else {
    small_labels.copyTo(labels);
  }
  return count;
}

}  // namespace exabot::path_follower
