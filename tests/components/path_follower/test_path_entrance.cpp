// Path entrances (issue 13): the appearance model learned on the path (PathDetector::model) is
// given back as a seed at the edge start, so the path is found when the ROI is on grass, "no
// path" is reported when nothing path-like is in view, and the seed is dropped once the robot
// is on the path. On frames rendered by the simulator core from params/worlds/park.yaml, scored
// against the renderer's path mask.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "exabot/path_follower/path_detector.hpp"
#include "sim_frames.hpp"
#include "synthetic_scene.hpp"

namespace exabot::path_follower {
namespace {

using test::along_polyline;
using test::beside;
using test::mask_iou;
using test::Park;
using test::SimFrame;

// The park composition's V floor (params/experiments/path_recovery.yaml): the park's sun
// shadows darken the gravel by 35 %, which the camvid-tuned default (800) calls "not path".
PathFollowerConfig park_config() {
  PathFollowerConfig c;
  c.model.classify_min_variance = {400.0, 400.0, 12000.0};
  return c;
}

// The place of the tests: 38 m along the loop from its first vertex (south of the loop, heading
// east-north-east, no tree shadow on the path). The loop runs counter-clockwise, so its outside
// (grass) is on the right.
constexpr double kPlaceArcM = 38.0;
constexpr double kHalfWidthM = 0.8;  // park.yaml: loop width_m 1.6

// Seeded IoU against the path mask that every entrance frame below must reach. Measured on
// these frames: 0.98 (both poses, seed and frame at t = 0) and 0.97-0.98 with the frame at
// t = 150 s (light 0.8 x, 5500 K); over 254 near entrance views at 8 places of the loop the
// median is 0.98 (README, "Path entrances").
constexpr double kSeededIouBar = 0.9;

double roi_path_fraction(const SimFrame& f, const PathFollowerConfig& c) {
  const cv::Rect roi = roi_rect(f.path_mask.size(), c.model);
  return cv::countNonZero(f.path_mask(roi)) / static_cast<double>(roi.area());
}

class PathEntrance : public ::testing::Test {
 protected:
  // (a) On the path, looking along it: the model the mission keeps for the edge.
  void SetUp() override {
    const SimFrame on = park_.render(beside(along_polyline(park_.region("loop"), kPlaceArcM), 0.0, 0.0));
    PathDetector teach{config_};
    const PathResult r = teach.process(on.bgr);
    ASSERT_TRUE(r.found) << r.message;
    taught_iou_ = mask_iou(r.path_mask, on.path_mask);
    model_ = teach.model();
  }
  sim::Pose2D at_place(double lateral_m, double yaw_offset_deg) const {
    return beside(along_polyline(park_.region("loop"), kPlaceArcM), lateral_m, yaw_offset_deg);
  }

