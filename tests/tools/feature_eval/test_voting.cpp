#include "voting.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "exabot/teach_replay/navigator.hpp"

namespace fe = exabot::feature_eval;

namespace {

// A 32-byte row with the first `ones` bits set.
void set_bits(cv::Mat& m, int row, int ones) {
  for (int b = 0; b < 32; ++b) m.at<std::uint8_t>(row, b) = 0;
  for (int i = 0; i < ones; ++i) m.at<std::uint8_t>(row, i / 8) |= static_cast<std::uint8_t>(1u << (i % 8));
}

using exabot::teach_replay::FrameChannel;

// One channel of one image: its keypoints and descriptor rows.
struct Image {
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  FrameChannel channel() const { return FrameChannel{&kps, &desc}; }
};

fe::VoteResult vote1(const Image& q, const Image& t, const exabot::teach_replay::ReplayConfig& o) {
  const FrameChannel a[1] = {q.channel()}, b[1] = {t.channel()};
  return fe::vote(std::span<const FrameChannel>(a, 1), std::span<const FrameChannel>(b, 1), o);
}

}  // namespace

TEST(VoteDefaults, GivenTheToolsDefaultsThenOnlyTheMeasuredFieldsDifferFromTheCoresAndTheyValidate) {
  const exabot::teach_replay::ReplayConfig d = fe::vote_defaults(), core{};
  EXPECT_NO_THROW(exabot::teach_replay::replay_table().validate(d));
  EXPECT_EQ(d.vote_weight, exabot::teach_replay::VoteWeight::kRatio);
  EXPECT_FLOAT_EQ(d.weight_exponent, 0.5f);
  EXPECT_FLOAT_EQ(d.vertical_bin_width_px, 20.0f);
  EXPECT_TRUE(d.peak_by_window);
  EXPECT_FLOAT_EQ(d.ratio, core.ratio);
  EXPECT_FLOAT_EQ(d.bin_width_px, core.bin_width_px);
  EXPECT_EQ(d.histogram_bins, core.histogram_bins);
  EXPECT_FLOAT_EQ(d.second_peak_separation_px, core.second_peak_separation_px);
  EXPECT_FLOAT_EQ(fe::weight_exponent_of(d), 0.5f);
  exabot::teach_replay::ReplayConfig unit = d;
  fe::set_weight_exponent(unit, 0.0f);
  EXPECT_EQ(unit.vote_weight, exabot::teach_replay::VoteWeight::kNone);
  EXPECT_FLOAT_EQ(fe::weight_exponent_of(unit), 0.0f);
}

// The teach_replay core votes x_train - x_query of every query feature's nearest train feature.
TEST(Vote, GivenTwoQueryFeaturesThenEachVotesItsNearestTrainFeatureWithItsSoftRatioWeight) {
  Image q{{cv::KeyPoint(100.f, 50.f, 7.f), cv::KeyPoint(300.f, 60.f, 7.f)}, cv::Mat(2, 32, CV_8U)};
  Image t{{cv::KeyPoint(130.f, 55.f, 7.f), cv::KeyPoint(0.f, 0.f, 7.f), cv::KeyPoint(250.f, 40.f, 7.f)},
          cv::Mat(3, 32, CV_8U)};
  set_bits(q.desc, 0, 0);    // query 0: distances 10, 40, 100 to the train rows
  set_bits(q.desc, 1, 125);  // query 1: distances 115, 85, 25 -> nearest row 2
  set_bits(t.desc, 0, 10);
  set_bits(t.desc, 1, 40);
  set_bits(t.desc, 2, 100);
  exabot::teach_replay::ReplayConfig o = fe::vote_defaults();
  o.ratio = 1.0f;
  fe::set_weight_exponent(o, 0.5f);
  o.peak_by_window = false;
  o.vertical_bin_width_px = 0.0f;  // 1-D, so both votes (dx 30 and -50) are in range
  o.second_peak_separation_px = 60.0f;
  const fe::VoteResult r = vote1(q, t, o);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.total_votes, 2);
  const double w0 = std::sqrt(1.0 - 10.0 / 40.0), w1 = std::sqrt(1.0 - 25.0 / 85.0);
  EXPECT_NEAR(r.total_weight, w0 + w1, 1e-6);
  // The heavier vote (w0 = 0.866 > w1 = 0.840) wins: its bin is the peak, its dx the mode.
  EXPECT_FLOAT_EQ(r.estimate_px, 30.f);
  EXPECT_NEAR(r.window_weight, w0, 1e-6);
  EXPECT_NEAR(r.second_weight, w1, 1e-6) << "dx -50 is 80 px from the peak";
  // Ratio 0.25: 10 < 0.25 * 40 and 25 < 0.25 * 85 both fail (strict test): no votes, no mode.
  o.ratio = 0.25f;
  EXPECT_FALSE(vote1(q, t, o).ok);
  o.ratio = 1.0f;
  fe::set_weight_exponent(o, 0.0f);  // unit weights
  EXPECT_FLOAT_EQ(vote1(q, t, o).total_weight, 2.f);
}

