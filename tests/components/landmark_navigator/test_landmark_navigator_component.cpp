// landmark_navigator over DDS: a map taught (by the core) on season_00, replayed with
// season_01 frames at the same odometric distances: the turn to the azimuth by odometry, then
// per frame a status with the histogram and mode equal to the core's, cmd_vel = c * mode, the
// Fig. 5.2 debug image, the frame deadline, and start-up errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <numeric>

#include "exabot/testkit/harness.hpp"
#include "exabot/features/features.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/teach_replay/navigator.hpp"
#include "exabot/teach_replay/odometry_history.hpp"
#include "exabot/teach_replay/teacher.hpp"
#include "season_truth.hpp"
#include "test_frames.hpp"
#include "../../executor/test_support.hpp"

using namespace exabot;
using namespace std::chrono_literals;
using exabot::testing::eventually;

namespace {

const std::string kLib = EXABOT_NAVIGATOR_LIB;
constexpr double kScale = 1.0;  // full 1024 x 384 frames
constexpr int kMaxFeatures = 1000;
constexpr double kStepM = 0.2;
constexpr int kFrames = 16;
constexpr double kAzimuth = 0.5;  // rad: the taught segment's heading
constexpr double kGain = 0.002;   // c, rad/s per px (default)

struct Extractor {
  std::unique_ptr<features::Detector> detector = features::make_detector("star");
  std::unique_ptr<features::Extractor> extractor = features::make_extractor("brief");
  void operator()(const cv::Mat& bgr, std::vector<cv::KeyPoint>& kps, cv::Mat& desc) {
    cv::Mat gray;
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    detector->detect(gray, kps, kMaxFeatures);
    extractor->compute(gray, kps, desc);
  }
};

// The map of season_00 frames 0..kFrames-1 at kStepM per frame, heading kAzimuth; built once.
const std::string& taught_map() {
  static const std::string dir = [] {
    const std::string d = exabot::testing::temp_dir() + "/navigator_map";
    Extractor extract;
    teach_replay::Mapper mapper;
    mapper.command(teach_replay::TeachCommand::kStartSegment, 0.0, kAzimuth);
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    for (int i = 0; i < kFrames; ++i) {
      extract(exabot::testing::season_frame("season_00", i, kScale), kps, desc);
      mapper.process(kps, desc, kStepM * i);
    }
    mapper.command(teach_replay::TeachCommand::kEndSegment, kStepM * (kFrames - 1), kAzimuth);
    maps::save_map(mapper.map(), d);
    return d;
  }();
  return dir;
}

// The navigator in the test kit's harness (its own executor; the probe plays camera, odometry
// and the commands over DDS, and records status, cmd_vel and the debug image).
const exabot::testing::ComponentUnderTest kNavigator{.name = "landmark_navigator", .library = kLib,
                                                     .cls = "exabot::landmark_navigator::LandmarkNavigator"};

struct Rig {
  exabot::testing::Harness harness;
  exabot::testing::DdsProbe* probe = nullptr;
  exabot::testing::Recorded<exabot_msgs::msg::LandmarkNavStatus>* status = nullptr;
  exabot::testing::Recorded<geometry_msgs::msg::Twist>* cmd = nullptr;

