#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "exabot/maps/topological_map.hpp"
#include "exabot/teach_replay/navigator.hpp"
#include "exabot/teach_replay/teacher.hpp"
#include "exabot/teach_replay/teleop.hpp"

namespace exabot::teach_replay {
namespace {

// A one-landmark segment whose landmark is at x = 500 over the whole segment.
maps::LandmarkSegment segment(double azimuth_rad, double length_m) {
  maps::LandmarkSegment s;
  s.azimuth_rad = azimuth_rad;
  s.length_m = length_m;
  maps::Landmark l;
  l.descriptor.fill(0x3C);
  l.first_position = l.last_position = {500.0F, 100.0F};
  l.last_distance_m = length_m;
  s.landmarks = {l};
  return s;
}

struct FrameWithFeatureAt {
  explicit FrameWithFeatureAt(float x) : desc(2, 32, CV_8U, cv::Scalar(0x3C)) {
    kps = {cv::KeyPoint(x, 100.0F, 7.0F), cv::KeyPoint(5.0F, 5.0F, 7.0F)};
    desc.row(1).setTo(cv::Scalar(0xC3));
  }
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
};

TEST(Navigator, GivenTwoSegmentsThenItTurnsFollowsAndFinishesByOdometry) {
  NavigatorConfig c;
  Navigator nav(c);
  EXPECT_EQ(nav.update(0.0, 0.0).phase, NavigationPhase::kIdle);
  nav.start({segment(0.5, 2.0), segment(-1.0, 1.0)});
  NavigationOutput out = nav.update(0.0, 0.0);
  EXPECT_EQ(out.phase, NavigationPhase::kTurning);
  EXPECT_GT(out.angular_radps, 0.0) << "azimuth 0.5 rad: turn counter-clockwise";
  EXPECT_DOUBLE_EQ(out.linear_mps, 0.0);
  out = nav.update(0.1, 0.49);  // within tolerance: start following, odometer origin 0.1
  EXPECT_EQ(out.phase, NavigationPhase::kFollowing);
  EXPECT_EQ(out.segment, 0);
  EXPECT_DOUBLE_EQ(out.distance_m, 0.0);
  EXPECT_DOUBLE_EQ(out.linear_mps, c.forward_speed_mps);
  // The current feature is 40 px left of the map's: mode = p_x - u_x = +40 -> turn left.
  FrameWithFeatureAt frame(460.0F);
  out = nav.update(frame.kps, frame.desc, 1.1, 0.5);
  ASSERT_TRUE(out.replay.has_value());
  EXPECT_EQ(out.replay->status, ReplayStatus::kOk);
  EXPECT_NEAR(out.angular_radps, c.steering_gain_radps_per_px * 40.0, 1e-9);
  EXPECT_NEAR(out.distance_m, 1.0, 1e-12);
  out = nav.update(1.5, 0.5);  // no image: keeps the last steering
  EXPECT_NEAR(out.angular_radps, c.steering_gain_radps_per_px * 40.0, 1e-9);
  out = nav.update(2.1, 0.5);  // 2.0 m done: turn to the second azimuth
  EXPECT_EQ(out.phase, NavigationPhase::kTurning);
  EXPECT_EQ(out.segment, 1);
  EXPECT_LT(out.angular_radps, 0.0);
  EXPECT_NEAR(out.heading_error_rad, -1.5, 1e-12);
  EXPECT_EQ(nav.update(2.1, -1.0).phase, NavigationPhase::kFollowing);
  out = nav.update(3.2, -1.0);
  EXPECT_EQ(out.phase, NavigationPhase::kFinished);
  EXPECT_DOUBLE_EQ(out.linear_mps, 0.0);
  EXPECT_DOUBLE_EQ(out.angular_radps, 0.0);
}

TEST(Navigator, GivenAHugeModeThenSteeringIsLimitedAndHeadingWrapsAcrossPi) {
  NavigatorConfig c;
  c.steering_gain_radps_per_px = 0.01;
  Navigator nav(c);
  nav.start({segment(3.0, 5.0)});
  const NavigationOutput turning = nav.update(0.0, -3.0);  // shortest turn: -0.28 rad, clockwise
  EXPECT_NEAR(turning.heading_error_rad, 6.0 - 2.0 * std::numbers::pi, 1e-12);
  EXPECT_LT(turning.angular_radps, 0.0);
  nav.update(0.0, 3.0);
  FrameWithFeatureAt frame(200.0F);  // mode +300 px
  const NavigationOutput out = nav.update(frame.kps, frame.desc, 0.5, 3.0);
  EXPECT_DOUBLE_EQ(out.angular_radps, c.max_angular_speed_radps);
}

// The ExaBot drive with a 1-pulse dead band moves the wheels from 0.219 rad/s on (robot_io:
// whole pulses per 8.1 ms); the thesis' turn gain 1.5/s commands 0.045 rad/s at the 0.03 rad
// tolerance, so a turn would stall short of the azimuth: refused at construction, by field.
TEST(Navigator, GivenATurnGainBelowTheDrivesSmallestTurn_WhenConstructed_ThenItIsRefusedNamingTheField) {
  NavigatorConfig c;
  c.min_turn_speed_radps = 0.22;
  c.turn_gain_per_s = 1.5;
  try {
    Navigator nav(c);
    FAIL() << "a turn gain that cannot move the robot was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("turn_gain_per_s", 0), 0u) << e.what();
  }
  c.turn_gain_per_s = 10.0;  // 0.3 rad/s at the tolerance: moves
  EXPECT_NO_THROW(Navigator{c});
  c.max_turn_speed_radps = 0.2;  // the turn limit itself below what moves the wheels
  EXPECT_THROW(Navigator{c}, ConfigError);
  c = NavigatorConfig{};  // drive unknown (0): the thesis defaults are not checked
  EXPECT_NO_THROW(Navigator{c});
}

// Runtime parameter change (issue 17): set_motion's gain and speed hold from the next update on;
// an invalid config changes nothing.
TEST(Navigator, GivenSetMotionWhileFollowing_ThenTheNextFrameSteersWithTheNewGainAndAnInvalidOneChangesNothing) {
  NavigatorConfig c;
  Navigator nav(c);
  nav.start({segment(0.0, 5.0)});
  ASSERT_EQ(nav.update(0.0, 0.0).phase, NavigationPhase::kFollowing);
  FrameWithFeatureAt frame(460.0F);  // mode +40 px
  EXPECT_NEAR(nav.update(frame.kps, frame.desc, 1.0, 0.0).angular_radps, 0.002 * 40.0, 1e-9);
  NavigatorConfig next = c;
  next.steering_gain_radps_per_px = 0.005;
  next.forward_speed_mps = 0.4;
  nav.set_motion(next);
  const NavigationOutput out = nav.update(frame.kps, frame.desc, 1.2, 0.0);
  EXPECT_NEAR(out.angular_radps, 0.005 * 40.0, 1e-9);
  EXPECT_DOUBLE_EQ(out.linear_mps, 0.4);
  NavigatorConfig bad = next;
  bad.min_turn_speed_radps = 0.5;  // turn_gain_per_s x turn_tolerance_rad = 0.045 rad/s is below it
  EXPECT_THROW(nav.set_motion(bad), exabot::config::ConfigError);
  EXPECT_NEAR(nav.update(frame.kps, frame.desc, 1.4, 0.0).angular_radps, 0.005 * 40.0, 1e-9);
}

TEST(Navigator, GivenAMapWithAPathEdgeThenLandmarkSegmentsThrows) {
  maps::TopologicalMap map;
  map.append_edge(segment(0.0, 1.0));
  EXPECT_EQ(landmark_segments(map).size(), 1U);
  map.append_edge(maps::PathFollowingEdge{3.0, {}});
  EXPECT_THROW((void)landmark_segments(map), maps::MapError);
}

// A hybrid map: start -(0: landmark 0.5 rad)-> a -(1: path)-> b -(2: landmark 3.0 rad)-> c
// -(3: landmark -1.0 rad)-> d.
maps::TopologicalMap hybrid_map() {
  maps::TopologicalMap map;
  const maps::NodeId start = map.add_node("start"), a = map.add_node("a"), b = map.add_node("b"),
                     c = map.add_node("c"), d = map.add_node("d");
  map.add_edge(start, a, segment(0.5, 2.0));
  maps::PathFollowingEdge path;
  path.length_m = 4.0;
  map.add_edge(a, b, path);
  map.add_edge(b, c, segment(3.0, 1.0));
  map.add_edge(c, d, segment(-1.0, 1.5));
  return map;
}

TEST(Navigator, GivenEdgeIdsOfAHybridMap_ThenExactlyThoseSegmentsInOrderWithTheOffsetAddedAndWrapped) {
  const maps::TopologicalMap map = hybrid_map();
  const std::vector<maps::EdgeId> ids{2, 3};
  // An offset of 0.5 rad: 3.0 + 0.5 wraps across pi to 3.5 - 2 pi; -1.0 + 0.5 = -0.5.
  const auto segments = landmark_segments(map, ids, 0.5);
  ASSERT_EQ(segments.size(), 2U);
  EXPECT_NEAR(segments[0].azimuth_rad, 3.5 - 2.0 * std::numbers::pi, 1e-12);
  EXPECT_DOUBLE_EQ(segments[0].length_m, 1.0);
  EXPECT_NEAR(segments[1].azimuth_rad, -0.5, 1e-12);
  EXPECT_DOUBLE_EQ(segments[1].length_m, 1.5);
  EXPECT_EQ(segments[1].landmarks, std::get<maps::LandmarkSegment>(map.edge(3).kind).landmarks);
  // One edge, a negative offset; offset 0 leaves the azimuth unchanged.
  const std::vector<maps::EdgeId> first{0};
  EXPECT_NEAR(landmark_segments(map, first, -0.75).front().azimuth_rad, -0.25, 1e-12);
  EXPECT_DOUBLE_EQ(landmark_segments(map, std::vector<maps::EdgeId>{3}, 0.0).front().azimuth_rad, -1.0);
}

TEST(Navigator, GivenEdgeIdsThatAreNotConsecutiveLandmarkEdges_ThenMapErrorNamesTheEdgeAndTheReason) {
  const maps::TopologicalMap map = hybrid_map();
  auto message = [&](std::vector<maps::EdgeId> ids) {
    try {
      (void)landmark_segments(map, ids, 0.0);
    } catch (const maps::MapError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // A path edge: named with its kind, even as the first of a list.
  EXPECT_NE(message({1}).find("edge 1 is a path-following edge"), std::string::npos) << message({1});
  EXPECT_NE(message({0, 1}).find("edge 1 is a path-following edge"), std::string::npos) << message({0, 1});
  // Landmark edges with the path edge between them, or in the wrong order: not connected.
  EXPECT_NE(message({0, 2}).find("edges 0 and 2 are not connected: edge 0 ends at node 1, edge 2 starts at node 2"),
            std::string::npos)
      << message({0, 2});
  EXPECT_NE(message({3, 2}).find("edges 3 and 2 are not connected"), std::string::npos) << message({3, 2});
  EXPECT_NE(message({2, 9}).find("unknown edge id 9"), std::string::npos) << message({2, 9});
  for (const double offset : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW((void)landmark_segments(map, std::vector<maps::EdgeId>{2}, offset), std::invalid_argument) << offset;
  }
}

TEST(Navigator, GivenNoEdgeIds_ThenTheMapsChainWithTheOffset_AndAHybridMapIsRefusedAsBefore) {
  maps::TopologicalMap chain;
  chain.append_edge(segment(0.25, 1.0));
  chain.append_edge(segment(-0.5, 2.0));
  const auto segments = landmark_segments(chain, {}, 0.25);
  ASSERT_EQ(segments.size(), 2U);
  EXPECT_DOUBLE_EQ(segments[0].azimuth_rad, 0.5);
  EXPECT_DOUBLE_EQ(segments[1].azimuth_rad, -0.25);
  EXPECT_EQ(landmark_segments(chain, {}, 0.0), landmark_segments(chain));
  EXPECT_THROW((void)landmark_segments(hybrid_map(), {}, 0.0), maps::MapError);
}

// The status' confidence: window votes / all votes of a frame with a mode, 0 without one (no
// votes), 0 while turning.
TEST(Navigator, GivenFramesWithAndWithoutVotes_ThenTheConfidenceIsTheWindowShareOrZero) {
  ModeEstimate none;
  none.confidence = 0.7F;  // not valid: never published
  EXPECT_EQ(status_confidence(none), 0.0F);
  ModeEstimate valid = none;
  valid.valid = true;
  EXPECT_EQ(status_confidence(valid), 0.7F);

  // Three landmarks at x = 500, 300, 100 voting +40, +40 and (far away) -200 px: 2 of 3 votes
  // in the window.
  maps::LandmarkSegment s = segment(0.0, 5.0);
  s.landmarks.resize(3, s.landmarks.front());
  s.landmarks[1].first_position = s.landmarks[1].last_position = {300.0F, 100.0F};
  s.landmarks[2].first_position = s.landmarks[2].last_position = {100.0F, 100.0F};
  for (std::size_t i = 0; i < 3; ++i) s.landmarks[i].descriptor.fill(static_cast<std::uint8_t>(0x11 * (i + 1)));
  std::vector<cv::KeyPoint> kps = {cv::KeyPoint(460.0F, 100.0F, 7.0F), cv::KeyPoint(260.0F, 100.0F, 7.0F),
                                   cv::KeyPoint(300.0F, 100.0F, 7.0F), cv::KeyPoint(5.0F, 5.0F, 7.0F)};
  cv::Mat desc(4, 32, CV_8U, cv::Scalar(0xFF));
  for (int i = 0; i < 3; ++i) desc.row(i).setTo(cv::Scalar(0x11 * (i + 1)));
  Navigator nav;
  nav.start({s});
  NavigationOutput out = nav.update(kps, desc, 0.0, 0.5);  // turning: no replay, confidence 0
  EXPECT_EQ(out.phase, NavigationPhase::kTurning);
  EXPECT_EQ(out.confidence, 0.0F);
  ASSERT_EQ(nav.update(0.0, 0.0).phase, NavigationPhase::kFollowing);
  out = nav.update(kps, desc, 1.0, 0.0);
  ASSERT_TRUE(out.replay.has_value());
  EXPECT_EQ(out.replay->mode.total_votes, 3);
  EXPECT_EQ(out.replay->mode.window_votes, 2);
  EXPECT_FLOAT_EQ(out.confidence, 2.0F / 3.0F);
  EXPECT_EQ(out.confidence, status_confidence(out.replay->mode));
  // A frame whose features match nothing: no votes, confidence 0.
  const cv::Mat far(4, 32, CV_8U, cv::Scalar(0xFF));  // equal distances: every ratio test fails
  out = nav.update(kps, far, 1.5, 0.0);
  ASSERT_TRUE(out.replay.has_value());
  EXPECT_EQ(out.replay->mode.total_votes, 0);
  EXPECT_EQ(out.confidence, 0.0F);
}

TEST(Mapper, GivenTeachCommandsThenTheMapIsAChainOfSegmentsWithOdometricAzimuthAndLength) {
  Mapper mapper;
  std::vector<cv::KeyPoint> kps = {cv::KeyPoint(10, 10, 7), cv::KeyPoint(20, 20, 7)};
  cv::Mat desc(2, 32, CV_8U, cv::Scalar(1));
  desc.row(1).setTo(cv::Scalar(0xFE));
  EXPECT_FALSE(mapper.command(TeachCommand::kEndSegment, 0.0, 0.0)) << "nothing to end";
  EXPECT_TRUE(mapper.command(TeachCommand::kStartSegment, 10.0, 0.2));
  EXPECT_EQ(mapper.process(kps, desc, 10.5).status, TeachStatus::kOk);
  EXPECT_EQ(mapper.process(kps, desc, 12.0).status, TeachStatus::kOk);
  EXPECT_TRUE(mapper.command(TeachCommand::kEndSegment, 13.0, 0.25));
  EXPECT_EQ(mapper.process(kps, desc, 13.5).status, TeachStatus::kNotLearning);
  EXPECT_TRUE(mapper.command(TeachCommand::kStartSegment, 13.0, 4.0));  // heading wraps to 4 - 2 pi
  EXPECT_TRUE(mapper.command(TeachCommand::kStartSegment, 14.0, 1.0));  // ends the second one too
  EXPECT_TRUE(mapper.command(TeachCommand::kEndSegment, 14.5, 1.0));
  const auto segments = landmark_segments(mapper.map());
  ASSERT_EQ(segments.size(), 3U);
  EXPECT_DOUBLE_EQ(segments[0].azimuth_rad, 0.2);
  EXPECT_DOUBLE_EQ(segments[0].length_m, 3.0);
  // Every sighting (2 features x 2 frames) belongs to exactly one landmark; the first track
  // matches again (k = 2, f = 0.5, g = 2.0). The last one has no second candidate left in S
  // for the ratio test, so it ends and its feature starts a new track.
  unsigned sightings = 0;
  for (const auto& l : segments[0].landmarks) sightings += l.count;
  EXPECT_EQ(sightings, 4U);
  const auto& first = segments[0].landmarks.back();  // tracks still open are stored last
  EXPECT_EQ(first.count, 1U);
  EXPECT_DOUBLE_EQ(first.first_distance_m, 2.0);
  const auto tracked = std::find_if(segments[0].landmarks.begin(), segments[0].landmarks.end(),
                                    [](const auto& l) { return l.count == 2; });
  ASSERT_NE(tracked, segments[0].landmarks.end());
  EXPECT_DOUBLE_EQ(tracked->first_distance_m, 0.5);
  EXPECT_DOUBLE_EQ(tracked->last_distance_m, 2.0);
  EXPECT_NEAR(segments[1].azimuth_rad, 4.0 - 2.0 * std::numbers::pi, 1e-12);
  EXPECT_DOUBLE_EQ(segments[1].length_m, 1.0);
  EXPECT_DOUBLE_EQ(segments[2].length_m, 0.5);
}

TEST(TurnMoveTeleop, GivenKeysThenTheyMapToInputsAndUnknownKeysToNothing) {
  EXPECT_EQ(teleop_input_from_key('w'), TeleopInput::kForward);
  EXPECT_EQ(teleop_input_from_key('a'), TeleopInput::kTurnLeft);
  EXPECT_EQ(teleop_input_from_key('d'), TeleopInput::kTurnRight);
  EXPECT_EQ(teleop_input_from_key(' '), TeleopInput::kStop);
  EXPECT_EQ(teleop_input_from_key('+'), TeleopInput::kFaster);
  EXPECT_EQ(teleop_input_from_key('x'), std::nullopt);
  EXPECT_EQ(teleop_input_from_word("left"), TeleopInput::kTurnLeft);
  EXPECT_EQ(teleop_input_from_word("jump"), std::nullopt);
  EXPECT_EQ(teleop_input_from_word(nullptr), std::nullopt);
}

TEST(TurnMoveTeleop, GivenTurnMoveDrivingThenSegmentsStartOnForwardAndEndOnStopOrTurn) {
  TeleopConfig c;
  TurnMoveTeleop t(c);
  TeleopOutput o = t.handle(TeleopInput::kForward, 0.0);
  EXPECT_EQ(o.teach, TeachCommand::kStartSegment);
  EXPECT_DOUBLE_EQ(o.linear_mps, c.forward_speed_mps);
  EXPECT_DOUBLE_EQ(o.angular_radps, 0.0);
  EXPECT_EQ(t.handle(TeleopInput::kForward, 0.1).teach, std::nullopt) << "key repeat does not restart";
  o = t.handle(TeleopInput::kTurnLeft, 0.2);
  EXPECT_EQ(o.teach, TeachCommand::kEndSegment);
  EXPECT_DOUBLE_EQ(o.linear_mps, 0.0) << "turn-move: never turn while driving";
  EXPECT_DOUBLE_EQ(o.angular_radps, c.turn_speed_radps);
  o = t.handle(TeleopInput::kTurnRight, 0.3);
  EXPECT_EQ(o.teach, std::nullopt);
  EXPECT_DOUBLE_EQ(o.angular_radps, -c.turn_speed_radps);
  EXPECT_EQ(t.handle(TeleopInput::kForward, 0.4).teach, TeachCommand::kStartSegment);
  EXPECT_EQ(t.handle(TeleopInput::kStop, 0.5).teach, TeachCommand::kEndSegment);
  EXPECT_EQ(t.handle(TeleopInput::kStop, 0.6).teach, std::nullopt);
  EXPECT_EQ(t.motion(), TeleopMotion::kStopped);
}

TEST(TurnMoveTeleop, GivenSpeedStepsAndTimeoutThenSpeedStaysInRangeAndTurnsStop) {
  TeleopConfig c;
  c.forward_speed_mps = 0.2;
  c.max_forward_speed_mps = 0.3;
  c.speed_step_mps = 0.05;
  c.input_timeout_s = 0.5;
  TurnMoveTeleop t(c);
  for (int i = 0; i < 10; ++i) t.handle(TeleopInput::kFaster, 0.0);
  EXPECT_DOUBLE_EQ(t.forward_speed_mps(), 0.3);
  for (int i = 0; i < 10; ++i) t.handle(TeleopInput::kSlower, 0.0);
  EXPECT_DOUBLE_EQ(t.forward_speed_mps(), 0.05);
  t.handle(TeleopInput::kTurnLeft, 1.0);
  EXPECT_EQ(t.tick(1.4).motion, TeleopMotion::kTurningLeft);
  EXPECT_EQ(t.tick(1.6).motion, TeleopMotion::kStopped);
  t.handle(TeleopInput::kForward, 2.0);
  EXPECT_EQ(t.tick(10.0).motion, TeleopMotion::kForward) << "forward is not dead-man controlled";
  c.forward_speed_mps = 0.5;
  EXPECT_THROW(TurnMoveTeleop{c}, exabot::config::ConfigError);
}

}  // namespace
}  // namespace exabot::teach_replay
