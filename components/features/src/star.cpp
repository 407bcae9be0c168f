// STAR / CenSurE detector (Agrawal, Konolige, Blas, ECCV 2008; thesis 6.3), written from the paper.
//
// A "star" of radius n is an upright square of side 2n+1 plus a 45-degree square (diamond) of the
// same radius, both summed in O(1) from two integral images: the upright one (cv::integral) and a
// 45-degree one T(y, x) = sum of the pixels in the upward cone {y' <= y, |x' - x| <= y - y'}.
// In rotated coordinates u = x + y, w = y - x the cone is a quadrant {u' <= u, w' <= w}, so any
// axis-aligned box in (u, w) is a four-lookup sum. A box with an even number of u and w values has
// all four corners on pixel positions; two such boxes offset by one (D_a and D_b below) are
// symmetric under 180-degree rotation about the centre and together weigh a diamond of radius n.
//
// Filter k is bi-level: +1/A_in on the inner star, -1/A_ring on the ring between the inner and the
// outer star (zero response on flat regions), i.e. response = mean(inner) - mean(ring) in grey
// levels. Seven (outer, inner) radius pairs up to a 45-pixel diameter, as the original detector.
// For each pixel the scale with the largest |response| is kept (this contains the 3x3x3
// scale-space maximum test: a pixel that wins over all scales and all neighbours in the
// suppression window is a maximum over every neighbouring scale), then non-maximum suppression
// in a suppress_nonmax_size window, then the two line-suppression tests of the original: a
// Harris-like trace^2/det ratio of the response gradients ("projected", 10) and of the scale-index
// map gradients ("binarized", 8) in a window proportional to the scale.
#include "detectors.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace exabot::features::detail {
namespace {

struct ScalePair {
  int outer, inner;
};
// (outer, inner) radii in pixels; diameter 2*outer+1 = 5, 9, ..., 45.
constexpr ScalePair kScales[] = {{2, 1}, {4, 2}, {6, 3}, {8, 4}, {12, 6}, {16, 8}, {22, 11}};

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define EXABOT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define EXABOT_CLONES
#endif

// Star sums of radius n for pixels x in [x0, x1) of row cy.
EXABOT_CLONES void star_row(const int* __restrict ii, int ii_step, const int* __restrict tt, int t_step,
                            int t_pad, int cy, int n, int x0, int x1, int* __restrict out) {
  const int* b_lo = ii + (cy - n) * ii_step;
  const int* b_hi = ii + (cy + n + 1) * ii_step;
  const int* ta_bot = tt + (cy + n - 1) * t_step + t_pad;
  const int* ta_mid = tt + (cy - 1) * t_step + t_pad;
  const int* ta_top = tt + (cy - n - 1) * t_step + t_pad;
  const int* tb_bot = tt + (cy + n) * t_step + t_pad;
  const int* tb_mid = tt + cy * t_step + t_pad;
  const int* tb_top = tt + (cy - n) * t_step + t_pad;
  for (int x = x0; x < x1; ++x) {
    const int box = b_hi[x + n + 1] - b_lo[x + n + 1] - b_hi[x - n] + b_lo[x - n];
    const int da = ta_bot[x] - ta_mid[x - n] - ta_mid[x + n] + ta_top[x];
    const int db = tb_bot[x] - tb_mid[x - n] - tb_mid[x + n] + tb_top[x];
    out[x] = box + da + db;
  }
}

EXABOT_CLONES void combine_row(const int* __restrict s_in, const int* __restrict s_out, float a, float b,
                               int k, int x0, int x1, float* __restrict best, float* __restrict best_abs,
                               std::uint8_t* __restrict best_k) {
  for (int x = x0; x < x1; ++x) {
    const float r = a * static_cast<float>(s_in[x]) - b * static_cast<float>(s_out[x]);
    const float ar = std::fabs(r);
    const bool better = ar > best_abs[x];
    best[x] = better ? r : best[x];
    best_abs[x] = better ? ar : best_abs[x];
    best_k[x] = better ? static_cast<std::uint8_t>(k) : best_k[x];
  }
}

EXABOT_CLONES void tilted_row(const int* __restrict prev, const int* __restrict prev2, int* __restrict cur,
                              int width) {
  cur[0] = 0;
  cur[width - 1] = 0;
  for (int x = 1; x < width - 1; ++x) cur[x] = prev[x - 1] + prev[x + 1] - prev2[x];
}

}  // namespace

