// replay_common: the parameter profiles exabot_replay_eval reads (params/profiles/*.yaml, the
// same files the executor loads for the landmark components).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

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

}  // namespace
}  // namespace exabot::replay_eval