  // extra_remaps: further remappings of the navigator, e.g. its command topic as in the hybrid
  // compositions ("/teach/command: /mission/navigator_command"); the probe publishes both.
  explicit Rig(const std::string& params, const std::string& extra_remaps = "")
      : harness(navigator(params, extra_remaps),
                "{image_pub: [/camera/image_raw], odom_pub: [/odom], twist_sub: [/landmark_navigator/cmd_vel], "
                "teach_pub: [/teach/command, /mission/navigator_command], "
                "nav_status_sub: [/landmark_navigator/status], image_sub: [/landmark_navigator/debug_image]}"),
        probe(&harness.probe()),
        status(&probe->nav_status["/landmark_navigator/status"]),
        cmd(&probe->twists["/landmark_navigator/cmd_vel"]) {}
  static exabot::testing::ComponentUnderTest navigator(const std::string& params, const std::string& extra_remaps) {
    auto c = kNavigator;
    c.parameters = params;
    c.remappings = "{image_raw: /camera/image_raw, odom: /odom, cmd_vel: /landmark_navigator/cmd_vel" +
                   (extra_remaps.empty() ? std::string() : ", " + extra_remaps) + "}";
    return c;
  }
  // Only one of the two command topics is the navigator's: the others matched, then a settle.
  bool matched() {
    return harness.wait_matched({"/camera/image_raw", "/odom", "/landmark_navigator/status",
                                 "/landmark_navigator/cmd_vel", "/landmark_navigator/debug_image"});
  }
  // How many statuses so far had state `state`.
  std::size_t count_state(const std::string& state) {
    std::size_t n = 0;
    for (const auto& s : status->copy()) n += s->state() == state ? 1 : 0;
    return n;
  }
  std::shared_ptr<const exabot_msgs::msg::LandmarkNavStatus> status_of(int64_t stamp_ns) {
    std::shared_ptr<const exabot_msgs::msg::LandmarkNavStatus> found;
    eventually([&] {
      for (const auto& s : status->copy()) {
        if (Time::from_msg(s->header().stamp()).ns == stamp_ns) found = s;
      }
      return found != nullptr;
    }, 15000ms);
    return found;
  }
};

int64_t stamp(int step) { return int64_t{1000000000} + int64_t{50000000} * step; }

}  // namespace