StarDetector::StarDetector(const DetectorConfig& config) : config_(config) {
  config_.validate();
  for (const auto& s : kScales) {
    if (2 * s.outer + 1 > config_.star_max_size_px) break;
    scale_count_++;
  }
}

void StarDetector::compute_integrals(const cv::Mat& gray) {
  cv::integral(gray, integral_, CV_32S);
  const int rows = gray.rows, cols = gray.cols;
  // Padding: a cone at row y spans y pixels either side, so row y is exact within the image
  // when the padded row is computed over [x - y, x + y]; padding by `rows` keeps every lookup
  // inside the image exact (errors from the array edge travel one column per row).
  t_pad_ = rows + 1;
  t_step_ = cols + 2 * t_pad_;
  tilted_.assign(static_cast<std::size_t>(rows) * t_step_, 0);
  zero_row_.assign(t_step_, 0);
  const int* zero = zero_row_.data();
  for (int y = 0; y < rows; ++y) {
    const int* prev = y >= 1 ? &tilted_[(y - 1) * t_step_] : zero;
    const int* prev2 = y >= 2 ? &tilted_[(y - 2) * t_step_] : zero;
    int* cur = &tilted_[y * t_step_];
    tilted_row(prev, prev2, cur, t_step_);
    const std::uint8_t* img = gray.ptr<std::uint8_t>(y);
    const std::uint8_t* img_prev = y >= 1 ? gray.ptr<std::uint8_t>(y - 1) : nullptr;
    int* c = cur + t_pad_;
    if (img_prev) {
      for (int x = 0; x < cols; ++x) c[x] += static_cast<int>(img[x]) + static_cast<int>(img_prev[x]);
    } else {
      for (int x = 0; x < cols; ++x) c[x] += static_cast<int>(img[x]);
    }
  }
}

void StarDetector::compute_responses(const cv::Mat& gray) {
  const int rows = gray.rows, cols = gray.cols;
  const int max_r = kScales[scale_count_ - 1].outer;
  border_ = max_r + 2;
  best_.create(rows, cols, CV_32F);
  best_abs_.create(rows, cols, CV_32F);
  best_k_.create(rows, cols, CV_8U);
  best_.setTo(0);
  best_abs_.setTo(0);
  best_k_.setTo(0);
  if (rows <= 2 * border_ || cols <= 2 * border_) return;

  // Distinct radii used by the active scales, and per scale the weights of S_in and S_out.
  std::vector<int> radii;
  for (int k = 0; k < scale_count_; ++k) {
    radii.push_back(kScales[k].inner);
    radii.push_back(kScales[k].outer);
  }
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  auto radius_index = [&](int n) {
    return static_cast<int>(std::lower_bound(radii.begin(), radii.end(), n) - radii.begin());
  };
  auto area = [](int n) { return static_cast<double>((2 * n + 1) * (2 * n + 1) + 4 * n * n); };
  sums_.assign(radii.size() * static_cast<std::size_t>(cols), 0);

  const int* ii = integral_.ptr<int>(0);
  const int ii_step = static_cast<int>(integral_.step1());
  const int x0 = border_, x1 = cols - border_;
  for (int y = border_; y < rows - border_; ++y) {
    for (std::size_t j = 0; j < radii.size(); ++j) {
      star_row(ii, ii_step, tilted_.data(), t_step_, t_pad_, y, radii[j], x0, x1, &sums_[j * cols]);
    }
    float* best = best_.ptr<float>(y);
    float* best_abs = best_abs_.ptr<float>(y);
    std::uint8_t* best_k = best_k_.ptr<std::uint8_t>(y);
    for (int k = 0; k < scale_count_; ++k) {
      const double a_in = area(kScales[k].inner), a_out = area(kScales[k].outer);
      const double ring = a_out - a_in;
      // r = S_in / A_in - (S_out - S_in) / ring
      const float a = static_cast<float>(1.0 / a_in + 1.0 / ring);
      const float b = static_cast<float>(1.0 / ring);
      combine_row(&sums_[radius_index(kScales[k].inner) * cols], &sums_[radius_index(kScales[k].outer) * cols],
                  a, b, k, x0, x1, best, best_abs, best_k);
    }
  }
}

int StarDetector::star_sum(int cx, int cy, int n) const {
  int v = 0;
  std::vector<int> row(static_cast<std::size_t>(integral_.cols), 0);
  star_row(integral_.ptr<int>(0), static_cast<int>(integral_.step1()), tilted_.data(), t_step_, t_pad_, cy, n, cx,
           cx + 1, row.data());
  v = row[cx];
  return v;
}

