// Each step of the thesis Ch. 4 pipeline on its own, on scenes built in code.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "exabot/path_follower/steps.hpp"
#include "synthetic_scene.hpp"

namespace exabot::path_follower {
namespace {

using test::make_scene;

cv::Mat intensity_of(const cv::Mat& bgr) {
  cv::Mat hsv, v;
  bgr_to_hsv(bgr, hsv);
  cv::extractChannel(hsv, v, 2);
  return v;
}

// Two flat halves (left/right) of different colours.
cv::Mat two_halves(cv::Size size, cv::Scalar left, cv::Scalar right) {
  cv::Mat img(size, CV_8UC3, left);
  img.colRange(size.width / 2, size.width).setTo(right);
  return img;
}

// ---- config -------------------------------------------------------------------------
TEST(Config, GivenDefaults_WhenValidated_ThenAccepted) { EXPECT_NO_THROW(PathFollowerConfig{}.validate()); }

TEST(Config, GivenEachBadField_WhenValidated_ThenConfigErrorNamesIt) {
  struct Case {
    const char* field;
    void (*spoil)(PathFollowerConfig&);
  };
  const Case cases[] = {
      {"horizon.stripe_count", [](PathFollowerConfig& c) { c.horizon.stripe_count = 1; }},
      {"horizon.search_fraction", [](PathFollowerConfig& c) { c.horizon.search_fraction = 0.0; }},
      {"blur.median_kernel_px", [](PathFollowerConfig& c) { c.blur.median_kernel_px = 4; }},
      {"blur.passes", [](PathFollowerConfig& c) { c.blur.passes = 0; }},
      {"segmentation.graph_k", [](PathFollowerConfig& c) { c.segmentation.graph_k = -1.0; }},
      {"segmentation.graph_grid_step", [](PathFollowerConfig& c) { c.segmentation.graph_grid_step = 9; }},
      {"segmentation.quickshift_tau", [](PathFollowerConfig& c) { c.segmentation.quickshift_tau = 0.0; }},
      {"model.roi_width_fraction", [](PathFollowerConfig& c) { c.model.roi_width_fraction = 1.5; }},
      {"model.coverage_fraction", [](PathFollowerConfig& c) { c.model.coverage_fraction = 1.0; }},
      {"model.classify_min_variance", [](PathFollowerConfig& c) { c.model.classify_min_variance[1] = -1; }},
      {"model.group_threshold", [](PathFollowerConfig& c) { c.model.group_threshold = NAN; }},
      {"contour.opening_diameter_fraction",
       [](PathFollowerConfig& c) { c.contour.opening_diameter_fraction = 0.5; }},
      {"control.alpha", [](PathFollowerConfig& c) { c.control.alpha = -2.0; }},
      {"control.row_step_px", [](PathFollowerConfig& c) { c.control.row_step_px = 0; }},
  };
  for (const Case& k : cases) {
    PathFollowerConfig c;
    k.spoil(c);
    EXPECT_THROW(c.validate(), ConfigError) << k.field;
    try {
      c.validate();
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), k.field);
      EXPECT_NE(std::string(e.what()).find(k.field), std::string::npos);
    }
  }
}

// ---- horizon (4.4) ------------------------------------------------------------------
TEST(Horizon, GivenSkyOverField_WhenDetected_ThenWinningStripeHoldsTheBoundary) {
  for (const double fraction : {0.2, 0.35, 0.5}) {
    const auto scene = make_scene({320, 240}, 0, fraction);
    HorizonScratch scratch;
    HorizonConfig cfg;
    const HorizonResult h = detect_horizon(intensity_of(scene.bgr), cfg, scratch);
    EXPECT_LE(h.stripe_top, scene.horizon_row) << fraction;
    EXPECT_GE(h.stripe_bottom, scene.horizon_row) << fraction;
    EXPECT_LE(std::abs(h.row - scene.horizon_row), 240 / cfg.stripe_count) << fraction;
    EXPECT_GT(h.foreground_px, 0);
  }
}

TEST(Horizon, GivenBoundaryBelowSearchedPart_WhenDetected_ThenRowStaysInSearchedPart) {
  const auto scene = make_scene({320, 240}, 0, 0.8);
  HorizonScratch scratch;
  HorizonConfig cfg;
  cfg.search_fraction = 0.5;
  EXPECT_LT(detect_horizon(intensity_of(scene.bgr), cfg, scratch).row, 120);
}

