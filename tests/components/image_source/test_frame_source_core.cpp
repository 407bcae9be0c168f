// FrameSource's configuration (the image_source core, no DDS): the table's ranges are enforced,
// and a configured size resizes every frame.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "exabot/image_source/frame_source.hpp"
#include "exabot/testkit/param_table_sweep.hpp"

using namespace exabot::image_source;
namespace fs = std::filesystem;

TEST(SourceConfig, GivenTheDefaults_WhenEachTableEntryLeavesItsRange_ThenConfigErrorNamesTheKey) {
  EXPECT_NO_THROW(SourceConfig{}.validate());
  EXPECT_EQ(exabot::testing::expect_table_rejects_out_of_range(source_table()), 4U);
  EXPECT_EQ(source_table().entries().size(), 4U) << "every SourceConfig field has an entry";
}

// GIVEN a folder of two 40x30 frames WHEN played with width 20, height 10 (and with one of
// them 0) THEN the frames are 20x10 (and 40x30: both must be set).
TEST(FrameSource, GivenASize_WhenPlayingAFolder_ThenEveryFrameHasThatSize) {
  std::string name = "exabot_frame_source_";
  name += std::to_string(::getpid());
  const fs::path dir = fs::temp_directory_path() / name;
  fs::create_directories(dir);
  for (int i = 0; i < 2; ++i) {
    const std::string file = (dir / cv::format("f%d.png", i)).string();
    ASSERT_TRUE(cv::imwrite(file, cv::Mat(30, 40, CV_8UC3, cv::Scalar(i, 2, 3))));
  }
  SourceConfig c;
  c.path = dir.string();
  c.loop = false;
  c.width = 20;
  c.height = 10;
  FrameSource resized(c);
  cv::Mat frame;
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(resized.next(frame)) << resized.error();
    EXPECT_EQ(frame.size(), cv::Size(20, 10));
  }
  EXPECT_FALSE(resized.next(frame)) << "loop false: the folder ends";
  c.height = 0;
  FrameSource kept(c);
  ASSERT_TRUE(kept.next(frame));
  EXPECT_EQ(frame.size(), cv::Size(40, 30));
  c.width = -1;
  EXPECT_THROW(FrameSource{c}, ConfigError);
  fs::remove_all(dir);
}
