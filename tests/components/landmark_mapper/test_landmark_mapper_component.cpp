// landmark_mapper over DDS: frames of season_00 as sensor_msgs/Image, synthetic /odom, teach
// commands -> a map directory that loads, equal to what the core Mapper builds from the same
// frames and distances; the azimuth of the second segment measured by odometry.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "exabot/testkit/harness.hpp"
#include "exabot/features/features.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/teach_replay/odometry_history.hpp"
#include "exabot/teach_replay/teacher.hpp"
#include "test_frames.hpp"
#include "../../executor/test_support.hpp"

using namespace exabot;
using namespace std::chrono_literals;
using exabot::testing::eventually;
namespace TC = exabot_msgs::msg::TeachCommand_Constants;

namespace {

const std::string kLib = EXABOT_MAPPER_LIB;
constexpr double kScale = 0.5;        // 512 x 192 frames: keeps the test short
constexpr int kMaxFeatures = 500;
constexpr double kStepM = 0.2;        // odometry advance per frame (issue)

// The typed status as key -> text, so the checks below read like the status' fields.
std::map<std::string, std::string> parse_status(const exabot_msgs::msg::LandmarkTeachStatus& m) {
  std::ostringstream d;
  d << m.distance_m();
  return {{"event", m.event()},
          {"learning", m.learning() ? "1" : "0"},
          {"segments", std::to_string(m.segments())},
          {"distance_m", d.str()},
          {"tracked", std::to_string(m.tracked())},
          {"map_landmarks", std::to_string(m.map_landmarks())},
          {"frames", std::to_string(m.frames_processed())},
          {"skipped", std::to_string(m.frames_skipped())},
          {"saved", m.saved_path()}};
}

// The mapper in the test kit's harness (its own executor; the probe plays camera, odometry
// and the teach commands over DDS).
const exabot::testing::ComponentUnderTest kMapper{.name = "landmark_mapper", .library = kLib,
                                                  .cls = "exabot::landmark_mapper::LandmarkMapper",
                                                  .remappings = "{image_raw: /camera/image_raw, odom: /odom}"};

struct Rig {
  exabot::testing::Harness harness;
  exabot::testing::DdsProbe* probe = nullptr;
  exabot::testing::Recorded<exabot_msgs::msg::LandmarkTeachStatus>* status = nullptr;

  Rig(const std::string& params)
      : harness(with_parameters(params), "{image_pub: [/camera/image_raw], odom_pub: [/odom], "
                                         "teach_pub: [/teach/command], teach_status_sub: [/landmark_mapper/status]}"),
        probe(&harness.probe()),
        status(&probe->teach_status["/landmark_mapper/status"]) {}
  static exabot::testing::ComponentUnderTest with_parameters(const std::string& params) {
    auto c = kMapper;
    c.parameters = params;
    return c;
  }
  // Every probe topic matched, and the component's writers given time to see our readers.
  bool matched() { return harness.wait_matched(); }
  // Waits for a status line with key == value; returns it (empty map on timeout).
  // The nth (1-based) such line.
  std::map<std::string, std::string> wait_status(const std::string& key, const std::string& value, int nth = 1,
                                                 std::chrono::milliseconds timeout = 15000ms) {
    std::map<std::string, std::string> found;
    eventually([&] {
      int seen = 0;
      for (const auto& m : status->copy()) {
        auto kv = parse_status(*m);
        if (kv[key] == value && ++seen == nth) {
          found = kv;
          return true;
        }
      }
      return false;
    }, timeout);
    return found;
  }
};

struct Pose {
  double x, y, yaw;
};

// Starts a segment at the origin (heading 0), feeds season_00 frames 0..frames-1 along +x,
// kStepM apart, one /odom per frame with the frame's stamp, each processed before the next, and
// saves the map (to map_path).
void teach_straight_and_save(Rig& rig, int frames) {
  auto& probe = *rig.probe;
  auto stamp = [](int step) { return int64_t{1000000000} + int64_t{100000000} * step; };
  int step = 0;
  probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step++), 0.0, 0.0, 0.0));
  probe.teach_pub["/teach/command"]->publish(exabot::testing::teach_message(TC::START_SEGMENT));
  ASSERT_FALSE(rig.wait_status("event", "started").empty());
  for (int i = 0; i < frames; ++i) {
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step), kStepM * i, 0.0, 0.0));
    probe.image_pub["/camera/image_raw"]->publish(
        exabot::testing::image_message(exabot::testing::season_frame("season_00", i, kScale), stamp(step)));
    ++step;
    ASSERT_FALSE(rig.wait_status("frames", std::to_string(i + 1)).empty()) << "frame " << i;
  }
  probe.teach_pub["/teach/command"]->publish(exabot::testing::teach_message(TC::SAVE_MAP));
  ASSERT_FALSE(rig.wait_status("event", "saved").empty());
}

}  // namespace