TEST(Vote, GivenEqualDistancesThenThereIsNoVoteAtRatioOne) {
  Image q{{cv::KeyPoint(10.f, 10.f, 7.f)}, cv::Mat(1, 32, CV_8U)};
  Image t{{cv::KeyPoint(20.f, 10.f, 7.f), cv::KeyPoint(40.f, 10.f, 7.f)}, cv::Mat(2, 32, CV_8U)};
  set_bits(q.desc, 0, 0);
  set_bits(t.desc, 0, 16);
  set_bits(t.desc, 1, 16);
  exabot::teach_replay::ReplayConfig o = fe::vote_defaults();
  o.ratio = 1.0f;
  const fe::VoteResult r = vote1(q, t, o);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.total_votes, 0);
}

TEST(Vote, GivenTwoChannelsThenTheirVotesShareOneHistogram) {
  // Channel 0 alone votes dx +30 once; channel 1 votes dx -100 twice: together -100 wins.
  Image q0{{cv::KeyPoint(100.f, 50.f, 7.f)}, cv::Mat(1, 32, CV_8U)};
  Image t0{{cv::KeyPoint(130.f, 50.f, 7.f), cv::KeyPoint(500.f, 50.f, 7.f)}, cv::Mat(2, 32, CV_8U)};
  set_bits(q0.desc, 0, 0);
  set_bits(t0.desc, 0, 2);
  set_bits(t0.desc, 1, 200);
  Image q1{{cv::KeyPoint(300.f, 60.f, 7.f), cv::KeyPoint(400.f, 70.f, 7.f)}, cv::Mat(2, 32, CV_8U)};
  Image t1{{cv::KeyPoint(200.f, 60.f, 7.f), cv::KeyPoint(300.f, 70.f, 7.f), cv::KeyPoint(0.f, 0.f, 7.f)},
           cv::Mat(3, 32, CV_8U)};
  set_bits(q1.desc, 0, 0);
  set_bits(q1.desc, 1, 100);
  set_bits(t1.desc, 0, 3);
  set_bits(t1.desc, 1, 103);
  set_bits(t1.desc, 2, 200);
  exabot::teach_replay::ReplayConfig o = fe::vote_defaults();
  o.ratio = 1.0f;
  fe::set_weight_exponent(o, 0.0f);
  EXPECT_FLOAT_EQ(vote1(q0, t0, o).estimate_px, 30.f);
  const FrameChannel a[2] = {q0.channel(), q1.channel()}, b[2] = {t0.channel(), t1.channel()};
  const fe::VoteResult r = fe::vote(std::span<const FrameChannel>(a, 2), std::span<const FrameChannel>(b, 2), o);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.total_votes, 3);
  EXPECT_FLOAT_EQ(r.estimate_px, -100.f);
  EXPECT_EQ(r.window_votes, 2);
}

