// replay_common: the parameter profiles exabot_replay_eval reads (params/profiles/*.yaml, the
// same files the executor loads for the landmark components), set through the components'
// parameter tables, and --set.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include "replay_common.hpp"

namespace exabot::replay_eval {
namespace {
namespace fs = std::filesystem;

fs::path profile(const std::string& name) { return fs::path(EXABOT_PROFILE_DIR) / (name + ".yaml"); }

TEST(Profiles, GivenTheSeasonalProfileThenBothComponentsRunTheSameTwoChannelPipeline) {
  const auto p = load_profile(profile("seasonal"));
  ASSERT_EQ(p.count("landmark_mapper"), 1U);
  ASSERT_EQ(p.count("landmark_navigator"), 1U);
  const auto& m = p.at("landmark_mapper");
  const auto& n = p.at("landmark_navigator");
  for (const char* key : {"detector", "extractor", "extractor2", "max_features", "clahe_clip", "clahe_tiles"}) {
    ASSERT_EQ(m.count(key), 1U) << key;
    EXPECT_EQ(m.at(key), n.at(key)) << key << ": a map is replayed with the features it was taught with";
  }
  EXPECT_EQ(n.at("extractor"), "brief");
  EXPECT_EQ(n.at("extractor2"), "grief_vote");
  EXPECT_EQ(m.at("track_landmarks"), "false") << "keyframe map";
  EXPECT_EQ(n.at("ratio"), "1.0");
  EXPECT_EQ(n.at("vote_weight"), "ratio");
  // A keyframe map is replayed with a margin of half the keyframe spacing.
  EXPECT_DOUBLE_EQ(std::stod(n.at("visibility_margin_m")) * 2.0, std::stod(m.at("keyframe_spacing_m")));
}

TEST(Profiles, GivenTheThesisProfileThenItHoldsTheThesisSettings) {
  const auto p = load_profile(profile("thesis"));
  EXPECT_EQ(p.at("landmark_navigator").at("extractor2"), "none");
  EXPECT_EQ(p.at("landmark_navigator").at("ratio"), "0.8");
  EXPECT_EQ(p.at("landmark_navigator").at("max_features"), "1000");
  EXPECT_EQ(p.at("landmark_mapper").at("track_landmarks"), "true");
}

TEST(Profiles, GivenAMissingOrMalformedFileThenUsageErrorNamesIt) {
  EXPECT_THROW(load_profile(profile("no_such_profile")), UsageError);
  const fs::path bad = fs::temp_directory_path() / ("exabot_bad_profile_" + std::to_string(::getpid()) + ".yaml");
  for (const char* text : {"[1, 2]\n", "landmark_navigator: 3\n", "landmark_navigator: {ratio: [1, 2]}\n", "a: {b: \n"}) {
    std::ofstream(bad) << text;
    try {
      (void)load_profile(bad);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
  }
  fs::remove(bad);
}

// A profile file written for one test, removed afterwards.
struct TempProfile {
  fs::path path = fs::temp_directory_path() / ("exabot_profile_" + std::to_string(::getpid()) + ".yaml");
  explicit TempProfile(const std::string& text) { std::ofstream(path) << text; }
  ~TempProfile() { fs::remove(path); }
};

std::string usage_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no UsageError)";
}

TEST(Settings, GivenTheSeasonalProfileWhenLoadedThenTheTablesHoldItsValues) {
  const Settings s = load_settings(profile("seasonal"));
  EXPECT_EQ(s.input.extractors(), (std::vector<std::string>{"brief", "grief_vote"}));
  EXPECT_EQ(s.input.max_features, 3000);
  EXPECT_DOUBLE_EQ(s.input.clahe_clip, 4.0);
  EXPECT_FALSE(s.teach.track_landmarks);
  EXPECT_DOUBLE_EQ(s.teach.keyframe_spacing_m, 0.2);
  EXPECT_FLOAT_EQ(s.navigator.replay.ratio, 1.0F);
  EXPECT_EQ(s.navigator.replay.vote_weight, teach_replay::VoteWeight::kRatio);
  EXPECT_FLOAT_EQ(s.navigator.replay.weight_exponent, 0.5F);
  EXPECT_FLOAT_EQ(s.navigator.replay.vertical_bin_width_px, 20.0F);
  EXPECT_TRUE(s.navigator.replay.peak_by_window);
  EXPECT_DOUBLE_EQ(s.navigator.replay.visibility_margin_m, 0.1);
  EXPECT_NO_THROW(validate_settings(s));
}

TEST(Settings, GivenTheThesisProfileWhenLoadedThenItIsTheThesisConfiguration) {
  const Settings s = load_settings(profile("thesis"));
  EXPECT_EQ(s.input.extractors(), (std::vector<std::string>{"brief"}));
  EXPECT_EQ(s.input.max_features, 1000);
  EXPECT_TRUE(s.teach.track_landmarks);
  EXPECT_FLOAT_EQ(s.navigator.replay.ratio, 0.8F);
  EXPECT_EQ(s.navigator.replay.vote_weight, teach_replay::VoteWeight::kNone);
  EXPECT_FLOAT_EQ(s.navigator.replay.vertical_bin_width_px, 0.0F);
}

TEST(Settings, GivenAnUnknownKeyInAProfileThenTheErrorNamesTheFileAndTheKey) {
  const TempProfile p("landmark_mapper: {ratio: 0.8}\nlandmark_navigator: {ratio: 0.8, no_such_key: 1}\n");
  const std::string what = usage_error_of([&] { (void)load_settings(p.path); });
  EXPECT_NE(what.find(p.path.string()), std::string::npos) << what;
  EXPECT_NE(what.find("landmark_navigator.no_such_key"), std::string::npos) << what;
}

TEST(Settings, GivenATeachKeyInTheNavigatorSectionThenItIsRefused) {
  // track_landmarks is the mapper's (teach_table), not a navigator parameter.
  const TempProfile p("landmark_mapper: {}\nlandmark_navigator: {track_landmarks: false}\n");
  EXPECT_NE(usage_error_of([&] { (void)load_settings(p.path); }).find("landmark_navigator.track_landmarks"),
            std::string::npos);
}

TEST(Settings, GivenAnOutOfRangeValueInAProfileThenTheErrorNamesTheKey) {
  const TempProfile p("landmark_mapper: {ratio: 0.8}\nlandmark_navigator: {ratio: 1.5}\n");
  const std::string what = usage_error_of([&] { (void)load_settings(p.path); });
  EXPECT_NE(what.find("landmark_navigator.ratio"), std::string::npos) << what;
  EXPECT_NE(what.find(p.path.string()), std::string::npos) << what;
}

TEST(Settings, GivenFeatureInputsThatDifferBetweenTheComponentsThenTheProfileIsRefused) {
  const TempProfile p("landmark_mapper: {max_features: 2000}\nlandmark_navigator: {max_features: 3000}\n");
  EXPECT_NE(usage_error_of([&] { (void)load_settings(p.path); }).find("differs"), std::string::npos);
}

TEST(Settings, GivenSetAssignmentsThenTheyOverrideTheProfileByTheComponentKeys) {
  Settings s = load_settings(profile("seasonal"));
  apply_assignments(s, {"ratio=0.9", "extractor2=none", "max_features=500", "vote_weight=none"});
  EXPECT_FLOAT_EQ(s.navigator.replay.ratio, 0.9F);
  EXPECT_FLOAT_EQ(s.teach.ratio, 0.8F) << "--set reaches the navigator's keys, not the teach's";
  EXPECT_EQ(s.input.extractors(), (std::vector<std::string>{"brief"}));
  EXPECT_EQ(s.input.max_features, 500);
  EXPECT_EQ(s.navigator.replay.vote_weight, teach_replay::VoteWeight::kNone);
  EXPECT_NE(usage_error_of([&] { apply_assignments(s, {"no_such_key=1"}); }).find("--set no_such_key"),
            std::string::npos);
  EXPECT_NE(usage_error_of([&] { apply_assignments(s, {"histogram_bins=many"}); }).find("--set histogram_bins"),
            std::string::npos);
}

TEST(Settings, GivenACrossFieldViolationThenValidateSettingsNamesTheKey) {
  Settings s = load_settings(profile("thesis"));
  apply_assignments(s, {"histogram_bins=30"});  // must be odd
  EXPECT_NE(usage_error_of([&] { validate_settings(s); }).find("histogram_bins"), std::string::npos);
}

TEST(Settings, GivenDescribeThenEveryNavigatorAndTeachKeyIsListedWithItsValue) {
  Settings s = load_settings(profile("seasonal"));
  const std::string text = describe_settings(s);
  for (const auto& e : landmark_shell::frame_input_table().entries()) EXPECT_NE(text.find("  " + e.key + " ("), std::string::npos) << e.key;
  for (const auto& e : teach_replay::navigator_table().entries()) EXPECT_NE(text.find("  " + e.key + " ("), std::string::npos) << e.key;
  for (const auto& e : teach_replay::teach_table().entries()) EXPECT_NE(text.find("  " + e.key + " ("), std::string::npos) << e.key;
  EXPECT_NE(text.find("max_features (int) = 3000"), std::string::npos) << text;
}

}  // namespace
}  // namespace exabot::replay_eval