  PathFollowerConfig config_ = park_config();
  Park park_;
  std::vector<HsvGaussian> model_;
  double taught_iou_ = 0.0;
};

// GIVEN the robot on the path looking along it WHEN a frame is processed THEN the path is found
// and model() holds the kept elements' models (finite, a usable seed).
TEST_F(PathEntrance, GivenOnThePath_WhenProcessed_ThenTheModelIsLearned) {
  EXPECT_GT(taught_iou_, 0.95);
  ASSERT_FALSE(model_.empty());
  EXPECT_EQ(seed_problem(model_), "");
  for (const HsvGaussian& g : model_) {
    EXPECT_GT(g.pixel_count, 0.0);
    EXPECT_GE(g.mean[0], 0.0);
    EXPECT_LT(g.mean[0], 360.0);
  }
}

// GIVEN the on-path frame and the same frame with the lights out (every byte x 0.05, the
//       hybrid `lost` experiment's camera fault) WHEN processed THEN the first finds the path
//       and the dark one is rejected (found false, zero command, the reason names the
//       parameter): the thesis' ROI model alone would "find" a path in it. With the check off
//       (0) the dark frame is processed again, so the check is what rejects it.
TEST_F(PathEntrance, GivenTheLightsOut_ThenTheFrameIsRejectedNotFollowed) {
  const SimFrame on = park_.render(beside(along_polyline(park_.region("loop"), kPlaceArcM), 0.0, 0.0));
  cv::Mat dark;
  on.bgr.convertTo(dark, -1, 0.05);
  PathDetector detector{config_};
  const PathResult lit = detector.process(on.bgr);
  EXPECT_TRUE(lit.found) << lit.message;
  const PathResult r = detector.process(dark);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.status, PathStatus::kBadInput);
  EXPECT_EQ(r.linear, 0.0);
  EXPECT_EQ(r.angular, 0.0);
  EXPECT_NE(r.message.find("frame.min_intensity_stddev"), std::string::npos) << r.message;
  PathFollowerConfig off = config_;
  off.frame.min_intensity_stddev = 0.0;
  PathDetector unchecked{off};
  EXPECT_NE(unchecked.process(dark).status, PathStatus::kBadInput) << "without the check the dark frame is processed";
}

struct EntrancePose {
  const char* what;
  double lateral_m;       // left of the centreline (negative: right, outside the loop)
  double yaw_offset_deg;  // from the path's direction, positive = to the left (towards the path)
  double time_s;          // the entrance frame's simulated time (the seed is from t = 0)
};

// GIVEN the robot off the path with the ROI on grass: 0.5 m outside the path's edge heading
//       30 deg towards it (arriving from the meadow at an angle), and 0.5 m right of the
//       centreline turned 30 deg away (path_recovery's start), also under the light of
//       t = 150 s
// WHEN processed unseeded THEN the ROI decides what path is: the detector follows the grass
//      (IoU against the path mask near 0, steering right, away from the path on the left)
// WHEN processed seeded with the on-path model THEN it finds the path (IoU above the bar)
//      and steers left, towards it; confidence (band rows reached) is positive.
TEST_F(PathEntrance, GivenRoiOnGrass_WhenSeeded_ThenThePathIsFoundAndSteeredTo) {
  const EntrancePose poses[] = {{"0.5 m outside the edge, 30 deg towards", -(kHalfWidthM + 0.5), 30.0, 0.0},
                                {"0.5 m right of the centre, 30 deg away", -0.5, -30.0, 0.0},
                                {"0.5 m outside the edge, light of t = 150 s", -(kHalfWidthM + 0.5), 30.0, 150.0},
                                {"0.5 m right of the centre, light of t = 150 s", -0.5, -30.0, 150.0}};
  for (const EntrancePose& p : poses) {
    SCOPED_TRACE(p.what);
    const SimFrame f = park_.render(at_place(p.lateral_m, p.yaw_offset_deg), p.time_s, 1);
    ASSERT_LT(roi_path_fraction(f, config_), 0.1) << "precondition: the ROI is on grass";

    PathDetector plain{config_};
    const PathResult u = plain.process(f.bgr);
    EXPECT_FALSE(u.seeded);
    EXPECT_LT(mask_iou(u.path_mask, f.path_mask), 0.1) << "unseeded, the grass in the ROI is the path";
    EXPECT_LE(u.angular, 0.0) << "unseeded, no turn towards the path on the left";

    PathDetector entering{config_};
    entering.seed(model_);
    ASSERT_TRUE(entering.seeded());
    const PathResult s = entering.process(f.bgr);
    ASSERT_EQ(s.status, PathStatus::kOk) << s.message;
    EXPECT_TRUE(s.seeded);
    EXPECT_FALSE(s.entrance_ended);
    const double iou = mask_iou(s.path_mask, f.path_mask);
    std::fprintf(stderr, "%s: unseeded IoU %.3f angular %+.2f | seeded IoU %.3f angular %+.2f confidence %.2f\n",
                 p.what, mask_iou(u.path_mask, f.path_mask), u.angular, iou, s.angular, s.confidence);
    EXPECT_GT(iou, kSeededIouBar);
    EXPECT_GT(s.angular, 0.2) << "the path is on the left: turn left";
    EXPECT_GT(s.confidence, 0.0);
    EXPECT_LE(s.confidence, 1.0);
    EXPECT_TRUE(entering.model().empty()) << "nothing is learned while seeded";
    EXPECT_TRUE(entering.seeded()) << "one frame with the ROI on grass does not end the entrance";
  }
}

// GIVEN meadow views with no path in sight (south and west of the loop, facing away from it)
// WHEN processed seeded THEN no path with the seed's reason and a zero command; unseeded the
// same frames give a "path" (the grass in the ROI), which is what the seed prevents.
TEST_F(PathEntrance, GivenAMeadow_WhenSeeded_ThenNoPathAndZeroCommand) {
  const sim::Pose2D meadows[] = {{0.0, -14.0, test::deg_to_rad(-90.0)}, {-17.0, 0.0, test::deg_to_rad(180.0)},
                                 {-15.0, -15.0, test::deg_to_rad(-135.0)}};
  for (const sim::Pose2D& pose : meadows) {
    SCOPED_TRACE(testing::Message() << "meadow at (" << pose.x_m << ", " << pose.y_m << ")");
    const SimFrame f = park_.render(pose, 0.0, 2);
    ASSERT_EQ(cv::countNonZero(f.path_mask), 0) << "precondition: no path in view";
    PathDetector plain{config_};
    EXPECT_TRUE(plain.process(f.bgr).found) << "unseeded, the meadow is followed";
    PathDetector entering{config_};
    entering.seed(model_);
    const PathResult s = entering.process(f.bgr);
    EXPECT_EQ(s.status, PathStatus::kNoPath);
    EXPECT_FALSE(s.found);
    EXPECT_EQ(s.message, "no path-like region (seed model)");
    EXPECT_LT(s.seed_area_fraction, config_.entrance.min_area_fraction);
    EXPECT_EQ(s.linear, 0.0);
    EXPECT_EQ(s.angular, 0.0);
    EXPECT_EQ(cv::countNonZero(s.path_mask), 0);
    EXPECT_TRUE(entering.seeded()) << "a meadow frame keeps the entrance going";
  }
}

// GIVEN a seeded detector WHEN on-path frames follow (the robot moving along the path) THEN the
// seed is kept for confirm_frames - 1 frames and cleared on the confirm_frames-th
// (entrance_ended), after which frames are processed as in the thesis and model() is learned
// again; an off-path frame in between restarts the count.
TEST_F(PathEntrance, GivenOnPathFrames_WhenConfirmFramesInARow_ThenTheSeedIsCleared) {
  const auto& loop = park_.region("loop");
  auto on_path = [&](int i) {
    return park_.render(beside(along_polyline(loop, kPlaceArcM + 0.03 * i), 0.0, 0.0), 0.1 * i, 10 + i).bgr;
  };
  const cv::Mat off_path = park_.render(at_place(-(kHalfWidthM + 0.5), 30.0), 0.0, 1).bgr;
  ASSERT_GE(config_.entrance.confirm_frames, 2);
  PathDetector d{config_};
  d.seed(model_);
  int frame = 0;
  for (int i = 0; i + 1 < config_.entrance.confirm_frames; ++i) {
    const PathResult r = d.process(on_path(frame++));
    ASSERT_TRUE(r.found) << r.message;
    EXPECT_GE(r.roi_coverage, config_.entrance.confirm_roi_fraction);
    EXPECT_FALSE(r.entrance_ended);
  }
  EXPECT_TRUE(d.seeded());
  // An off-path frame (ROI on grass) breaks the run: confirm_frames more are needed.
  EXPECT_FALSE(d.process(off_path).entrance_ended);
  for (int i = 0; i + 1 < config_.entrance.confirm_frames; ++i) {
    EXPECT_FALSE(d.process(on_path(frame++)).entrance_ended);
  }
  ASSERT_TRUE(d.seeded());
  const PathResult last = d.process(on_path(frame++));
  EXPECT_TRUE(last.seeded);
  EXPECT_TRUE(last.entrance_ended);
  EXPECT_TRUE(last.found);
  EXPECT_FALSE(d.seeded());
  const PathResult after = d.process(on_path(frame++));
  EXPECT_FALSE(after.seeded);
  EXPECT_TRUE(after.found);
  EXPECT_GE(after.kept_elements, 1);
  EXPECT_FALSE(d.model().empty());
}

// GIVEN any frame WHEN processed by a fresh detector and by one that was seeded, ran seeded and
// was cleared THEN the results are identical: the entrance leaves no trace in thesis mode.
TEST_F(PathEntrance, GivenASeedCleared_ThenUnseededResultsAreUnchanged) {
  const cv::Mat frames[] = {park_.render(at_place(0.0, 0.0), 0.0, 3).bgr,
                            park_.render(at_place(-(kHalfWidthM + 0.5), 30.0), 0.0, 4).bgr,
                            test::make_scene().bgr};
  PathDetector used{config_};
  used.seed(model_);
  used.process(frames[1]);
  used.clear_seed();
  EXPECT_FALSE(used.seeded());
  for (const cv::Mat& f : frames) {
    PathDetector fresh{config_};
    const PathResult a = fresh.process(f);
    const PathResult b = used.process(f);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(cv::countNonZero(a.path_mask != b.path_mask), 0);
    EXPECT_EQ(a.angular, b.angular);
    EXPECT_EQ(a.linear, b.linear);
    EXPECT_EQ(a.confidence, b.confidence);
    EXPECT_EQ(a.kept_elements, b.kept_elements);
    EXPECT_EQ(fresh.model().size(), used.model().size());
  }
}

// GIVEN models that cannot be seeds (non-finite values, negative count, asymmetric covariance)
// WHEN seeded THEN std::invalid_argument naming the element and the reason, and the detector's
// state is kept; seed({}) is clear_seed(); model() is empty before a frame and after a bad one.
TEST(PathEntranceApi, GivenBadSeeds_ThenRefusedWithTheReason) {
  PathDetector d{PathFollowerConfig{}};
  EXPECT_TRUE(d.model().empty());
  EXPECT_FALSE(d.seeded());
  const HsvGaussian good{100.0, {30.0, 80.0, 150.0}, cv::Matx33d(50, 1, 2, 1, 60, 3, 2, 3, 70)};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    HsvGaussian g;
    const char* reason;
  };
  std::vector<Bad> bad;
  bad.push_back({good, "element 1: mean not finite"});
  bad.back().g.mean[1] = nan;
  bad.push_back({good, "element 1: covariance not finite"});
  bad.back().g.cov(2, 2) = std::numeric_limits<double>::infinity();
  bad.push_back({good, "element 1: pixel count not finite or negative"});
  bad.back().g.pixel_count = -1.0;
  bad.push_back({good, "element 1: covariance not symmetric"});
  bad.back().g.cov(0, 1) = 40.0;
  d.seed({good});
  ASSERT_TRUE(d.seeded());
  for (const Bad& b : bad) {
    EXPECT_EQ(seed_problem({good, b.g}), b.reason);
    try {
      d.seed({good, b.g});
      ADD_FAILURE() << b.reason << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(b.reason), std::string::npos) << e.what();
    }
    EXPECT_TRUE(d.seeded()) << "the previous seed is kept";
  }
  d.seed({});
  EXPECT_FALSE(d.seeded());
  d.process(test::make_scene().bgr);
  EXPECT_FALSE(d.model().empty());
  d.process(cv::Mat());
  EXPECT_TRUE(d.model().empty()) << "a rejected frame learns nothing";
}

