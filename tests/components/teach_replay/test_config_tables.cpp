// The parameter tables of the teach / replay / navigator cores (config.hpp): every range is
// enforced (table-driven sweep), the rules name their key, and the keys are the flat field names
// the landmark_mapper / landmark_navigator declare and the profiles use.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "exabot/testkit/param_table_sweep.hpp"
#include "exabot/teach_replay/config.hpp"
#include "exabot/teach_replay/navigator.hpp"

namespace exabot::teach_replay {
namespace {

template <class Config>
std::string field_of_error(const config::ParamTable<Config>& table, const Config& c) {
  try {
    table.validate(c);
  } catch (const ConfigError& e) {
    return e.field();
  }
  return "";
}

TEST(TeachTable, GivenTheDefaults_WhenEachEntryLeavesItsRange_ThenConfigErrorNamesTheKey) {
  EXPECT_NO_THROW(TeachConfig{}.validate());
  EXPECT_GE(exabot::testing::expect_table_rejects_out_of_range(teach_table()), 5U);
  EXPECT_EQ(teach_table().entries().size(), 4U) << "every TeachConfig field has an entry";
}

TEST(ReplayTable, GivenTheDefaults_WhenEachEntryLeavesItsRange_ThenConfigErrorNamesTheKey) {
  EXPECT_NO_THROW(ReplayConfig{}.validate());
  EXPECT_GE(exabot::testing::expect_table_rejects_out_of_range(replay_table()), 25U);
  EXPECT_EQ(replay_table().entries().size(), 16U) << "every ReplayConfig field has an entry";
}

TEST(ReplayTable, GivenAnEvenBinCount_ThenTheOddRuleNamesTheKey) {
  ReplayConfig c;
  c.histogram_bins = 30;
  EXPECT_EQ(field_of_error(replay_table(), c), "histogram_bins");
  c = ReplayConfig{};
  c.vertical_bins = 14;
  EXPECT_EQ(field_of_error(replay_table(), c), "vertical_bins");
  c.vertical_bins = 15;
  EXPECT_EQ(field_of_error(replay_table(), c), "");
}

TEST(NavigatorTable, GivenTheDefaults_WhenEachEntryLeavesItsRange_ThenConfigErrorNamesTheKey) {
  EXPECT_NO_THROW(NavigatorConfig{}.validate());
  EXPECT_GE(exabot::testing::expect_table_rejects_out_of_range(navigator_table()), 38U);
  EXPECT_EQ(navigator_table().entries().size(), replay_table().entries().size() + 7U)
      << "every ReplayConfig and NavigatorConfig field has an entry";
}

TEST(NavigatorTable, GivenItsKeys_ThenTheyAreTheFlatNamesOfTheNavigatorComponent) {
  std::set<std::string> keys;
  for (const auto& e : navigator_table().entries()) {
    EXPECT_EQ(e.key.find('.'), std::string::npos) << e.key << ": the component's parameters are flat";
    EXPECT_TRUE(keys.insert(e.key).second) << e.key << " twice";
  }
  for (const char* key : {"ratio", "histogram_bins", "bin_width_px", "mode_window_px", "vertical_bin_width_px",
                          "peak_by_window", "vote_weight", "weight_exponent", "visibility_margin_m",
                          "forward_speed_mps", "steering_gain_radps_per_px", "turn_gain_per_s",
                          "min_turn_speed_radps"}) {
    EXPECT_EQ(keys.count(key), 1U) << key;
  }
}

TEST(NavigatorTable, GivenProfileTextByKey_WhenSet_ThenTheNestedReplayFieldsChange) {
  NavigatorConfig c;
  navigator_table().set_text(c, "ratio", "1.0");
  navigator_table().set_text(c, "vote_weight", "ratio");
  navigator_table().set_text(c, "peak_by_window", "true");
  navigator_table().set_text(c, "turn_gain_per_s", "10");
  EXPECT_FLOAT_EQ(c.replay.ratio, 1.0F);
  EXPECT_EQ(c.replay.vote_weight, VoteWeight::kRatio);
  EXPECT_TRUE(c.replay.peak_by_window);
  EXPECT_DOUBLE_EQ(c.turn_gain_per_s, 10.0);
  try {
    navigator_table().set_text(c, "vote_weight", "distance");
    ADD_FAILURE() << "the removed distance weight was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "vote_weight");
  }
  EXPECT_THROW(navigator_table().set_text(c, "replay.ratio", "0.5"), ConfigError) << "no prefixed key";
}

// The drive moves the wheels from 0.22 rad/s on (robot_io); both turn rules name their key.
TEST(NavigatorTable, GivenTurnSpeedsBelowTheDrivesSmallestTurn_ThenTheRuleNamesTheKey) {
  NavigatorConfig c;
  c.min_turn_speed_radps = 0.22;
  c.turn_gain_per_s = 1.5;  // 0.045 rad/s at the 0.03 rad tolerance: stalls
  EXPECT_EQ(field_of_error(navigator_table(), c), "turn_gain_per_s");
  c.turn_gain_per_s = 10.0;  // 0.3 rad/s: moves
  EXPECT_EQ(field_of_error(navigator_table(), c), "");
  c.max_turn_speed_radps = 0.2;
  EXPECT_EQ(field_of_error(navigator_table(), c), "max_turn_speed_radps");
  EXPECT_THROW(Navigator{c}, ConfigError) << "the constructor validates with the table";
}

TEST(VoteWeightNames, GivenTheTable_ThenItsChoicesAreTheParsedNames) {
  const auto* e = replay_table().find("vote_weight");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->info.choices, vote_weight_names());
  for (const auto& name : vote_weight_names()) {
    VoteWeight w = VoteWeight::kNone;
    ASSERT_TRUE(parse_vote_weight(name, &w)) << name;
    ReplayConfig c;
    c.vote_weight = w;
    EXPECT_EQ(std::get<std::string>(e->get(c)), name);
  }
}

}  // namespace
}  // namespace exabot::teach_replay
