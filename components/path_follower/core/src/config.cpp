#include "exabot/path_follower/config.hpp"

#include <cmath>

namespace exabot::path_follower {

ConfigError::ConfigError(const std::string& field, const std::string& reason)
    : std::invalid_argument(field + ": " + reason), field_(field) {}

namespace {

void check_range(const std::string& field, double value, double lo, double hi, bool lo_open = false,
                 bool hi_open = false) {
  const bool below = lo_open ? !(value > lo) : !(value >= lo);
  const bool above = hi_open ? !(value < hi) : !(value <= hi);
  if (!std::isfinite(value) || below || above) {
    throw ConfigError(field, "value " + std::to_string(value) + " outside " + (lo_open ? "(" : "[") +
                                 std::to_string(lo) + ", " + std::to_string(hi) + (hi_open ? ")" : "]"));
  }
}

}  // namespace

void HorizonConfig::validate() const {
  check_range("horizon.stripe_count", stripe_count, 2, 100);
  check_range("horizon.erosion_size_px", erosion_size_px, 1, 15);
  check_range("horizon.search_fraction", search_fraction, 0.1, 1.0);
  check_range("horizon.row_in_stripe", row_in_stripe, 0.0, 1.0);
}

void BlurConfig::validate() const {
  check_range("blur.median_kernel_px", median_kernel_px, 1, 15);
  if (median_kernel_px % 2 == 0) throw ConfigError("blur.median_kernel_px", "must be odd");
  check_range("blur.passes", passes, 1, 4);
}

void SegmentationConfig::validate() const {
  check_range("segmentation.graph_k", graph_k, 0.0, 1e5, true);
  check_range("segmentation.graph_min_size_px", graph_min_size_px, 1, 10000);
  check_range("segmentation.graph_grid_step", graph_grid_step, 1, 4);
  check_range("segmentation.quickshift_sigma", quickshift_sigma, 0.0, 10.0, true);
  check_range("segmentation.quickshift_tau", quickshift_tau, 0.0, 30.0, true);
  check_range("segmentation.quickshift_ratio", quickshift_ratio, 0.0, 10.0, true);
}

void PathModelConfig::validate() const {
  check_range("model.roi_width_fraction", roi_width_fraction, 0.0, 1.0, true);
  check_range("model.roi_height_fraction", roi_height_fraction, 0.0, 1.0, true);
  check_range("model.roi_bottom_margin_fraction", roi_bottom_margin_fraction, 0.0, 0.5, false, true);
  if (roi_height_fraction + roi_bottom_margin_fraction > 1.0) {
    throw ConfigError("model.roi_height_fraction", "ROI height plus bottom margin exceeds the frame");
  }
  check_range("model.coverage_fraction", coverage_fraction, 0.0, 1.0, false, true);
  static const char* names[3] = {"h", "s", "v"};
  for (int i = 0; i < 3; ++i) {
    check_range(std::string("model.group_min_variance.") + names[i], group_min_variance[i], 0.0, 1e5);
    check_range(std::string("model.classify_min_variance.") + names[i], classify_min_variance[i], 0.0, 1e5);
  }
  check_range("model.group_threshold", group_threshold, 0.0, 100.0, true);
  check_range("model.classify_threshold", classify_threshold, 0.0, 100.0, true);
}

void ContourConfig::validate() const {
  check_range("contour.opening_diameter_fraction", opening_diameter_fraction, 0.0, 0.2);
  check_range("contour.min_area_fraction", min_area_fraction, 0.0, 1.0, false, true);
}

void ControlConfig::validate() const {
  check_range("control.alpha", alpha, 0.0, 100.0);
  check_range("control.beta", beta, 0.0, 100.0);
  check_range("control.row_step_px", row_step_px, 1, 64);
}

void PathFollowerConfig::validate() const {
  horizon.validate();
  blur.validate();
  segmentation.validate();
  model.validate();
  contour.validate();
  control.validate();
}

}  // namespace exabot::path_follower
