#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "exabot/maps/map_storage.hpp"
#include "exabot/teach_replay/debug_view.hpp"
#include "exabot/teach_replay/navigator.hpp"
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


// Two descriptor channels (e.g. BRIEF and GRIEF of the same keypoints): each landmark is
// matched against its own channel's features and every vote lands in one histogram.
TEST(ReplayTwoChannels, GivenLandmarksOfTwoChannelsThenEachMatchesItsOwnChannelAndAllVoteTogether) {
  auto landmark = [](float x, float y, std::uint8_t byte) {
    maps::Landmark l;
    l.descriptor.fill(byte);
    l.first_position = l.last_position = {x, y};
    l.first_distance_m = 0.0;
    l.last_distance_m = 1.0;
    return l;
  };
  maps::LandmarkSegment s;
  s.length_m = 1.0;
  s.landmarks = {landmark(110.0F, 50.0F, 0x0F), landmark(210.0F, 80.0F, 0xF0)};  // channel 0
  s.extra_channels = {{landmark(330.0F, 120.0F, 0x0F)}};                          // channel 1
  // Channel 0's frame: 0x0F at x 100, 0xF0 at x 200 (dx +10 each), plus a far row.
  const std::vector<cv::KeyPoint> k0 = {cv::KeyPoint(100.0F, 50.0F, 7.0F), cv::KeyPoint(200.0F, 80.0F, 7.0F),
                                        cv::KeyPoint(600.0F, 10.0F, 7.0F)};
  cv::Mat d0(3, 32, CV_8U, cv::Scalar(0x0F));
  d0.row(1).setTo(cv::Scalar(0xF0));
  d0.row(2).setTo(cv::Scalar(0x33));
  // Channel 1's frame: the same byte 0x0F at x 318 (dx +12), but at x 900 in channel 0's
  // coordinates would be wrong: each channel has its own rows.
  const std::vector<cv::KeyPoint> k1 = {cv::KeyPoint(318.0F, 121.0F, 7.0F), cv::KeyPoint(700.0F, 10.0F, 7.0F)};
  cv::Mat d1(2, 32, CV_8U, cv::Scalar(0x0F));
  d1.row(1).setTo(cv::Scalar(0x33));
  ReplayConfig c;
  c.vertical_bin_width_px = 20.0F;
  SegmentReplayer replayer(c);
  replayer.set_segment(s);
  ASSERT_EQ(replayer.channel_count(), 2U);
  ASSERT_EQ(replayer.landmark_count(), 3U);
  const FrameChannel frame[2] = {{&k0, &d0}, {&k1, &d1}};
  const ReplayResult r = replayer.process(std::span<const FrameChannel>(frame, 2), 0.5);
  ASSERT_EQ(r.status, ReplayStatus::kOk);
  EXPECT_EQ(r.active_landmarks, 3);
  EXPECT_EQ(r.matched_landmarks, 3);
  ASSERT_EQ(replayer.correspondences().size(), 3U);
  const Correspondence& a = replayer.correspondences()[0];
  const Correspondence& b = replayer.correspondences()[1];
  const Correspondence& e = replayer.correspondences()[2];
  EXPECT_EQ(a.channel, 0U);
  EXPECT_EQ(a.feature, 0U);
  EXPECT_FLOAT_EQ(a.difference_px, 10.0F);
  EXPECT_EQ(b.channel, 0U);
  EXPECT_EQ(b.feature, 1U);
  EXPECT_FLOAT_EQ(b.difference_px, 10.0F);
  EXPECT_EQ(e.channel, 1U);
  EXPECT_EQ(e.landmark, 0U) << "index within its channel";
  EXPECT_EQ(e.feature, 0U);
  EXPECT_FLOAT_EQ(e.difference_px, 12.0F);
  EXPECT_EQ(r.mode.total_votes, 3) << "both channels in one histogram";
  EXPECT_EQ(r.mode.window_votes, 3);
  EXPECT_FLOAT_EQ(r.mode.mode_px, 32.0F / 3.0F);
  // The same segment with a frame of only one channel is refused.
  EXPECT_EQ(replayer.process(k0, d0, 0.5).status, ReplayStatus::kBadFeatures);
}

TEST(ReplayTwoChannels, GivenAMapperWithTwoChannelsThenTheSegmentAndTheSavedMapHoldBoth) {
  TeachConfig t;
  t.track_landmarks = false;  // keyframe map
  Mapper mapper(t, std::vector<std::string>{"star_brief32", "star_grief_vote32"});
  const std::vector<cv::KeyPoint> k = {cv::KeyPoint(100.0F, 50.0F, 7.0F), cv::KeyPoint(200.0F, 80.0F, 7.0F)};
  cv::Mat d0(2, 32, CV_8U, cv::Scalar(0x0F)), d1(2, 32, CV_8U, cv::Scalar(0x55));
  d0.row(1).setTo(cv::Scalar(0xF0));
  d1.row(1).setTo(cv::Scalar(0xAA));
  const FrameChannel frame[2] = {{&k, &d0}, {&k, &d1}};
  mapper.command(TeachCommand::kStartSegment, 0.0, 0.0);
  EXPECT_EQ(mapper.process(std::span<const FrameChannel>(frame, 2), 0.0).status, TeachStatus::kOk);
  EXPECT_EQ(mapper.process(std::span<const FrameChannel>(frame, 2), 0.2).started, 4) << "keyframe map: all new";
  EXPECT_EQ(mapper.process(k, d0, 0.4).status, TeachStatus::kBadFeatures) << "one channel for a two-channel map";
  mapper.command(TeachCommand::kEndSegment, 0.4, 0.0);
  const auto segments = landmark_segments(mapper.map());
  ASSERT_EQ(segments.size(), 1U);
  ASSERT_EQ(segments[0].extra_channels.size(), 1U);
  EXPECT_EQ(segments[0].landmarks.size(), 4U);
  EXPECT_EQ(segments[0].extra_channels[0].size(), 4U);
  EXPECT_EQ(segments[0].extra_channels[0][1].descriptor[0], 0xAA);
  EXPECT_EQ(mapper.map().descriptor_types(), (std::vector<std::string>{"star_brief32", "star_grief_vote32"}));
  // Replay the keyframe map at a taught distance: every landmark of that frame matches.
  SegmentReplayer replayer(ReplayConfig{});
  replayer.set_segment(segments[0]);
  const ReplayResult r = replayer.process(std::span<const FrameChannel>(frame, 2), 0.2);
  ASSERT_EQ(r.status, ReplayStatus::kOk);
  EXPECT_EQ(r.active_landmarks, 4) << "the 2 + 2 landmarks taught at 0.2 m";
  EXPECT_EQ(r.mode.total_votes, 4);
  EXPECT_FLOAT_EQ(r.mode.mode_px, 0.0F);
  // Between keyframes nothing is active without a visibility margin.
  EXPECT_EQ(replayer.process(std::span<const FrameChannel>(frame, 2), 0.3).status, ReplayStatus::kNoActiveLandmarks);
}

}  // namespace
}  // namespace exabot::teach_replay