TEST(LandmarkNavigatorComponent, GivenATaughtMap_WhenReplayingSeason01_ThenItTurnsByOdometryAndSteersWithCTimesTheMode) {
  exabot::testing::claim_domain();
  Rig rig("{map_path: " + taught_map() + ", max_features: " + std::to_string(kMaxFeatures) + ", odom_wait_ms: 2000}");
  ASSERT_TRUE(rig.matched());
  auto& probe = *rig.probe;
  int step = 0;

  // WHEN the robot stands at yaw 0 and turns towards the taught azimuth (0.5 rad)
  // THEN each /odom gives omega = clamp(1.5 x error, 0.6) and no forward speed, until the
  // heading is within the tolerance; then it drives forward without turning.
  const std::vector<double> yaws{0.0, 0.1, 0.2, 0.3, 0.4, 0.46, 0.49};
  for (double yaw : yaws) {
    const std::size_t before = rig.cmd->size();
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step++), 0.0, 0.0, yaw));
    ASSERT_TRUE(eventually([&] { return rig.cmd->size() > before; }, 5000ms)) << "no cmd_vel for yaw " << yaw;
    const auto t = rig.cmd->last();
    const double error = kAzimuth - yaw;
    if (error > 0.03) {
      EXPECT_NEAR(t->angular().z(), std::min(1.5 * error, 0.6), 1e-6) << "yaw " << yaw;
      EXPECT_EQ(t->linear().x(), 0.0) << "turning in place";
    } else {
      EXPECT_EQ(t->angular().z(), 0.0) << "turn done at yaw " << yaw;
      EXPECT_NEAR(t->linear().x(), 0.2, 1e-9);
    }
  }
  ASSERT_TRUE(eventually([&] {
    for (const auto& s : rig.status->copy()) if (s->state() == "following") return true;
    return false;
  }, 5000ms));

  // WHEN season_01 frames arrive at the taught distances along the azimuth
  teach_replay::OdometryHistory odo;
  odo.add(stamp(step - 1), 0.0, 0.0, 0.49);
  teach_replay::NavigatorConfig core_config;
  teach_replay::SegmentReplayer core(core_config.replay);
  core.set_segment(teach_replay::landmark_segments(maps::load_map(taught_map())).front());
  Extractor extract;
  const std::vector<double> dx = exabot::testing::season_01_dx();
  int close_to_truth = 0, valid = 0;
  uint32_t total_votes = 0;
  std::vector<float> processing_ms;
  for (int i = 0; i < kFrames - 1; ++i) {
    const double d = kStepM * i;
    const int64_t t = stamp(step++);
    const cv::Mat frame = exabot::testing::season_frame("season_01", i, kScale);
    ASSERT_FALSE(frame.empty());
    probe.odom_pub["/odom"]->publish(
        exabot::testing::odom_message(t, d * std::cos(kAzimuth), d * std::sin(kAzimuth), kAzimuth));
    odo.add(t, d * std::cos(kAzimuth), d * std::sin(kAzimuth), kAzimuth);
    probe.image_pub["/camera/image_raw"]->publish(exabot::testing::image_message(frame, t));
    const auto s = rig.status_of(t);
    ASSERT_NE(s, nullptr) << "no status for frame " << i;
    // THEN the status is the core's result for this frame and distance
    EXPECT_EQ(s->state(), "following");
    EXPECT_EQ(s->segment_count(), 1u);
    EXPECT_NEAR(s->distance_m(), d, 1e-5);
    EXPECT_NEAR(s->segment_length_m(), kStepM * (kFrames - 1), 1e-5);
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    extract(frame, kps, desc);
    const teach_replay::ReplayResult r = core.process(kps, desc, odo.at(t).odometer_m);
    ASSERT_EQ(s->histogram().size(), 31u);
    const std::vector<uint32_t> bins(core.histogram().bins().begin(), core.histogram().bins().end());
    EXPECT_EQ(s->histogram(), bins) << "frame " << i;
    EXPECT_EQ(s->landmarks_expected(), static_cast<uint32_t>(r.active_landmarks));
    EXPECT_EQ(s->landmarks_processed(), s->landmarks_expected()) << "no deadline: every active landmark";
    EXPECT_EQ(s->matches(), static_cast<uint32_t>(r.matched_landmarks));
    // Every vote is an accepted match (differences beyond +-310 px fall outside the bins).
    const uint32_t votes = std::accumulate(s->histogram().begin(), s->histogram().end(), 0u);
    EXPECT_LE(votes, s->matches()) << "frame " << i;
    total_votes += votes;
    processing_ms.push_back(s->processing_ms());
    EXPECT_EQ(s->mode_px(), r.mode.valid ? r.mode.mode_px : 0.0F);
    EXPECT_FLOAT_EQ(s->confidence(), r.mode.valid ? r.mode.confidence : 0.0F);
    // ... omega = c * mode (clamped), published on cmd_vel with the forward speed
    const double expected_omega = r.mode.valid ? std::clamp(kGain * r.mode.mode_px, -0.6, 0.6) : 0.0;
    EXPECT_NEAR(s->angular_cmd(), expected_omega, 1e-6);
    // (cmd_vel and the status are different topics: their arrival order is not guaranteed)
    EXPECT_TRUE(eventually([&] { return std::abs(rig.cmd->last()->angular().z() - expected_omega) < 1e-6; }, 10000ms))
        << "frame " << i << ": cmd_vel " << rig.cmd->last()->angular().z() << " vs c x mode " << expected_omega;
    const auto c = rig.cmd->last();
    EXPECT_NEAR(c->linear().x(), 0.2, 1e-9);
    if (r.mode.valid) {
      ++valid;
      // season_01 frame i shows season_00's scene shifted by dx: the map's landmarks lie at
      // -dx relative to the current ones (mode = p_x - u_x), and omega has the mode's sign.
      const double truth = -dx[static_cast<std::size_t>(i)] * kScale;
      if (std::abs(r.mode.mode_px - truth) < 35.0 * kScale) {
        ++close_to_truth;
        if (std::abs(truth) > 30.0) {
          EXPECT_EQ(std::signbit(c->angular().z()), std::signbit(truth)) << "frame " << i;
        }
      }
    }
  }
  EXPECT_GE(valid, kFrames / 2);
  EXPECT_GT(total_votes, static_cast<uint32_t>(10 * kFrames));
  std::sort(processing_ms.begin(), processing_ms.end());
  std::fprintf(stderr,
               "replay: %d of %d frames with a mode, %d within 35 px (full-size) of the true shift, %u votes, "
               "processing (extraction + matching) median %.1f ms, max %.1f ms\n",
               valid, kFrames - 1, close_to_truth, total_votes, processing_ms[processing_ms.size() / 2],
               processing_ms.back());

  // WHEN the odometer passes the segment length THEN the replay is done and the robot stops.
  const double end_m = kStepM * kFrames;
  probe.odom_pub["/odom"]->publish(
      exabot::testing::odom_message(stamp(step++), end_m * std::cos(kAzimuth), end_m * std::sin(kAzimuth), kAzimuth));
  EXPECT_TRUE(eventually([&] {
    for (const auto& st : rig.status->copy()) if (st->state() == "done") return true;
    return false;
  }, 5000ms));
  EXPECT_TRUE(eventually([&] { auto c = rig.cmd->last(); return c->linear().x() == 0.0 && c->angular().z() == 0.0; }));
  EXPECT_GE(close_to_truth, valid / 4) << "the mode follows the true shift in a fair share of frames";

  // AND a debug image (frame + histogram strip) was published while the probe subscribed
  ASSERT_GT(probe.images["/landmark_navigator/debug_image"].size(), 0u);
  const auto dbg = probe.images["/landmark_navigator/debug_image"].last();
  EXPECT_EQ(dbg->encoding(), "bgr8");
  EXPECT_EQ(dbg->width(), static_cast<uint32_t>(1024 * kScale));
  EXPECT_EQ(dbg->height(), static_cast<uint32_t>(384 * kScale) + 120u);
}