TEST(Horizon, GivenDisabledOrTinyImage_WhenDetected_ThenRowZero) {
  const auto scene = make_scene();
  HorizonScratch scratch;
  HorizonConfig off;
  off.enabled = false;
  EXPECT_EQ(detect_horizon(intensity_of(scene.bgr), off, scratch).row, 0);
  EXPECT_EQ(detect_horizon(cv::Mat(10, 50, CV_8UC1, cv::Scalar(3)), HorizonConfig{}, scratch).row, 0);
}

// ---- pre-processing -------------------------------------------------------------------
TEST(Preprocess, GivenSaltNoise_WhenMedianBlurred_ThenNoiseGoneAndKernelOneCopies) {
  cv::Mat img(60, 60, CV_8UC3, cv::Scalar(50, 60, 70));
  for (int i = 5; i < 60; i += 9) img.at<cv::Vec3b>(i, (i * 7) % 60) = {255, 255, 255};
  cv::Mat out, scratch;
  for (const int passes : {1, 2}) {
    median_blur(img, 5, passes, out, scratch);
    EXPECT_EQ(cv::norm(out, cv::Mat(60, 60, CV_8UC3, cv::Scalar(50, 60, 70)), cv::NORM_INF), 0.0);
  }
  median_blur(img, 1, 2, out, scratch);
  EXPECT_EQ(cv::norm(out, img, cv::NORM_INF), 0.0);
}

TEST(Preprocess, GivenPrimaryColours_WhenConvertedToHsvDegrees_ThenTextbookValues) {
  const struct {
    cv::Vec3d bgr, hsv;
  } cases[] = {{{0, 0, 255}, {0, 255, 255}},   {{0, 255, 0}, {120, 255, 255}}, {{255, 0, 0}, {240, 255, 255}},
               {{0, 255, 255}, {60, 255, 255}}, {{100, 100, 100}, {0, 0, 100}},  {{128, 0, 255}, {330, 255, 255}}};
  for (const auto& c : cases) {
    const cv::Vec3d hsv = bgr_to_hsv_degrees(c.bgr);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(hsv[i], c.hsv[i], 0.6) << c.bgr << " channel " << i;
  }
  // Consistent with the 8-bit image conversion used for the pixels (H in 2-degree units).
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(40, 200, 90)), hsv;
  bgr_to_hsv(px, hsv);
  const cv::Vec3d mine = bgr_to_hsv_degrees({40, 200, 90});
  EXPECT_NEAR(2.0 * hsv.at<cv::Vec3b>(0, 0)[0], mine[0], 2.0);
  EXPECT_NEAR(hsv.at<cv::Vec3b>(0, 0)[1], mine[1], 1.0);
}

// ---- segmentation (4.5) -----------------------------------------------------------------
TEST(Segmentation, GivenTwoFlatHalves_WhenSegmentedByEachMethod_ThenTwoPureSegments) {
  const cv::Mat img = two_halves({64, 48}, {30, 160, 60}, {130, 130, 130});
  SegmentationConfig cfg;
  GraphSegmentationScratch scratch;
  for (const auto method : {SegmentationMethod::kGraph, SegmentationMethod::kOpenCvGraph}) {
    cv::Mat labels;
    const int n = method == SegmentationMethod::kGraph ? segment_graph(img, cfg, labels, scratch)
                                                       : segment_opencv_graph(img, cfg, labels);
    ASSERT_EQ(n, 2);
    EXPECT_NE(labels.at<int>(10, 5), labels.at<int>(10, 60));
    EXPECT_EQ(labels.at<int>(0, 0), labels.at<int>(47, 31));
    EXPECT_EQ(labels.at<int>(0, 32), labels.at<int>(47, 63));
  }
  cv::Mat labels;
  const int n = segment_quick_shift(img, cfg, labels);
  EXPECT_GE(n, 2);
  EXPECT_LT(n, 64 * 48 / 20);  // modes, not pixels
  // No Quick shift segment crosses the colour boundary.
  std::set<int> left, right;
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) (x < 32 ? left : right).insert(labels.at<int>(y, x));
  }
  for (const int l : left) EXPECT_EQ(right.count(l), 0u);
}