TEST(LandmarkMapperComponent, GivenFramesOdometryAndCommands_WhenSaved_ThenTheMapLoadsAndEqualsTheCoresMap) {
  exabot::testing::claim_domain();
  const std::string map_dir = exabot::testing::temp_dir() + "/mapper_map";
  std::filesystem::remove_all(map_dir);
  Rig rig("{map_path: " + map_dir + ", max_features: " + std::to_string(kMaxFeatures) + ", odom_wait_ms: 2000}");
  ASSERT_TRUE(rig.matched());
  auto& probe = *rig.probe;

  // GIVEN the drive: segment 1 along +x (frames 0..19), a 90-degree turn in place measured by
  // odometry, segment 2 along +y (frames 20..29); one /odom per frame with the frame's stamp.
  constexpr int kFirst = 20, kTotal = 30;
  std::vector<Pose> poses;
  for (int i = 0; i < kTotal; ++i) {
    poses.push_back(i < kFirst ? Pose{kStepM * i, 0.0, 0.0}
                               : Pose{kStepM * (kFirst - 1), kStepM * (i - kFirst + 1), M_PI / 2});
  }
  auto stamp = [](int step) { return int64_t{1000000000} + int64_t{100000000} * step; };
  int step = 0, frames_seen = 0;
  // Publishes odom + frame i with the same stamp and waits until the mapper has processed it.
  auto feed = [&](int i, const Pose& p) {
    const cv::Mat frame = exabot::testing::season_frame("season_00", i, kScale);
    ASSERT_FALSE(frame.empty());
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step), p.x, p.y, p.yaw));
    probe.image_pub["/camera/image_raw"]->publish(exabot::testing::image_message(frame, stamp(step)));
    ++step;
    ++frames_seen;
    ASSERT_FALSE(rig.wait_status("frames", std::to_string(frames_seen)).empty()) << "frame " << i << " not processed";
  };

  // WHEN teaching
  probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step++), 0.0, 0.0, 0.0));
  probe.teach_pub["/teach/command"]->publish(exabot::testing::teach_message(TC::START_SEGMENT));
  ASSERT_FALSE(rig.wait_status("event", "started").empty());
  for (int i = 0; i < kFirst; ++i) feed(i, poses[i]);
  probe.teach_pub["/teach/command"]->publish(exabot::testing::teach_message(TC::END_SEGMENT));
  ASSERT_FALSE(rig.wait_status("event", "ended").empty());
  for (int k = 1; k <= 5; ++k) {
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step++), poses[kFirst - 1].x, 0.0, M_PI / 2 * k / 5));
  }
  feed(kFirst - 1, {poses[kFirst - 1].x, 0.0, M_PI / 2});  // not learning: a barrier for the turn's odometry
  probe.teach_pub["/teach/command"]->publish(exabot::testing::teach_message(TC::START_SEGMENT));
  ASSERT_FALSE(rig.wait_status("event", "started", 2).empty());
  for (int i = kFirst; i < kTotal; ++i) feed(i, poses[i]);
  probe.teach_pub["/teach/command"]->publish(exabot::testing::teach_message(TC::SAVE_MAP));
  const auto saved = rig.wait_status("event", "saved");
  ASSERT_FALSE(saved.empty());
  EXPECT_EQ(saved.at("skipped"), "0") << "lock-step feeding: no frame may be skipped";
  EXPECT_EQ(saved.at("saved"), map_dir);

  // THEN the map loads: two segments, azimuths and lengths by odometry, landmarks...
  const maps::TopologicalMap map = maps::load_map(map_dir);
  const auto chain = map.chain();
  ASSERT_EQ(chain.size(), 2u);
  const auto& s1 = std::get<maps::LandmarkSegment>(map.edge(chain[0]).kind);
  const auto& s2 = std::get<maps::LandmarkSegment>(map.edge(chain[1]).kind);
  EXPECT_NEAR(s1.azimuth_rad, 0.0, 1e-9);
  EXPECT_NEAR(s2.azimuth_rad, M_PI / 2, 1e-6);
  EXPECT_NEAR(s1.length_m, kStepM * (kFirst - 1), 1e-9);
  EXPECT_NEAR(s2.length_m, kStepM * (kTotal - kFirst), 1e-9);
  EXPECT_GT(s1.landmarks.size(), 100u);
  EXPECT_GT(s2.landmarks.size(), 50u);

  // ... equal to the core's map from the same frames at the same distances.
  auto detector = features::make_detector("star");
  auto extractor = features::make_extractor("brief");
  teach_replay::Mapper core;
  teach_replay::OdometryHistory odo;
  auto extract = [&](int i, std::vector<cv::KeyPoint>& kps, cv::Mat& desc) {
    cv::Mat gray;
    cv::cvtColor(exabot::testing::season_frame("season_00", i, kScale), gray, cv::COLOR_BGR2GRAY);
    detector->detect(gray, kps, kMaxFeatures);
    extractor->compute(gray, kps, desc);
  };
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  core.command(teach_replay::TeachCommand::kStartSegment, 0.0, 0.0);
  for (int i = 0; i < kTotal; ++i) {
    odo.add(i, poses[i].x, poses[i].y, poses[i].yaw);
    if (i == kFirst) {
      core.command(teach_replay::TeachCommand::kEndSegment, odo.at(i - 1).odometer_m, 0.0);
      core.command(teach_replay::TeachCommand::kStartSegment, odo.at(i - 1).odometer_m, M_PI / 2);
    }
    extract(i, kps, desc);
    core.process(kps, desc, odo.at(i).odometer_m);
  }
  core.command(teach_replay::TeachCommand::kEndSegment, odo.latest().odometer_m, M_PI / 2);
  const auto core_chain = core.map().chain();
  ASSERT_EQ(core_chain.size(), 2u);
  for (std::size_t e = 0; e < 2; ++e) {
    const auto& a = std::get<maps::LandmarkSegment>(map.edge(chain[e]).kind).landmarks;
    const auto& b = std::get<maps::LandmarkSegment>(core.map().edge(core_chain[e]).kind).landmarks;
    ASSERT_EQ(a.size(), b.size()) << "segment " << e;
    for (std::size_t j = 0; j < a.size(); ++j) {
      EXPECT_EQ(a[j].count, b[j].count) << "segment " << e << " landmark " << j;
      EXPECT_NEAR(a[j].first_position.x_px, b[j].first_position.x_px, 1e-3);
      EXPECT_NEAR(a[j].last_distance_m, b[j].last_distance_m, 1e-9);
      if (HasFailure()) return;
    }
  }

  // WHEN saving where no directory can be created THEN the mapper reports it and keeps running.
  probe.teach_pub["/teach/command"]->publish(exabot::testing::teach_message(TC::SAVE_MAP, "/proc/no_such_dir/map"));
  EXPECT_FALSE(rig.wait_status("event", "save_failed").empty());

  // WHEN frames come faster than they are processed (a burst of 10, odometry already there)
  // THEN stale ones are skipped and the newest is processed.
  probe.teach_pub["/teach/command"]->publish(exabot::testing::teach_message(TC::START_SEGMENT));
  ASSERT_FALSE(rig.wait_status("event", "started", 3).empty());
  const std::size_t before_index = rig.status->size() - 1;
  const auto before = parse_status(*rig.status->copy()[before_index]);
  constexpr double kBurstStepM = 0.15;
  const int first = step;
  constexpr int kBurst = 10;
  const Pose end = poses.back();
  for (int k = 1; k <= kBurst; ++k) {
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(first + k), end.x, end.y + kBurstStepM * k, M_PI / 2));
  }
  // The frames are read and converted before the burst: reading one from disk took about as long
  // as the mapper takes for it, so on a fast machine a read-as-you-go burst was processed whole.
  std::vector<sensor_msgs::msg::Image> burst;
  for (int k = 1; k <= kBurst; ++k)
    burst.push_back(exabot::testing::image_message(exabot::testing::season_frame("season_00", k, 1.0), stamp(first + k)));
  for (const auto& frame : burst) probe.image_pub["/camera/image_raw"]->publish(frame);
  std::map<std::string, std::string> newest;
  ASSERT_TRUE(eventually([&] {
    const auto all = rig.status->copy();
    for (std::size_t j = before_index + 1; j < all.size(); ++j) {
      auto kv = parse_status(*all[j]);
      if (kv["event"] == "frame" && std::abs(std::stod(kv["distance_m"]) - kBurstStepM * kBurst) < 1e-6) newest = kv;
    }
    return !newest.empty();
  }, 15000ms)) << "the newest frame of the burst was not processed";
  const int processed = std::stoi(newest["frames"]) - std::stoi(before.at("frames"));
  const int skipped = std::stoi(newest["skipped"]) - std::stoi(before.at("skipped"));
  std::fprintf(stderr, "burst of %d: %d processed, %d skipped by the mapper, %d lost before it\n", kBurst, processed,
               skipped, kBurst - processed - skipped);
  EXPECT_LT(processed, kBurst) << "stale frames are not all processed";
  EXPECT_LE(processed + skipped, kBurst);
}