TEST(LandmarkNavigatorComponent, GivenTheTaughtFramesShiftedSideways_ThenOmegaTurnsBackTowardsTheTaughtView) {
  exabot::testing::claim_domain();
  Rig rig("{map_path: " + taught_map() + ", max_features: " + std::to_string(kMaxFeatures) + ", odom_wait_ms: 2000}");
  ASSERT_TRUE(rig.matched());
  auto& probe = *rig.probe;
  int step = 0;
  probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step++), 0.0, 0.0, kAzimuth));
  // The scene moving right in the image (+shift) means the robot has turned left of the taught
  // heading: mode = p_x - u_x = -shift and omega = c x mode < 0 (clockwise, back to the right).
  int i = 2;
  for (double shift_px : {60.0, -60.0, 100.0}) {
    const double d = kStepM * i;
    const int64_t t = stamp(step++);
    cv::Mat frame = exabot::testing::season_frame("season_00", i, kScale);
    const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, shift_px, 0, 1, 0);
    cv::warpAffine(frame, frame, m, frame.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(t, d * std::cos(kAzimuth), d * std::sin(kAzimuth), kAzimuth));
    probe.image_pub["/camera/image_raw"]->publish(exabot::testing::image_message(frame, t));
    const auto s = rig.status_of(t);
    ASSERT_NE(s, nullptr);
    EXPECT_NEAR(s->mode_px(), -shift_px, 5.0) << "shift " << shift_px;
    EXPECT_NEAR(s->angular_cmd(), kGain * s->mode_px(), 1e-6);
    EXPECT_EQ(std::signbit(s->angular_cmd()), shift_px > 0) << "shift " << shift_px;
    EXPECT_GT(s->confidence(), 0.3F) << "a clear peak for an exact shifted copy";
    ++i;
  }
}

TEST(LandmarkNavigatorComponent, GivenATinyFrameDeadline_ThenLandmarksAreCutShortButAModeIsStillGiven) {
  exabot::testing::claim_domain();
  Rig rig("{map_path: " + taught_map() + ", max_features: " + std::to_string(kMaxFeatures) +
          ", odom_wait_ms: 2000, frame_deadline_ms: 0.001}");
  ASSERT_TRUE(rig.matched());
  auto& probe = *rig.probe;
  int step = 0;
  probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step++), 0.0, 0.0, kAzimuth));
  int cut = 0, with_mode = 0;
  for (int i = 1; i <= 3; ++i) {
    const double d = kStepM * i;
    const int64_t t = stamp(step++);
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(t, d * std::cos(kAzimuth), d * std::sin(kAzimuth), kAzimuth));
    probe.image_pub["/camera/image_raw"]->publish(
        exabot::testing::image_message(exabot::testing::season_frame("season_01", i, kScale), t));
    const auto s = rig.status_of(t);
    ASSERT_NE(s, nullptr);
    ASSERT_EQ(s->state(), "following");
    EXPECT_GE(s->landmarks_processed(), 1u) << "the first block always runs";
    if (s->landmarks_processed() < s->landmarks_expected()) ++cut;
    if (s->confidence() > 0.0F) ++with_mode;
  }
  EXPECT_EQ(cut, 3) << "extraction alone exceeds 1 us: every frame is cut short";
  EXPECT_GE(with_mode, 1) << "the highest-k landmarks still vote";
}