TEST(Segmentation, GivenRealFrame_WhenKGrows_ThenSegmentsDoNotIncreaseAndLabelsCoverFrame) {
  cv::Mat img = cv::imread(std::string(EXABOT_SHARED_DIR) + "/data/trails/trail_0.jpg");
  ASSERT_FALSE(img.empty());
  cv::resize(img, img, {320, 170}, 0, 0, cv::INTER_AREA);
  GraphSegmentationScratch scratch;
  int previous = std::numeric_limits<int>::max();
  for (const double k : {20.0, 140.0, 1000.0}) {
    for (const int step : {1, 2}) {
      SegmentationConfig cfg;
      cfg.graph_k = k;
      cfg.graph_grid_step = step;
      cv::Mat labels;
      const int n = segment_graph(img, cfg, labels, scratch);
      ASSERT_EQ(labels.size(), img.size());
      double lo, hi;
      cv::minMaxLoc(labels, &lo, &hi);
      EXPECT_EQ(lo, 0.0);
      EXPECT_EQ(hi, n - 1.0);
      if (step == 1) {
        EXPECT_LE(n, previous) << "k " << k;
        previous = n;
      }
    }
  }
  EXPECT_GT(previous, 0);
}

TEST(Segmentation, GivenMinSize_WhenSegmented_ThenNoSegmentSmallerThanIt) {
  cv::Mat img(40, 40, CV_8UC3, cv::Scalar(50, 50, 50));
  cv::RNG rng(3);
  for (int i = 0; i < 30; ++i) img.at<cv::Vec3b>(rng.uniform(0, 40), rng.uniform(0, 40)) = {250, 10, 10};
  SegmentationConfig cfg;
  cfg.graph_min_size_px = 20;
  GraphSegmentationScratch scratch;
  cv::Mat labels;
  const int n = segment_graph(img, cfg, labels, scratch);
  std::vector<int> sizes(n, 0);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) ++sizes[labels.at<int>(y, x)];
  for (const int s : sizes) EXPECT_GE(s, 20);
}

// ---- segment models (4.6.1) ---------------------------------------------------------
TEST(SegmentModels, GivenFlatSegment_WhenModelled_ThenMeanIsItsHsvAndCovarianceZero) {
  const cv::Mat img = two_halves({20, 10}, {30, 160, 60}, {200, 100, 50});
  cv::Mat hsv;
  bgr_to_hsv(img, hsv);
  cv::Mat labels(img.size(), CV_32SC1, cv::Scalar(0));
  labels.colRange(10, 20).setTo(1);
  std::vector<HsvGaussian> models;
  compute_segment_models(img, hsv, labels, 2, false, models);
  ASSERT_EQ(models.size(), 2u);
  EXPECT_EQ(models[0].pixel_count, 100.0);
  const cv::Vec3d expected = bgr_to_hsv_degrees({30, 160, 60});
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(models[0].mean[i], expected[i], 1e-9);
  EXPECT_LT(cv::norm(models[0].cov), 5.0);  // only 8-bit hue rounding (< 2 degrees)
}

TEST(SegmentModels, GivenRedHuesAcrossZero_WhenModelled_ThenHueVarianceIsSmall) {
  // Reds with hue about 354 and 6 degrees: a linear mean would say 180 degrees and a
  // variance of about 174^2; the circular model gives about 6^2.
  cv::Mat img(10, 20, CV_8UC3);
  img.colRange(0, 10).setTo(cv::Scalar(25, 0, 255));   // hue ~354
  img.colRange(10, 20).setTo(cv::Scalar(0, 25, 255));  // hue ~6
  cv::Mat hsv;
  bgr_to_hsv(img, hsv);
  const cv::Mat labels(img.size(), CV_32SC1, cv::Scalar(0));
  std::vector<HsvGaussian> models;
  compute_segment_models(img, hsv, labels, 1, false, models);
  EXPECT_LT(std::abs(hue_difference_deg(models[0].mean[0], 0.0)), 2.0);
  EXPECT_LT(models[0].cov(0, 0), 100.0);
  EXPECT_GT(models[0].cov(0, 0), 10.0);
}

TEST(SegmentModels, GivenHueDifferences_WhenWrapped_ThenShortestSignedAngle) {
  EXPECT_DOUBLE_EQ(hue_difference_deg(350.0, 10.0), -20.0);
  EXPECT_DOUBLE_EQ(hue_difference_deg(10.0, 350.0), 20.0);
  EXPECT_DOUBLE_EQ(hue_difference_deg(90.0, 30.0), 60.0);
  EXPECT_DOUBLE_EQ(hue_difference_deg(0.0, 180.0), -180.0);
}

// ---- path model and classification (4.6.2) -------------------------------------------
HsvGaussian gaussian(double n, cv::Vec3d mean, double var) {
  HsvGaussian g;
  g.pixel_count = n;
  g.mean = mean;
  g.cov = cv::Matx33d::eye() * var;
  return g;
}

