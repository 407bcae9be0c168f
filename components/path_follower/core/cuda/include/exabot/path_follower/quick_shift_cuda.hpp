// Optional CUDA Quick shift (thesis 4.5.2), library exabot_path_follower_cuda. Built only when
// EXABOT_WITH_CUDA is ON and CMake finds a working CUDA compiler; the target then exists and
// the compile definition EXABOT_HAVE_PATH_FOLLOWER_CUDA=1 is set for its users.
//
// Same inputs and outputs as segment_quick_shift (steps.hpp): a CV_8UC3 BGR frame, the same
// SegmentationConfig fields (quickshift_sigma, quickshift_tau, quickshift_ratio,
// graph_grid_step) and a CV_32SC1 label map of the frame's size with labels 0..count-1,
// numbered in the CPU's order (by the first pixel, row-major, of each segment). The CPU
// function is the oracle: the labels agree except where a density differs by an ulp of exp()
// between the GPU and glibc and flips a comparison (see the README for the measured fraction).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "exabot/path_follower/config.hpp"
#include "exabot/path_follower/detail/quick_shift_device.hpp"

namespace exabot::path_follower {

namespace detail {
struct DeviceBuffers;  // device memory of one QuickShiftCuda, defined in quick_shift_cuda.cu
struct DeviceBuffersDeleter {
  void operator()(DeviceBuffers* buffers) const noexcept;
};
}  // namespace detail

// True when the CUDA runtime sees a device that can run our kernels (built for
// EXABOT_CUDA_ARCHITECTURES). Otherwise false, with the reason (no driver, no device, no
// kernel image for this GPU) in `reason` when given. Never throws.
bool cuda_device_available(std::string* reason = nullptr);

// Quick shift on the GPU with reused device and host buffers: after the first frame of a size,
// segment() allocates nothing (device memory grows only when a larger frame comes).
// Not thread-safe; one instance per thread. Uses the current CUDA device and the default stream.
class QuickShiftCuda {
 public:
  QuickShiftCuda();
  ~QuickShiftCuda();
  QuickShiftCuda(const QuickShiftCuda&) = delete;
  QuickShiftCuda& operator=(const QuickShiftCuda&) = delete;

  // Segments `bgr` (CV_8UC3) into `labels` (CV_32SC1, size of `bgr`). Returns true on success
  // with the number of segments in `segment_count` (when given). Returns false, never throws,
  // when the frame is not CV_8UC3, the configuration is invalid (SegmentationConfig::validate)
  // or the CUDA runtime fails (e.g. no device); `error` (when given) then says why and
  // `labels` is unspecified. An empty frame gives an empty label map and 0 segments.
  bool segment(const cv::Mat& bgr, const SegmentationConfig& config, cv::Mat& labels, int* segment_count = nullptr,
               std::string* error = nullptr);

 private:
  std::unique_ptr<detail::DeviceBuffers, detail::DeviceBuffersDeleter> device_;
  cv::Mat small_, small_labels_;
  std::vector<std::int32_t> roots_, root_label_;
};

// One-shot form of QuickShiftCuda::segment (allocates device memory per call).
bool segment_quick_shift_cuda(const cv::Mat& bgr, const SegmentationConfig& config, cv::Mat& labels,
                              int* segment_count = nullptr, std::string* error = nullptr);

namespace detail {

// The constants of one run from `config` on a width x height grid, computed with the same
// expressions (and float roundings) as segment_quick_shift.
QuickShiftParams make_quick_shift_params(const SegmentationConfig& config, int width, int height);

// Labels from the mode of every cell: label numbers in order of the first cell of each mode
// (the CPU's numbering). `roots` has width*height entries; `root_label` is scratch of the same
// size. Writes `labels` (CV_32SC1 height x width, preallocated) and returns the count.
int label_modes(const std::int32_t* roots, std::vector<std::int32_t>& root_label, cv::Mat& labels);

}  // namespace detail
}  // namespace exabot::path_follower
