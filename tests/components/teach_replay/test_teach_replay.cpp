#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "exabot/maps/map_storage.hpp"
#include "exabot/teach_replay/debug_view.hpp"
#include "exabot/teach_replay/replayer.hpp"
#include "exabot/teach_replay/teacher.hpp"
#include "test_features.hpp"

namespace exabot::teach_replay {
namespace {
using testing::extract;
using testing::load_gray;
using testing::shifted;

const char* kTeachFrame = "season_pair/season_00/000000010.jpg";

SegmentTeacher started_teacher(const TeachConfig& config) {
  SegmentTeacher teacher(config);
  teacher.start(0.0);
  return teacher;
}

TEST(SegmentTeacher, GivenTheSameFrameTwiceThenMostLandmarksAreTrackedWithKTwo) {
  const auto f = extract(load_gray(kTeachFrame));
  ASSERT_GT(f.keypoints.size(), 500U);
  SegmentTeacher teacher;
  teacher.start(0.3);
  const TeachFrameResult first = teacher.process(f.keypoints, f.descriptors, 0.0);
  EXPECT_EQ(first.status, TeachStatus::kOk);
  EXPECT_EQ(first.started, static_cast<int>(f.keypoints.size()));
  const TeachFrameResult second = teacher.process(f.keypoints, f.descriptors, 0.2);
  // Identical descriptors: distance 0 passes the ratio test unless a duplicate exists.
  EXPECT_GT(second.continued, static_cast<int>(0.95 * static_cast<double>(f.keypoints.size())));
  EXPECT_EQ(second.continued + second.finished, first.tracked);
  const maps::LandmarkSegment s = teacher.finish(0.25);
  EXPECT_DOUBLE_EQ(s.length_m, 0.25);
  EXPECT_DOUBLE_EQ(s.azimuth_rad, 0.3);
  const auto tracked = std::count_if(s.landmarks.begin(), s.landmarks.end(), [](const maps::Landmark& l) {
    return l.count == 2 && l.first_distance_m == 0.0 && l.last_distance_m == 0.2 && l.first_position == l.last_position;
  });
  EXPECT_EQ(tracked, second.continued);
  EXPECT_FALSE(teacher.learning());
}

TEST(SegmentTeacher, GivenAShiftedSecondFrameThenTrackedLandmarksMoveByTheShift) {
  const cv::Mat gray = load_gray(kTeachFrame);
  const auto a = extract(gray);
  const auto b = extract(shifted(gray, 40.0));
  SegmentTeacher teacher;
  teacher.start(0.0);
  teacher.process(a.keypoints, a.descriptors, 1.0);
  teacher.process(b.keypoints, b.descriptors, 1.5);
  const maps::LandmarkSegment s = teacher.finish(2.0);
  std::vector<float> moves;
  for (const auto& l : s.landmarks) {
    if (l.count == 2) moves.push_back(l.last_position.x_px - l.first_position.x_px);
  }
  ASSERT_GT(moves.size(), 100U);
  std::nth_element(moves.begin(), moves.begin() + static_cast<long>(moves.size() / 2), moves.end());
  EXPECT_NEAR(moves[moves.size() / 2], 40.0F, 2.0F);
}

TEST(SegmentTeacher, GivenMinCountThenSingleSightingsAreDroppedAtTheEnd) {
  const auto f = extract(load_gray(kTeachFrame));
  TeachConfig c;
  c.min_count_to_keep = 2;
  SegmentTeacher teacher = started_teacher(c);
  teacher.process(f.keypoints, f.descriptors, 0.0);
  const auto g = extract(load_gray("season_pair/season_00/000000050.jpg"));  // unrelated view
  teacher.process(g.keypoints, g.descriptors, 0.1);
  teacher.process(g.keypoints, g.descriptors, 0.2);
  const auto s = teacher.finish(0.2);
  EXPECT_FALSE(s.landmarks.empty());
  for (const auto& l : s.landmarks) EXPECT_GE(l.count, 2U);
}

TEST(SegmentTeacher, GivenNoTrackingThenEveryFeatureOfEveryFrameIsItsOwnLandmark) {
  const auto f = extract(load_gray(kTeachFrame));
  TeachConfig c;
  c.track_landmarks = false;
  SegmentTeacher teacher = started_teacher(c);
  const TeachFrameResult first = teacher.process(f.keypoints, f.descriptors, 0.0);
  const TeachFrameResult second = teacher.process(f.keypoints, f.descriptors, 0.2);
  EXPECT_EQ(first.continued, 0);
  EXPECT_EQ(second.continued, 0);  // the same frame again: tracking would continue nearly all
  EXPECT_EQ(second.finished, static_cast<int>(f.keypoints.size()));
  const auto s = teacher.finish(0.2);
  ASSERT_EQ(s.landmarks.size(), 2 * f.keypoints.size());
  for (const auto& l : s.landmarks) {
    EXPECT_EQ(l.count, 1U);
    EXPECT_EQ(l.first_distance_m, l.last_distance_m);
    EXPECT_EQ(l.first_position.x_px, l.last_position.x_px);
  }
}

TEST(SegmentTeacher, GivenKeyframeSpacingThenNearerFramesAreSkipped) {
  const auto f = extract(load_gray(kTeachFrame));
  TeachConfig c;
  c.keyframe_spacing_m = 0.5;
  SegmentTeacher teacher = started_teacher(c);
  EXPECT_TRUE(teacher.keyframe_due(0.0));
  EXPECT_EQ(teacher.process(f.keypoints, f.descriptors, 0.0).status, TeachStatus::kOk);
  EXPECT_FALSE(teacher.keyframe_due(0.2));
  EXPECT_EQ(teacher.process(f.keypoints, f.descriptors, 0.2).status, TeachStatus::kSkipped);
  EXPECT_EQ(teacher.process(f.keypoints, f.descriptors, 0.5).status, TeachStatus::kOk);
  EXPECT_EQ(teacher.process(f.keypoints, f.descriptors, 0.9).status, TeachStatus::kSkipped);
  EXPECT_EQ(teacher.process(f.keypoints, f.descriptors, 1.0).status, TeachStatus::kOk);
  const auto s = teacher.finish(1.0);
  // Three processed frames of the same view: tracked landmarks reach k = 3, none more.
  unsigned k_max = 0;
  for (const auto& l : s.landmarks) k_max = std::max(k_max, l.count);
  EXPECT_EQ(k_max, 3U);
  EXPECT_STREQ(to_string(TeachStatus::kSkipped), "skipped");
  c.keyframe_spacing_m = -0.1;
  EXPECT_THROW(SegmentTeacher{c}, ConfigError);
}

TEST(SegmentTeacher, GivenBadInputThenStatusValuesAndLogicErrorForFinish) {
  SegmentTeacher teacher;
  const std::vector<cv::KeyPoint> kps(3);
  EXPECT_EQ(teacher.process(kps, cv::Mat(3, 32, CV_8U), 0.0).status, TeachStatus::kNotLearning);
  EXPECT_THROW((void)teacher.finish(1.0), std::logic_error);
  teacher.start(0.0);
  EXPECT_EQ(teacher.process(kps, cv::Mat(3, 16, CV_8U), 0.0).status, TeachStatus::kBadFeatures);
  EXPECT_EQ(teacher.process(kps, cv::Mat(2, 32, CV_8U), 0.0).status, TeachStatus::kBadFeatures);
  EXPECT_EQ(teacher.process(kps, cv::Mat(3, 32, CV_8U, cv::Scalar(1)), 1.0).status, TeachStatus::kOk);
  EXPECT_EQ(teacher.process(kps, cv::Mat(3, 32, CV_8U, cv::Scalar(1)), 0.5).status, TeachStatus::kDistanceBackwards);
  EXPECT_THROW(SegmentTeacher(TeachConfig{0.0F, 1}), ConfigError);
}

class ReplayOnRealImage : public ::testing::Test {
 protected:
  void SetUp() override {
    gray_ = load_gray(kTeachFrame);
    const auto f = extract(gray_);
    SegmentTeacher teacher;
    teacher.start(0.0);
    teacher.process(f.keypoints, f.descriptors, 0.0);
    teacher.process(f.keypoints, f.descriptors, 1.0);  // k = 2, visible over [0, 1] m
    segment_ = teacher.finish(1.0);
  }
  int active_at(double d) const {
    return static_cast<int>(std::count_if(segment_.landmarks.begin(), segment_.landmarks.end(), [&](const auto& l) {
      return l.first_distance_m <= d && d <= l.last_distance_m;
    }));
  }
  cv::Mat gray_;
  maps::LandmarkSegment segment_;
};

TEST_F(ReplayOnRealImage, GivenTheRepeatViewShiftedThenMinusModeRecoversTheShift) {
  for (const ReplayConfig& config : {ReplayConfig{}, [] {
         ReplayConfig c;
         c.vertical_bin_width_px = 20.0F;
         c.peak_by_window = true;
         return c;
       }()}) {
    SegmentReplayer replayer(config);
    replayer.set_segment(segment_);
    for (double dx : {-150.0, -45.0, 0.0, 12.0, 80.0, 240.0}) {
      const auto f = extract(shifted(gray_, dx, 7.0));
      const ReplayResult r = replayer.process(f.keypoints, f.descriptors, 0.5);
      ASSERT_EQ(r.status, ReplayStatus::kOk) << "dx " << dx;
      EXPECT_NEAR(-r.mode.mode_px, dx, 3.0) << "dx " << dx;
      EXPECT_GT(r.mode.confidence, 0.5F) << "dx " << dx;
      EXPECT_EQ(r.active_landmarks, active_at(0.5));
      EXPECT_FALSE(r.cut_short);
      EXPECT_EQ(static_cast<int>(replayer.correspondences().size()), r.matched_landmarks);
    }
  }
}

TEST_F(ReplayOnRealImage, GivenSoftRatioWeightsWithoutAHardTestThenTheShiftIsStillRecovered) {
  ReplayConfig c;
  c.ratio = 1.0F;  // every landmark votes; the weight does the ratio test's job
  c.vote_weight = VoteWeight::kRatio;
  c.vertical_bin_width_px = 20.0F;
  c.peak_by_window = true;
  SegmentReplayer replayer(c);
  replayer.set_segment(segment_);
  for (double dx : {-120.0, 35.0, 200.0}) {
    const auto f = extract(shifted(gray_, dx, -5.0));
    const ReplayResult r = replayer.process(f.keypoints, f.descriptors, 0.5);
    ASSERT_EQ(r.status, ReplayStatus::kOk) << "dx " << dx;
    EXPECT_NEAR(-r.mode.mode_px, dx, 3.0) << "dx " << dx;
    float total = 0.0F;
    bool varied = false;
    for (const Correspondence& corr : replayer.correspondences()) {
      EXPECT_GE(corr.weight, 0.0F);
      EXPECT_LE(corr.weight, 1.0F);
      varied = varied || (corr.weight > 0.0F && corr.weight < 1.0F);
      total += corr.weight;
    }
    EXPECT_TRUE(varied) << "weights should be graded, not all 0 or 1";
    // total_weight holds the votes inside the 2-D histogram only (a few fall outside it).
    EXPECT_LE(r.mode.total_weight, total * 1.0001F);
    EXPECT_GT(r.mode.total_weight, 0.9F * total);
    EXPECT_GT(r.mode.window_weight, 0.5F * r.mode.total_weight) << "right pairs have the clearer margins";
  }
}

TEST_F(ReplayOnRealImage, GivenChanceVotesThenTheShiftIsRecoveredAndTheExpectedChanceIsAccounted) {
  ReplayConfig c;
  c.ratio = 1.0F;  // every landmark votes: most votes are then chance votes
  c.vote_weight = VoteWeight::kRatio;
  c.vertical_bin_width_px = 20.0F;
  c.peak_by_window = true;
  c.subtract_chance_votes = true;
  SegmentReplayer replayer(c);
  replayer.set_segment(segment_);
  for (double dx : {-120.0, 200.0}) {
    const auto f = extract(shifted(gray_, dx, -5.0));
    const ReplayResult r = replayer.process(f.keypoints, f.descriptors, 0.5);
    ASSERT_EQ(r.status, ReplayStatus::kOk) << "dx " << dx;
    EXPECT_NEAR(-r.mode.mode_px, dx, 3.0) << "dx " << dx;
    EXPECT_GT(r.mode.chance_weight, 0.0F) << "dx " << dx;
    EXPECT_LT(r.mode.chance_weight, 0.5F * r.mode.window_weight) << "dx " << dx;
  }
}

TEST(ReplayKeyframeMap, GivenAVisibilityMarginThenBetweenKeyframesTheNearestOneIsReplayed) {
  const cv::Mat gray = load_gray(kTeachFrame);
  const auto near_view = extract(gray);
  const auto far_view = extract(load_gray("season_pair/season_00/000000050.jpg"));
  TeachConfig tc;
  tc.track_landmarks = false;
  SegmentTeacher teacher(tc);
  teacher.start(0.0);
  teacher.process(near_view.keypoints, near_view.descriptors, 0.0);
  teacher.process(far_view.keypoints, far_view.descriptors, 1.0);
  const auto segment = teacher.finish(1.0);
  const auto repeat = extract(shifted(gray, 60.0, 4.0));
  ReplayConfig rc;
  SegmentReplayer without_margin(rc);
  without_margin.set_segment(segment);
  EXPECT_EQ(without_margin.process(repeat.keypoints, repeat.descriptors, 0.4).status, ReplayStatus::kNoActiveLandmarks);
  rc.visibility_margin_m = 0.5;  // half the keyframe spacing
  SegmentReplayer replayer(rc);
  replayer.set_segment(segment);
  const ReplayResult r = replayer.process(repeat.keypoints, repeat.descriptors, 0.4);
  ASSERT_EQ(r.status, ReplayStatus::kOk);
  EXPECT_EQ(r.active_landmarks, static_cast<int>(near_view.keypoints.size()));  // only the keyframe at 0 m
  EXPECT_NEAR(-r.mode.mode_px, 60.0, 3.0);
}

TEST_F(ReplayOnRealImage, GivenAPastDeadlineThenOneBlockOfTheStrongestLandmarksStillGivesAMode) {
  // Give half of the landmarks k = 5 so that the order by k is visible.
  for (std::size_t i = 0; i < segment_.landmarks.size(); i += 2) segment_.landmarks[i].count = 5;
  ReplayConfig c;
  c.deadline_check_interval = 64;
  SegmentReplayer replayer(c);
  replayer.set_segment(segment_);
  const auto f = extract(shifted(gray_, 60.0));
  const ReplayResult r = replayer.process(f.keypoints, f.descriptors, 0.5, Clock::now() - std::chrono::seconds(1));
  EXPECT_TRUE(r.cut_short);
  EXPECT_EQ(r.processed_landmarks, 64);
  EXPECT_EQ(r.active_landmarks, active_at(0.5));
  ASSERT_EQ(r.status, ReplayStatus::kOk);
  EXPECT_NEAR(-r.mode.mode_px, 60.0, 3.0);
  for (const Correspondence& corr : replayer.correspondences()) EXPECT_EQ(segment_.landmarks[corr.landmark].count, 5U);
  // And with no deadline every active landmark is processed.
  const ReplayResult full = replayer.process(f.keypoints, f.descriptors, 0.5);
  EXPECT_FALSE(full.cut_short);
  EXPECT_EQ(full.processed_landmarks, full.active_landmarks);
}

TEST_F(ReplayOnRealImage, GivenMapSavedAndLoadedThenReplayGivesTheSameMode) {
  const auto dir = std::filesystem::temp_directory_path() / ("exabot_tr_map_" + std::to_string(::getpid()));
  maps::TopologicalMap map;
  map.append_edge(segment_);
  maps::save_map(map, dir);
  const auto loaded = std::get<maps::LandmarkSegment>(maps::load_map(dir).edges().front().kind);
  std::filesystem::remove_all(dir);
  const auto f = extract(shifted(gray_, -70.0));
  SegmentReplayer a, b;
  a.set_segment(segment_);
  b.set_segment(loaded);
  EXPECT_EQ(a.process(f.keypoints, f.descriptors, 0.3).mode.mode_px, b.process(f.keypoints, f.descriptors, 0.3).mode.mode_px);
}

TEST(SegmentReplayer, GivenALandmarkBetweenSightingsThenItsPositionIsInterpolated) {
  maps::LandmarkSegment s;
  s.length_m = 4.0;
  maps::Landmark l;
  l.count = 3;
  l.descriptor.fill(0x0F);
  l.first_position = {100.0F, 50.0F};
  l.last_position = {200.0F, 70.0F};
  l.first_distance_m = 1.0;
  l.last_distance_m = 3.0;
  s.landmarks = {l};
  SegmentReplayer replayer;
  replayer.set_segment(s);
  // Two features: an exact copy of the descriptor at x = 140 and a distant one.
  std::vector<cv::KeyPoint> kps = {cv::KeyPoint(140.0F, 60.0F, 7.0F), cv::KeyPoint(10.0F, 10.0F, 7.0F)};
  cv::Mat desc(2, 32, CV_8U, cv::Scalar(0x0F));
  desc.row(1).setTo(cv::Scalar(0xF0));
  const ReplayResult r = replayer.process(kps, desc, 2.0);
  ASSERT_EQ(r.status, ReplayStatus::kOk);
  ASSERT_EQ(replayer.predictions().size(), 1U);
  EXPECT_FLOAT_EQ(replayer.predictions()[0].x, 150.0F);
  EXPECT_FLOAT_EQ(replayer.predictions()[0].y, 60.0F);
  EXPECT_FLOAT_EQ(r.mode.mode_px, 10.0F);  // p_x - u_x
  EXPECT_EQ(replayer.process(kps, desc, 3.5).status, ReplayStatus::kNoActiveLandmarks);
  EXPECT_EQ(replayer.process(kps, desc, 0.5).status, ReplayStatus::kNoActiveLandmarks);
  EXPECT_EQ(replayer.process(kps, cv::Mat(2, 16, CV_8U), 2.0).status, ReplayStatus::kBadFeatures);
  EXPECT_EQ(replayer.process({kps[0]}, desc.row(0), 2.0).status, ReplayStatus::kNoFeatures);
  SegmentReplayer empty;
  EXPECT_EQ(empty.process(kps, desc, 2.0).status, ReplayStatus::kNoSegment);
  ReplayConfig margin;
  margin.visibility_margin_m = 1.0;
  SegmentReplayer wide(margin);
  wide.set_segment(s);
  EXPECT_EQ(wide.process(kps, desc, 3.5).status, ReplayStatus::kOk);
  EXPECT_FLOAT_EQ(wide.predictions()[0].x, 200.0F) << "prediction clamped to v beyond g";
}

TEST(SegmentReplayer, GivenLowerRowsWeightThenVotesOfLowFeaturesCountLess) {
  // Three landmarks, each matched exactly by one feature: one high in the image votes +10, two
  // low ones vote -40 and -38. Unweighted the two low votes win; with the lower rows weighted
  // below 0.5 the single high vote wins.
  maps::LandmarkSegment s;
  s.length_m = 1.0;
  maps::Landmark high, low1, low2;
  high.descriptor.fill(0x0F);
  low1.descriptor.fill(0xF0);
  low2.descriptor.fill(0xCC);
  for (maps::Landmark* l : {&high, &low1, &low2}) {
    l->first_distance_m = 0.0;
    l->last_distance_m = 1.0;
  }
  high.first_position = high.last_position = {110.0F, 50.0F};
  low1.first_position = low1.last_position = {260.0F, 300.0F};
  low2.first_position = low2.last_position = {362.0F, 320.0F};
  s.landmarks = {high, low1, low2};
  const std::vector<cv::KeyPoint> kps = {cv::KeyPoint(100.0F, 50.0F, 7.0F), cv::KeyPoint(300.0F, 300.0F, 7.0F),
                                         cv::KeyPoint(400.0F, 320.0F, 7.0F), cv::KeyPoint(600.0F, 10.0F, 7.0F)};
  cv::Mat desc(4, 32, CV_8U, cv::Scalar(0x0F));
  desc.row(1).setTo(cv::Scalar(0xF0));
  desc.row(2).setTo(cv::Scalar(0xCC));
  desc.row(3).setTo(cv::Scalar(0x33));  // 128 bits from every landmark: a second candidate
  ReplayConfig c;
  c.lower_rows_from_px = 200.0F;
  for (const auto& [w, expected] : std::vector<std::pair<float, float>>{{1.0F, -39.0F}, {0.6F, -39.0F},
                                                                       {0.4F, 10.0F}, {0.0F, 10.0F}}) {
    c.lower_rows_weight = w;
    SegmentReplayer replayer(c);
    replayer.set_segment(s);
    const ReplayResult r = replayer.process(kps, desc, 0.5);
    ASSERT_EQ(r.status, ReplayStatus::kOk) << "w " << w;
    ASSERT_EQ(replayer.correspondences().size(), 3U);
    for (const Correspondence& corr : replayer.correspondences()) {
      EXPECT_FLOAT_EQ(corr.weight, corr.feature == 0 ? 1.0F : w);
    }
    EXPECT_FLOAT_EQ(r.mode.mode_px, expected) << "w " << w;
    EXPECT_FLOAT_EQ(r.mode.total_weight, 1.0F + 2.0F * w);
  }
  c.lower_rows_from_px = 0.0F;  // every feature is "low": the same factor everywhere
  c.lower_rows_weight = 0.4F;
  SegmentReplayer all_low(c);
  all_low.set_segment(s);
  EXPECT_FLOAT_EQ(all_low.process(kps, desc, 0.5).mode.mode_px, -39.0F);
}

}  // namespace
}  // namespace exabot::teach_replay