TEST(LandmarkNavigatorComponent, GivenNoUsableMap_ThenStartFailsNamingTheReason) {
  exabot::testing::claim_domain();
  {
    Executor ex(exabot::testing::one_component("landmark_navigator", kLib, "exabot::landmark_navigator::LandmarkNavigator",
                                               "{map_path: " + exabot::testing::temp_dir() + "/no_such_map}"));
    EXPECT_THROW(ex.start(), ComponentError);
  }
  {
    Executor ex(exabot::testing::one_component("landmark_navigator", kLib, "exabot::landmark_navigator::LandmarkNavigator", "{}"));
    EXPECT_THROW(ex.start(), ParameterError) << "autostart without map_path";
  }
  {
    // A one-channel (BRIEF) map replayed with two channels: refused, naming both.
    Executor ex(exabot::testing::one_component("landmark_navigator", kLib, "exabot::landmark_navigator::LandmarkNavigator",
                                               "{map_path: " + taught_map() + ", extractor2: grief_vote}"));
    try {
      ex.start();
      ADD_FAILURE() << "a map of other descriptors was accepted";
    } catch (const ComponentError& e) {
      EXPECT_NE(std::string(e.what()).find("star_brief32+star_grief_vote32"), std::string::npos) << e.what();
    }
  }
  for (const std::string params : {"{histogram_bins: 2}", "{vote_weight: soft}", "{vote_weight: distance}",
                                   "{weight_exponent: 0}", "{extractor2: usurf}",
                                   "{visibility_margin_m: -1}", "{clahe_clip: 200}", "{histogram_bins: 30}",
                                   "{frame_budget_ms: -1}", "{vertical_bins: 4}", "{extractor2: brief}",
                                   // the drive's rule (a table check): 1.5/s x 0.03 rad is below 0.22 rad/s
                                   "{turn_gain_per_s: 1.5, min_turn_speed_radps: 0.22}"}) {
    EXPECT_TRUE(exabot::testing::refuses_parameter(kNavigator, params));  // naming its key, never a re-parsed what()
  }
}

