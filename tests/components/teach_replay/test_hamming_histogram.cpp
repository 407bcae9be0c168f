#include <gtest/gtest.h>

#include <bitset>
#include <cmath>
#include <limits>
#include <random>

#include "exabot/teach_replay/config.hpp"
#include "exabot/features/hamming.hpp"
#include "exabot/teach_replay/histogram.hpp"
#include "exabot/teach_replay/replayer.hpp"

namespace exabot::teach_replay {
namespace {

using features::best_two;
using features::BestTwo;
using features::hamming32;
using features::passes_ratio;
constexpr std::size_t kDescriptorBytes = features::kBinaryDescriptorBytes;

int reference_distance(const std::uint8_t* a, const std::uint8_t* b) {
  int bits = 0;
  for (std::size_t i = 0; i < kDescriptorBytes; ++i) bits += static_cast<int>(std::bitset<8>(a[i] ^ b[i]).count());
  return bits;
}

TEST(Hamming, GivenRandomDescriptorsWhenSearchingThenBestTwoMatchBruteForce) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::size_t n = 300;
  std::vector<std::uint8_t> rows(n * kDescriptorBytes);
  for (auto& b : rows) b = static_cast<std::uint8_t>(byte(rng));
  std::vector<std::uint8_t> excluded(n, 0);
  for (std::size_t i = 0; i < n; i += 3) excluded[i] = 1;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<std::uint8_t> q(kDescriptorBytes);
    for (auto& b : q) b = static_cast<std::uint8_t>(byte(rng));
    for (const std::uint8_t* mask : {static_cast<const std::uint8_t*>(nullptr), static_cast<const std::uint8_t*>(excluded.data())}) {
      int best = 257, second = 257, best_i = -1;
      for (std::size_t i = 0; i < n; ++i) {
        if (mask != nullptr && mask[i] != 0) continue;
        const int d = reference_distance(q.data(), rows.data() + i * kDescriptorBytes);
        EXPECT_EQ(hamming32(q.data(), rows.data() + i * kDescriptorBytes), d);
        if (d < best) {
          second = best;
          best = d;
          best_i = static_cast<int>(i);
        } else if (d < second) {
          second = d;
        }
      }
      const BestTwo m = best_two(q.data(), rows.data(), n, mask);
      EXPECT_EQ(m.best_index, best_i);
      EXPECT_EQ(m.best_distance, best);
      EXPECT_EQ(m.second_distance, second);
    }
  }
}

TEST(Hamming, GivenDuplicateRowsThenSecondEqualsBestAndRatioRejects) {
  std::vector<std::uint8_t> rows(2 * kDescriptorBytes, 0xA5);
  std::vector<std::uint8_t> q(kDescriptorBytes, 0xA5);
  q[0] = 0xA4;  // distance 1 to both
  const BestTwo m = best_two(q.data(), rows.data(), 2);
  EXPECT_EQ(m.best_index, 0);  // ties keep the lowest row
  EXPECT_EQ(m.second_distance, 1);
  EXPECT_FALSE(passes_ratio(m, 0.8F));
  EXPECT_FALSE(passes_ratio(best_two(q.data(), rows.data(), 1), 0.8F)) << "a lone row must not pass";
}

TEST(Histogram, GivenVotesAroundOnePeakThenModeIsTheirMeanWithinThirtyPx) {
  DisplacementHistogram h;  // thesis: 31 bins x 20 px
  for (float v : {41.0F, 43.0F, 47.0F, 52.0F, 35.0F}) h.add(v);  // peak bin [30, 50) centred 40
  h.add(-200.0F);
  h.add(73.0F);  // in a neighbour-of-neighbour bin, 33 px from 40: outside the window
  const ModeEstimate m = h.estimate();
  ASSERT_TRUE(m.valid);
  EXPECT_EQ(m.peak_bin, 17);
  EXPECT_FLOAT_EQ(h.bin_centre_px(m.peak_bin), 40.0F);
  EXPECT_EQ(m.peak_votes, 4);
  EXPECT_EQ(m.window_votes, 5);
  EXPECT_NEAR(m.mode_px, (41.0F + 43.0F + 47.0F + 52.0F + 35.0F) / 5.0F, 1e-4);
  EXPECT_EQ(m.total_votes, 7);
  EXPECT_NEAR(m.confidence, 5.0F / 7.0F, 1e-6);
}