TEST(PathModel, GivenCovarianceBelowMinimums_WhenClamped_ThenMinimumsApplyPerChannel) {
  const std::array<double, 3> t{100.0, 50.0, 25.0};
  const cv::Matx33d c = clamp_eigenvalues(cv::Matx33d::zeros(), t);
  EXPECT_NEAR(c(0, 0), 100.0, 1e-9);
  EXPECT_NEAR(c(1, 1), 50.0, 1e-9);
  EXPECT_NEAR(c(2, 2), 25.0, 1e-9);
  const cv::Matx33d big(900, 30, 0, 30, 800, 0, 0, 0, 700);
  EXPECT_LT(cv::norm(clamp_eigenvalues(big, t) - big), 1e-9);
}

TEST(PathModel, GivenGaussians_WhenCompared_ThenEq43IsZeroForSelfSymmetricAndGrowsWithDistance) {
  const std::array<double, 3> t{100.0, 100.0, 100.0};
  const HsvGaussian a = gaussian(10, {30, 100, 100}, 50);
  const HsvGaussian b = gaussian(10, {30, 100, 110}, 50);
  const HsvGaussian c = gaussian(10, {30, 100, 160}, 50);
  EXPECT_NEAR(gaussian_distance(a, a, t, false), 0.0, 1e-12);
  EXPECT_NEAR(gaussian_distance(a, b, t, false), gaussian_distance(b, a, t, false), 1e-12);
  EXPECT_NEAR(gaussian_distance(a, b, t, false), 100.0 / 100.0, 1e-9);  // 10^2 / (50 + 50)
  EXPECT_GT(gaussian_distance(a, c, t, false), gaussian_distance(a, b, t, false));
  // Hue across 0/360 is close; with saturation weighting grey hues barely count.
  const HsvGaussian r1 = gaussian(10, {355, 200, 100}, 50), r2 = gaussian(10, {5, 200, 100}, 50);
  EXPECT_NEAR(gaussian_distance(r1, r2, t, false), 1.0, 1e-9);
  const HsvGaussian g1 = gaussian(10, {0, 5, 100}, 50), g2 = gaussian(10, {120, 5, 100}, 50);
  EXPECT_GT(gaussian_distance(g1, g2, t, false), 10.0);
  EXPECT_LT(gaussian_distance(g1, g2, t, true), 1.0);
}

TEST(PathModel, GivenTwoGaussians_WhenMerged_ThenCountsAddAndMomentsAreCountWeighted) {
  const HsvGaussian m = merge_gaussians(gaussian(30, {350, 100, 60}, 10), gaussian(10, {10, 140, 100}, 50));
  EXPECT_EQ(m.pixel_count, 40.0);
  EXPECT_NEAR(m.mean[0], 355.0, 1e-9);
  EXPECT_NEAR(m.mean[1], 110.0, 1e-9);
  EXPECT_NEAR(m.mean[2], 70.0, 1e-9);
  EXPECT_NEAR(m.cov(0, 0), 20.0, 1e-9);
}

TEST(PathModel, GivenFrame_WhenRoiComputed_ThenBottomCentreWithConfiguredSize) {
  PathModelConfig cfg;
  const cv::Rect r = roi_rect({320, 240}, cfg);
  EXPECT_EQ(r, cv::Rect(80, 192, 160, 48));
  cfg.roi_bottom_margin_fraction = 0.1;
  EXPECT_EQ(roi_rect({320, 240}, cfg).y + 48, 240 - 24);
}

// Label map: ROI split between segments 0, 1 and 2; segment 3 outside.
struct MixtureFixture {
  cv::Mat labels{100, 100, CV_32SC1, cv::Scalar(3)};
  cv::Rect roi{0, 50, 100, 50};
  std::vector<HsvGaussian> segments;
  MixtureFixture(const HsvGaussian& s0, const HsvGaussian& s1, const HsvGaussian& s2, const HsvGaussian& s3) {
    labels(cv::Rect(0, 50, 45, 50)).setTo(0);   // 45 % of the ROI
    labels(cv::Rect(45, 50, 45, 50)).setTo(1);  // 45 %
    labels(cv::Rect(90, 50, 10, 50)).setTo(2);  // 10 %
    segments = {s0, s1, s2, s3};
  }
};

