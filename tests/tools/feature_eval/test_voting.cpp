#include "voting.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace fe = exabot::feature_eval;

namespace {

// A 32-byte row with the first `ones` bits set.
void set_bits(cv::Mat& m, int row, int ones) {
  for (int b = 0; b < 32; ++b) m.at<std::uint8_t>(row, b) = 0;
  for (int i = 0; i < ones; ++i) m.at<std::uint8_t>(row, i / 8) |= static_cast<std::uint8_t>(1u << (i % 8));
}

std::vector<fe::Vote> votes_at(float dx, float dy, int n, float w = 1.0f) {
  std::vector<fe::Vote> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = {dx + static_cast<float>(i % 5) - 2.0f, dy, w};
  return v;
}

}  // namespace

TEST(CollectVotes, NearestDisplacementRatioAndWeight) {
  cv::Mat q(2, 32, CV_8U), t(3, 32, CV_8U);
  set_bits(q, 0, 0);    // query 0: distances 10, 40, 100 to the train rows
  set_bits(q, 1, 120);  // query 1: distances 110, 80, 20 -> nearest row 2
  set_bits(t, 0, 10);
  set_bits(t, 1, 40);
  set_bits(t, 2, 100);
  const std::vector<cv::KeyPoint> qk = {cv::KeyPoint(100.f, 50.f, 7.f), cv::KeyPoint(300.f, 60.f, 7.f)};
  const std::vector<cv::KeyPoint> tk = {cv::KeyPoint(130.f, 55.f, 7.f), cv::KeyPoint(0.f, 0.f, 7.f),
                                        cv::KeyPoint(250.f, 40.f, 7.f)};
  fe::VotingOptions o;
  o.ratio = 1.0f;
  o.weight_exponent = 0.5f;
  const auto v = fe::collect_votes(qk, q, tk, t, o);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_FLOAT_EQ(v[0].dx_px, 30.f);
  EXPECT_FLOAT_EQ(v[0].dy_px, 5.f);
  EXPECT_NEAR(v[0].weight, std::sqrt(1.0 - 10.0 / 40.0), 1e-6);
  EXPECT_FLOAT_EQ(v[1].dx_px, -50.f);
  EXPECT_FLOAT_EQ(v[1].dy_px, -20.f);
  EXPECT_NEAR(v[1].weight, std::sqrt(1.0 - 20.0 / 80.0), 1e-6);
  // Ratio 0.3: 10 < 0.3 * 40 passes, 20 < 0.3 * 80 passes; 0.2: neither (strict test).
  o.ratio = 0.2f;
  EXPECT_TRUE(fe::collect_votes(qk, q, tk, t, o).empty());
  o.weight_exponent = 0.0f;  // unit weights
  o.ratio = 1.0f;
  for (const auto& x : fe::collect_votes(qk, q, tk, t, o)) EXPECT_FLOAT_EQ(x.weight, 1.0f);
}

TEST(CollectVotes, EqualDistancesAreNoVoteAtRatioOne) {
  cv::Mat q(1, 32, CV_8U), t(2, 32, CV_8U);
  set_bits(q, 0, 0);
  set_bits(t, 0, 16);
  set_bits(t, 1, 16);
  const std::vector<cv::KeyPoint> qk = {cv::KeyPoint(10.f, 10.f, 7.f)};
  const std::vector<cv::KeyPoint> tk = {cv::KeyPoint(20.f, 10.f, 7.f), cv::KeyPoint(40.f, 10.f, 7.f)};
  fe::VotingOptions o;
  o.ratio = 1.0f;
  EXPECT_TRUE(fe::collect_votes(qk, q, tk, t, o).empty());
}

TEST(CollectVotes, RejectsMismatchedInput) {
  cv::Mat q(1, 32, CV_8U, cv::Scalar(0)), t(1, 16, CV_8U, cv::Scalar(0));
  const std::vector<cv::KeyPoint> k = {cv::KeyPoint(1.f, 1.f, 7.f)};
  EXPECT_THROW(fe::collect_votes(k, q, k, t, fe::VotingOptions{}), std::invalid_argument);
  EXPECT_THROW(fe::collect_votes({}, q, k, q, fe::VotingOptions{}), std::invalid_argument);
}