TEST(Vote, GivenMalformedInputThenInvalidArgument) {
  Image q{{cv::KeyPoint(1.f, 1.f, 7.f)}, cv::Mat(1, 32, CV_8U, cv::Scalar(0))};
  Image t16{{cv::KeyPoint(1.f, 1.f, 7.f)}, cv::Mat(1, 16, CV_8U, cv::Scalar(0))};
  Image no_kps{{}, cv::Mat(1, 32, CV_8U, cv::Scalar(0))};
  EXPECT_THROW(vote1(q, t16, fe::vote_defaults()), std::invalid_argument);
  EXPECT_THROW(vote1(no_kps, q, fe::vote_defaults()), std::invalid_argument);
  const FrameChannel a[1] = {q.channel()};
  EXPECT_THROW(fe::vote(std::span<const FrameChannel>(a, 1), std::span<const FrameChannel>(), fe::vote_defaults()),
               std::invalid_argument);
}

TEST(Vote, NoVotesNoMode) {
  const Image empty{{}, cv::Mat()};
  const fe::VoteResult r = vote1(empty, empty, fe::vote_defaults());
  EXPECT_FALSE(r.ok);
  for (const auto c : fe::all_confidences()) EXPECT_EQ(fe::confidence(r, c), -1.0);
}

TEST(Confidence, NamesRoundTrip) {
  for (const auto c : fe::all_confidences()) {
    fe::Confidence back;
    ASSERT_TRUE(fe::parse_confidence(fe::confidence_name(c), &back));
    EXPECT_EQ(back, c);
  }
  fe::Confidence x;
  EXPECT_FALSE(fe::parse_confidence("bogus", &x));
}

TEST(Calibrate, SmallestThresholdMeetingTheIncorrectLimit) {
  // Scores: incorrect at 0.2 and 0.5, correct at 0.1, 0.3, 0.6, 0.7; one without mode (-1).
  const std::vector<double> s = {0.1, 0.2, 0.3, 0.5, 0.6, 0.7, -1.0};
  const std::vector<char> ok = {1, 0, 1, 0, 1, 1, 0};
  // No incorrect allowed: threshold 0.5 (accept 0.6, 0.7).
  auto c = fe::calibrate_threshold(s, ok, 0.0);
  EXPECT_DOUBLE_EQ(c.threshold, 0.5);
  EXPECT_EQ(c.accepted_correct, 2);
  EXPECT_EQ(c.accepted_incorrect, 0);
  EXPECT_EQ(c.n, 7);
  // One of 7 allowed: threshold 0.2 (accept 0.3, 0.5, 0.6, 0.7).
  c = fe::calibrate_threshold(s, ok, 1.5 / 7.0);
  EXPECT_DOUBLE_EQ(c.threshold, 0.2);
  EXPECT_EQ(c.accepted_correct, 3);
  EXPECT_EQ(c.accepted_incorrect, 1);
  // Two allowed: -1 accepts every comparison with a mode.
  c = fe::calibrate_threshold(s, ok, 2.5 / 7.0);
  EXPECT_DOUBLE_EQ(c.threshold, -1.0);
  EXPECT_EQ(c.accepted_correct, 4);
  EXPECT_EQ(c.accepted_incorrect, 2);
}

TEST(Calibrate, TiesMoveTogether) {
  // An incorrect and a correct comparison share the top score: both must go.
  const std::vector<double> s = {0.4, 0.9, 0.9};
  const std::vector<char> ok = {1, 0, 1};
  const auto c = fe::calibrate_threshold(s, ok, 0.0);
  EXPECT_DOUBLE_EQ(c.threshold, 0.9);
  EXPECT_EQ(c.accepted_correct, 0);
  EXPECT_EQ(c.accepted_incorrect, 0);
  EXPECT_THROW(fe::calibrate_threshold({0.1}, {}, 0.0), std::invalid_argument);
}

