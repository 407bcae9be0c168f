// The steps of the thesis Ch. 4 pipeline (Fig. 4.2), each usable and testable on its own.
// All images are OpenCV matrices: colour frames CV_8UC3 in BGR order, masks CV_8UC1 with
// 0 = not path and 255 = path, label maps CV_32SC1 with labels 0..count-1.
// Output matrices are reallocated only when their size or type changes, so a caller that
// keeps them between frames does not allocate per frame.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "exabot/path_follower/config.hpp"

namespace exabot::path_follower {

// ---- 4.4 horizon ----------------------------------------------------------------------
struct HorizonResult {
  int row = 0;            // crop line: rows >= row are searched for the path
  int stripe_top = 0;     // winning stripe [stripe_top, stripe_bottom)
  int stripe_bottom = 0;
  int foreground_px = 0;  // eroded Otsu foreground pixels in the winning stripe
};

// Reused buffers of detect_horizon (no per-frame allocation once sized).
struct HorizonScratch {
  cv::Mat sobel, magnitude, binary, eroded, row_counts;
};

// Horizon detection of thesis 4.4 on an 8-bit intensity image (e.g. the V channel): Sobel-Y,
// Otsu threshold of |dI/dy|, erosion, then `stripe_count` equal stripes counted twice (second
// pass offset by half a stripe); the stripe with most foreground holds the horizon. Only the
// top `search_fraction` of the image is searched. Returns row 0 when disabled or the image
// has fewer than 2 * stripe_count rows.
HorizonResult detect_horizon(const cv::Mat& intensity, const HorizonConfig& config,
                             HorizonScratch& scratch);

// ---- 4.5 pre-processing ---------------------------------------------------------------
// Median blur with an odd kernel (1 copies), `passes` times. Input and output may not alias;
// `scratch` is a reused buffer for multiple passes.
void median_blur(const cv::Mat& bgr, int kernel_px, int passes, cv::Mat& out, cv::Mat& scratch);
// BGR -> HSV with OpenCV's 8-bit convention: H in [0, 180) (2 degrees per unit), S, V in [0, 255].
void bgr_to_hsv(const cv::Mat& bgr, cv::Mat& hsv);
// HSV of one BGR colour with components in [0, 255]: H in degrees [0, 360), S, V in [0, 255].
cv::Vec3d bgr_to_hsv_degrees(const cv::Vec3d& bgr);

// ---- 4.5 segmentation -----------------------------------------------------------------
struct GraphSegmentationScratch {
  cv::Mat small, small_labels;
  std::vector<std::uint16_t> weights;
  std::vector<std::uint32_t> order, histogram;
  std::vector<std::int32_t> parent, size, root_label;
  std::vector<float> threshold;
};

// Ours: Felzenszwalb-Huttenlocher graph-based segmentation (thesis 4.5.1, Algorithm 2) on a
// 4-connected grid, optionally subsampled by `graph_grid_step` (area averaging), with integer
// Euclidean RGB weights in [0, 442] sorted by counting sort (O(m)) and a union-find forest
// with path halving. Components smaller than `graph_min_size_px` cells are merged into a
// neighbour. Writes `labels` (CV_32SC1, size of `bgr`) and returns the number of segments.
int segment_graph(const cv::Mat& bgr, const SegmentationConfig& config, cv::Mat& labels,
                  GraphSegmentationScratch& scratch);

// Ours: Quick shift (thesis 4.5.2, Algorithm 3) on the CPU. Feature of a pixel: its position
// in px and its colour times `quickshift_ratio`; density with a Gaussian of `quickshift_sigma`
// over a (2*ceil(3 sigma)+1)^2 window; every pixel links to the nearest pixel of higher
// density within `quickshift_tau`; trees are segments. Returns the number of segments.
int segment_quick_shift(const cv::Mat& bgr, const SegmentationConfig& config, cv::Mat& labels);

// OpenCV ximgproc's Felzenszwalb (reference implementation, sigma 0, k = graph_k,
// min_size = graph_min_size_px), with the same subsampling as segment_graph.
int segment_opencv_graph(const cv::Mat& bgr, const SegmentationConfig& config, cv::Mat& labels);

// ---- 4.6.1 segment models -------------------------------------------------------------
// A Gaussian colour model: H in degrees (circular), S, V in [0, 255].
struct HsvGaussian {
  double pixel_count = 0.0;
  cv::Vec3d mean;        // H deg, S, V
  cv::Matx33d cov;       // HSV covariance (deg^2 and level^2)
};

// Per segment (thesis 4.6.1): mean colour from the RGB mean converted to HSV (no circular
// averaging needed), covariance from the per-pixel HSV deviations with the hue difference
// wrapped to [-180, 180) degrees; with `saturation_weighted_hue` the hue deviation is scaled
// by the pixel's S/255. `bgr` and `hsv` (8-bit, OpenCV convention) are the same image;
// `models` gets `count` entries.
void compute_segment_models(const cv::Mat& bgr, const cv::Mat& hsv, const cv::Mat& labels, int count,
                            bool saturation_weighted_hue, std::vector<HsvGaussian>& models);

// ---- 4.6.2 path class model and classification ----------------------------------------
// Hue difference a - b wrapped to [-180, 180) degrees.
double hue_difference_deg(double a_deg, double b_deg);
// Eq. 4.4: eigenvalues of the symmetric `cov` clamped from below by `min_variance`
// (per channel, in the order of the eigenvalues sorted ascending against T sorted ascending).
cv::Matx33d clamp_eigenvalues(const cv::Matx33d& cov, const std::array<double, 3>& min_variance);
// Left side of eq. 4.3 with the covariance sum clamped by eq. 4.4. With
// `saturation_weighted_hue` the hue difference is scaled by the mean saturation / 255.
double gaussian_distance(const HsvGaussian& a, const HsvGaussian& b, const std::array<double, 3>& min_variance,
                         bool saturation_weighted_hue);
// Merge of thesis 4.6.2: N = N1 + N2, mu and Sigma count-weighted (hue averaged circularly).
HsvGaussian merge_gaussians(const HsvGaussian& a, const HsvGaussian& b);

// ROI in front of the robot in full-frame coordinates (bottom centre).
cv::Rect roi_rect(cv::Size frame, const PathModelConfig& config);

struct MixtureElement {
  HsvGaussian model;
  double roi_coverage = 0.0;       // fraction of the ROI covered by its segments, [0, 1]
  bool kept = false;               // passed the coverage rule
};

struct PathModelScratch {
  std::vector<std::int32_t> roi_pixels;     // per segment: pixels inside the ROI
  std::vector<std::int32_t> element_of;     // per segment: mixture element or -1
  std::vector<double> distance;             // element pair distances (internal)
  std::vector<std::int32_t> merged_into, new_index;  // (internal)
  std::vector<std::uint8_t> alive;          // (internal)
};

// Thesis 4.6.2: segments overlapping `roi` (in label-map coordinates) become mixture elements
// which are merged pairwise, always the globally nearest pair with eq. 4.3 <= group_threshold
// under the grouping minimums, until no pair qualifies. Elements covering more than
// `coverage_fraction` of the ROI are kept (with keep_best_if_none_covers, the best one at
// least). `element_of` tells, per segment, which element it ended in.
void build_path_mixture(const std::vector<HsvGaussian>& segments, const cv::Mat& labels, const cv::Rect& roi,
                        const PathModelConfig& config, std::vector<MixtureElement>& mixture,
                        PathModelScratch& scratch);

// Eq. 4.3 against every kept element under the classification minimums: is_path[i] = 1 when
// segment i is within classify_threshold of any of them (segments of a kept element always are).
void classify_segments(const std::vector<HsvGaussian>& segments, const std::vector<MixtureElement>& mixture,
                       const PathModelScratch& model_scratch, const PathModelConfig& config,
                       std::vector<std::uint8_t>& is_path);

// Ours (issue 13), the entrance classification: eq. 4.3 of every segment against each of
// `models` (a seed: the kept elements of another frame) under the classification minimums:
// is_path[i] = 1 when segment i is within classify_threshold of any of them. Unlike
// classify_segments, no segment is path for lying in the ROI.
void classify_segments_against(const std::vector<HsvGaussian>& segments, const std::vector<HsvGaussian>& models,
                               const PathModelConfig& config, std::vector<std::uint8_t>& is_path);

// Paints mask(y, x) = 255 where is_path[labels(y, x)].
void paint_mask(const cv::Mat& labels, const std::vector<std::uint8_t>& is_path, cv::Mat& mask);

// ---- 4.7 contour ----------------------------------------------------------------------
// Outer contour of largest perimeter among the connected regions of `mask`; false when the
// mask is empty.
bool largest_perimeter_contour(const cv::Mat& mask, std::vector<cv::Point>& contour);
// Ours: keeps only the connected regions of `mask` (8-connectivity) that have a pixel inside
// `roi`, in place, so that a large look-alike region away from the robot (thesis 4.7's
// failure case) cannot win the largest-perimeter rule. Returns false (mask unchanged) when
// no region reaches the ROI. `components` is a reused buffer.
bool keep_regions_touching(cv::Mat& mask, const cv::Rect& roi, cv::Mat& components);
// Morphological opening (erode then dilate) with a disc of `diameter_px` (< 2: no-op), in place.
void open_mask(cv::Mat& mask, int diameter_px);
// Paints `contour` filled (holes filled) into a zeroed mask of `size`.
void fill_contour(const std::vector<cv::Point>& contour, cv::Size size, cv::Mat& mask);

// ---- 4.8 control ----------------------------------------------------------------------
// Per row (every `row_step` rows) with path pixels: the point midway between the leftmost
// and the rightmost path pixel. Points are appended top to bottom; `y_offset` is added to y.
void middle_points(const cv::Mat& mask, int row_step, int y_offset, std::vector<cv::Point2f>& points);

struct ControlCommand {
  double linear = 0.0;    // normalised forward speed [0, 1]
  double angular = 0.0;   // normalised turn rate [-1, 1], positive = turn left (CCW)
};

// The thesis 4.8 law in the resolution-free form documented at ControlConfig.
// `frame` is the full image size (w for the centre line, h for normalising n).
ControlCommand control_law(const std::vector<cv::Point2f>& points, cv::Size frame, const ControlConfig& config);

}  // namespace exabot::path_follower