// The hybrid mission's use (its /mission/navigator_command remapped onto the navigator's
// /teach/command): a map of landmark edges 0 and 2 with a path edge 1 between them; START_REPLAY
// of edge 2 only, with an azimuth offset, turns to edge 2's azimuth + offset and follows it as the
// only segment; a path edge or edges that are not connected are refused with state "failed".
TEST(LandmarkNavigatorComponent, GivenAHybridMap_WhenStartReplayNamesTheSecondLandmarkEdgeAndAnOffset_ThenItTurnsToTheShiftedAzimuth) {
  exabot::testing::claim_domain();
  // GIVEN start -(0: landmark, 0.5 rad)-> a -(1: path, 3 m)-> b -(2: landmark, -0.3 rad)-> c,
  // both landmark edges the season_00 segment taught above.
  const maps::TopologicalMap taught = maps::load_map(taught_map());
  maps::TopologicalMap map(taught.descriptor_type());
  const maps::NodeId start = map.add_node("start"), a = map.add_node("a"), b = map.add_node("b"), c = map.add_node("c");
  maps::LandmarkSegment first = teach_replay::landmark_segments(taught).front();
  maps::LandmarkSegment second = first;
  second.azimuth_rad = -0.3;
  maps::PathFollowingEdge path;
  path.length_m = 3.0;
  const maps::EdgeId e0 = map.add_edge(start, a, first), e1 = map.add_edge(a, b, path), e2 = map.add_edge(b, c, second);
  const std::string dir = exabot::testing::temp_dir() + "/navigator_hybrid_map";
  maps::save_map(map, dir);
  constexpr double kOffset = 0.4;  // rad: -0.3 + 0.4 = 0.1 rad to turn to
  constexpr double kShifted = 0.1;

  Rig rig("{autostart: false, max_features: " + std::to_string(kMaxFeatures) + ", odom_wait_ms: 2000}",
          "/teach/command: /mission/navigator_command");
  ASSERT_TRUE(rig.matched());
  auto& probe = *rig.probe;
  auto start_replay = [&](std::vector<uint32_t> ids, float offset) {
    exabot_msgs::msg::TeachCommand cmd;
    cmd.command(exabot_msgs::msg::TeachCommand_Constants::START_REPLAY);
    cmd.argument(dir);
    cmd.edge_ids(std::move(ids));
    cmd.azimuth_offset_rad(offset);
    probe.teach_pub["/mission/navigator_command"]->publish(std::move(cmd));
  };
  // A refused START_REPLAY gives one more status with state "failed".
  auto refused = [&](std::vector<uint32_t> ids, float offset) {
    const std::size_t before = rig.count_state("failed");
    start_replay(std::move(ids), offset);
    return eventually([&] { return rig.count_state("failed") > before; }, 10000ms);
  };
  // WHEN START_REPLAY names the path edge, or landmark edges with the path edge between them,
  // or gives a non-finite offset THEN each is refused (error log, state "failed").
  EXPECT_TRUE(refused({e1}, 0.0F)) << "a path edge";
  EXPECT_TRUE(refused({e0, e2}, 0.0F)) << "edges 0 and 2 are not connected";
  EXPECT_TRUE(refused({e2}, std::numeric_limits<float>::quiet_NaN())) << "NaN offset";
  int step = 0;

  // WHEN START_REPLAY names edge 2 with the offset (the command topic remapped as in a hybrid
  // composition) THEN from yaw 0 the turn is towards -0.3 + 0.4 = 0.1 rad: omega = 1.5 x 0.1
  // (not 1.5 x -0.3: offset ignored; not 0.6: edge 0), one segment.
  start_replay({e2}, static_cast<float>(kOffset));
  std::shared_ptr<const geometry_msgs::msg::Twist> turn;
  ASSERT_TRUE(eventually([&] {
    const std::size_t before = rig.cmd->size();
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step++), 0.0, 0.0, 0.0));
    if (!eventually([&] { return rig.cmd->size() > before; }, 1000ms)) return false;
    turn = rig.cmd->last();
    return turn->angular().z() != 0.0;
  }, 10000ms)) << "no turn after START_REPLAY";
  EXPECT_NEAR(turn->angular().z(), 1.5 * kShifted, 1e-6);
  EXPECT_EQ(turn->linear().x(), 0.0);
  ASSERT_TRUE(eventually([&] { return rig.count_state("turning") > 0; }, 5000ms));
  for (const auto& s : rig.status->copy()) {
    if (s->state() == "turning") {
      EXPECT_EQ(s->segment_count(), 1u) << "edge 2 only";
    }
  }
  // A frame while turning gets a status too, confidence 0 (no histogram).
  {
    const int64_t t = stamp(step++);
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(t, 0.0, 0.0, 0.05));
    probe.image_pub["/camera/image_raw"]->publish(
        exabot::testing::image_message(exabot::testing::season_frame("season_01", 0, kScale), t));
    const auto s = rig.status_of(t);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->state(), "turning");
    EXPECT_EQ(s->confidence(), 0.0F);
  }
  // ... and within the tolerance of 0.1 rad it follows the segment at 0.2 m/s.
  {
    const std::size_t before = rig.cmd->size();
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step++), 0.0, 0.0, kShifted - 0.01));
    ASSERT_TRUE(eventually([&] { return rig.cmd->size() > before; }, 5000ms));
    EXPECT_EQ(rig.cmd->last()->angular().z(), 0.0);
    EXPECT_NEAR(rig.cmd->last()->linear().x(), 0.2, 1e-9);
  }
  // A frame while following: its status carries the histogram's confidence in [0, 1].
  {
    const double d = kStepM;
    const int64_t t = stamp(step++);
    probe.odom_pub["/odom"]->publish(
        exabot::testing::odom_message(t, d * std::cos(kShifted), d * std::sin(kShifted), kShifted));
    probe.image_pub["/camera/image_raw"]->publish(
        exabot::testing::image_message(exabot::testing::season_frame("season_00", 1, kScale), t));
    const auto s = rig.status_of(t);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->state(), "following");
    EXPECT_EQ(s->segment_count(), 1u);
    EXPECT_GT(s->confidence(), 0.3F) << "a taught frame itself: a clear peak";
    EXPECT_LE(s->confidence(), 1.0F);
  }
  // WHEN a refused START_REPLAY arrives while following THEN the replay stops (zero command).
  EXPECT_TRUE(refused({e1}, 0.0F));
  EXPECT_TRUE(eventually([&] { auto t = rig.cmd->last(); return t->linear().x() == 0.0 && t->angular().z() == 0.0; }));
}

// ---- ~/debug_image only for subscribers, in this process or any other (issue 14)

