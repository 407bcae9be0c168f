// The shipped seasonal profile (params/profiles/seasonal.yaml) through the real shells over DDS:
// landmark_mapper teaches season_00 with the profile's parameters (two channels, CLAHE,
// keyframe map), landmark_navigator replays that map with the profile's parameters on season_01
// frames shifted sideways by a known amount, and its mode follows the known offset. Both
// components get the profile the way a user's composition does (`profiles: [seasonal]`, resolved
// from the source tree's params/ folder), so what runs here is the shipped file itself.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/test_domain.hpp"
#include "exabot/maps/map_storage.hpp"
#include "season_truth.hpp"
#include "test_frames.hpp"
#include "../../executor/test_support.hpp"

using namespace exabot;
using namespace std::chrono_literals;
using exabot::testing::eventually;
namespace fs = std::filesystem;
namespace TC = exabot_msgs::msg::TeachCommand_Constants;

namespace {

const std::string kMapperLib = EXABOT_MAPPER_LIB;
const std::string kNavigatorLib = EXABOT_NAVIGATOR_LIB;
const std::string kParamsDir = std::string(EXABOT_SOURCE_DIR) + "/params";
const std::string kProfileFile = kParamsDir + "/profiles/seasonal.yaml";

// Full 1024 x 384 frames: the resolution the profile was validated at. No parameter of the
// profile is overridden (max_features and keyframe_spacing_m run as shipped).
// The stretch of season_pair used: frames kFirst.. of both seasons. Chosen where the profile's
// core result is good unshifted (exabot_replay_eval per_frame errors 1-25 px for frames 13..26;
// frames 3 and 7 are 44 and 116 px off in the core too), so that this test measures the shells
// and the known shift, not the data set's hard frames.
constexpr int kFirst = 13;
constexpr int kFrames = 11;  // taught; the replay uses the first kFrames-1 (the last ends the segment)
// Odometry per frame: a hair over the profile's keyframe spacing (0.2 m) so that rounding of the
// odometer never skips a keyframe; with the profile's visibility margin (0.1 m) exactly one
// keyframe is active at each taught distance (checked below against the profile).
constexpr double kStepM = 0.21;
// The replayed season_01 frames are shifted right by this (content moves +x): the true mode is
// -(dx + kShiftPx), dx the season_01 displacement of the data set.
constexpr double kShiftPx = 60.0;
constexpr double kTolerancePx = 35.0;  // the within_35px criterion (full-size px)

int64_t stamp(int step) { return int64_t{1000000000} + int64_t{50000000} * step; }

// A composition of one component of `library`/`cls` that includes the seasonal profile by name,
// as params/teach.yaml or params/replay.yaml would; `params_yaml` are the composition's own
// parameters (they win over the profile's, as in any composition).
CompositionSpec seasonal_composition(const std::string& name, const std::string& library, const std::string& cls,
                                     const std::string& params_yaml, const std::string& remaps_yaml) {
  return parse_composition("threads: 2\ntransport: camera\nprofiles: [seasonal]\ncomponents:\n  - name: " + name +
                               "\n    plugin: {library: " + library + ", class: " + cls + "}\n    parameters: " +
                               params_yaml + "\n    remappings: " + remaps_yaml + "\n",
                           kParamsDir + "/" + name + "_seasonal_test.yaml", kParamsDir);
}

// The profile's section for `component`, read from the shipped file.
YAML::Node profile_section(const std::string& component) { return YAML::LoadFile(kProfileFile)[component]; }

// GIVEN-check: the composition applied the shipped profile, and every parameter of the
// profile's section that the composition does not set itself reaches the component as given.
void expect_profile_applied(const CompositionSpec& spec, const std::string& component) {
  ASSERT_EQ(spec.profiles, std::vector<std::string>{kProfileFile});
  ASSERT_EQ(spec.components.size(), 1u);
  const YAML::Node section = profile_section(component);
  ASSERT_TRUE(section.IsMap() && section.size() > 0) << "no section '" << component << "' in " << kProfileFile;
  for (auto it = section.begin(); it != section.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    const YAML::Node value = spec.components[0].parameters[key];
    ASSERT_TRUE(value.IsDefined()) << component << "." << key;
    EXPECT_EQ(value.as<std::string>(), it->second.as<std::string>()) << component << "." << key;
  }
}

// The channel count of the status is not in LandmarkNavStatus: |T| is counted here per channel
// from the saved map (landmarks with f - margin <= d <= g + margin, as the replayer does).
std::size_t active(const std::vector<maps::Landmark>& landmarks, double distance_m, double margin_m) {
  std::size_t n = 0;
  for (const auto& l : landmarks) {
    n += (l.first_distance_m - margin_m <= distance_m && distance_m <= l.last_distance_m + margin_m) ? 1 : 0;
  }
  return n;
}

// The component under test and a DDS probe in an executor of its own, both started; `ready()`
// once every probe publisher has a subscriber and every recorded topic a publisher.
struct Rig {
  Executor component, probe_ex;
  exabot::testing::DdsProbe* probe = nullptr;
  Rig(const CompositionSpec& spec, const std::string& probe_params)
      : component(spec),
        probe_ex(exabot::testing::one_component("probe", "builtin", "exabot::testing::DdsProbe", probe_params)) {
    component.start();
    probe_ex.start();
    probe = &exabot::testing::probe_of(probe_ex);
  }
  bool ready() {
    const bool matched = eventually([&] {
      for (const auto& [topic, pub] : probe->image_pub) if (pub->subscription_count() == 0) return false;
      for (const auto& [topic, pub] : probe->odom_pub) if (pub->subscription_count() == 0) return false;
      for (const auto& [topic, pub] : probe->teach_pub) if (pub->subscription_count() == 0) return false;
      for (const auto& [topic, count] : probe->publishers_of) if (count() == 0) return false;
      return true;
    }, 10000ms);
    // Reader-side matching is seen first; the component's writers learn of the probe's readers
    // a little later (discovery is per direction), and volatile samples sent before are lost.
    std::this_thread::sleep_for(300ms);
    return matched;
  }
  ~Rig() {
    probe_ex.shutdown();
    component.shutdown();
  }
};

// Teaches season_00 frames kFirst..kFirst+kFrames-1 along +x with the real landmark_mapper and
// the seasonal profile, saved to `map_dir`.
void teach_seasonal_map(const std::string& map_dir) {
  fs::remove_all(map_dir);
  const CompositionSpec spec = seasonal_composition(
      "landmark_mapper", kMapperLib, "exabot::landmark_mapper::LandmarkMapper",
      "{map_path: " + map_dir + ", odom_wait_ms: 2000}", "{image_raw: /camera/image_raw, odom: /odom}");
  ASSERT_NO_FATAL_FAILURE(expect_profile_applied(spec, "landmark_mapper"));
  Rig rig(spec,
          "{image_pub: [/camera/image_raw], odom_pub: [/odom], teach_pub: [/teach/command], "
          "teach_status_sub: [/landmark_mapper/status]}");
  ASSERT_TRUE(rig.ready());
  auto& probe = *rig.probe;
  auto& status = probe.teach_status["/landmark_mapper/status"];
  auto seen = [&](const std::function<bool(const exabot_msgs::msg::LandmarkTeachStatus&)>& pred) {
    return eventually([&] {
      for (const auto& m : status.copy()) if (pred(*m)) return true;
      return false;
    }, 15000ms);
  };
  int step = 0;
  probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step++), 0.0, 0.0, 0.0));
  probe.teach_pub["/teach/command"]->publish(exabot::testing::teach_message(TC::START_SEGMENT));
  ASSERT_TRUE(seen([](const auto& m) { return m.event() == "started"; }));
  for (int i = 0; i < kFrames; ++i) {
    const cv::Mat frame = exabot::testing::season_frame("season_00", kFirst + i, 1.0);
    ASSERT_FALSE(frame.empty());
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step), kStepM * i, 0.0, 0.0));
    probe.image_pub["/camera/image_raw"]->publish(exabot::testing::image_message(frame, stamp(step)));
    ++step;
    ASSERT_TRUE(seen([&](const auto& m) { return m.frames_processed() == static_cast<uint64_t>(i + 1); }))
        << "frame " << i << " not processed";
  }
  probe.teach_pub["/teach/command"]->publish(exabot::testing::teach_message(TC::END_SEGMENT));
  ASSERT_TRUE(seen([](const auto& m) { return m.event() == "ended"; }));
  probe.teach_pub["/teach/command"]->publish(exabot::testing::teach_message(TC::SAVE_MAP));
  ASSERT_TRUE(seen([](const auto& m) { return m.event() == "saved"; }));
  for (const auto& m : status.copy()) {
    EXPECT_NE(m->event(), "keyframe_skipped") << "every frame is kStepM > keyframe_spacing_m after the last";
  }
}

}  // namespace

