// PathDetector: the whole thesis Ch. 4 iteration (Fig. 4.2) on one BGR frame.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "exabot/path_follower/config.hpp"
#include "exabot/path_follower/steps.hpp"

namespace exabot::path_follower {

enum class PathStatus {
  kOk,        // path found, command valid
  kNoPath,    // frame processed, no path region: linear = angular = 0 (never a guessed turn)
  kBadInput,  // frame rejected (empty, not CV_8UC3, or too small): nothing computed
};

const char* to_string(PathStatus status);

// Step names of thesis Fig. 4.9, in this order in PathResult::timings_ms.
inline constexpr std::array<const char*, 9> kStepNames = {
    "rgb2hsv", "blur", "horizon", "rgb2hsv2", "segment", "detect_segments", "classify", "contour", "control"};

struct PathResult {
  PathStatus status = PathStatus::kBadInput;
  bool found = false;
  std::string message;                  // why the frame was rejected / no path, empty when kOk
  int horizon_row = 0;                  // first row searched for the path (full-frame px)
  cv::Rect roi;                         // the ROI used, full-frame px
  cv::Mat path_mask;                    // CV_8UC1 full-frame, 255 = path (final region)
  std::vector<cv::Point> contour;       // final path contour, full-frame px
  std::vector<cv::Point2f> middle_points;  // top to bottom, full-frame px
  double confidence = 0.0;              // fraction of the ROI inside the final region, [0, 1]
  double linear = 0.0;                  // [0, 1]
  double angular = 0.0;                 // [-1, 1], positive = turn left
  int segment_count = 0;
  int mixture_elements = 0;             // after grouping
  int kept_elements = 0;                // after the coverage rule
  std::array<double, kStepNames.size()> timings_ms{};  // per step, see kStepNames
  double total_ms = 0.0;
};

class PathDetector {
 public:
  // Throws ConfigError when the configuration is invalid.
  explicit PathDetector(const PathFollowerConfig& config);

  const PathFollowerConfig& config() const noexcept { return config_; }

  // Processes one frame. Never throws for bad frames: they come back as kBadInput.
  PathResult process(const cv::Mat& bgr);
  // Same, reusing `result`'s buffers (no per-frame allocation once sizes are stable).
  void process(const cv::Mat& bgr, PathResult& result);

 private:
  PathFollowerConfig config_;
  cv::Mat hsv_full_, intensity_, blurred_, hsv_crop_, labels_, raw_mask_, region_mask_, components_, blur_scratch_;
  HorizonScratch horizon_scratch_;
  GraphSegmentationScratch graph_scratch_;
  PathModelScratch model_scratch_;
  std::vector<HsvGaussian> segments_;
  std::vector<MixtureElement> mixture_;
  std::vector<std::uint8_t> is_path_;
};

// The overlay of thesis Fig. 4.5: ROI (green), horizon (yellow line), contour (blue), middle
// points (yellow), top-left bars for linear [0, 1] and angular [-1, 1] speed, plus the status.
cv::Mat draw_debug(const cv::Mat& bgr, const PathResult& result);

}  // namespace exabot::path_follower
