#include "exabot/path_follower/config.hpp"

// The one declaration of every PathFollowerConfig field: key, range, unit, description. The
// ranges are those the core enforced before the table (where the shell declared another, the
// core's was kept: the shell's were tighter copies, e.g. classify_min_variance [1e-6, 1e6]).
namespace exabot::path_follower {

using config::ParamTable;

const ParamTable<HorizonConfig>& horizon_table() {
  static const auto table =
      ParamTable<HorizonConfig>()
          .add("horizon.enabled", [](auto& c) -> auto& { return c.enabled; },
               {"", "crop the image above the detected horizon; false: search the whole frame (thesis 4.4)"})
          .add("horizon.stripe_count", [](auto& c) -> auto& { return c.stripe_count; },
               {"", "stripes per pass, two passes, the second offset by half (thesis 4.4: 10)", 2, 100})
          .add("horizon.erosion_size_px", [](auto& c) -> auto& { return c.erosion_size_px; },
               {"px", "horizontal erosion line length at 320 px width (ours: a line, not a square)", 1, 15})
          .add("horizon.search_fraction", [](auto& c) -> auto& { return c.search_fraction; },
               {"", "upper fraction of the frame height searched for the horizon (ours; 1 = thesis)", 0.1, 1.0})
          .add("horizon.row_in_stripe", [](auto& c) -> auto& { return c.row_in_stripe; },
               {"", "crop row within the winning stripe: 0 = stripe top, 0.5 = middle (ours)", 0.0, 1.0});
  return table;
}

const ParamTable<FrameCheckConfig>& frame_check_table() {
  static const auto table = ParamTable<FrameCheckConfig>().add(
      "frame.min_intensity_stddev", [](auto& c) -> auto& { return c.min_intensity_stddev; },
      {"grey levels",
       "frames whose V standard deviation is below this are rejected as too dark or flat (a covered or failed "
       "camera: no path is claimed); 0 = off (ours, issue 13)",
       0.0, 128.0});
  return table;
}

void FrameCheckConfig::validate() const { frame_check_table().validate(*this); }

const ParamTable<BlurConfig>& blur_table() {
  static const auto table =
      ParamTable<BlurConfig>()
          .add("blur.median_kernel_px", [](auto& c) -> auto& { return c.median_kernel_px; },
               {"px", "median blur kernel before segmentation, odd; 1 = none (thesis 4.5)", 1, 15})
          .add("blur.passes", [](auto& c) -> auto& { return c.passes; },
               {"", "median blur passes (ours: two 5x5 smooth like one 7x7, much faster)", 1, 4})
          .check([](const BlurConfig& c) {
            if (c.median_kernel_px % 2 == 0) throw ConfigError("blur.median_kernel_px", "must be odd");
          });
  return table;
}

const ParamTable<SegmentationConfig>& segmentation_table() {
  static const auto table =
      ParamTable<SegmentationConfig>()
          .add_enum("segmentation.method", [](auto& c) -> auto& { return c.method; },
                    std::vector<std::pair<std::string, SegmentationMethod>>{
                        {"graph", SegmentationMethod::kGraph},
                        {"quickshift", SegmentationMethod::kQuickShift},
                        {"opencv_graph", SegmentationMethod::kOpenCvGraph}},
                    {"", "graph (ours, Felzenszwalb-Huttenlocher), quickshift (ours) or opencv_graph (thesis 4.5)"})
          .add("segmentation.graph_k", [](auto& c) -> auto& { return c.graph_k; },
               ParamInfo("", "Felzenszwalb threshold k (thesis 4.5.1: 140)").above(0.0).at_most(1e5))
          .add("segmentation.graph_min_size_px", [](auto& c) -> auto& { return c.graph_min_size_px; },
               {"px", "smaller segments are merged, counted in grid cells (thesis 4.5.1)", 1, 10000})
          .add("segmentation.graph_grid_step", [](auto& c) -> auto& { return c.graph_grid_step; },
               {"", "subsampling factor of the grid every segmenter works on (ours)", 1, 4})
          .add("segmentation.quickshift_sigma", [](auto& c) -> auto& { return c.quickshift_sigma; },
               ParamInfo("px", "Quick shift kernel sigma (thesis 4.5.2: 2)").above(0.0).at_most(10.0))
          .add("segmentation.quickshift_tau", [](auto& c) -> auto& { return c.quickshift_tau; },
               ParamInfo("px", "Quick shift max link distance (thesis 4.5.2: 8)").above(0.0).at_most(30.0))
          .add("segmentation.quickshift_ratio", [](auto& c) -> auto& { return c.quickshift_ratio; },
               ParamInfo("", "Quick shift weight of colour (0..255 units) against position").above(0.0).at_most(10.0));
  return table;
}

const ParamTable<PathModelConfig>& path_model_table() {
  static const auto table =
      ParamTable<PathModelConfig>()
          .add("model.roi_width_fraction", [](auto& c) -> auto& { return c.roi_width_fraction; },
               ParamInfo("", "ROI width / image width (thesis 4.6.2; lab detector: 0.5)").above(0.0).at_most(1.0))
          .add("model.roi_height_fraction", [](auto& c) -> auto& { return c.roi_height_fraction; },
               ParamInfo("", "ROI height / image height (thesis 4.6.2; lab detector: 0.2)").above(0.0).at_most(1.0))
          .add("model.roi_bottom_margin_fraction", [](auto& c) -> auto& { return c.roi_bottom_margin_fraction; },
               ParamInfo("", "gap between the ROI and the frame bottom / image height").at_least(0.0).below(0.5))
          .add("model.coverage_fraction", [](auto& c) -> auto& { return c.coverage_fraction; },
               ParamInfo("", "thesis c (4.6.2): a mixture element must cover more than this of the ROI")
                   .at_least(0.0)
                   .below(1.0))
          .add("model.keep_best_if_none_covers", [](auto& c) -> auto& { return c.keep_best_if_none_covers; },
               {"", "keep the element covering most of the ROI when none reaches the coverage (ours)"})
          .add("model.group_min_variance", [](auto& c) -> auto& { return c.group_min_variance; },
               {"deg^2, 1, 1", "H, S, V eigenvalue floors T of eq. 4.4 for grouping (tuned on camvid_val)", 0.0, 1e5})
          .add("model.classify_min_variance", [](auto& c) -> auto& { return c.classify_min_variance; },
               {"deg^2, 1, 1", "H, S, V eigenvalue floors T of eq. 4.4 for classification (tuned on camvid_val)", 0.0,
                1e5})
          .add("model.group_threshold", [](auto& c) -> auto& { return c.group_threshold; },
               ParamInfo("", "eq. 4.3 bound for grouping (thesis 4.6: 1)").above(0.0).at_most(100.0))
          .add("model.classify_threshold", [](auto& c) -> auto& { return c.classify_threshold; },
               ParamInfo("", "eq. 4.3 bound for classification (thesis 4.6: 1)").above(0.0).at_most(100.0))
          .add("model.saturation_weighted_hue", [](auto& c) -> auto& { return c.saturation_weighted_hue; },
               {"", "scale hue deviations by saturation/255 (ours; false = thesis)"})
          .check([](const PathModelConfig& c) {
            if (c.roi_height_fraction + c.roi_bottom_margin_fraction > 1.0) {
              throw ConfigError("model.roi_height_fraction", "ROI height plus bottom margin exceeds the frame");
            }
          });
  return table;
}

const ParamTable<ContourConfig>& contour_table() {
  static const auto table =
      ParamTable<ContourConfig>()
          .add("contour.opening_diameter_fraction", [](auto& c) -> auto& { return c.opening_diameter_fraction; },
               {"", "opening disc diameter / image width, 0 = none (thesis 4.7; lab detector: 0.03125)", 0.0, 0.2})
          .add("contour.fill_holes", [](auto& c) -> auto& { return c.fill_holes; },
               {"", "fill holes of the chosen region (ours; false = thesis)"})
          .add("contour.require_roi_contact", [](auto& c) -> auto& { return c.require_roi_contact; },
               {"", "only regions reaching the ROI compete for the largest perimeter (ours; false = thesis)"})
          .add("contour.min_area_fraction", [](auto& c) -> auto& { return c.min_area_fraction; },
               ParamInfo("", "smaller final regions (of the frame area) mean no path").at_least(0.0).below(1.0));
  return table;
}

const ParamTable<ControlConfig>& control_table() {
  static const auto table =
      ParamTable<ControlConfig>()
          .add("control.alpha", [](auto& c) -> auto& { return c.alpha; },
               {"", "angular gain of the control law (thesis 4.8)", 0.0, 100.0})
          .add("control.beta", [](auto& c) -> auto& { return c.beta; },
               {"", "linear gain of the control law (thesis 4.8)", 0.0, 100.0})
          .add("control.row_step_px", [](auto& c) -> auto& { return c.row_step_px; },
               {"px", "one middle point every this many rows (thesis 4.8)", 1, 64});
  return table;
}

const ParamTable<EntranceConfig>& entrance_table() {
  // Defaults measured on rendered park frames (README "Path entrances"), never on the trails.
  static const auto table =
      ParamTable<EntranceConfig>()
          .add("entrance.bottom_band_fraction", [](auto& c) -> auto& { return c.bottom_band_fraction; },
               ParamInfo("", "seeded: the path region must reach the lowest this fraction of the rows (ours (issue "
                             "13))")
                   .above(0.0)
                   .at_most(1.0))
          .add("entrance.min_area_fraction", [](auto& c) -> auto& { return c.min_area_fraction; },
               ParamInfo("", "seeded: less seed-classified area (of the image below the horizon) is no path "
                             "(ours (issue 13))")
                   .at_least(0.0)
                   .below(1.0))
          .add("entrance.confirm_roi_fraction", [](auto& c) -> auto& { return c.confirm_roi_fraction; },
               ParamInfo("", "seeded: a region covering this much of the ROI means on the path (ours (issue 13))")
                   .above(0.0)
                   .at_most(1.0))
          .add("entrance.confirm_frames", [](auto& c) -> auto& { return c.confirm_frames; },
               {"", "seeded: consecutive on-path frames that end the entrance, seed cleared (ours (issue 13))", 1,
                1000});
  return table;
}

const ParamTable<PathFollowerConfig>& path_follower_table() {
  // The sections' keys already carry their prefix, so they are included with none.
  static const auto table = ParamTable<PathFollowerConfig>()
                                .include("", frame_check_table(), [](auto& c) -> auto& { return c.frame; })
                                .include("", horizon_table(), [](auto& c) -> auto& { return c.horizon; })
                                .include("", blur_table(), [](auto& c) -> auto& { return c.blur; })
                                .include("", segmentation_table(), [](auto& c) -> auto& { return c.segmentation; })
                                .include("", path_model_table(), [](auto& c) -> auto& { return c.model; })
                                .include("", contour_table(), [](auto& c) -> auto& { return c.contour; })
                                .include("", control_table(), [](auto& c) -> auto& { return c.control; })
                                .include("", entrance_table(), [](auto& c) -> auto& { return c.entrance; });
  return table;
}

void HorizonConfig::validate() const { horizon_table().validate(*this); }
void BlurConfig::validate() const { blur_table().validate(*this); }
void SegmentationConfig::validate() const { segmentation_table().validate(*this); }
void PathModelConfig::validate() const { path_model_table().validate(*this); }
void ContourConfig::validate() const { contour_table().validate(*this); }
void ControlConfig::validate() const { control_table().validate(*this); }
void EntranceConfig::validate() const { entrance_table().validate(*this); }
void PathFollowerConfig::validate() const { path_follower_table().validate(*this); }

}  // namespace exabot::path_follower