TEST(Histogram, GivenBinEdgesAndOutOfRangeValuesThenBinningFollowsTheContract) {
  DisplacementHistogram h;
  h.add(-10.0F);   // middle bin [-10, 10)
  h.add(9.99F);    // middle bin
  h.add(10.0F);    // next bin
  h.add(-310.0F);  // first bin [-310, -290)
  h.add(310.0F);   // beyond the last bin [290, 310): out of range
  h.add(-311.0F);
  EXPECT_EQ(h.bins()[15], 2);
  EXPECT_EQ(h.bins()[16], 1);
  EXPECT_EQ(h.bins()[0], 1);
  EXPECT_EQ(h.estimate().out_of_range, 2);
  h.reset();
  EXPECT_FALSE(h.estimate().valid);
  EXPECT_EQ(h.estimate().peak_bin, -1);
}

TEST(Histogram, GivenEqualBinsThenThePeakNearestZeroWins) {
  DisplacementHistogram h;
  h.add(-100.0F);
  h.add(21.0F);
  h.add(200.0F);
  EXPECT_EQ(h.estimate().peak_bin, 16);
  EXPECT_FLOAT_EQ(h.estimate().mode_px, 21.0F);
}

TEST(Histogram, GivenMinVotesThenTooFewVotesGiveNoMode) {
  ReplayConfig c;
  c.min_votes = 3;
  DisplacementHistogram h(c);
  h.add(5.0F);
  h.add(6.0F);
  EXPECT_FALSE(h.estimate().valid);
  h.add(7.0F);
  EXPECT_TRUE(h.estimate().valid);
}

TEST(Histogram, GivenTwoDimensionalVotingThenAVerticallyConsistentClusterBeatsAScatteredOne) {
  // Four votes at dx ~ -100 spread over dy (wrong matches); three at dx ~ 60 with one dy.
  const std::vector<std::pair<float, float>> votes = {{-101, -120}, {-99, -40}, {-100, 50}, {-102, 130},
                                                      {58, 22},     {61, 18},   {63, 25}};
  ReplayConfig one_d;
  DisplacementHistogram h1(one_d);
  ReplayConfig two_d;
  two_d.vertical_bin_width_px = 20.0F;
  DisplacementHistogram h2(two_d);
  for (const auto& [dx, dy] : votes) {
    h1.add(dx, dy);
    h2.add(dx, dy);
  }
  EXPECT_NEAR(h1.estimate().mode_px, -100.5F, 1e-4);
  EXPECT_NEAR(h2.estimate().mode_px, (58.0F + 61.0F + 63.0F) / 3.0F, 1e-4);
  EXPECT_EQ(h2.bins()[10], 4) << "bins() stays the horizontal marginal";
}

TEST(Histogram, GivenAPeakSplitAcrossTwoBinsThenPeakByWindowFindsIt) {
  // Two votes either side of the 30 px bin edge vs. three in one bin far away.
  const std::vector<float> votes = {28, 29, 31, 32, -145, -146, -147};
  ReplayConfig thesis;
  ReplayConfig windowed;
  windowed.peak_by_window = true;
  DisplacementHistogram a(thesis), b(windowed);
  for (float v : votes) {
    a.add(v);
    b.add(v);
  }
  EXPECT_NEAR(a.estimate().mode_px, -146.0F, 1e-4);
  EXPECT_NEAR(b.estimate().mode_px, 30.0F, 1e-4);
}