// Issue 13: the threshold is calibrated on the navigator's own confidence. In kNavigator
// orientation the histogram is the navigator's (votes x_query - x_train, the query image as the
// map): the confidence equals teach_replay::Navigator's status confidence on the same segment
// and frame. Votes on the half-open bin edges (here 10 and -10 px) make the tool's reflected
// orientation give another peak and another confidence, so it could not stand in for it.
TEST(Vote, GivenVotesOnBinEdges_ThenTheNavigatorOrientationGivesTheNavigatorsConfidence) {
  // Navigator votes x_q - x_t: 10, 10, 29, -10 px (four distinct descriptors, exact matches).
  Image q{{cv::KeyPoint(200.f, 50.f, 7.f), cv::KeyPoint(300.f, 50.f, 7.f), cv::KeyPoint(400.f, 50.f, 7.f),
           cv::KeyPoint(500.f, 50.f, 7.f)},
          cv::Mat(4, 32, CV_8U)};
  Image t{{cv::KeyPoint(190.f, 50.f, 7.f), cv::KeyPoint(290.f, 50.f, 7.f), cv::KeyPoint(371.f, 50.f, 7.f),
           cv::KeyPoint(510.f, 50.f, 7.f)},
          cv::Mat(4, 32, CV_8U)};
  const int fills[4] = {0x00, 0xFF, 0x0F, 0xF0};
  for (int i = 0; i < 4; ++i) {
    q.desc.row(i).setTo(cv::Scalar(fills[i]));
    t.desc.row(i).setTo(cv::Scalar(fills[i]));
  }
  const exabot::teach_replay::ReplayConfig thesis{};  // the navigator's defaults: unit votes, 1-D
  const FrameChannel a[1] = {q.channel()}, b[1] = {t.channel()};
  const fe::VoteResult nav = fe::vote(a, b, thesis, fe::VoteOrientation::kNavigator);
  const fe::VoteResult tool = fe::vote(a, b, thesis, fe::VoteOrientation::kTruthSign);
  ASSERT_TRUE(nav.ok);
  ASSERT_TRUE(tool.ok);
  // Navigator orientation: peak bin [10, 30) (10, 10, 29), -10 is 30 px from its centre: 3 of 4.
  EXPECT_FLOAT_EQ(exabot::teach_replay::status_confidence(nav.mode), 0.75F);
  EXPECT_NEAR(nav.estimate_px, -49.0F / 3.0F, 1e-4) << "x_train - x_query: the mode negated";
  // Reflected: votes -10, -10, -29, 10, peak bin [-10, 10): all four in its window.
  EXPECT_FLOAT_EQ(exabot::teach_replay::status_confidence(tool.mode), 1.0F);
  EXPECT_NEAR(tool.estimate_px, -9.75F, 1e-4);

  // The navigator itself on the query image as a one-frame segment, at distance 0.
  exabot::maps::LandmarkSegment segment;
  segment.length_m = 1.0;
  for (int i = 0; i < 4; ++i) {
    exabot::maps::Landmark l;
    std::copy_n(q.desc.ptr<std::uint8_t>(i), l.descriptor.size(), l.descriptor.begin());
    l.first_position = l.last_position = {q.kps[static_cast<std::size_t>(i)].pt.x, q.kps[static_cast<std::size_t>(i)].pt.y};
    segment.landmarks.push_back(l);
  }
  exabot::teach_replay::Navigator navigator;
  navigator.start({segment});
  ASSERT_EQ(navigator.update(0.0, 0.0).phase, exabot::teach_replay::NavigationPhase::kFollowing);
  const auto out = navigator.update(t.kps, t.desc, 0.0, 0.0);
  ASSERT_TRUE(out.replay.has_value());
  EXPECT_EQ(out.confidence, exabot::teach_replay::status_confidence(nav.mode));
  EXPECT_EQ(out.replay->mode.mode_px, nav.mode.mode_px);
}
