#include "exabot/path_follower/path_detector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace exabot::path_follower {

const char* to_string(PathStatus status) {
  switch (status) {
    case PathStatus::kOk:
      return "ok";
    case PathStatus::kNoPath:
      return "no_path";
    case PathStatus::kBadInput:
      return "bad_input";
  }
  return "unknown";
}

namespace {

constexpr int kMinFrameSide = 32;  // px; smaller frames cannot hold 10 horizon stripes and a ROI

using Clock = std::chrono::steady_clock;

class StepTimer {
 public:
  explicit StepTimer(std::array<double, kStepNames.size()>& out) : out_(out), last_(Clock::now()) {}
  void lap(int step) {
    const auto now = Clock::now();
    out_[step] += std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
  }

 private:
  std::array<double, kStepNames.size()>& out_;
  Clock::time_point last_;
};

enum Step { kRgb2Hsv, kBlur, kHorizon, kRgb2Hsv2, kSegment, kDetectSegments, kClassify, kContour, kControl };

}  // namespace

PathDetector::PathDetector(const PathFollowerConfig& config) : config_(config) { config_.validate(); }

PathResult PathDetector::process(const cv::Mat& bgr) {
  PathResult result;
  process(bgr, result);
  return result;
}

void PathDetector::process(const cv::Mat& bgr, PathResult& r) {
  const auto start = Clock::now();
  r.status = PathStatus::kBadInput;
  r.found = false;
  r.message.clear();
  r.contour.clear();
  r.middle_points.clear();
  r.confidence = r.linear = r.angular = 0.0;
  r.segment_count = r.mixture_elements = r.kept_elements = 0;
  r.timings_ms.fill(0.0);
  r.horizon_row = 0;
  r.roi = cv::Rect();
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    r.message = "expected a non-empty 8-bit 3-channel BGR image";
    r.path_mask.release();
    return;
  }
  if (bgr.cols < kMinFrameSide || bgr.rows < kMinFrameSide) {
    r.message = "frame smaller than 32x32 px";
    r.path_mask.release();
    return;
  }
  const cv::Size frame = bgr.size();
  StepTimer timer(r.timings_ms);

  // 1. HSV of the original frame; its V channel is the intensity for the horizon step.
  bgr_to_hsv(bgr, hsv_full_);
  cv::extractChannel(hsv_full_, intensity_, 2);
  timer.lap(kRgb2Hsv);

  // 2. Horizon (4.4); the crop never starts below the ROI top.
  r.roi = roi_rect(frame, config_.model);
  const HorizonResult horizon = detect_horizon(intensity_, config_.horizon, horizon_scratch_);
  r.horizon_row = std::clamp(horizon.row, 0, r.roi.y);
  timer.lap(kHorizon);
  const cv::Mat crop = bgr.rowRange(r.horizon_row, frame.height);

  // 3. Median blur and HSV of the blurred crop (4.5).
  median_blur(crop, config_.blur.median_kernel_px, config_.blur.passes, blurred_, blur_scratch_);
  timer.lap(kBlur);
  bgr_to_hsv(blurred_, hsv_crop_);
  timer.lap(kRgb2Hsv2);

  // 4. Segmentation (4.5.1 / 4.5.2).
  switch (config_.segmentation.method) {
    case SegmentationMethod::kGraph:
      r.segment_count = segment_graph(blurred_, config_.segmentation, labels_, graph_scratch_);
      break;
    case SegmentationMethod::kQuickShift:
      r.segment_count = segment_quick_shift(blurred_, config_.segmentation, labels_);
      break;
    case SegmentationMethod::kOpenCvGraph:
      r.segment_count = segment_opencv_graph(blurred_, config_.segmentation, labels_);
      break;
  }
  timer.lap(kSegment);

  // 5. Segment models (4.6.1).
  compute_segment_models(blurred_, hsv_crop_, labels_, r.segment_count, config_.model.saturation_weighted_hue,
                         segments_);
  timer.lap(kDetectSegments);

  // 6. Path class model from the ROI and classification (4.6.2).
  const cv::Rect roi_crop = r.roi - cv::Point(0, r.horizon_row);
  build_path_mixture(segments_, labels_, roi_crop, config_.model, mixture_, model_scratch_);
  r.mixture_elements = static_cast<int>(mixture_.size());
  for (const MixtureElement& e : mixture_) r.kept_elements += e.kept ? 1 : 0;
  classify_segments(segments_, mixture_, model_scratch_, config_.model, is_path_);
  paint_mask(labels_, is_path_, raw_mask_);
  timer.lap(kClassify);

  // 7. Contour (4.7): largest-perimeter region, opening, final contour. With fill_holes the
  // region is its filled outer contour; otherwise the region keeps the mask's holes.
  r.path_mask.create(frame, CV_8UC1);
  r.path_mask.setTo(0);
  cv::Mat full_region = r.path_mask.rowRange(r.horizon_row, frame.height);
  std::vector<cv::Point>& contour = r.contour;
  const int opening_px = static_cast<int>(std::lround(config_.contour.opening_diameter_fraction * frame.width));
  if (config_.contour.require_roi_contact) keep_regions_touching(raw_mask_, roi_crop, components_);
  bool have = largest_perimeter_contour(raw_mask_, contour);
  if (have) {
    fill_contour(contour, raw_mask_.size(), region_mask_);
    if (!config_.contour.fill_holes) cv::bitwise_and(region_mask_, raw_mask_, region_mask_);
    open_mask(region_mask_, opening_px);
    // A region that the opening cut off from the ROI is not the path in front of the robot.
    const bool reaches_roi =
        !config_.contour.require_roi_contact || keep_regions_touching(region_mask_, roi_crop, components_);
    have = reaches_roi && largest_perimeter_contour(region_mask_, contour);
  }
  double area = 0.0;
  if (have) {
    if (config_.contour.fill_holes) {
      fill_contour(contour, region_mask_.size(), full_region);
    } else {
      cv::Mat only;
      fill_contour(contour, region_mask_.size(), only);
      cv::bitwise_and(only, region_mask_, full_region);
    }
    area = cv::countNonZero(full_region);
    for (cv::Point& p : contour) p.y += r.horizon_row;
  }
  timer.lap(kContour);

  // 8. Middle points and control law (4.8).
  const double min_area = config_.contour.min_area_fraction * frame.area();
  if (!have || area <= min_area || area == 0.0) {
    r.status = PathStatus::kNoPath;
    r.message = r.kept_elements == 0 ? "no ROI model survived the coverage rule" : "no path region found";
    r.contour.clear();
    r.path_mask.setTo(0);
    timer.lap(kControl);
    r.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return;
  }
  middle_points(full_region, config_.control.row_step_px, r.horizon_row, r.middle_points);
  const ControlCommand cmd = control_law(r.middle_points, frame, config_.control);
  r.linear = cmd.linear;
  r.angular = cmd.angular;
  const cv::Rect roi_in = r.roi & cv::Rect(0, 0, frame.width, frame.height);
  r.confidence = roi_in.area() > 0 ? cv::countNonZero(r.path_mask(roi_in)) / static_cast<double>(roi_in.area()) : 0.0;
  r.found = true;
  r.status = PathStatus::kOk;
  timer.lap(kControl);
  r.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace exabot::path_follower