TEST(LandmarkMapperComponent, GivenAKeyframeMapWithClahe_ThenNearFramesAreSkippedAndEveryLandmarkIsOneSighting) {
  exabot::testing::claim_domain();
  const std::string map_dir = exabot::testing::temp_dir() + "/mapper_keyframe_map";
  std::filesystem::remove_all(map_dir);
  Rig rig("{map_path: " + map_dir + ", max_features: " + std::to_string(kMaxFeatures) +
          ", odom_wait_ms: 2000, track_landmarks: false, keyframe_spacing_m: 0.3, clahe_clip: 4}");
  ASSERT_TRUE(rig.matched());
  // Frames every 0.2 m with keyframes at least 0.3 m apart: 0, 0.4, 0.8 are kept; 0.2, 0.6 skipped.
  ASSERT_NO_FATAL_FAILURE(teach_straight_and_save(rig, 5));
  EXPECT_FALSE(rig.wait_status("event", "keyframe_skipped", 2).empty());
  const maps::TopologicalMap map = maps::load_map(map_dir);
  ASSERT_EQ(map.chain().size(), 1u);
  const auto& landmarks = std::get<maps::LandmarkSegment>(map.edge(map.chain()[0]).kind).landmarks;
  // The core on the CLAHE images of the three keyframes gives the same count.
  auto detector = features::make_detector("star");
  auto clahe = cv::createCLAHE(4.0, cv::Size(8, 8));
  std::size_t expected = 0;
  std::vector<double> keyframe_distances;
  for (int i : {0, 2, 4}) {
    cv::Mat gray, equalized;
    cv::cvtColor(exabot::testing::season_frame("season_00", i, kScale), gray, cv::COLOR_BGR2GRAY);
    clahe->apply(gray, equalized);
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    detector->detect(equalized, kps, kMaxFeatures);
    features::make_extractor("brief")->compute(equalized, kps, desc);
    expected += kps.size();
  }
  EXPECT_EQ(landmarks.size(), expected);
  std::set<double> distances;
  for (const auto& l : landmarks) {
    EXPECT_EQ(l.count, 1u);
    EXPECT_EQ(l.first_distance_m, l.last_distance_m);
    distances.insert(std::round(l.first_distance_m * 10.0) / 10.0);
  }
  EXPECT_EQ(distances, (std::set<double>{0.0, 0.4, 0.8}));
}