TEST(PathModel, GivenSimilarRoiSegments_WhenMixtureBuilt_ThenMergedAndOutlierDroppedByCoverage) {
  const MixtureFixture f(gaussian(2250, {30, 100, 100}, 40), gaussian(2250, {30, 100, 104}, 40),
                         gaussian(500, {200, 200, 30}, 40), gaussian(5000, {30, 100, 102}, 40));
  PathModelConfig cfg;
  std::vector<MixtureElement> mixture;
  PathModelScratch scratch;
  build_path_mixture(f.segments, f.labels, f.roi, cfg, mixture, scratch);
  ASSERT_EQ(mixture.size(), 2u);
  EXPECT_EQ(scratch.element_of[0], scratch.element_of[1]);
  EXPECT_NE(scratch.element_of[0], scratch.element_of[2]);
  EXPECT_EQ(scratch.element_of[3], -1);
  const MixtureElement& road = mixture[scratch.element_of[0]];
  EXPECT_NEAR(road.roi_coverage, 0.9, 1e-9);
  EXPECT_TRUE(road.kept);
  EXPECT_FALSE(mixture[scratch.element_of[2]].kept);  // 10 % < c = 30 %

  std::vector<std::uint8_t> is_path;
  classify_segments(f.segments, mixture, scratch, cfg, is_path);
  EXPECT_EQ(is_path, (std::vector<std::uint8_t>{1, 1, 0, 1}));
  cv::Mat mask;
  paint_mask(f.labels, is_path, mask);
  EXPECT_EQ(cv::countNonZero(mask), 100 * 100 - 500);
}

TEST(PathModel, GivenNoElementCoveringEnough_WhenMixtureBuilt_ThenFallbackKeepsTheBestOnlyIfEnabled) {
  const MixtureFixture f(gaussian(2250, {30, 100, 40}, 10), gaussian(2250, {200, 100, 200}, 10),
                         gaussian(500, {100, 250, 120}, 10), gaussian(5000, {30, 100, 42}, 10));
  PathModelConfig cfg;
  cfg.coverage_fraction = 0.5;
  std::vector<MixtureElement> mixture;
  PathModelScratch scratch;
  build_path_mixture(f.segments, f.labels, f.roi, cfg, mixture, scratch);
  ASSERT_EQ(mixture.size(), 3u);
  int kept = 0;
  for (const auto& e : mixture) kept += e.kept;
  EXPECT_EQ(kept, 1);
  cfg.keep_best_if_none_covers = false;
  build_path_mixture(f.segments, f.labels, f.roi, cfg, mixture, scratch);
  for (const auto& e : mixture) EXPECT_FALSE(e.kept);
  std::vector<std::uint8_t> is_path;
  classify_segments(f.segments, mixture, scratch, cfg, is_path);
  EXPECT_EQ(is_path, (std::vector<std::uint8_t>{0, 0, 0, 0}));
}

// ---- contour (4.7) --------------------------------------------------------------------
TEST(Contour, GivenTwoRegions_WhenLargestPerimeterTaken_ThenTheLongOneWins) {
  cv::Mat mask = cv::Mat::zeros(100, 200, CV_8UC1);
  cv::rectangle(mask, cv::Rect(10, 10, 40, 40), cv::Scalar(255), cv::FILLED);   // perimeter 160
  cv::rectangle(mask, cv::Rect(80, 45, 110, 8), cv::Scalar(255), cv::FILLED);  // perimeter 236
  std::vector<cv::Point> contour;
  ASSERT_TRUE(largest_perimeter_contour(mask, contour));
  EXPECT_GE(cv::boundingRect(contour).x, 80);
  EXPECT_FALSE(largest_perimeter_contour(cv::Mat::zeros(10, 10, CV_8UC1), contour));
  EXPECT_TRUE(contour.empty());
}

TEST(Contour, GivenRegionWithThinPeninsula_WhenOpened_ThenPeninsulaGoneBodyKept) {
  cv::Mat mask = cv::Mat::zeros(100, 100, CV_8UC1);
  cv::rectangle(mask, cv::Rect(20, 40, 40, 40), cv::Scalar(255), cv::FILLED);
  cv::rectangle(mask, cv::Rect(60, 58, 35, 3), cv::Scalar(255), cv::FILLED);  // 3 px wide
  open_mask(mask, 9);
  EXPECT_EQ(cv::countNonZero(mask.colRange(65, 100)), 0);
  EXPECT_GT(cv::countNonZero(mask(cv::Rect(20, 40, 40, 40))), 40 * 40 * 95 / 100);
}

