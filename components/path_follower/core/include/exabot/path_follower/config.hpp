// Configuration of the segmentation-based path detector (thesis Ch. 4).
// Every field has a default (the thesis value where the thesis gives one, otherwise the value
// tuned on data/camvid_val and named as such). Key, range, unit and a one-line description of
// every field are declared once, in path_follower_table() (config.cpp); validate() checks the
// config against that table and throws exabot::config::ConfigError naming the key (e.g.
// "blur.median_kernel_px"). The component shell declares the same table as its parameters and
// exabot_path_eval's --set/--describe use it, so a value tuned there deploys with the same key.
#pragma once

#include <array>
#include <string>

#include "exabot/config/param_table.hpp"

namespace exabot::path_follower {

// The one configuration error of every core (field() = the parameter key, reason()).
using ConfigError = exabot::config::ConfigError;

// Horizon detection (thesis 4.4): Sobel-Y of the intensity, Otsu, erosion, stripe histogram.
struct HorizonConfig {
  bool enabled = true;            // false: the whole frame is searched (horizon_row = 0)
  int stripe_count = 10;          // stripes per pass; thesis: 10 (two passes, 2nd offset by half)
  int erosion_size_px = 3;        // horizontal erosion line length in px at 320 px width
  // Ours: the horizon is only searched in the upper part of the frame (fraction of the
  // height); the ROI in front of the robot is never above it. 1.0 = thesis (whole frame).
  double search_fraction = 0.6;
  // Ours: which row of the winning stripe is the crop line: 0 = stripe top (keeps all
  // of the stripe, i.e. never cuts the far path), 0.5 = stripe middle.
  double row_in_stripe = 0.0;
  void validate() const;
};

// Median blur before segmentation (thesis 4.5).
struct BlurConfig {
  int median_kernel_px = 5;       // odd; 1 = no blur. Lab detector: 7
  // Ours: the median is applied this many times. Two 5x5 passes smooth about like one
  // 7x7 (IoU on camvid_val within 0.005) at a fraction of the cost: OpenCV's 8-bit median
  // switches to a much slower algorithm above 5x5.
  int passes = 2;
  void validate() const;
};

enum class SegmentationMethod {
  kGraph,        // ours: Felzenszwalb-Huttenlocher graph-based, integer weights, counting sort
  kQuickShift,   // ours: Quick shift on the CPU (thesis 4.5.2)
  kOpenCvGraph,  // OpenCV ximgproc's Felzenszwalb (reference, slower)
};

struct SegmentationConfig {
  SegmentationMethod method = SegmentationMethod::kGraph;
  double graph_k = 140.0;         // Felzenszwalb threshold k; thesis: 140
  int graph_min_size_px = 20;     // segments smaller than this are merged (grid cells)
  int graph_grid_step = 1;        // segment on a grid subsampled by this factor (not px)
  double quickshift_sigma = 2.0;  // Quick shift kernel sigma in px; thesis: 2
  double quickshift_tau = 8.0;    // Quick shift max link distance in px; thesis: 8
  double quickshift_ratio = 0.5;  // weight of colour (0..255 units) against position
  void validate() const;
};

// Path class model (thesis 4.6.2) and classification (4.6 eq. 4.3, 4.4).
// Colour space: H in degrees [0, 360) (circular), S and V in [0, 255].
struct PathModelConfig {
  double roi_width_fraction = 0.5;    // ROI width / image width; lab detector: 0.5
  double roi_height_fraction = 0.2;   // ROI height / image height; lab detector: 0.2
  double roi_bottom_margin_fraction = 0.0;  // gap between ROI and frame bottom / height
  // thesis c: a mixture element must cover > c of the ROI. Lab detector: 0.3 (kept:
  // 0.15 gains only 0.003 IoU on camvid_val and lets grass into the model on the trails).
  double coverage_fraction = 0.3;
  // Ours: when no element reaches the coverage rule, keep the element covering most of the
  // ROI instead of reporting no path (the lab detector lost 1 of 9 trail frames to this).
  bool keep_best_if_none_covers = true;
  // Minimum eigenvalues T of eq. 4.4 (H deg^2, S^2, V^2); the thesis gives no
  // values, these are tuned on camvid_val (V is loosest: brightness changes towards the
  // vanishing point and in shadows, thesis 4.6.2).
  std::array<double, 3> group_min_variance = {200.0, 200.0, 200.0};
  std::array<double, 3> classify_min_variance = {400.0, 400.0, 800.0};
  double group_threshold = 1.0;       // eq. 4.3 bound for grouping; thesis: 1
  double classify_threshold = 1.0;    // eq. 4.3 bound for classification; thesis: 1
  // Ours: hue deviations are scaled by saturation/255 when building covariances and
  // distances, so that the (meaningless) hue of grey pixels does not dominate. false = thesis.
  bool saturation_weighted_hue = true;
  void validate() const;
};

// Contour extraction (thesis 4.7).
struct ContourConfig {
  // Opening disc diameter as a fraction of the image width; the lab detector used
  // a 10 px disc at 320 px (0.03125); 0.015 (5 px at 320) is tuned on camvid_val. 0 = none.
  double opening_diameter_fraction = 0.015;
  // Ours: fill holes of the chosen region (obstacle-free interior), true; false = thesis.
  bool fill_holes = true;
  // Ours: only regions reaching the ROI compete for the largest perimeter; false = thesis.
  bool require_roi_contact = true;
  double min_area_fraction = 0.005;   // smaller final regions (of the frame) mean "no path"
  void validate() const;
};

// Control law (thesis 4.8) in resolution-free form: with x~_i = (x_i - w/2)/(w/2) and h the
// image height, angular = -alpha * sum(x~_i)/h and linear = beta * n/h - |angular|, clamped
// to [-1, 1] and [0, 1]. Positive angular turns left (counter-clockwise, REP 103), so a path
// on the right gives a negative (clockwise) command; the thesis' alpha carries that sign.
struct ControlConfig {
  double alpha = 2.0;                 // angular gain
  double beta = 2.0;                  // linear gain
  int row_step_px = 1;                // one middle point every this many rows
  void validate() const;
};

// Ours (issue 13): path entrance. While PathDetector holds a seed (the appearance model kept
// while teaching the path edge), each frame is classified against the seed instead of the
// mixture learned in the ROI, because at an entrance the ROI may be on grass (the robot arrives
// from an open area at an angle). Unseeded processing never reads these fields. Defaults
// measured on rendered park frames (components/path_follower/README.md, "Path entrances").
struct EntranceConfig {
  // The path region must reach the lowest this fraction of the image rows (the ground right in
  // front of the robot, any column): the ROI may not be on the path yet.
  double bottom_band_fraction = 0.5;
  // Seed-classified area / image area below the horizon under this: "no path" (nothing
  // path-like in view, e.g. a meadow), zero command.
  double min_area_fraction = 0.02;
  // The entrance ends (seed cleared, the next frame learns from the ROI as in thesis 4.6.2)
  // when the region covers at least confirm_roi_fraction of the ROI on confirm_frames
  // consecutive frames, i.e. the robot is on the path.
  double confirm_roi_fraction = 0.8;
  int confirm_frames = 3;
  void validate() const;
};

// Ours (issue 13, "knowing when it is lost"): a frame with almost no intensity variation (a
// covered, failed or dark camera) cannot show a path. The thesis' model is learned in the ROI of
// every frame, so it "finds" a path in any image, also a black one; such frames are rejected
// (kBadInput, found = false), so the mission sees the primitive lose the path and stops.
struct FrameCheckConfig {
  // Standard deviation of the V channel over the whole frame, grey levels; below it the frame
  // is rejected. 0 = off. Daylight scenes lie far above (README "Frame check").
  double min_intensity_stddev = 4.0;
  void validate() const;
};

struct PathFollowerConfig {
  FrameCheckConfig frame;
  HorizonConfig horizon;
  BlurConfig blur;
  SegmentationConfig segmentation;
  PathModelConfig model;
  ContourConfig contour;
  ControlConfig control;
  EntranceConfig entrance;
  void validate() const;  // path_follower_table().validate(*this)
};

// The parameter tables. Keys are the field paths of PathFollowerConfig ("horizon.stripe_count"),
// also in the sections' tables, so that a section's validate() names the same key as the whole.
const config::ParamTable<FrameCheckConfig>& frame_check_table();
const config::ParamTable<HorizonConfig>& horizon_table();
const config::ParamTable<BlurConfig>& blur_table();
const config::ParamTable<SegmentationConfig>& segmentation_table();
const config::ParamTable<PathModelConfig>& path_model_table();
const config::ParamTable<ContourConfig>& contour_table();
const config::ParamTable<ControlConfig>& control_table();
const config::ParamTable<EntranceConfig>& entrance_table();
// Every field of PathFollowerConfig, in declaration order, with the cross-field rules.
const config::ParamTable<PathFollowerConfig>& path_follower_table();

}  // namespace exabot::path_follower
