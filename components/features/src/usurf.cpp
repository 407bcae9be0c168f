// Upright SURF (Bay, Ess, Tuytelaars, Van Gool, CVIU 2008; thesis 6.2), written from the paper.
// Detector: Fast-Hessian, box-filter approximations of the second derivatives at filter sizes
// 9, 15, 21, 27 (octave 1, doubling the step and the size increments each octave), determinant
// det = Dxx Dyy - (0.9 Dxy)^2 on filters normalised by their area, 3x3x3 non-maximum suppression
// over (x, y, scale) within an octave. Descriptor (upright, no orientation): a 20s x 20s window of
// 4x4 sub-regions, Haar wavelet responses of size 2s at 5x5 samples per sub-region, Gaussian
// weighted (sigma 3.3s), sum dx, sum dy, sum |dx|, sum |dy| per sub-region, unit length.
#include "detectors.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace exabot::features::detail {
namespace {

// Sum of the pixels in [x0, x1) x [y0, y1), clamped to the image; integral is CV_64F.
inline double box(const cv::Mat& ii, int x0, int y0, int x1, int y1) {
  x0 = std::clamp(x0, 0, ii.cols - 1);
  x1 = std::clamp(x1, 0, ii.cols - 1);
  y0 = std::clamp(y0, 0, ii.rows - 1);
  y1 = std::clamp(y1, 0, ii.rows - 1);
  if (x1 <= x0 || y1 <= y0) return 0.0;
  const double* a = ii.ptr<double>(y0);
  const double* b = ii.ptr<double>(y1);
  return b[x1] - b[x0] - a[x1] + a[x0];
}

struct Layer {
  int size;  // filter side L in pixels
  cv::Mat det;
};

void hessian_layer(const cv::Mat& ii, int rows, int cols, int step, Layer& layer) {
  const int L = layer.size, l = L / 3, half = L / 2;
  const double inv_area = 1.0 / (static_cast<double>(L) * L);
  const int out_rows = rows / step, out_cols = cols / step;
  layer.det.create(out_rows, out_cols, CV_32F);
  layer.det.setTo(0);
  for (int r = 0; r < out_rows; ++r) {
    const int y = r * step;
    if (y - half < 0 || y + half >= rows) continue;
    float* d = layer.det.ptr<float>(r);
    for (int c = 0; c < out_cols; ++c) {
      const int x = c * step;
      if (x - half < 0 || x + half >= cols) continue;
      // Dyy: three lobes of height l stacked vertically, width 2l - 1, weights +1 -2 +1.
      const double dyy = box(ii, x - l + 1, y - half, x + l, y + half + 1) -
                         3.0 * box(ii, x - l + 1, y - l / 2, x + l, y + l / 2 + 1);
      const double dxx = box(ii, x - half, y - l + 1, x + half + 1, y + l) -
                         3.0 * box(ii, x - l / 2, y - l + 1, x + l / 2 + 1, y + l);
      const double dxy = box(ii, x + 1, y - l, x + l + 1, y) + box(ii, x - l, y + 1, x, y + l + 1) -
                         box(ii, x - l, y - l, x, y) - box(ii, x + 1, y + 1, x + l + 1, y + l + 1);
      const double xx = dxx * inv_area, yy = dyy * inv_area, xy = dxy * inv_area;
      d[c] = static_cast<float>(xx * yy - 0.81 * xy * xy);
    }
  }
}

}  // namespace

UsurfDetector::UsurfDetector(const DetectorConfig& config) : config_(config) { config_.validate(); }

