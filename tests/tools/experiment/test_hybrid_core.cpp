// The middleware-free parts of the hybrid experiments: the scripted hybrid teach operator, the
// lock-step answer through cmd_mux, the camera fault, map sizes and the plot's legend/markers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "exabot/experiment/hybrid_core.hpp"

using namespace exabot::experiment;
namespace fs = std::filesystem;

namespace {

struct Unicycle {
  double x = 0, y = 0, yaw = 0;
  void step(double v, double w, double dt) {
    x += v * std::cos(yaw) * dt;
    y += v * std::sin(yaw) * dt;
    yaw = wrap_rad(yaw + w * dt);
  }
};

// A stand-in for the path follower: drives toward `to` at 0.3 m/s.
void follow_path(Unicycle& u, Point2 to, double dt) {
  const double err = wrap_rad(std::atan2(to.y_m - u.y, to.x_m - u.x) - u.yaw);
  u.step(0.3, std::clamp(2.0 * err, -0.8, 0.8), dt);
}

struct Event {
  HybridAction action;
  std::string argument;
  double x, y;
};

}  // namespace

// GIVEN a route of a path leg, two landmark legs and a path leg, with named places
// WHEN the hybrid teach driver runs on a unicycle (the path legs driven by a stand-in follower)
// THEN it sends START_TEACH, then per leg its start/end pair ending near the leg's end, names
// the places right after the ends, never commands the robot on a path leg, and ends with SAVE_MAP.
TEST(HybridTeachDriver, GivenMixedRoute_WhenDriven_ThenCommandsInOrderAndEndsNearCorners) {
  const std::vector<HybridLeg> legs = {{LegKind::kPath, {6, 0}, "a"},
                                       {LegKind::kLandmark, {6, 3}, ""},
                                       {LegKind::kLandmark, {3, 3}, "b"},
                                       {LegKind::kPath, {3, 8}, "c"}};
  HybridTeachConfig cfg;
  cfg.path_end_radius_m = 0.5;
  HybridTeachDriver driver({0, 0}, "start", legs, cfg);
  Unicycle u;
  std::vector<Event> events;
  bool on_path = false;
  double t = 0;
  for (int i = 0; i < 20000; ++i, t += 0.1) {
    const HybridStep s = driver.update(t, u.x, u.y, u.yaw);
    if (s.action != HybridAction::kNone) events.push_back({s.action, s.argument, u.x, u.y});
    // START_PATH_EDGE itself holds the robot (teleop zero) until the mission made the path
    // follower active; from the next step the operator leaves the robot alone.
    if (s.action == HybridAction::kEndPathEdge) on_path = false;
    if (s.done) break;
    if (on_path) {
      EXPECT_FALSE(s.teleop) << "the operator must leave a path leg to the path follower (t " << t << ")";
      follow_path(u, legs[static_cast<std::size_t>(s.leg)].to, 0.1);
    } else if (s.action == HybridAction::kStartPathEdge) {
      EXPECT_TRUE(s.teleop);
      EXPECT_EQ(s.linear_mps, 0.0);
      on_path = true;
    } else {
      EXPECT_TRUE(s.teleop);
      u.step(s.linear_mps, s.angular_radps, 0.1);
    }
  }
  const std::vector<HybridAction> want = {
      HybridAction::kStartTeach,   HybridAction::kStartPathEdge, HybridAction::kEndPathEdge, HybridAction::kNamePlace,
      HybridAction::kStartSegment, HybridAction::kEndSegment,    HybridAction::kStartSegment, HybridAction::kEndSegment,
      HybridAction::kNamePlace,    HybridAction::kStartPathEdge, HybridAction::kEndPathEdge, HybridAction::kNamePlace,
      HybridAction::kSaveMap};
  ASSERT_EQ(events.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(events[i].action, want[i]) << "action " << i << " " << to_string(events[i].action);
  EXPECT_EQ(events[0].argument, "start");
  EXPECT_EQ(events[3].argument, "a");
  EXPECT_EQ(events[8].argument, "b");
  EXPECT_EQ(events[11].argument, "c");
  // Ends: path legs within the radius (and the robot moves on by one step at most), landmark
  // legs within one step of the corner.
  EXPECT_LT(std::hypot(events[2].x - 6, events[2].y), 0.5 + 0.05);
  EXPECT_LT(std::hypot(events[5].x - 6, events[5].y - 3), 0.3 * 0.1 + 0.05);
  EXPECT_LT(std::hypot(events[7].x - 3, events[7].y - 3), 0.3 * 0.1 + 0.05);
  EXPECT_LT(std::hypot(events[10].x - 3, events[10].y - 8), 0.5 + 0.05);
}

// GIVEN invalid hybrid routes and settings
// WHEN constructing the driver or parsing a leg kind
// THEN ExperimentError names the field.
TEST(HybridTeachDriver, GivenBadInput_WhenConstructed_ThenErrorNamesField) {
  HybridTeachConfig cfg;
  EXPECT_THROW(HybridTeachDriver({0, 0}, "s", {}, cfg), ExperimentError);
  EXPECT_THROW(HybridTeachDriver({0, 0}, "s", {{LegKind::kPath, {0.05, 0}, ""}}, cfg), ExperimentError);
  HybridTeachConfig bad;
  bad.path_end_radius_m = 0;
  try {
    HybridTeachDriver({0, 0}, "s", {{LegKind::kPath, {5, 0}, ""}}, bad);
    ADD_FAILURE() << "accepted";
  } catch (const ExperimentError& e) {
    EXPECT_NE(std::string(e.what()).find("path_end_radius_m"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_leg_kind("path", "k"), LegKind::kPath);
  EXPECT_EQ(parse_leg_kind("landmark", "k"), LegKind::kLandmark);
  try {
    parse_leg_kind("road", "leg_kinds[2]");
    ADD_FAILURE() << "accepted";
  } catch (const ExperimentError& e) {
    EXPECT_NE(std::string(e.what()).find("leg_kinds[2]"), std::string::npos) << e.what();
  }
}

// GIVEN the path follower active at speed scale 0.5
// WHEN a frame is published
// THEN the gate answers only after the path follower answered AND cmd_mux's /cmd_vel carries that
// answer x 0.5 (a stale or unscaled value is waited out), exactly once.
TEST(LockstepGate, GivenPathFollowerActive_WhenFrame_ThenAnswerOnceMuxCarriesScaledCommand) {
  LockstepGate g;
  g.active_primitive(CommandSource::kPathFollower);
  g.speed_scale(0.5);
  g.frame(1);
  EXPECT_EQ(g.take_answer(), 0);
  g.mux_output({0.2, 0.1});  // the previous frame's command, republished by the mux timer
  EXPECT_EQ(g.take_answer(), 0);
  g.primitive_command(CommandSource::kPathFollower, {0.3, -0.2});
  EXPECT_EQ(g.take_answer(), 0) << "the mux has not forwarded it yet";
  g.mux_output({0.3, -0.2});
  EXPECT_EQ(g.take_answer(), 0) << "unscaled";
  g.mux_output({0.15, -0.1});
  EXPECT_EQ(g.take_answer(), 1);
  EXPECT_EQ(g.take_answer(), 0);
  EXPECT_FALSE(g.pending());
}

// GIVEN the operator teleoperating, then nothing selected
// WHEN frames are published
// THEN teleop's command (unscaled) is expected, and with no source cmd_mux's zero; the
// operator's own readiness holds the frame when asked for.
TEST(LockstepGate, GivenTeleopThenNone_WhenFrames_ThenExpectedCommandFollowsSource) {
  LockstepGate g;
  g.speed_scale(0.5);
  g.hold_frames(true);
  g.frame(1);
  g.teleop(PlanarCommand{0.3, 0.0});
  g.mux_output({0.3, 0.0});
  EXPECT_EQ(g.take_answer(), 0) << "not ready";
  g.frame_ready();
  EXPECT_EQ(g.expected_source(), CommandSource::kTeleop);
  EXPECT_EQ(g.take_answer(), 1);
  g.hold_frames(false);
  g.teleop(std::nullopt);
  g.frame(2);
  EXPECT_EQ(g.expected_source(), CommandSource::kNone);
  EXPECT_EQ(g.take_answer(), 0) << "robot_io still holds the teleop command";
  g.mux_output({0.0, 0.0});
  EXPECT_EQ(g.take_answer(), 1);
}

// GIVEN landmark_navigator active and running
// WHEN its answer to an /odom arrives before the /odom itself (robot_io's delivery order)
// THEN that answer counts for the /odom; a frame clears such a credit; while the navigator does
// not run, /odom needs no answer from it.
TEST(LockstepGate, GivenNavigatorAnswerBeforeOdom_WhenOdom_ThenCredited) {
  LockstepGate g;
  g.active_primitive(CommandSource::kLandmarkNavigator);
  g.navigator_running(true);
  g.primitive_command(CommandSource::kLandmarkNavigator, {0.3, 0.05});
  g.mux_output({0.3, 0.05});
  g.odom(10);
  EXPECT_EQ(g.take_answer(), 1);
  g.odom(20);
  EXPECT_EQ(g.take_answer(), 0) << "no answer to this /odom yet";
  g.primitive_command(CommandSource::kLandmarkNavigator, {0.3, 0.06});
  g.mux_output({0.3, 0.06});
  EXPECT_EQ(g.take_answer(), 1);
  g.primitive_command(CommandSource::kLandmarkNavigator, {0.3, 0.07});  // a credit...
  g.frame(30);                                                         // ...not for a frame
  g.mux_output({0.3, 0.07});
  EXPECT_EQ(g.take_answer(), 0) << "frames are answered after their event (through the camera relay)";
  g.primitive_command(CommandSource::kLandmarkNavigator, {0.3, 0.08});
  g.mux_output({0.3, 0.08});
  EXPECT_EQ(g.take_answer(), 1) << "the frame's answer";
  g.odom(40);
  EXPECT_EQ(g.take_answer(), 0) << "no credit left for this /odom";
  g.navigator_running(false);
  EXPECT_EQ(g.take_answer(), 1) << "a navigator that does not run does not answer /odom";
}

// GIVEN an event left unanswered
// WHEN the next event comes
// THEN the old one is dropped (counted) and only the new one is answered.
TEST(LockstepGate, GivenUnansweredEvent_WhenNextEvent_ThenDroppedAndCounted) {
  LockstepGate g;
  g.active_primitive(CommandSource::kPathFollower);
  g.frame(1);
  g.frame(2);
  EXPECT_EQ(g.dropped(), 1U);
  g.primitive_command(CommandSource::kPathFollower, {0, 0});
  EXPECT_EQ(g.take_answer(), 1);
  EXPECT_EQ(g.take_answer(), 0);
  EXPECT_EQ(parse_source("landmark_navigator"), CommandSource::kLandmarkNavigator);
  EXPECT_EQ(parse_source(""), CommandSource::kNone);
  EXPECT_FALSE(parse_source("wheel").has_value());
}

// GIVEN image bytes
// WHEN darkened by a factor
// THEN each byte is scaled and rounded; factors outside [0, 1] are clamped.
TEST(CameraFault, GivenBytes_WhenDarkened_ThenScaledRoundedClamped) {
  std::vector<std::uint8_t> d = {0, 10, 15, 100, 255};
  darken(d, 0.1);
  EXPECT_EQ(d, (std::vector<std::uint8_t>{0, 1, 2, 10, 26}));
  std::vector<std::uint8_t> e = {7, 255};
  darken(e, 2.0);
  EXPECT_EQ(e, (std::vector<std::uint8_t>{7, 255}));
  darken(e, -1.0);
  EXPECT_EQ(e, (std::vector<std::uint8_t>{0, 0}));
}

// GIVEN a folder with files in a subfolder
// WHEN its size is measured
// THEN every regular file's bytes count; a missing folder is an error naming it.
TEST(MapSize, GivenFolder_WhenMeasured_ThenBytesOfAllFiles) {
  const fs::path dir = fs::temp_directory_path() / ("exabot_hybrid_core_" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "a.bin") << std::string(100, 'x');
  std::ofstream(dir / "sub" / "b.bin") << std::string(23, 'y');
  EXPECT_EQ(directory_bytes(dir), 123U);
  fs::remove_all(dir);
  try {
    directory_bytes(dir);
    ADD_FAILURE() << "accepted";
  } catch (const ExperimentError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
  }
  EXPECT_DOUBLE_EQ(polyline_length_m({{0, 0}, {3, 4}, {3, 0}}), 9.0);
}

// GIVEN stretches of one primitive in several series and a marker
// WHEN plotted
// THEN the legend lists each (name, colour) once, unnamed series not at all, and the marker's
// label is drawn.
TEST(SvgPlot, GivenRepeatedNamesAndMarker_WhenPlotted_ThenOneLegendRowEachAndMarker) {
  const std::vector<TrajectorySample> a = {{0, 0, 0, 0}, {1, 1, 0, 0}}, b = {{2, 1, 0, 0}, {3, 2, 1, 0}};
  const std::string svg = svg_plot("t", {{"mission: path_follower", "#ff7f0e", a, false},
                                         {"mission: landmark_navigator", "#1f77b4", b, false},
                                         {"mission: path_follower", "#ff7f0e", b, false},
                                         {"", "#000000", a, false}},
                                   {}, {{{2, 1}, "loop 1: 0.021 m", "#d62728"}});
  auto count = [&](const std::string& needle) {
    std::size_t n = 0;
    for (auto p = svg.find(needle); p != std::string::npos; p = svg.find(needle, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(">mission: path_follower<"), 1U);
  EXPECT_EQ(count(">mission: landmark_navigator<"), 1U);
  EXPECT_EQ(count("<polyline"), 4U);
  EXPECT_EQ(count(">loop 1: 0.021 m<"), 1U);
  EXPECT_EQ(count("<circle"), 1U);
}
