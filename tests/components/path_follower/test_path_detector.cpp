// The whole iteration (PathDetector) on synthetic scenes and on real frames.
#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "exabot/path_follower/path_detector.hpp"
#include "synthetic_scene.hpp"

namespace exabot::path_follower {
namespace {

using test::iou;
using test::make_scene;

const std::string kShared = EXABOT_SHARED_DIR;

TEST(PathDetector, GivenInvalidConfig_WhenConstructed_ThenConfigError) {
  PathFollowerConfig cfg;
  cfg.model.coverage_fraction = 2.0;
  EXPECT_THROW(PathDetector{cfg}, ConfigError);
}

TEST(PathDetector, GivenStraightPath_WhenProcessed_ThenMaskMatchesAndRobotGoesStraight) {
  for (const cv::Size size : {cv::Size(320, 240), cv::Size(640, 480)}) {
    const auto scene = make_scene(size);
    PathDetector detector{PathFollowerConfig{}};
    const PathResult r = detector.process(scene.bgr);
    ASSERT_EQ(r.status, PathStatus::kOk) << r.message;
    EXPECT_TRUE(r.found);
    EXPECT_LE(std::abs(r.horizon_row - scene.horizon_row), size.height / 10);
    EXPECT_GT(iou(r.path_mask, scene.path), 0.85);
    ASSERT_FALSE(r.middle_points.empty());
    for (const auto& p : r.middle_points) EXPECT_NEAR(p.x, size.width / 2.0, 0.05 * size.width);
    EXPECT_LT(std::abs(r.angular), 0.1);
    EXPECT_GT(r.linear, 0.5);
    EXPECT_GT(r.confidence, 0.95);
    EXPECT_FALSE(r.contour.empty());
    EXPECT_GT(r.segment_count, 1);
    EXPECT_GE(r.kept_elements, 1);
    for (const double t : r.timings_ms) EXPECT_GE(t, 0.0);
    EXPECT_GT(r.total_ms, 0.0);
  }
}

TEST(PathDetector, GivenPathBendingLeftOrRight_WhenProcessed_ThenTurnsThatWay) {
  PathDetector detector{PathFollowerConfig{}};
  const PathResult left = detector.process(make_scene({320, 240}, -110).bgr);
  const PathResult right = detector.process(make_scene({320, 240}, +110).bgr);
  ASSERT_TRUE(left.found && right.found);
  EXPECT_GT(left.angular, 0.05);   // positive = turn left
  EXPECT_LT(right.angular, -0.05);
  EXPECT_LT(left.middle_points.front().x, 160.0f);
  EXPECT_GT(right.middle_points.front().x, 160.0f);
}

// Runtime parameter change (issue 17): set_control's gain holds from the next frame on; the
// angular command scales with alpha (below the clamp); an invalid gain changes nothing.
TEST(PathDetector, GivenSetControl_ThenTheNextFrameUsesTheNewGainAndAnInvalidOneChangesNothing) {
  PathDetector detector{PathFollowerConfig{}};
  const cv::Mat bend = make_scene({320, 240}, -110).bgr;
  const PathResult before = detector.process(bend);
  ASSERT_TRUE(before.found);
  ASSERT_LT(std::abs(before.angular), 0.5) << "alpha 2: below the clamp, so half the gain halves it";
  ControlConfig half = detector.config().control;
  half.alpha = 1.0;
  detector.set_control(half);
  const PathResult after = detector.process(bend);
  ASSERT_TRUE(after.found);
  EXPECT_NEAR(after.angular, before.angular / 2.0, 1e-9);
  ControlConfig bad = half;
  bad.alpha = -1.0;
  EXPECT_THROW(detector.set_control(bad), ConfigError);
  EXPECT_EQ(detector.config().control.alpha, 1.0);
}

TEST(PathDetector, GivenBadFrames_WhenProcessed_ThenRejectedWithReasonAndZeroCommand) {
  PathDetector detector{PathFollowerConfig{}};
  const cv::Mat bad[] = {cv::Mat(), cv::Mat(240, 320, CV_8UC1, cv::Scalar(9)),
                         cv::Mat(240, 320, CV_32FC3, cv::Scalar(0.5)), cv::Mat(20, 20, CV_8UC3, cv::Scalar(1))};
  for (const cv::Mat& frame : bad) {
    const PathResult r = detector.process(frame);
    EXPECT_EQ(r.status, PathStatus::kBadInput);
    EXPECT_FALSE(r.found);
    EXPECT_FALSE(r.message.empty());
    EXPECT_EQ(r.linear, 0.0);
    EXPECT_EQ(r.angular, 0.0);
  }
  // The detector still works on the next good frame.
  EXPECT_TRUE(detector.process(make_scene().bgr).found);
}

TEST(PathDetector, GivenRoiOfManyUnrelatedColours_WhenNoFallback_ThenNoPathAndZeroSpeed) {
  // Random 8x8 blocks of saturated colours: every ROI element covers a few percent only.
  cv::Mat frame(240, 320, CV_8UC3);
  cv::RNG rng(11);
  for (int y = 0; y < 240; y += 8)
    for (int x = 0; x < 320; x += 8)
      frame(cv::Rect(x, y, 8, 8)).setTo(cv::Scalar(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256)));
  PathFollowerConfig cfg;
  cfg.model.keep_best_if_none_covers = false;
  cfg.model.group_min_variance = {1.0, 1.0, 1.0};
  PathDetector detector{cfg};
  const PathResult r = detector.process(frame);
  EXPECT_EQ(r.status, PathStatus::kNoPath);
  EXPECT_FALSE(r.found);
  EXPECT_FALSE(r.message.empty());
  EXPECT_EQ(r.linear, 0.0);
  EXPECT_EQ(r.angular, 0.0);
  EXPECT_EQ(cv::countNonZero(r.path_mask), 0);
  EXPECT_EQ(r.kept_elements, 0);
}

TEST(PathDetector, GivenFramesOfChangingSize_WhenProcessedWithOneResult_ThenEachMaskHasItsSize) {
  PathDetector detector{PathFollowerConfig{}};
  PathResult r;
  for (const cv::Size size : {cv::Size(320, 240), cv::Size(160, 120), cv::Size(640, 480), cv::Size(320, 240)}) {
    detector.process(make_scene(size).bgr, r);
    EXPECT_TRUE(r.found);
    EXPECT_EQ(r.path_mask.size(), size);
  }
}

TEST(PathDetector, GivenEachSegmenter_WhenProcessingStraightPath_ThenAllFindIt) {
  for (const auto method :
       {SegmentationMethod::kGraph, SegmentationMethod::kOpenCvGraph, SegmentationMethod::kQuickShift}) {
    PathFollowerConfig cfg;
    cfg.segmentation.method = method;
    cfg.segmentation.graph_grid_step = method == SegmentationMethod::kQuickShift ? 2 : 1;
    PathDetector detector{cfg};
    const auto scene = make_scene({160, 120});
    const PathResult r = detector.process(scene.bgr);
    ASSERT_TRUE(r.found) << static_cast<int>(method);
    EXPECT_GT(iou(r.path_mask, scene.path), 0.8) << static_cast<int>(method);
  }
}

// Real frames: CamVid road (class 3) at 320x240, scored at the original resolution.
TEST(PathDetector, GivenCamVidFrames_WhenProcessed_ThenRoadIsFoundWithHighOverlap) {
  const std::string dir = kShared + "/data/camvid_val/";
  double sum = 0.0;
  const char* names[] = {"0016E5_07959.png", "0016E5_08013.png", "0016E5_08091.png", "0016E5_08141.png"};
  PathDetector detector{PathFollowerConfig{}};
  for (const char* name : names) {
    const cv::Mat img = cv::imread(dir + "images/" + name), labels = cv::imread(dir + "masks/" + name, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty()) << name;
    ASSERT_FALSE(labels.empty()) << name;
    cv::Mat small;
    cv::resize(img, small, {320, 240}, 0, 0, cv::INTER_AREA);
    const PathResult r = detector.process(small);
    ASSERT_TRUE(r.found) << name;
    cv::Mat mask;
    cv::resize(r.path_mask, mask, img.size(), 0, 0, cv::INTER_NEAREST);
    const double score = iou(mask, labels == 3);
    EXPECT_GT(score, 0.5) << name;
    sum += score;
  }
  EXPECT_GT(sum / 4.0, 0.7);
}

TEST(PathDetector, GivenTrailFrames_WhenProcessed_ThenPathFoundOnEachAndOverlayDrawn) {
  PathDetector detector{PathFollowerConfig{}};
  for (int i = 0; i < 9; ++i) {
    const std::string file = kShared + "/data/trails/trail_" + std::to_string(i) + ".jpg";
    const cv::Mat img = cv::imread(file);
    ASSERT_FALSE(img.empty()) << file;
    cv::Mat small;
    cv::resize(img, small, {320, 240}, 0, 0, cv::INTER_AREA);
    const PathResult r = detector.process(small);
    EXPECT_TRUE(r.found) << file << ": " << r.message;
    // The chosen region must reach the ROI in front of the robot (require_roi_contact).
    EXPECT_GT(r.confidence, 0.0) << file;
    const cv::Mat overlay = draw_debug(small, r);
    ASSERT_EQ(overlay.size(), small.size());
    ASSERT_EQ(overlay.type(), CV_8UC3);
    // The ROI border (its bottom edge, never under the horizon line) is drawn in green.
    EXPECT_EQ(overlay.at<cv::Vec3b>(r.roi.y + r.roi.height - 1, r.roi.x + r.roi.width / 2), cv::Vec3b(0, 255, 0)) << file;
  }
}

TEST(DebugDraw, GivenEmptyOrUnsupportedImage_WhenDrawn_ThenEmptyResult) {
  EXPECT_TRUE(draw_debug(cv::Mat(), PathResult{}).empty());
  EXPECT_TRUE(draw_debug(cv::Mat(10, 10, CV_32FC1), PathResult{}).empty());
}

}  // namespace
}  // namespace exabot::path_follower