TEST(LandmarkNavigatorSeasonal, GivenAMapTaughtWithTheSeasonalProfile_WhenReplayingTheOtherSeasonShifted_ThenTheModeIsTheKnownOffsetAndBothChannelsVote) {
  exabot::testing::claim_domain();
  const YAML::Node nav_profile = profile_section("landmark_navigator");
  const double margin_m = nav_profile["visibility_margin_m"].as<double>();
  const double spacing_m = profile_section("landmark_mapper")["keyframe_spacing_m"].as<double>();
  ASSERT_GT(kStepM, spacing_m) << "every taught frame a keyframe";
  ASSERT_GT(kStepM, 2.0 * margin_m) << "one keyframe active at each taught distance";

  // GIVEN a map taught by the real mapper with the profile: two channels, a keyframe map
  const std::string map_dir = exabot::testing::temp_dir() + "/seasonal_map";
  ASSERT_NO_FATAL_FAILURE(teach_seasonal_map(map_dir));
  const maps::TopologicalMap map = maps::load_map(map_dir);
  const std::string extractor2 = profile_section("landmark_mapper")["extractor2"].as<std::string>();
  ASSERT_EQ(map.descriptor_types().size(), 2u);
  EXPECT_NE(map.descriptor_types()[1].find(extractor2), std::string::npos) << map.descriptor_types()[1];
  ASSERT_EQ(map.chain().size(), 1u);
  const auto& segment = std::get<maps::LandmarkSegment>(map.edge(map.chain()[0]).kind);
  ASSERT_EQ(segment.extra_channels.size(), 1u);
  EXPECT_EQ(segment.landmarks.size(), segment.extra_channels[0].size()) << "both descriptors at the same keypoints";
  EXPECT_GT(segment.landmarks.size(), static_cast<std::size_t>(kFrames) * 500u) << "thousands of features per keyframe";
  for (const auto& l : segment.landmarks) ASSERT_EQ(l.count, 1u) << "a keyframe map: every landmark one sighting";
  int channel_files = 0;  // the second channel's file, beside the first's
  for (const auto& entry : fs::directory_iterator(map_dir)) {
    const std::string name = entry.path().filename().string();
    channel_files += name.find("_c1.") != std::string::npos && entry.path().extension() == ".lmk" ? 1 : 0;
  }
  EXPECT_EQ(channel_files, 1) << "one segment, one second-channel file in " << map_dir;

  // WHEN the real navigator replays it with the profile on season_01, shifted by kShiftPx
  const CompositionSpec spec = seasonal_composition(
      "landmark_navigator", kNavigatorLib, "exabot::landmark_navigator::LandmarkNavigator",
      "{map_path: " + map_dir + ", odom_wait_ms: 2000}",
      "{image_raw: /camera/image_raw, odom: /odom, cmd_vel: /landmark_navigator/cmd_vel}");
  ASSERT_NO_FATAL_FAILURE(expect_profile_applied(spec, "landmark_navigator"));
  auto rig = std::make_unique<Rig>(
      spec, "{image_pub: [/camera/image_raw], odom_pub: [/odom], nav_status_sub: [/landmark_navigator/status]}");
  ASSERT_TRUE(rig->ready());
  auto& probe = *rig->probe;
  auto& status = probe.nav_status["/landmark_navigator/status"];
  int step = 0;
  probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step++), 0.0, 0.0, 0.0));  // at the azimuth
  const std::vector<double> dx = exabot::testing::season_01_dx();
  ASSERT_GE(dx.size(), static_cast<std::size_t>(kFirst + kFrames));
  int within = 0;
  std::vector<float> processing_ms;
  for (int i = 0; i < kFrames - 1; ++i) {
    const double d = kStepM * i;
    const int64_t t = stamp(step++);
    cv::Mat frame = exabot::testing::season_frame("season_01", kFirst + i, 1.0);
    ASSERT_FALSE(frame.empty());
    const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, kShiftPx, 0, 1, 0);
    cv::warpAffine(frame, frame, m, frame.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(t, d, 0.0, 0.0));
    probe.image_pub["/camera/image_raw"]->publish(exabot::testing::image_message(frame, t));
    std::shared_ptr<const exabot_msgs::msg::LandmarkNavStatus> s;
    ASSERT_TRUE(eventually([&] {
      for (const auto& x : status.copy()) if (Time::from_msg(x->header().stamp()).ns == t) s = x;
      return s != nullptr;
    }, 15000ms)) << "no status for frame " << i;
    // THEN the status is of a followed frame at the taught distance...
    EXPECT_EQ(s->state(), "following") << "frame " << i;
    EXPECT_NEAR(s->distance_m(), d, 1e-5);
    // ... both channels' landmarks are active (|T| = the two channels' counts at d) and the
    // second channel votes: more votes than the first channel has landmarks.
    const std::size_t brief = active(segment.landmarks, d, margin_m);
    const std::size_t second = active(segment.extra_channels[0], d, margin_m);
    ASSERT_GT(brief, 0u);
    EXPECT_EQ(s->landmarks_expected(), brief + second) << "frame " << i;
    EXPECT_EQ(s->landmarks_processed(), s->landmarks_expected()) << "no deadline";
    EXPECT_GT(s->matches(), brief) << "frame " << i << ": channel 2 votes too";
    // ... and the mode is the known offset: season_01's displacement plus the shift.
    const double truth_px = -(dx[static_cast<std::size_t>(kFirst + i)] + kShiftPx);
    const bool ok = s->confidence() > 0.0F && std::abs(s->mode_px() - truth_px) < kTolerancePx;
    within += ok ? 1 : 0;
    processing_ms.push_back(s->processing_ms());
    std::fprintf(stderr,
                 "season_01 frame %d: mode %+.1f px, truth %+.1f px, confidence %.2f, |T| %u (%zu + %zu), "
                 "matches %u, %.1f ms%s\n",
                 kFirst + i, s->mode_px(), truth_px, s->confidence(), s->landmarks_expected(), brief, second,
                 s->matches(), s->processing_ms(), ok ? "" : "  (off)");
  }
  // All of them are within 25 px in the core unshifted; allow one miss for the shift's border.
  EXPECT_GE(within, kFrames - 2) << "frames within " << kTolerancePx << " px of the known offset";
  std::sort(processing_ms.begin(), processing_ms.end());
  std::fprintf(stderr, "seasonal replay: %d of %d within %.0f px; processing median %.1f ms, max %.1f ms\n", within,
               kFrames - 1, kTolerancePx, processing_ms[processing_ms.size() / 2], processing_ms.back());
  rig.reset();

  // AND a navigator with the profile but one channel refuses the two-channel map, naming both.
  const CompositionSpec one = seasonal_composition(
      "landmark_navigator", kNavigatorLib, "exabot::landmark_navigator::LandmarkNavigator",
      "{map_path: " + map_dir + ", extractor2: none}", "{}");
  Executor ex(one);
  try {
    ex.start();
    ADD_FAILURE() << "a one-channel navigator accepted the two-channel map";
  } catch (const ComponentError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("has descriptors " + map.descriptor_types()[0] + "+" + map.descriptor_types()[1]),
              std::string::npos) << what;
    EXPECT_NE(what.find("give " + map.descriptor_types()[0]), std::string::npos) << what;
  }
}