bool StarDetector::is_line(int x, int y, int k) const {
  // Window half-size grows with the filter (the original uses a window proportional to the
  // scale); at least 2 pixels so the gradients see the blob's flanks.
  const int r = std::max(2, kScales[k].inner);
  double pxx = 0, pyy = 0, pxy = 0, bxx = 0, byy = 0, bxy = 0;
  for (int v = y - r; v <= y + r; ++v) {
    const float* rm = best_.ptr<float>(v);
    const float* ru = best_.ptr<float>(v - 1);
    const float* rd = best_.ptr<float>(v + 1);
    const std::uint8_t* km = best_k_.ptr<std::uint8_t>(v);
    const std::uint8_t* ku = best_k_.ptr<std::uint8_t>(v - 1);
    const std::uint8_t* kd = best_k_.ptr<std::uint8_t>(v + 1);
    for (int u = x - r; u <= x + r; ++u) {
      const double dx = rm[u + 1] - rm[u - 1];
      const double dy = rd[u] - ru[u];
      pxx += dx * dx;
      pyy += dy * dy;
      pxy += dx * dy;
      const double kx = static_cast<double>(km[u + 1]) - km[u - 1];
      const double ky = static_cast<double>(kd[u]) - ku[u];
      bxx += kx * kx;
      byy += ky * ky;
      bxy += kx * ky;
    }
  }
  const double p_trace = pxx + pyy, p_det = pxx * pyy - pxy * pxy;
  if (p_trace * p_trace >= config_.star_line_threshold_projected * p_det) return true;
  const double b_trace = bxx + byy, b_det = bxx * byy - bxy * bxy;
  if (b_trace > 0 && b_trace * b_trace >= config_.star_line_threshold_binarized * b_det) return true;
  return false;
}

void StarDetector::detect(const cv::Mat& gray_in, std::vector<cv::KeyPoint>& out, int max_features) {
  out.clear();
  if (gray_in.empty() || gray_in.type() != CV_8UC1 || scale_count_ == 0) return;
  const cv::Mat gray = gray_in.isContinuous() ? gray_in : gray_in.clone();
  compute_integrals(gray);
  compute_responses(gray);

  const int half = config_.star_suppress_nonmax_size_px / 2;
  const int line_r = std::max(2, kScales[scale_count_ - 1].inner) + 1;
  const int margin = border_ + std::max(half, line_r);
  const int rows = gray.rows, cols = gray.cols;
  const float thr = config_.star_response_threshold;
  // Non-maximum suppression: a separable max filter (cv::dilate, SIMD) finds the window maxima;
  // only pixels equal to it are examined further. Ties (plateaus): the first in raster order wins.
  cv::dilate(best_abs_, dilated_, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * half + 1, 2 * half + 1)));
  candidates_.clear();
  for (int y = margin; y < rows - margin; ++y) {
    const float* a = best_abs_.ptr<float>(y);
    const float* m = dilated_.ptr<float>(y);
    for (int x = margin; x < cols - margin; ++x) {
      const float v = a[x];
      if (v != m[x] || v < thr || v <= 0.0f) continue;
      bool first = true;
      for (int dy = -half; dy <= 0 && first; ++dy) {
        const float* row = best_abs_.ptr<float>(y + dy);
        const int dx_end = dy < 0 ? half : -1;
        for (int dx = -half; dx <= dx_end; ++dx) {
          if (row[x + dx] == v) {
            first = false;
            break;
          }
        }
      }
      if (first) candidates_.push_back({v, y * cols + x});
    }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& l, const Candidate& r) {
    return l.response != r.response ? l.response > r.response : l.index < r.index;
  });
  const std::size_t limit = max_features > 0 ? static_cast<std::size_t>(max_features) : candidates_.size();
  out.reserve(std::min(limit, candidates_.size()));
  for (const Candidate& c : candidates_) {
    if (out.size() >= limit) break;
    const int y = c.index / cols, x = c.index % cols;
    const int k = best_k_.at<std::uint8_t>(y, x);
    if (is_line(x, y, k)) continue;
    cv::KeyPoint kp(static_cast<float>(x), static_cast<float>(y), static_cast<float>(2 * kScales[k].outer + 1),
                    -1.0f, c.response, 0, k);
    out.push_back(kp);
  }
}

}  // namespace exabot::features::detail
