// Ours, written from the description in Felzenszwalb & Huttenlocher (IJCV 2004) and thesis
// 4.5.1. Differences from the textbook version, all for speed: 4-connectivity instead of 8,
// no Gaussian pre-smoothing (the pipeline's median blur plays that role), integer weights so
// the edges sort in linear time, optional grid subsampling.
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/segmentation.hpp>

#include "exabot/path_follower/steps.hpp"

namespace exabot::path_follower {

namespace {

constexpr int kMaxWeight = 442;  // ceil(sqrt(3) * 255)

inline std::int32_t find_root(std::vector<std::int32_t>& parent, std::int32_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

inline int colour_distance(const std::uint8_t* a, const std::uint8_t* b) {
  const int d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return static_cast<int>(std::sqrt(static_cast<float>(d0 * d0 + d1 * d1 + d2 * d2)) + 0.5f);
}

const cv::Mat& subsample(const cv::Mat& bgr, int step, cv::Mat& small) {
  if (step <= 1) return bgr;
  cv::resize(bgr, small, cv::Size((bgr.cols + step - 1) / step, (bgr.rows + step - 1) / step), 0, 0,
             cv::INTER_AREA);
  return small;
}

void upsample_labels(const cv::Mat& small_labels, cv::Size size, cv::Mat& labels) {
  cv::resize(small_labels, labels, size, 0, 0, cv::INTER_NEAREST);
}

}  // namespace

int segment_graph(const cv::Mat& bgr, const SegmentationConfig& config, cv::Mat& labels,
                  GraphSegmentationScratch& s) {
  CV_Assert(bgr.type() == CV_8UC3);
  const int step = config.graph_grid_step;
  const cv::Mat& img = subsample(bgr, step, s.small);
  const int w = img.cols, h = img.rows, n = w * h;
  if (n == 0) {
    labels.create(bgr.size(), CV_32SC1);
    return 0;
  }

  // Edge e = 2 * pixel + dir (dir 0: right neighbour, 1: lower neighbour). Invalid edges
  // (off the image) get the sentinel weight kMaxWeight + 1 and are never sorted in.
  s.weights.assign(static_cast<std::size_t>(2) * n, kMaxWeight + 1);
  s.histogram.assign(kMaxWeight + 2, 0);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = img.ptr<std::uint8_t>(y);
    const std::uint8_t* below = y + 1 < h ? img.ptr<std::uint8_t>(y + 1) : nullptr;
    std::uint16_t* wrow = s.weights.data() + static_cast<std::size_t>(2) * y * w;
    for (int x = 0; x < w; ++x) {
      if (x + 1 < w) {
        const int d = colour_distance(row + 3 * x, row + 3 * (x + 1));
        wrow[2 * x] = static_cast<std::uint16_t>(d);
        ++s.histogram[d];
      }
      if (below != nullptr) {
        const int d = colour_distance(row + 3 * x, below + 3 * x);
        wrow[2 * x + 1] = static_cast<std::uint16_t>(d);
        ++s.histogram[d];
      }
    }
  }
  // Counting sort: prefix sums give each weight's first slot.
  std::uint32_t total = 0;
  for (int i = 0; i <= kMaxWeight; ++i) {
    const std::uint32_t c = s.histogram[i];
    s.histogram[i] = total;
    total += c;
  }
  s.order.resize(total);
  for (std::uint32_t e = 0; e < static_cast<std::uint32_t>(2 * n); ++e) {
    const int wgt = s.weights[e];
    if (wgt <= kMaxWeight) s.order[s.histogram[wgt]++] = e;
  }

  s.parent.resize(n);
  s.size.assign(n, 1);
  s.threshold.assign(n, static_cast<float>(config.graph_k));  // Int(C) + k/|C| with Int = 0
  for (int i = 0; i < n; ++i) s.parent[i] = i;
  const float k = static_cast<float>(config.graph_k);

  auto endpoints = [w](std::uint32_t e, std::int32_t& a, std::int32_t& b) {
    a = static_cast<std::int32_t>(e >> 1);
    b = (e & 1u) ? a + w : a + 1;
  };
  for (const std::uint32_t e : s.order) {
    std::int32_t a, b;
    endpoints(e, a, b);
    a = find_root(s.parent, a);
    b = find_root(s.parent, b);
    if (a == b) continue;
    const float wgt = s.weights[e];
    if (wgt <= s.threshold[a] && wgt <= s.threshold[b]) {
      if (s.size[a] < s.size[b]) std::swap(a, b);
      s.parent[b] = a;
      s.size[a] += s.size[b];
      // Edges arrive in non-decreasing order, so wgt is the new component's largest MST edge.
      s.threshold[a] = wgt + k / static_cast<float>(s.size[a]);
    }
  }
  const int min_size = config.graph_min_size_px;
  if (min_size > 1) {
    for (const std::uint32_t e : s.order) {
      std::int32_t a, b;
      endpoints(e, a, b);
      a = find_root(s.parent, a);
      b = find_root(s.parent, b);
      if (a != b && (s.size[a] < min_size || s.size[b] < min_size)) {
        if (s.size[a] < s.size[b]) std::swap(a, b);
        s.parent[b] = a;
        s.size[a] += s.size[b];
      }
    }
  }

  s.root_label.assign(n, -1);
  cv::Mat& out = step <= 1 ? labels : s.small_labels;
  out.create(h, w, CV_32SC1);
  int count = 0;
  for (int y = 0; y < h; ++y) {
    std::int32_t* lrow = out.ptr<std::int32_t>(y);
    for (int x = 0; x < w; ++x) {
      const std::int32_t r = find_root(s.parent, y * w + x);
      if (s.root_label[r] < 0) s.root_label[r] = count++;
      lrow[x] = s.root_label[r];
    }
  }
  if (step > 1) upsample_labels(s.small_labels, bgr.size(), labels);
  return count;
}

int segment_opencv_graph(const cv::Mat& bgr, const SegmentationConfig& config, cv::Mat& labels) {
  CV_Assert(bgr.type() == CV_8UC3);
  cv::Mat small;
  const cv::Mat& img = subsample(bgr, config.graph_grid_step, small);
  auto seg = cv::ximgproc::segmentation::createGraphSegmentation(0.0, static_cast<float>(config.graph_k),
                                                                 config.graph_min_size_px);
  cv::Mat out;
  seg->processImage(img, out);
  double max_label = -1.0;
  if (!out.empty()) cv::minMaxLoc(out, nullptr, &max_label);
  if (config.graph_grid_step > 1) {
    upsample_labels(out, bgr.size(), labels);
  } else {
    out.copyTo(labels);
  }
  return static_cast<int>(max_label) + 1;
}

}  // namespace exabot::path_follower
