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
  double confidence = 0.0;              // fraction of the ROI inside the region, [0, 1]; seeded: below
  double linear = 0.0;                  // [0, 1]
  double angular = 0.0;                 // [-1, 1], positive = turn left
  int segment_count = 0;
  int mixture_elements = 0;             // after grouping (0 when seeded: no mixture is built)
  int kept_elements = 0;                // after the coverage rule (0 when seeded)
  // Entrance mode (ours, issue 13): this frame was classified against the seed. Then
  // `confidence` is the fraction of the bottom band's rows (entrance.bottom_band_fraction of the
  // image rows) that the region reaches, since the ROI is not on the path yet by design;
  // roi_coverage is the ROI measure that ends the entrance.
  bool seeded = false;
  double roi_coverage = 0.0;            // fraction of the ROI inside the final region, [0, 1]
  double seed_area_fraction = 0.0;      // seeded: seed-classified area / area below the horizon
  // This frame was the confirm_frames-th consecutive on-path frame: the seed is now cleared and
  // the next frame is processed as in the thesis (ROI learning).
  bool entrance_ended = false;
  std::array<double, kStepNames.size()> timings_ms{};  // per step, see kStepNames
  double total_ms = 0.0;
};

class PathDetector {
 public:
  // Throws ConfigError when the configuration is invalid.
  explicit PathDetector(const PathFollowerConfig& config);

  const PathFollowerConfig& config() const noexcept { return config_; }
  // The control law's gains from the next frame on (a runtime parameter change). Throws
  // ConfigError for an invalid `control` (nothing changes then).
  void set_control(const ControlConfig& control);

  // Processes one frame. Never throws for bad frames: they come back as kBadInput.
  PathResult process(const cv::Mat& bgr);
  // Same, reusing `result`'s buffers (no per-frame allocation once sizes are stable).
  void process(const cv::Mat& bgr, PathResult& result);

  // The appearance model of the last processed frame: the models of its kept mixture elements
  // (thesis 4.6.2; H deg, S, V, pixel_count = the element's pixels), in mixture order. Empty
  // before the first frame, after a rejected frame and after a seeded frame (no mixture is
  // learned while seeded).
  std::vector<HsvGaussian> model() const;

  // Path entrance (ours, issue 13). seed(m): the following frames are classified against `m`
  // (eq. 4.3 under the classification minimums, classify_segments_against) instead of the ROI
  // mixture; the path region is the largest-perimeter seed-classified region reaching the
  // bottom band (EntranceConfig); "no path" when the seed-classified area is below
  // entrance.min_area_fraction of the image below the horizon. The seed is cleared by
  // clear_seed() or by the detector itself once the region covered confirm_roi_fraction of the
  // ROI on confirm_frames consecutive frames (PathResult::entrance_ended). seed({}) is
  // clear_seed(). Throws std::invalid_argument (seed_problem's reason) for a bad model; the
  // previous state is then kept.
  void seed(std::vector<HsvGaussian> model);
  void clear_seed();
  bool seeded() const noexcept { return !seed_.empty(); }

 private:
  PathFollowerConfig config_;
  cv::Mat hsv_full_, intensity_, blurred_, hsv_crop_, labels_, raw_mask_, region_mask_, components_, blur_scratch_;
  HorizonScratch horizon_scratch_;
  GraphSegmentationScratch graph_scratch_;
  PathModelScratch model_scratch_;
  std::vector<HsvGaussian> segments_;
  std::vector<MixtureElement> mixture_;
  std::vector<std::uint8_t> is_path_;
  std::vector<HsvGaussian> seed_;
  int confirmed_frames_ = 0;            // consecutive seeded frames on the path
};

// Why `model` cannot be a seed ("element 1: covariance not finite"), empty when it can: every
// mean and covariance entry finite, pixel_count finite and >= 0, covariance symmetric.
std::string seed_problem(const std::vector<HsvGaussian>& model);

// The overlay of thesis Fig. 4.5 (overlay.hpp's draw_overlay) with the normalised commands: a
// new CV_8UC3 image, empty for an empty or unsupported frame. For tools (path_eval).
cv::Mat draw_debug(const cv::Mat& bgr, const PathResult& result);

}  // namespace exabot::path_follower