TEST(Contour, GivenContourOfRing_WhenFilled_ThenHoleIsFilled) {
  cv::Mat ring = cv::Mat::zeros(60, 60, CV_8UC1);
  cv::circle(ring, {30, 30}, 20, cv::Scalar(255), 4);
  std::vector<cv::Point> contour;
  ASSERT_TRUE(largest_perimeter_contour(ring, contour));
  cv::Mat filled;
  fill_contour(contour, ring.size(), filled);
  EXPECT_EQ(filled.at<std::uint8_t>(30, 30), 255);
  EXPECT_EQ(ring.at<std::uint8_t>(30, 30), 0);
}

// ---- control (4.8) ----------------------------------------------------------------------
TEST(Control, GivenRectangleMask_WhenMiddlePointsTaken_ThenOnePerRowAtItsCentre) {
  cv::Mat mask = cv::Mat::zeros(50, 300, CV_8UC1);
  mask(cv::Rect(100, 10, 100, 30)).setTo(255);
  std::vector<cv::Point2f> pts;
  middle_points(mask, 1, 7, pts);
  ASSERT_EQ(pts.size(), 30u);
  for (const auto& p : pts) EXPECT_FLOAT_EQ(p.x, 149.5f);
  EXPECT_FLOAT_EQ(pts.front().y, 17.0f);
  middle_points(mask, 4, 0, pts);
  EXPECT_EQ(pts.size(), 7u);  // rows 0, 4, 8, ... that hit [10, 40): 12, 16, ..., 36
}

TEST(Control, GivenPathLeftCentredOrRight_WhenControlLawApplied_ThenTurnsTowardsIt) {
  const cv::Size frame{320, 240};
  ControlConfig cfg;
  auto points_at = [](float x) {
    std::vector<cv::Point2f> p;
    for (int y = 100; y < 240; ++y) p.emplace_back(x, static_cast<float>(y));
    return p;
  };
  const ControlCommand left = control_law(points_at(100.0f), frame, cfg);
  const ControlCommand centre = control_law(points_at(160.0f), frame, cfg);
  const ControlCommand right = control_law(points_at(220.0f), frame, cfg);
  EXPECT_GT(left.angular, 0.0);
  EXPECT_LT(right.angular, 0.0);
  EXPECT_NEAR(centre.angular, 0.0, 1e-12);
  EXPECT_NEAR(left.angular, -right.angular, 1e-9);
  EXPECT_GT(centre.linear, left.linear);  // slows down to turn
  EXPECT_NEAR(centre.linear, std::min(1.0, cfg.beta * 140.0 / 240.0), 1e-9);
  for (const auto& c : {left, centre, right}) {
    EXPECT_GE(c.linear, 0.0);
    EXPECT_LE(c.linear, 1.0);
    EXPECT_LE(std::abs(c.angular), 1.0);
  }
  const ControlCommand none = control_law({}, frame, cfg);
  EXPECT_EQ(none.linear, 0.0);
  EXPECT_EQ(none.angular, 0.0);
}

}  // namespace
}  // namespace exabot::path_follower

namespace exabot::path_follower {
namespace {

TEST(Contour, GivenBigRegionAwayFromRoiAndSmallOneInIt_WhenFilteredByRoi_ThenOnlyTheRoiRegionRemains) {
  cv::Mat mask = cv::Mat::zeros(100, 200, CV_8UC1);
  cv::rectangle(mask, cv::Rect(0, 0, 120, 40), cv::Scalar(255), cv::FILLED);   // large, far away
  cv::rectangle(mask, cv::Rect(140, 60, 30, 40), cv::Scalar(255), cv::FILLED);  // in the ROI
  cv::Mat components;
  cv::Mat filtered = mask.clone();
  ASSERT_TRUE(keep_regions_touching(filtered, cv::Rect(130, 80, 60, 20), components));
  EXPECT_EQ(cv::countNonZero(filtered), 30 * 40);
  std::vector<cv::Point> contour;
  ASSERT_TRUE(largest_perimeter_contour(filtered, contour));
  EXPECT_GE(cv::boundingRect(contour).x, 140);
  // No region in the ROI: mask left as it was.
  filtered = mask.clone();
  EXPECT_FALSE(keep_regions_touching(filtered, cv::Rect(0, 90, 20, 10), components));
  EXPECT_EQ(cv::countNonZero(filtered), cv::countNonZero(mask));
}

}  // namespace
}  // namespace exabot::path_follower
