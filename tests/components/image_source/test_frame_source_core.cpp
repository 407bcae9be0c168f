// FrameSource's configuration (the image_source core, no DDS): the table's ranges are enforced,
// and a configured size resizes every frame.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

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

// Issue 15 (untrusted bytes): a JPEG cut short decoded half grey and was published with no
// file name. GIVEN a folder of a real frame as JPEG, the same JPEG cut in half, a file that is
// not an image and a second whole frame WHEN played THEN only the two whole frames come out, and
// the two bad files are counted and the last is named with its reason.
TEST(FrameSource, GivenATruncatedJpegAndAFileThatIsNoImage_WhenPlayed_ThenTheyAreDroppedCountedAndNamed) {
  const cv::Mat real = cv::imread(std::string(EXABOT_SHARED_DIR) + "/data/stromovka/images/0101.png");
  ASSERT_FALSE(real.empty());
  std::vector<uchar> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", real, jpeg));
  const fs::path dir = fs::temp_directory_path() / ("exabot_frame_source_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto write = [&](const std::string& name, const uchar* data, std::size_t n) {
    std::ofstream((dir / name).string(), std::ios::binary).write(reinterpret_cast<const char*>(data),
                                                                 static_cast<std::streamsize>(n));
  };
  write("a_whole.jpg", jpeg.data(), jpeg.size());
  write("b_cut.jpg", jpeg.data(), jpeg.size() / 2);
  const std::string text = "not an image at all";
  write("c_text.jpg", reinterpret_cast<const uchar*>(text.data()), text.size());
  write("d_whole.jpg", jpeg.data(), jpeg.size());
  // The cut file does decode with OpenCV alone (that was the bug): the check must not rely on it.
  EXPECT_FALSE(cv::imread((dir / "b_cut.jpg").string()).empty());

  FrameSource source(dir.string(), false);
  cv::Mat frame;
  int frames = 0;
  while (source.next(frame)) {
    ++frames;
    EXPECT_EQ(frame.size(), real.size());
  }
  EXPECT_EQ(frames, 2);
  EXPECT_EQ(source.dropped_files(), 2U);
  EXPECT_NE(source.last_dropped().find("c_text.jpg"), std::string::npos) << source.last_dropped();
  std::string why;
  cv::Mat out;
  EXPECT_FALSE(read_image_file((dir / "b_cut.jpg").string(), out, why));
  EXPECT_NE(why.find("truncated JPEG"), std::string::npos) << why;
  EXPECT_TRUE(read_image_file((dir / "a_whole.jpg").string(), out, why)) << why;
  fs::remove_all(dir);
}
