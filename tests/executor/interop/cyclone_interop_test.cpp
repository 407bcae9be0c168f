// A second DDS vendor as a stand-in for ROS 2 tools (rmw_cyclonedds uses Cyclone DDS): a
// Cyclone DDS participant in this test process talks to exabot_executor (Fast DDS) running as a
// child process, with ROS 2 topic and type names on the wire.
//   executor image_source --rt/camera/image_raw (sensor_msgs::msg::dds_::Image_)--> Cyclone reader
//   Cyclone writer --rt/cmd_vel (geometry_msgs::msg::dds_::Twist_)--> Probe component
//   Probe component --rt/cmd_vel_echo--> Cyclone reader (proves the component received it)
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ros2_types.h"
#include "exabot/testkit/test_domain.hpp"
#include "test_process.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using exabot::test::ChildProcess;
using exabot::test::TempDir;

// What works here (Cyclone 0.10.2 <-> Fast DDS 2.9.1 on one host): Cyclone on its default
// interface (the first non-loopback one) with multicast for SPDP discovery only, so that user
// data (1.2 MB frames) goes unicast and stays inside the host. Restricting Cyclone to `lo` with a
// unicast peer 127.0.0.1 does not work: Cyclone receives the executor's SPDP but drops the
// participant ("no unicast address"), because Fast DDS announces only non-loopback locators when
// another interface is up.
const char* kCycloneConfig = "<General><AllowMulticast>spdp</AllowMulticast></General>";

// A Cyclone DDS participant on `domain`; deletes everything it made at scope exit.
class CycloneParticipant {
 public:
  explicit CycloneParticipant(dds_domainid_t domain) {
    // EXABOT_INTEROP_CYCLONE_CONFIG replaces the configuration (to experiment with other set-ups).
    const char* env = std::getenv("EXABOT_INTEROP_CYCLONE_CONFIG");
    domain_ = dds_create_domain(domain, env != nullptr ? env : kCycloneConfig);
    participant_ = dds_create_participant(domain, nullptr, nullptr);
  }
  ~CycloneParticipant() {
    if (participant_ > 0) dds_delete(participant_);
    if (domain_ > 0) dds_delete(domain_);
  }
  bool ok() const { return domain_ > 0 && participant_ > 0; }
  dds_entity_t get() const { return participant_; }

