// landmark_shell::frame_input_table() (exabot_landmark_input_config, no DDS): the input
// parameters both landmark shells declare and the tools load by key.
#include <gtest/gtest.h>

#include "exabot/testkit/param_table_sweep.hpp"
#include "exabot/landmark_shell/frame_input_config.hpp"

namespace exabot::landmark_shell {
namespace {

TEST(FrameInputTable, GivenTheDefaults_WhenEachEntryLeavesItsRange_ThenConfigErrorNamesTheKey) {
  EXPECT_NO_THROW(FrameInputConfig{}.validate());
  EXPECT_GE(exabot::testing::expect_table_rejects_out_of_range(frame_input_table()), 11U);
  EXPECT_EQ(frame_input_table().entries().size(), 7U) << "every FrameInputConfig field has an entry";
}

TEST(FrameInputTable, GivenTheSameExtractorTwice_ThenTheRuleNamesExtractor2) {
  FrameInputConfig c;
  frame_input_table().set_text(c, "extractor2", "brief");
  try {
    c.validate();
    ADD_FAILURE() << "two equal channels were accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.field(), "extractor2");
  }
  EXPECT_THROW(frame_input_table().set_text(c, "extractor", "usurf"), config::ConfigError)
      << "not a 32-byte binary descriptor";
}

TEST(FrameInputTable, GivenTheSeasonalProfilesKeys_ThenThePipelineHasTwoChannelsAtTheSameSettings) {
  FrameInputConfig c;
  for (const auto& [key, text] : std::vector<std::pair<std::string, std::string>>{
           {"extractor2", "grief_vote"}, {"max_features", "3000"}, {"clahe_clip", "4.0"}}) {
    frame_input_table().set_text(c, key, text);
  }
  c.validate();
  const features::FramePipelineConfig pc = c.pipeline_config();
  EXPECT_EQ(pc.detector, "star");
  EXPECT_EQ(pc.extractors, (std::vector<std::string>{"brief", "grief_vote"}));
  EXPECT_EQ(pc.max_features, 3000);
  EXPECT_DOUBLE_EQ(pc.clahe_clip, 4.0);
  EXPECT_EQ(pc.clahe_tiles, 8);
  EXPECT_EQ(FrameInputConfig{}.pipeline_config().extractors, (std::vector<std::string>{"brief"})) << "none: one channel";
}

}  // namespace
}  // namespace exabot::landmark_shell