// GIVEN segment models and seed models WHEN classified against the seed THEN a segment is path
// exactly when it is within classify_threshold of a seed element (eq. 4.3, classification
// minimums); empty segments and an empty seed give no path.
TEST(PathEntranceApi, GivenSegmentsAndASeed_ThenClassifiedByDistanceOnly) {
  const PathModelConfig c;
  const cv::Matx33d cov = cv::Matx33d::eye() * 100.0;
  const std::vector<HsvGaussian> seed = {{500.0, {30.0, 60.0, 160.0}, cov}};
  const std::vector<HsvGaussian> segments = {{50.0, {32.0, 62.0, 165.0}, cov},   // gravel-like: near
                                             {50.0, {110.0, 150.0, 90.0}, cov},  // grass-like: far
                                             {0.0, {30.0, 60.0, 160.0}, cov}};   // empty segment
  std::vector<std::uint8_t> is_path;
  classify_segments_against(segments, seed, c, is_path);
  EXPECT_EQ(is_path, (std::vector<std::uint8_t>{1, 0, 0}));
  for (std::size_t i = 0; i < 2; ++i) {
    const double d = gaussian_distance(segments[i], seed[0], c.classify_min_variance, c.saturation_weighted_hue);
    EXPECT_EQ(is_path[i] == 1, d <= c.classify_threshold) << i;
  }
  classify_segments_against(segments, {}, c, is_path);
  EXPECT_EQ(is_path, (std::vector<std::uint8_t>{0, 0, 0}));
}

}  // namespace
}  // namespace exabot::path_follower