 private:
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
};

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
std::unique_ptr<dds_qos_t, QosDeleter> reliable_qos(int32_t depth) {
  std::unique_ptr<dds_qos_t, QosDeleter> q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

// A domain id no other test process holds (ROS_DOMAIN_ID; exabot/testkit/test_domain.hpp).
int unique_domain() { return static_cast<int>(exabot::testing::claim_domain().id); }

struct ReceivedImage {
  uint32_t width = 0, height = 0, step = 0;
  uint8_t is_bigendian = 0;
  std::string encoding, frame_id;
  std::vector<uint8_t> data;
};

// Index of the expected RGB frame equal to `data`, or -1; `best_diff` gets the smallest number of
// differing bytes over all candidates of the right size.
int match_frame(const std::vector<cv::Mat>& expected_rgb, const std::vector<uint8_t>& data, std::size_t& best_diff) {
  best_diff = data.size();
  for (std::size_t i = 0; i < expected_rgb.size(); ++i) {
    const cv::Mat& e = expected_rgb[i];
    std::size_t n = e.total() * e.elemSize();
    if (n != data.size()) continue;
    std::size_t diff = 0;
    for (std::size_t b = 0; b < n; ++b) diff += e.data[b] != data[b];
    best_diff = std::min(best_diff, diff);
    if (diff == 0) return static_cast<int>(i);
  }
  return -1;
}

TEST(CycloneInterop, GivenExecutorWithImageSourceAndProbe_WhenCycloneReadsAndWrites_ThenImagesAndTwistCrossVendors) {
  // GIVEN a folder of three season_00 images, the executor playing it at 10 Hz on
  // /camera/image_raw (camera transport: UDPv4, frames by data sharing) and the probe echoing /cmd_vel.
  const fs::path source = exabot::test::shared_dir() / "data/season_pair/season_00";
  const auto images = exabot::test::first_images(source, 3);
  ASSERT_EQ(images.size(), 3u) << "need 3 images in " << source;
  TempDir tmp("exabot_interop_");
  const fs::path frames = tmp.path() / "frames";
  fs::create_directories(frames);
  std::vector<cv::Mat> expected_rgb;
  for (auto& f : images) {
    fs::create_symlink(f, frames / f.filename());
    cv::Mat bgr = cv::imread(f.string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(bgr.empty()) << "cannot read " << f;
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    expected_rgb.push_back(rgb);
  }
  const int domain = unique_domain();
  const fs::path composition = tmp.path() / "interop.yaml";
  {
    std::ofstream y(composition);
    y << "name: interop_test\nthreads: 2\ntransport: camera\n"
         "components:\n"
         "  - name: image_source\n"
         "    plugin: {library: exabot_image_source_component, class: exabot::image_source::ImageSource}\n"
         "    parameters: {path: \""
      << frames.string()
      << "\", rate_hz: 10.0, loop: true, encoding: rgb8}\n"
         "    remappings: {image_raw: /camera/image_raw}\n"
         "  - name: probe\n"
         "    plugin: {library: exabot_interop_probe_component, class: exabot::interop::Probe}\n"
         "    remappings: {cmd_vel: /cmd_vel, cmd_vel_echo: /cmd_vel_echo, image: /camera/image_raw}\n";
  }

  CycloneParticipant pp(domain);
  ASSERT_TRUE(pp.ok()) << "cannot create the Cyclone DDS participant on domain " << domain;
  dds_entity_t image_topic =
      dds_create_topic(pp.get(), &sensor_msgs_msg_dds__Image__desc, "rt/camera/image_raw", nullptr, nullptr);
  dds_entity_t cmd_topic = dds_create_topic(pp.get(), &geometry_msgs_msg_dds__Twist__desc, "rt/cmd_vel", nullptr, nullptr);
  dds_entity_t echo_topic =
      dds_create_topic(pp.get(), &geometry_msgs_msg_dds__Twist__desc, "rt/cmd_vel_echo", nullptr, nullptr);
  ASSERT_GT(image_topic, 0);
  ASSERT_GT(cmd_topic, 0);
  ASSERT_GT(echo_topic, 0);
  // RELIABLE readers, as RViz and `ros2 topic echo` use (the camera writer is RELIABLE).
  dds_entity_t image_reader = dds_create_reader(pp.get(), image_topic, reliable_qos(2).get(), nullptr);
  dds_entity_t echo_reader = dds_create_reader(pp.get(), echo_topic, reliable_qos(10).get(), nullptr);
  dds_entity_t cmd_writer = dds_create_writer(pp.get(), cmd_topic, reliable_qos(10).get(), nullptr);
  ASSERT_GT(image_reader, 0);
  ASSERT_GT(echo_reader, 0);
  ASSERT_GT(cmd_writer, 0);

  ChildProcess executor({(exabot::test::build_dir() / "bin/exabot_executor").string(), composition.string()},
                        exabot::test::logged_to(tmp.path() / "executor.log", {"ROS_DOMAIN_ID=" + std::to_string(domain)}));

  // WHEN Cyclone reads images and writes a Twist every 100 ms (linear.y numbers them) until it
  // has 3 images and an echo, or 20 s pass.
  std::vector<ReceivedImage> received;
  std::vector<int> matched_index;
  std::vector<std::size_t> best_diffs;
  bool echo_ok = false;
  int echoes = 0, sent = 0;
  geometry_msgs_msg_dds__Twist_ last_echo{};
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < deadline && (received.size() < 3 || !echo_ok)) {
    ASSERT_TRUE(executor.running()) << "exabot_executor exited early:\n" << executor.output_tail();
    geometry_msgs_msg_dds__Twist_ cmd{};
    cmd.linear.x = 0.25;
    cmd.linear.y = static_cast<double>(sent++);
    cmd.angular.z = -0.5;
    ASSERT_EQ(dds_write(cmd_writer, &cmd), DDS_RETCODE_OK);

    void* samples[4] = {nullptr, nullptr, nullptr, nullptr};
    dds_sample_info_t infos[4];
    int n = dds_take(image_reader, samples, infos, 4, 4);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      auto* m = static_cast<const sensor_msgs_msg_dds__Image_*>(samples[i]);
      ReceivedImage r;
      r.width = m->width;
      r.height = m->height;
      r.step = m->step;
      r.is_bigendian = m->is_bigendian;
      r.encoding = m->encoding != nullptr ? m->encoding : "";
      r.frame_id = m->header.frame_id != nullptr ? m->header.frame_id : "";
      r.data.assign(m->data._buffer, m->data._buffer + m->data._length);
      std::size_t diff = 0;
      matched_index.push_back(match_frame(expected_rgb, r.data, diff));
      best_diffs.push_back(diff);
      received.push_back(std::move(r));
    }
    if (n > 0) dds_return_loan(image_reader, samples, n);

    void* e[8] = {};
    dds_sample_info_t einfos[8];
    int ne = dds_take(echo_reader, e, einfos, 8, 8);
    for (int i = 0; i < ne; ++i) {
      if (!einfos[i].valid_data) continue;
      last_echo = *static_cast<const geometry_msgs_msg_dds__Twist_*>(e[i]);
      ++echoes;
      // The echo must carry what this test wrote: one of the numbers sent so far.
      echo_ok = last_echo.linear.x == 0.25 && last_echo.angular.z == -0.5 && last_echo.linear.y >= 0 &&
                last_echo.linear.y < sent && last_echo.linear.y == static_cast<int>(last_echo.linear.y);
    }
    if (ne > 0) dds_return_loan(echo_reader, e, ne);
    std::this_thread::sleep_for(100ms);
  }
  const int exit_code = executor.terminate();
  const std::string log = executor.output_tail();

  // THEN three images arrived with the file's geometry, rgb8 and exactly its decoded pixels, the
  // Twist made the round trip through the probe component, and the executor shut down cleanly.
  ASSERT_GE(received.size(), 3u) << "Cyclone received " << received.size() << " images in 20 s\n" << log;
  for (std::size_t i = 0; i < received.size(); ++i) {
    const auto& r = received[i];
    SCOPED_TRACE("image " + std::to_string(i));
    EXPECT_EQ(r.width, static_cast<uint32_t>(expected_rgb[0].cols));
    EXPECT_EQ(r.height, static_cast<uint32_t>(expected_rgb[0].rows));
    EXPECT_EQ(r.encoding, "rgb8");
    EXPECT_EQ(r.step, r.width * 3);
    EXPECT_EQ(r.is_bigendian, 0);
    EXPECT_EQ(r.frame_id, "camera_optical_frame");
    ASSERT_EQ(r.data.size(), static_cast<std::size_t>(r.height) * r.step);
    EXPECT_GE(matched_index[i], 0) << "pixels equal none of the 3 files; closest differs in " << best_diffs[i]
                                   << " bytes";
    // A few pixel bytes spelled out (first pixel, centre pixel) against the decoded file.
    if (matched_index[i] >= 0) {
      const cv::Mat& e = expected_rgb[static_cast<std::size_t>(matched_index[i])];
      cv::Vec3b centre = e.at<cv::Vec3b>(e.rows / 2, e.cols / 2);
      std::size_t c = (static_cast<std::size_t>(e.rows / 2) * r.step) + static_cast<std::size_t>(e.cols / 2) * 3;
      EXPECT_EQ(r.data[0], e.data[0]);
      EXPECT_EQ(r.data[c], centre[0]);
      EXPECT_EQ(r.data[c + 2], centre[2]);
    }
  }
  EXPECT_TRUE(echo_ok) << echoes << " echoes of " << sent << " Twists; last linear.x " << last_echo.linear.x << "\n"
                       << log;
  EXPECT_EQ(exit_code, 0) << log;
}

TEST(CycloneInterop, GivenTypeNames_WhenGeneratedByIdlc_ThenTheyAreRos2WireNames) {
  // GIVEN the idlc descriptors THEN the type names are what rmw announces for ROS 2 messages;
  // a different name would silently never match the executor's topics.
  EXPECT_STREQ(sensor_msgs_msg_dds__Image__desc.m_typename, "sensor_msgs::msg::dds_::Image_");
  EXPECT_STREQ(geometry_msgs_msg_dds__Twist__desc.m_typename, "geometry_msgs::msg::dds_::Twist_");
}

}  // namespace