TEST(Histogram, GivenWeightsThenAHeavyClusterBeatsALargerLightOneAndTheModeIsTheWeightedMean) {
  ReplayConfig c;
  DisplacementHistogram unweighted(c), weighted(c);
  // Four light votes around -100 against two heavy ones around 60.
  for (float v : {-101.0F, -99.0F, -100.0F, -102.0F}) {
    unweighted.add(v);
    weighted.add(v, 0.0F, 0.1F);
  }
  unweighted.add(56.0F);
  unweighted.add(64.0F);
  weighted.add(56.0F, 0.0F, 0.9F);
  weighted.add(64.0F, 0.0F, 0.3F);
  EXPECT_NEAR(unweighted.estimate().mode_px, -100.5F, 1e-4);
  const ModeEstimate m = weighted.estimate();
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.mode_px, (0.9F * 56.0F + 0.3F * 64.0F) / 1.2F, 1e-3) << "weighted mean, not 60";
  EXPECT_EQ(m.window_votes, 2);
  EXPECT_NEAR(m.window_weight, 1.2F, 1e-5);
  EXPECT_NEAR(m.total_weight, 1.6F, 1e-5);
  EXPECT_EQ(m.total_votes, 6);
}

TEST(Histogram, GivenUnitWeightsThenTheEstimateEqualsTheUnweightedOne) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> dx(-300.0F, 300.0F), dy(-140.0F, 140.0F);
  for (const bool two_d : {false, true}) {
    ReplayConfig c;
    if (two_d) {
      c.vertical_bin_width_px = 20.0F;
      c.peak_by_window = true;
    }
    DisplacementHistogram a(c), b(c);
    for (int i = 0; i < 500; ++i) {
      const float x = i % 3 == 0 ? 42.0F + static_cast<float>(i % 7) : dx(rng);
      const float y = dy(rng);
      a.add(x, y);
      b.add(x, y, 1.0F);
    }
    const ModeEstimate ma = a.estimate(), mb = b.estimate();
    EXPECT_EQ(ma.peak_bin, mb.peak_bin);
    EXPECT_EQ(ma.mode_px, mb.mode_px);
    EXPECT_EQ(ma.window_votes, mb.window_votes);
    EXPECT_FLOAT_EQ(mb.window_weight, static_cast<float>(mb.window_votes));
  }
}

TEST(Histogram, GivenOnlyZeroOrInvalidWeightsThenThereIsNoMode) {
  DisplacementHistogram h;
  h.add(10.0F, 0.0F, 0.0F);
  h.add(12.0F, 0.0F, -1.0F);  // negative -> 0
  h.add(14.0F, 0.0F, std::numeric_limits<float>::quiet_NaN());
  const ModeEstimate m = h.estimate();
  EXPECT_FALSE(m.valid);
  EXPECT_EQ(m.peak_bin, -1);
  EXPECT_EQ(m.total_votes, 3);
  h.add(-50.0F, 0.0F, 0.5F);
  EXPECT_TRUE(h.estimate().valid);
  EXPECT_FLOAT_EQ(h.estimate().mode_px, -50.0F);
}


TEST(VoteWeight, GivenDistancesThenEachRuleGivesItsWeight) {
  ReplayConfig c;
  EXPECT_FLOAT_EQ(vote_weight(c, 30, 60), 1.0F) << "thesis: unweighted";
  c.vote_weight = VoteWeight::kRatio;
  EXPECT_FLOAT_EQ(vote_weight(c, 30, 60), 0.5F);
  EXPECT_FLOAT_EQ(vote_weight(c, 40, 40), 0.0F);
  EXPECT_FLOAT_EQ(vote_weight(c, 0, 0), 0.0F) << "duplicate rows: no information";
  EXPECT_FLOAT_EQ(vote_weight(c, 10, 257), 0.0F) << "no second row";
  c.weight_exponent = 2.0F;
  EXPECT_FLOAT_EQ(vote_weight(c, 30, 60), 0.25F);
}

TEST(VoteWeight, GivenTheRemovedDistanceRuleThenItsNameIsNoLongerAccepted) {
  VoteWeight w = VoteWeight::kRatio;
  EXPECT_FALSE(parse_vote_weight("distance", &w)) << "measured, did not help, removed after 923cdb5";
  EXPECT_EQ(w, VoteWeight::kRatio) << "unchanged on failure";
  EXPECT_EQ(vote_weight_names(), (std::vector<std::string>{"none", "ratio"}));
  ReplayConfig c;
  c.vote_weight = static_cast<VoteWeight>(2);  // the old kDistance value
  EXPECT_THROW(c.validate(), ConfigError);
}