namespace {

// A viewer in a participant of its own (an exabot::Executor is one DDS participant): a remote
// DDS reader to the navigator, as a Foxglove bridge on another executor or host would be.
std::unique_ptr<Executor> start_viewer() {
  auto viewer = std::make_unique<Executor>(exabot::testing::one_component(
      "viewer", "builtin", "exabot::testing::DdsProbe", "{image_sub: [/landmark_navigator/debug_image]}"));
  viewer->start();
  return viewer;
}

}  // namespace

// GIVEN a navigator following a taught segment, its probe (another participant) playing camera
//       and odometry without subscribing the overlay
// WHEN frames come while nobody subscribes ~/debug_image, then while a viewer in a third
//      participant subscribes, then after it left and a second viewer came
// THEN every frame gets its status; the viewers get overlays (frame + histogram strip, the
//      legend box over the frame) only of frames sent after they subscribed.
TEST(LandmarkNavigatorDebugImage, GivenNoSubscriberThenARemoteReaderThenNone_ThenOverlaysOnlyWhileAReaderIsThere) {
  exabot::testing::Harness h(Rig::navigator("{map_path: " + taught_map() + ", max_features: 300, odom_wait_ms: 2000}", ""),
                             "{image_pub: [/camera/image_raw], odom_pub: [/odom], "
                             "nav_status_sub: [/landmark_navigator/status]}");
  ASSERT_TRUE(h.wait_matched());
  auto& probe = h.probe();
  auto& status = probe.nav_status["/landmark_navigator/status"];
  int step = 0;
  probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step++), 0.0, 0.0, kAzimuth));
  ASSERT_TRUE(eventually([&] {
    for (const auto& s : status.copy()) if (s->state() == "following") return true;
    return false;
  }, 5000ms));
  const cv::Mat frame = exabot::testing::season_frame("season_00", 2, kScale);
  // One frame at 0.4 m (the taught frame 2): its status is waited for.
  auto send_and_wait = [&] {
    const int64_t t = stamp(step++);
    const double d = kStepM * 2;
    probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(t, d * std::cos(kAzimuth), d * std::sin(kAzimuth), kAzimuth));
    probe.image_pub["/camera/image_raw"]->publish(exabot::testing::image_message(frame, t));
    return eventually([&] {
      for (const auto& s : status.copy()) if (Time::from_msg(s->header().stamp()).ns == t) return true;
      return false;
    }, 10000ms);
  };
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(send_and_wait());

  const int64_t first_with_viewer = stamp(step);
  auto viewer = start_viewer();
  auto& overlays = exabot::testing::probe_of(*viewer, "viewer").images["/landmark_navigator/debug_image"];
  ASSERT_TRUE(eventually([&] { return send_and_wait() && overlays.size() >= 2; }, 20000ms))
      << "a DDS reader of another participant must be counted as a subscriber";
  for (const auto& img : overlays.copy()) {
    EXPECT_GE(Time::from_msg(img->header().stamp()).ns, first_with_viewer) << "only frames sent after it subscribed";
    EXPECT_EQ(img->encoding(), "bgr8");
    ASSERT_EQ(img->width(), static_cast<uint32_t>(frame.cols));
    ASSERT_EQ(img->height(), static_cast<uint32_t>(frame.rows) + 120u);
  }
  const auto last = overlays.last();
  const cv::Mat drawn(static_cast<int>(last->height()), static_cast<int>(last->width()), CV_8UC3,
                      const_cast<std::uint8_t*>(last->data().data()));
  const cv::Rect corner(0, 0, 80, 30);
  EXPECT_LT(cv::mean(drawn(corner))[0] + 20.0, cv::mean(frame(corner))[0]) << "the dark legend box";
  EXPECT_GT(cv::countNonZero(drawn.rowRange(frame.rows, drawn.rows).reshape(1)), 0) << "the histogram strip has bars";

  viewer->shutdown();
  viewer.reset();
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(send_and_wait());
  const int64_t first_with_second = stamp(step);
  auto second = start_viewer();
  auto& overlays2 = exabot::testing::probe_of(*second, "viewer").images["/landmark_navigator/debug_image"];
  ASSERT_TRUE(eventually([&] { return send_and_wait() && overlays2.size() >= 1; }, 20000ms));
  for (const auto& img : overlays2.copy()) EXPECT_GE(Time::from_msg(img->header().stamp()).ns, first_with_second);
  second->shutdown();
}