// The seasonal profile's two channels: BRIEF and grief_vote at the same keypoints, one map.
TEST(LandmarkMapperComponent, GivenASecondExtractor_ThenTheMapHoldsBothChannelsAtTheSameKeypoints) {
  exabot::testing::claim_domain();
  const std::string map_dir = exabot::testing::temp_dir() + "/mapper_two_channel_map";
  std::filesystem::remove_all(map_dir);
  Rig rig("{map_path: " + map_dir + ", max_features: " + std::to_string(kMaxFeatures) +
          ", odom_wait_ms: 2000, track_landmarks: false, extractor2: grief_vote}");
  ASSERT_TRUE(rig.matched());
  ASSERT_NO_FATAL_FAILURE(teach_straight_and_save(rig, 2));
  const maps::TopologicalMap map = maps::load_map(map_dir);
  EXPECT_EQ(map.descriptor_types(), (std::vector<std::string>{"star_brief32", "star_grief_vote32"}));
  const auto& segment = std::get<maps::LandmarkSegment>(map.edge(map.chain()[0]).kind);
  ASSERT_EQ(segment.extra_channels.size(), 1u);
  const auto& brief = segment.landmarks;
  const auto& grief = segment.extra_channels[0];
  ASSERT_EQ(brief.size(), grief.size()) << "one detection, both descriptors";
  ASSERT_GT(brief.size(), 100u);
  int differ = 0;
  for (std::size_t i = 0; i < brief.size(); ++i) {
    EXPECT_EQ(brief[i].first_position, grief[i].first_position);
    differ += brief[i].descriptor != grief[i].descriptor ? 1 : 0;
  }
  EXPECT_GT(differ, static_cast<int>(brief.size()) / 2) << "two pair sets";
}

TEST(LandmarkMapperComponent, GivenInvalidParameters_ThenLoadingNamesTheParameter) {
  exabot::testing::claim_domain();
  for (const std::string params : {"{extractor: usurf}", "{max_features: 0}", "{ratio: 1.5}", "{detector: nope}",
                                   "{keyframe_spacing_m: -0.1}", "{clahe_clip: -1}", "{clahe_tiles: 0}",
                                   "{extractor2: usurf}", "{extractor2: brief}", "{min_count_to_keep: 0}"}) {
    EXPECT_TRUE(exabot::testing::refuses_parameter(kMapper, params));  // naming its key, never a re-parsed what()
  }
}