TEST(Histogram, GivenTwoSeparatedPeaksThenSecondWeightAndTheConfidenceScoresFollow) {
  ReplayConfig c;
  c.peak_by_window = true;
  DisplacementHistogram h(c);
  for (int i = 0; i < 5; ++i) h.add(100.0F);
  for (int i = 0; i < 2; ++i) h.add(-100.0F);
  h.add(80.0F);  // within 60 px of the peak: not the second peak
  const ModeEstimate m = h.estimate();
  ASSERT_TRUE(m.valid);
  EXPECT_FLOAT_EQ(m.window_weight, 6.0F);
  EXPECT_FLOAT_EQ(m.second_weight, 2.0F);
  EXPECT_DOUBLE_EQ(confidence_score(m, Confidence::kMargin), 4.0);
  EXPECT_DOUBLE_EQ(confidence_score(m, Confidence::kRelMargin), 1.0 - 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(confidence_score(m, Confidence::kShare), 6.0 / 8.0);
  EXPECT_DOUBLE_EQ(confidence_score(ModeEstimate{}, Confidence::kShare), -1.0) << "no mode";
  Confidence k;
  ASSERT_TRUE(parse_confidence("relmargin", &k));
  EXPECT_EQ(k, Confidence::kRelMargin);
  EXPECT_FALSE(parse_confidence("chance", &k));
}

TEST(Config, GivenEachInvalidFieldThenValidateThrowsNamingIt) {
  const std::vector<std::pair<const char*, void (*)(ReplayConfig&)>> cases = {
      {"ratio", [](ReplayConfig& c) { c.ratio = 0.0F; }},
      {"ratio", [](ReplayConfig& c) { c.ratio = 1.5F; }},
      {"histogram_bins", [](ReplayConfig& c) { c.histogram_bins = 30; }},
      {"bin_width_px", [](ReplayConfig& c) { c.bin_width_px = -1.0F; }},
      {"mode_window_px", [](ReplayConfig& c) { c.mode_window_px = 0.0F; }},
      {"vertical_bin_width_px", [](ReplayConfig& c) { c.vertical_bin_width_px = -2.0F; }},
      {"vertical_bins", [](ReplayConfig& c) { c.vertical_bins = 4; }},
      {"min_votes", [](ReplayConfig& c) { c.min_votes = 0; }},
      {"min_landmark_count", [](ReplayConfig& c) { c.min_landmark_count = 0; }},
      {"max_vertical_difference_px", [](ReplayConfig& c) { c.max_vertical_difference_px = 1e6F; }},
      {"visibility_margin_m", [](ReplayConfig& c) { c.visibility_margin_m = -0.1; }},
      {"vote_weight", [](ReplayConfig& c) { c.vote_weight = static_cast<VoteWeight>(7); }},
      {"weight_exponent", [](ReplayConfig& c) { c.weight_exponent = 0.0F; }},
      {"second_peak_separation_px", [](ReplayConfig& c) { c.second_peak_separation_px = -1.0F; }},
      {"frame_budget_ms", [](ReplayConfig& c) { c.frame_budget_ms = -1.0; }},
      {"deadline_check_interval", [](ReplayConfig& c) { c.deadline_check_interval = 0; }},
  };
  for (const auto& [field, breaker] : cases) {
    ReplayConfig c;
    EXPECT_NO_THROW(c.validate());
    breaker(c);
    try {
      c.validate();
      ADD_FAILURE() << field << " not rejected";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), field) << e.what();  // the key: the field name, as the navigator declares it
    }
  }
  TeachConfig t;
  t.ratio = 2.0F;
  EXPECT_THROW(t.validate(), ConfigError);
  t = TeachConfig{};
  t.min_count_to_keep = 0;
  EXPECT_THROW(t.validate(), ConfigError);
  NavigatorConfig n;
  n.forward_speed_mps = 2.0;
  EXPECT_THROW(n.validate(), ConfigError);
  n = NavigatorConfig{};
  n.replay.ratio = -1.0F;
  EXPECT_THROW(n.validate(), ConfigError);
}

}  // namespace
}  // namespace exabot::teach_replay