TEST(Vote, ModeShareAndSeparatedSecondPeak) {
  auto v = votes_at(100.f, 0.f, 20);
  const auto wrong = votes_at(-100.f, 10.f, 5);
  v.insert(v.end(), wrong.begin(), wrong.end());
  fe::VotingOptions o;
  const fe::VoteResult r = fe::vote(v, o);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.estimate_px, 100.f, 1e-4);
  EXPECT_EQ(r.total_votes, 25);
  EXPECT_EQ(r.window_votes, 20);
  EXPECT_FLOAT_EQ(r.window_weight, 20.f);
  EXPECT_FLOAT_EQ(r.second_weight, 5.f);
  EXPECT_NEAR(fe::confidence(r, fe::Confidence::kShare), 0.8, 1e-9);
  EXPECT_NEAR(fe::confidence(r, fe::Confidence::kWeightShare), 0.8, 1e-6);
  EXPECT_NEAR(fe::confidence(r, fe::Confidence::kMargin), 15.0, 1e-6);
  EXPECT_NEAR(fe::confidence(r, fe::Confidence::kRelMargin), 0.75, 1e-6);
}

TEST(Vote, NeighbourWithinSeparationIsNotASecondPeak) {
  auto v = votes_at(100.f, 0.f, 20);
  const auto near = votes_at(140.f, 0.f, 8);  // 40 px away: the same heading for the margin
  v.insert(v.end(), near.begin(), near.end());
  fe::VotingOptions o;
  o.separation_px = 60.f;
  EXPECT_FLOAT_EQ(fe::vote(v, o).second_weight, 0.f);
  o.separation_px = 30.f;  // now the cell at 140 is separated
  EXPECT_GT(fe::vote(v, o).second_weight, 0.f);
}

TEST(Vote, TwoDimensionalVotingSeparatesByDy) {
  // 12 right votes at dy 0; 15 wrong ones share dx -60 but scatter over dy: they win the 1-D
  // histogram, not the 2-D one.
  auto v = votes_at(100.f, 0.f, 12);
  for (int i = 0; i < 15; ++i) v.push_back({-60.f, -140.f + 20.f * static_cast<float>(i), 1.f});
  fe::VotingOptions o;
  o.vertical_bin_width_px = 20.f;
  EXPECT_NEAR(fe::vote(v, o).estimate_px, 99.75f, 1e-4);  // mean of the 12 offsets -2..2
  o.vertical_bin_width_px = 0.f;  // 1-D: the 15 wrong votes win
  EXPECT_NEAR(fe::vote(v, o).estimate_px, -60.f, 1e-4);
}

TEST(Vote, WeightsDecideThePeak) {
  auto v = votes_at(100.f, 0.f, 10, 0.1f);  // many weak votes
  const auto strong = votes_at(-100.f, 0.f, 4, 1.0f);
  v.insert(v.end(), strong.begin(), strong.end());
  const fe::VoteResult r = fe::vote(v, fe::VotingOptions{});
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.estimate_px, -100.5f, 1e-4);  // mean of -102, -101, -100, -99
  EXPECT_NEAR(r.second_weight, 1.0f, 1e-5);
}

TEST(Vote, ChanceVotesMovePeakAndMarginAndAreRequiredWhenSwitchedOn) {
  // 12 votes at dx 0 and 10 at dx +200, all anchored at x 500; the train image's features lie
  // at x 480..520 (so a chance vote falls at dx -20..+20) plus 10 near x 700.
  auto v = votes_at(0.f, 0.f, 12);
  const auto far = votes_at(200.f, 0.f, 10);
  v.insert(v.end(), far.begin(), far.end());
  for (auto& x : v) {
    x.anchor_x_px = 500.f;
    x.anchor_y_px = 100.f;
  }
  std::vector<cv::KeyPoint> train;
  for (int x = 480; x < 520; ++x) train.emplace_back(static_cast<float>(x), 100.f, 7.f);
  for (int x = 695; x < 705; ++x) train.emplace_back(static_cast<float>(x), 100.f, 7.f);
  fe::VotingOptions o;
  EXPECT_NEAR(fe::vote(v, o).estimate_px, 0.f, 3.f);  // raw votes: 12 > 10
  o.subtract_chance_votes = true;
  EXPECT_THROW(fe::vote(v, o), std::invalid_argument);
  exabot::teach_replay::ChanceVotes chance(o.replay_config());
  fe::add_chance(chance, v, train);
  const fe::VoteResult r = fe::vote(v, o, &chance.expected());
  ASSERT_TRUE(r.ok);
  // 80 % of each vote's chance weight lies within +-20 px of 0, 20 % near +200.
  EXPECT_NEAR(r.estimate_px, 200.f, 3.f);
  EXPECT_NEAR(r.chance_weight, 0.2f * 22.f, 1e-3f);
  // The window at 0 now scores 12 - 17.6 < 0; an empty window far away scores 0, the best
  // separated score, so the margin is the peak's excess 10 - 4.4.
  EXPECT_NEAR(r.second_weight, 0.f, 1e-3f);
  EXPECT_NEAR(fe::confidence(r, fe::Confidence::kMargin), 10.f - 4.4f, 1e-3);
}

TEST(Vote, NoVotesNoMode) {
  const fe::VoteResult r = fe::vote({}, fe::VotingOptions{});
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
