// OpenCV side of the CUDA Quick shift: input checks, the same subsampling as the CPU version,
// label numbering and upsampling. The GPU work is in quick_shift_cuda.cu.
#include "exabot/path_follower/quick_shift_cuda.hpp"

#include <cmath>
#include <exception>

#include <opencv2/imgproc.hpp>

#include "quick_shift_runtime.hpp"

namespace exabot::path_follower {

namespace detail {

void DeviceBuffersDeleter::operator()(DeviceBuffers* buffers) const noexcept { destroy_device_buffers(buffers); }

QuickShiftParams make_quick_shift_params(const SegmentationConfig& config, int width, int height) {
  // The expressions of segment_quick_shift (core/src/quick_shift.cpp), rounding included.
  QuickShiftParams p;
  p.width = width;
  p.height = height;
  const float sigma = static_cast<float>(config.quickshift_sigma);
  p.ratio2 = static_cast<float>(config.quickshift_ratio * config.quickshift_ratio);
  p.inv_two_sigma2 = 1.0f / (2.0f * sigma * sigma);
  p.tau2 = static_cast<float>(config.quickshift_tau * config.quickshift_tau);
  p.density_radius = static_cast<int>(std::ceil(3.0 * sigma));
  p.link_radius = static_cast<int>(std::ceil(config.quickshift_tau));
  p.cutoff2 = 9.0f * sigma * sigma;
  return p;
}

int label_modes(const std::int32_t* roots, std::vector<std::int32_t>& root_label, cv::Mat& labels) {
  const int n = labels.rows * labels.cols;
  root_label.assign(static_cast<std::size_t>(n), -1);
  std::int32_t* out = labels.ptr<std::int32_t>();
  int count = 0;
  for (int i = 0; i < n; ++i) {
    std::int32_t& lab = root_label[static_cast<std::size_t>(roots[i])];
    if (lab < 0) lab = count++;
    out[i] = lab;
  }
  return count;
}

}  // namespace detail

bool cuda_device_available(std::string* reason) { return detail::device_available(reason); }

QuickShiftCuda::QuickShiftCuda() = default;
QuickShiftCuda::~QuickShiftCuda() = default;

bool QuickShiftCuda::segment(const cv::Mat& bgr, const SegmentationConfig& config, cv::Mat& labels,
                             int* segment_count, std::string* error) {
  if (segment_count) *segment_count = 0;
  if (bgr.type() != CV_8UC3) {
    if (error) *error = "segment_quick_shift_cuda: frame must be CV_8UC3 (BGR), got type " + std::to_string(bgr.type());
    return false;
  }
  try {
    config.validate();
  } catch (const std::exception& e) {
    if (error) *error = std::string("segment_quick_shift_cuda: invalid configuration: ") + e.what();
    return false;
  }
  labels.create(bgr.size(), CV_32SC1);
  if (bgr.empty()) return true;

  // The grid the kernels read: the frame itself, or its INTER_AREA subsampling as on the CPU.
  const int step = config.graph_grid_step;
  const cv::Mat* grid = &bgr;
  if (step > 1) {
    cv::resize(bgr, small_, cv::Size((bgr.cols + step - 1) / step, (bgr.rows + step - 1) / step), 0, 0,
               cv::INTER_AREA);
    grid = &small_;
  } else if (!bgr.isContinuous()) {
    bgr.copyTo(small_);
    grid = &small_;
  }

  if (!device_) {
    device_.reset(detail::create_device_buffers(error));
    if (!device_) return false;
  }
  const auto params = detail::make_quick_shift_params(config, grid->cols, grid->rows);
  roots_.resize(static_cast<std::size_t>(grid->cols) * static_cast<std::size_t>(grid->rows));
  if (!detail::run_quick_shift_device(*device_, grid->ptr<std::uint8_t>(), params, roots_.data(), error)) {
    return false;
  }
  small_labels_.create(grid->size(), CV_32SC1);
  const int count = detail::label_modes(roots_.data(), root_label_, small_labels_);
  if (step > 1) {
    cv::resize(small_labels_, labels, bgr.size(), 0, 0, cv::INTER_NEAREST);
  } else {
    small_labels_.copyTo(labels);
  }
  if (segment_count) *segment_count = count;
  return true;
}

bool segment_quick_shift_cuda(const cv::Mat& bgr, const SegmentationConfig& config, cv::Mat& labels,
                              int* segment_count, std::string* error) {
  QuickShiftCuda segmenter;
  return segmenter.segment(bgr, config, labels, segment_count, error);
}

}  // namespace exabot::path_follower
