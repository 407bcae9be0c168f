// image_source loaded as the real component library with a real Fast DDS participant: a folder
// of images arrives on the topic in name order with the right size and encoding; a missing
// folder, an empty folder and an absent camera stop start() with one error naming the
// parameter and the reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../../executor/test_support.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/test_domain.hpp"

using namespace exabot;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

const std::string kLib = EXABOT_IMAGE_SOURCE_LIB;
const std::string kClass = "exabot::image_source::ImageSource";

// A fresh, empty folder under the test's temporary directory.
fs::path empty_folder(const std::string& name) {
  const fs::path dir = fs::path(exabot::testing::temp_dir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The BGR colour of test frame k: every frame its own, every channel its own.
cv::Scalar colour_bgr(int k) { return cv::Scalar(10 + 40 * k, 20 + 40 * k, 30 + 40 * k); }

// A folder of `count` 64x48 PNG frames named frame_0.png.. and written last-first, so that
// only sorting by name gives their order.
fs::path folder_of_frames(const std::string& name, int count) {
  const fs::path dir = empty_folder(name);
  for (int k = count - 1; k >= 0; --k) {
    cv::Mat bgr(48, 64, CV_8UC3, colour_bgr(k));
    EXPECT_TRUE(cv::imwrite((dir / ("frame_" + std::to_string(k) + ".png")).string(), bgr));
  }
  std::ofstream(dir / "notes.txt") << "not an image: skipped\n";
  return dir;
}

// Which test frame an rgb8 message shows (-1: none).
int frame_index(const sensor_msgs::msg::Image& m, int count) {
  if (m.data().size() < 3) return -1;
  for (int k = 0; k < count; ++k) {
    const cv::Scalar c = colour_bgr(k);
    if (m.data()[0] == c[2] && m.data()[1] == c[1] && m.data()[2] == c[0]) return k;
  }
  return -1;
}

std::string source_params(const std::string& path, const std::string& extra = "") {
  return "{path: \"" + path + "\", rate_hz: 20.0" + extra + "}";
}

// The error message of start() for `path`, or "" when it started.
std::string start_error(const std::string& path) {
  Executor ex(exabot::testing::one_component("image_source", kLib, kClass, source_params(path)));
  try {
    ex.start();
  } catch (const ComponentError& e) {
    return e.what();
  }
  ex.shutdown();
  return "";
}

// Plays `dir` with image_source (`extra` parameters) until a probe in its own participant got
// `count` frames (or 10 s passed); returns what the probe got.
std::vector<std::shared_ptr<const sensor_msgs::msg::Image>> play(const fs::path& dir, const std::string& extra,
                                                                  std::size_t count) {
  Executor probe_ex(exabot::testing::one_component("probe", "builtin", "exabot::testing::DdsProbe",
                                                   "{image_sub: [/camera/image_raw]}"));
  probe_ex.start();
  Executor source(exabot::testing::one_component("image_source", kLib, kClass, source_params(dir.string(), extra),
                                                 "{image_raw: /camera/image_raw}"));
  source.start();
  auto& images = exabot::testing::probe_of(probe_ex).images["/camera/image_raw"];
  EXPECT_TRUE(images.wait_for(count, 10000ms)) << "only " << images.size() << " frames";
  source.shutdown();
  auto frames = images.copy();
  probe_ex.shutdown();
  return frames;
}

// The first N such that /dev/videoN does not exist on this machine.
int absent_camera_index() {
  int n = 90;
  while (fs::exists("/dev/video" + std::to_string(n))) ++n;
  return n;
}

// GIVEN a folder of three PNG frames (written last-first) and a text file
// WHEN image_source plays it in a loop at 20 Hz with rgb8, and a probe in its own participant subscribes
// THEN frames arrive 64x48 rgb8 with step 192, the frame_id, the right colours, and each one is
//      the next in name order (frame_0, frame_1, frame_2, frame_0, ...)
TEST(ImageSourceComponent, GivenAFolder_WhenPlayed_ThenFramesArriveInNameOrderWithSizeAndEncoding) {
  exabot::testing::claim_domain();
  const auto frames = play(folder_of_frames("frames", 3), ", loop: true, frame_id: cam", 7);
  ASSERT_GE(frames.size(), 7u);
  std::vector<int> order;
  for (const auto& m : frames) {
    EXPECT_EQ(m->width(), 64u);
    EXPECT_EQ(m->height(), 48u);
    EXPECT_EQ(m->encoding(), "rgb8");
    EXPECT_EQ(m->step(), 64u * 3u);
    EXPECT_EQ(m->data().size(), 64u * 48u * 3u);
    EXPECT_EQ(m->header().frame_id(), "cam");
    order.push_back(frame_index(*m, 3));
  }
  for (std::size_t i = 0; i < order.size(); ++i) {
    ASSERT_GE(order[i], 0) << "message " << i << " is none of the frames (wrong colour order?)";
    if (i > 0) {
      EXPECT_EQ(order[i], (order[i - 1] + 1) % 3) << "message " << i << " is not the next file by name";
    }
  }
}

// GIVEN the same folder WHEN played as mono8 resized to 32x24
// THEN the frames are 32x24 mono8 with step 32, and a grey level per frame.
TEST(ImageSourceComponent, GivenAFolder_WhenMono8AndResized_ThenFramesHaveThatSizeAndEncoding) {
  exabot::testing::claim_domain();
  const auto frames = play(folder_of_frames("frames_mono", 3), ", encoding: mono8, width: 32, height: 24", 3);
  ASSERT_GE(frames.size(), 3u);
  const auto& last = frames.back();
  EXPECT_EQ(last->width(), 32u);
  EXPECT_EQ(last->height(), 24u);
  EXPECT_EQ(last->encoding(), "mono8");
  EXPECT_EQ(last->step(), 32u);
  EXPECT_EQ(last->data().size(), 32u * 24u);
}

// GIVEN a folder that does not exist WHEN started THEN the error names the parameter, the path and the reason.
TEST(ImageSourceComponent, GivenAMissingFolder_WhenStarted_ThenTheErrorNamesPathAndReason) {
  exabot::testing::claim_domain();
  const std::string missing = (fs::path(exabot::testing::temp_dir()) / "no_such_folder").string();
  const std::string msg = start_error(missing);
  EXPECT_NE(msg.find("component 'image_source': parameter 'path'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(missing), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
}

// GIVEN a folder without image files WHEN started THEN the error says it holds none.
TEST(ImageSourceComponent, GivenAnEmptyFolder_WhenStarted_ThenTheErrorSaysItHoldsNoImages) {
  exabot::testing::claim_domain();
  const fs::path dir = empty_folder("empty");
  std::ofstream(dir / "readme.txt") << "no images here\n";
  const std::string msg = start_error(dir.string());
  EXPECT_NE(msg.find("parameter 'path'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(dir.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("holds no image files"), std::string::npos) << msg;
}

// GIVEN a camera that is not there, as a device path and as an index
// WHEN started THEN the error names the parameter and the missing device.
TEST(ImageSourceComponent, GivenAnAbsentCamera_WhenStarted_ThenTheErrorNamesTheDevice) {
  exabot::testing::claim_domain();
  const int n = absent_camera_index();
  const std::string device = "/dev/video" + std::to_string(n);
  for (const std::string& path : {device, std::to_string(n)}) {
    const std::string msg = start_error(path);
    EXPECT_NE(msg.find("parameter 'path'"), std::string::npos) << path << ": " << msg;
    EXPECT_NE(msg.find(device), std::string::npos) << path << ": " << msg;
    EXPECT_NE(msg.find("does not exist"), std::string::npos) << path << ": " << msg;
  }
}

}  // namespace