void UsurfDetector::detect(const cv::Mat& gray, std::vector<cv::KeyPoint>& out, int max_features) {
  out.clear();
  if (gray.empty() || gray.type() != CV_8UC1) return;
  cv::Mat f;
  gray.convertTo(f, CV_64F, 1.0 / 255.0);
  cv::integral(f, integral_, CV_64F);
  const float thr = static_cast<float>(config_.surf_hessian_threshold);
  for (int o = 0; o < config_.surf_octaves; ++o) {
    const int step = 1 << o;
    std::vector<Layer> layers(4);
    for (int i = 0; i < 4; ++i) {
      layers[i].size = 3 * ((1 << (o + 1)) * (i + 1) + 1);
      hessian_layer(integral_, gray.rows, gray.cols, step, layers[i]);
    }
    for (int i = 1; i < 3; ++i) {
      const cv::Mat& cur = layers[i].det;
      const int margin = (layers[i + 1].size / 2) / step + 1;
      for (int r = margin; r < cur.rows - margin; ++r) {
        for (int c = margin; c < cur.cols - margin; ++c) {
          const float v = cur.at<float>(r, c);
          if (v <= thr) continue;
          bool is_max = true;
          for (int di = -1; di <= 1 && is_max; ++di) {
            const cv::Mat& m = layers[i + di].det;
            for (int dr = -1; dr <= 1 && is_max; ++dr) {
              for (int dc = -1; dc <= 1; ++dc) {
                if (di == 0 && dr == 0 && dc == 0) continue;
                if (m.at<float>(r + dr, c + dc) >= v) {
                  is_max = false;
                  break;
                }
              }
            }
          }
          if (!is_max) continue;
          const float scale = 1.2f * static_cast<float>(layers[i].size) / 9.0f;
          out.emplace_back(static_cast<float>(c * step), static_cast<float>(r * step), 9.0f * scale, -1.0f, v, 0,
                           o * 4 + i);
        }
      }
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  if (max_features > 0 && out.size() > static_cast<std::size_t>(max_features)) out.resize(max_features);
}

void UsurfExtractor::compute(const cv::Mat& gray, std::vector<cv::KeyPoint>& kps, cv::Mat& descriptors) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    kps.clear();
    descriptors.create(0, 64, CV_32F);
    return;
  }
  cv::Mat f;
  gray.convertTo(f, CV_64F, 1.0 / 255.0);
  cv::integral(f, integral_, CV_64F);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < kps.size(); ++i) {
    const auto& p = kps[i].pt;
    if (p.x >= 0 && p.y >= 0 && p.x < gray.cols && p.y < gray.rows && kps[i].size > 0) kps[kept++] = kps[i];
  }
  kps.resize(kept);
  descriptors.create(static_cast<int>(kps.size()), 64, CV_32F);
  for (std::size_t k = 0; k < kps.size(); ++k) {
    const double s = std::max(1.0, kps[k].size / 9.0);
    const double kx = kps[k].pt.x, ky = kps[k].pt.y;
    const int h = std::max(1, static_cast<int>(std::lround(s)));  // Haar half-size: filter 2s
    const double inv_two_sigma2 = 1.0 / (2.0 * 3.3 * s * 3.3 * s);
    float* d = descriptors.ptr<float>(static_cast<int>(k));
    double norm2 = 0.0;
    for (int sy = 0; sy < 4; ++sy) {
      for (int sx = 0; sx < 4; ++sx) {
        double sdx = 0, sdy = 0, adx = 0, ady = 0;
        for (int j = 0; j < 5; ++j) {
          for (int i = 0; i < 5; ++i) {
            const double ox = (sx * 5 + i - 10 + 0.5) * s, oy = (sy * 5 + j - 10 + 0.5) * s;
            const int x = static_cast<int>(std::lround(kx + ox)), y = static_cast<int>(std::lround(ky + oy));
            const double dx = box(integral_, x, y - h, x + h, y + h) - box(integral_, x - h, y - h, x, y + h);
            const double dy = box(integral_, x - h, y, x + h, y + h) - box(integral_, x - h, y - h, x + h, y);
            const double w = std::exp(-(ox * ox + oy * oy) * inv_two_sigma2);
            sdx += w * dx;
            sdy += w * dy;
            adx += w * std::fabs(dx);
            ady += w * std::fabs(dy);
          }
        }
        float* cell = d + 4 * (sy * 4 + sx);
        cell[0] = static_cast<float>(sdx);
        cell[1] = static_cast<float>(sdy);
        cell[2] = static_cast<float>(adx);
        cell[3] = static_cast<float>(ady);
        norm2 += sdx * sdx + sdy * sdy + adx * adx + ady * ady;
      }
    }
    const float inv = norm2 > 0 ? static_cast<float>(1.0 / std::sqrt(norm2)) : 0.0f;
    for (int i = 0; i < 64; ++i) d[i] *= inv;
  }
}

}  // namespace exabot::features::detail
