#include "exabot/path_follower/path_detector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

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

void PathDetector::set_control(const ControlConfig& control) {
  control.validate();
  config_.control = control;
}

std::string seed_problem(const std::vector<HsvGaussian>& model) {
  for (std::size_t i = 0; i < model.size(); ++i) {
    const HsvGaussian& g = model[i];
    const std::string element = "element " + std::to_string(i) + ": ";
    if (!std::isfinite(g.pixel_count) || g.pixel_count < 0.0) return element + "pixel count not finite or negative";
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(g.mean[c])) return element + "mean not finite";
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(g.cov(r, c))) return element + "covariance not finite";
        // Relative tolerance: a model sent as float32 keeps its symmetry only to float precision.
        const double a = g.cov(r, c), b = g.cov(c, r);
        if (std::abs(a - b) > 1e-5 * std::max(1.0, std::abs(a) + std::abs(b))) {
          return element + "covariance not symmetric";
        }
      }
    }
  }
  return {};
}

std::vector<HsvGaussian> PathDetector::model() const {
  std::vector<HsvGaussian> out;
  for (const MixtureElement& e : mixture_) {
    if (e.kept) out.push_back(e.model);
  }
  return out;
}

void PathDetector::seed(std::vector<HsvGaussian> model) {
  const std::string problem = seed_problem(model);
  if (!problem.empty()) throw std::invalid_argument("path seed model: " + problem);
  for (HsvGaussian& g : model) {
    g.mean[0] = std::fmod(g.mean[0], 360.0);  // hue in [0, 360) as the detector's own models
    if (g.mean[0] < 0.0) g.mean[0] += 360.0;
    g.cov = 0.5 * (g.cov + g.cov.t());
  }
  seed_ = std::move(model);
  confirmed_frames_ = 0;
}

void PathDetector::clear_seed() {
  seed_.clear();
  confirmed_frames_ = 0;
}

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
  r.seeded = r.entrance_ended = false;
  r.roi_coverage = r.seed_area_fraction = 0.0;
  r.timings_ms.fill(0.0);
  mixture_.clear();
  r.horizon_row = 0;
  r.roi = cv::Rect();
  // Only consecutive on-path frames end an entrance: any other frame restarts the count.
  const int confirmed_before = confirmed_frames_;
  confirmed_frames_ = 0;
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
  r.seeded = seeded();
  const cv::Size frame = bgr.size();
  StepTimer timer(r.timings_ms);

  // 1. HSV of the original frame; its V channel is the intensity for the horizon step.
  bgr_to_hsv(bgr, hsv_full_);
  cv::extractChannel(hsv_full_, intensity_, 2);
  timer.lap(kRgb2Hsv);
  if (config_.frame.min_intensity_stddev > 0.0) {
    cv::Scalar mean, stddev;
    cv::meanStdDev(intensity_, mean, stddev);
    if (stddev[0] < config_.frame.min_intensity_stddev) {
      std::ostringstream m;
      m << "frame too dark or flat: intensity standard deviation " << std::fixed << std::setprecision(1) << stddev[0]
        << " < frame.min_intensity_stddev " << config_.frame.min_intensity_stddev << " (mean " << mean[0] << ")";
      r.message = m.str();
      r.path_mask.release();
      r.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      return;
    }
  }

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

  // 6. Path class model from the ROI and classification (4.6.2); in entrance mode the seed
  // replaces the ROI mixture, and the region must reach the bottom band instead of the ROI.
  const cv::Rect roi_crop = r.roi - cv::Point(0, r.horizon_row);
  cv::Rect contact = roi_crop;
  bool require_contact = config_.contour.require_roi_contact;
  if (r.seeded) {
    classify_segments_against(segments_, seed_, config_.model, is_path_);
    paint_mask(labels_, is_path_, raw_mask_);
    r.seed_area_fraction = cv::countNonZero(raw_mask_) / static_cast<double>(raw_mask_.total());
    const int band_rows =
        std::max(1, static_cast<int>(std::lround(config_.entrance.bottom_band_fraction * frame.height)));
    const int band_top = std::max(0, raw_mask_.rows - band_rows);
    contact = cv::Rect(0, band_top, raw_mask_.cols, raw_mask_.rows - band_top);
    require_contact = true;
  } else {
    build_path_mixture(segments_, labels_, roi_crop, config_.model, mixture_, model_scratch_);
    r.mixture_elements = static_cast<int>(mixture_.size());
    for (const MixtureElement& e : mixture_) r.kept_elements += e.kept ? 1 : 0;
    classify_segments(segments_, mixture_, model_scratch_, config_.model, is_path_);
    paint_mask(labels_, is_path_, raw_mask_);
  }
  timer.lap(kClassify);

  // 7. Contour (4.7): largest-perimeter region, opening, final contour. With fill_holes the
  // region is its filled outer contour; otherwise the region keeps the mask's holes.
  r.path_mask.create(frame, CV_8UC1);
  r.path_mask.setTo(0);
  cv::Mat full_region = r.path_mask.rowRange(r.horizon_row, frame.height);
  std::vector<cv::Point>& contour = r.contour;
  const int opening_px = static_cast<int>(std::lround(config_.contour.opening_diameter_fraction * frame.width));
  const bool seed_too_small = r.seeded && r.seed_area_fraction < config_.entrance.min_area_fraction;
  if (require_contact && !seed_too_small) keep_regions_touching(raw_mask_, contact, components_);
  bool have = !seed_too_small && largest_perimeter_contour(raw_mask_, contour);
  if (have) {
    fill_contour(contour, raw_mask_.size(), region_mask_);
    if (!config_.contour.fill_holes) cv::bitwise_and(region_mask_, raw_mask_, region_mask_);
    open_mask(region_mask_, opening_px);
    // A region that the opening cut off from the ROI (the band) is not the path in front of
    // the robot.
    const bool reaches = !require_contact || keep_regions_touching(region_mask_, contact, components_);
    have = reaches && largest_perimeter_contour(region_mask_, contour);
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
    if (seed_too_small) {
      r.message = "no path-like region (seed model)";
    } else if (r.seeded) {
      r.message = "no path region reaching the bottom band (seed model)";
    } else {
      r.message = r.kept_elements == 0 ? "no ROI model survived the coverage rule" : "no path region found";
    }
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
  r.roi_coverage =
      roi_in.area() > 0 ? cv::countNonZero(r.path_mask(roi_in)) / static_cast<double>(roi_in.area()) : 0.0;
  r.confidence = r.roi_coverage;
  if (r.seeded) {
    // The ROI is not on the path yet by design: confidence is the share of the bottom band's
    // rows that the region reaches (a path entering the view diagonally reaches all of them).
    int rows_with_path = 0;
    for (int y = contact.y; y < contact.y + contact.height; ++y) {
      rows_with_path += cv::countNonZero(full_region.row(y)) > 0 ? 1 : 0;
    }
    r.confidence = rows_with_path / static_cast<double>(contact.height);
    if (r.roi_coverage >= config_.entrance.confirm_roi_fraction) confirmed_frames_ = confirmed_before + 1;
    if (confirmed_frames_ >= config_.entrance.confirm_frames) {
      clear_seed();
      r.entrance_ended = true;
    }
  }
  r.found = true;
  r.status = PathStatus::kOk;
  timer.lap(kControl);
  r.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace exabot::path_follower
