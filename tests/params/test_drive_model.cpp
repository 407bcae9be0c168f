// The shipped replay compositions state the drive they run on: min_turn_speed_radps is the
// smallest turn in place that moves the wheels of the robot_io beside them, computed here the way
// robot_io turns a twist into wheel pulses, and their turn gain clears it (issue 12: the thesis'
// 1.5/s stalled the simulated robot short of every azimuth).
#include <gtest/gtest.h>

#include <string>

#include "exabot/executor/executor.hpp"
#include "exabot/robot_io/kinematics.hpp"
#include "exabot/teach_replay/config.hpp"

namespace {

using exabot::robot_io::DeadBandMode;
using exabot::robot_io::DriveConfig;

const exabot::ComponentSpec& component(const exabot::CompositionSpec& spec, const std::string& name) {
  for (const auto& c : spec.components) {
    if (c.name == name) return c;
  }
  throw std::runtime_error(spec.source + ": no component " + name);
}

// robot_io's drive as the composition configures it (the parameters this needs; defaults else).
DriveConfig drive_of(const exabot::CompositionSpec& spec) {
  const YAML::Node p = component(spec, "robot_io").parameters;
  DriveConfig d;
  if (p["meters_per_pulse"]) d.meters_per_pulse = p["meters_per_pulse"].as<double>();
  if (p["pid_period_s"]) d.pid_period_s = p["pid_period_s"].as<double>();
  if (p["track_width_m"]) d.track_width_m = p["track_width_m"].as<double>();
  if (p["max_wheel_pulses"]) d.max_wheel_pulses = p["max_wheel_pulses"].as<int>();
  if (p["dead_band_pulses"]) d.dead_band_pulses = p["dead_band_pulses"].as<int>();
  const std::string mode = p["dead_band_mode"] ? p["dead_band_mode"].as<std::string>() : "nearest";
  d.dead_band_mode = mode == "zero" ? DeadBandMode::zero : mode == "minimum" ? DeadBandMode::minimum : DeadBandMode::nearest;
  return d;
}

// The smallest |omega| of a turn in place that gives a wheel a nonzero pulse count (bisection).
double smallest_turn_radps(const DriveConfig& d) {
  const auto moves = [&](double w) {
    const auto s = exabot::robot_io::quantize_wheel_rates(exabot::robot_io::twist_to_wheel_rates(0.0, w, d), d);
    return s.right_pulses != 0 || s.left_pulses != 0;
  };
  double lo = 0.0, hi = 20.0;
  if (!moves(hi)) return hi;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (moves(mid) ? hi : lo) = mid;
  }
  return hi;
}

exabot::teach_replay::NavigatorConfig navigator_of(const exabot::CompositionSpec& spec) {
  const YAML::Node p = component(spec, "landmark_navigator").parameters;
  exabot::teach_replay::NavigatorConfig c;
  const auto get = [&](const char* key, double& field) {
    if (p[key]) field = p[key].as<double>();
  };
  get("turn_gain_per_s", c.turn_gain_per_s);
  get("turn_tolerance_rad", c.turn_tolerance_rad);
  get("max_turn_speed_radps", c.max_turn_speed_radps);
  get("min_turn_speed_radps", c.min_turn_speed_radps);
  return c;
}

struct Pair {
  const char* robot;   // composition with robot_io
  const char* replay;  // composition with landmark_navigator
};

class ShippedReplay : public ::testing::TestWithParam<Pair> {};

TEST_P(ShippedReplay, GivenTheRobotIoBesideIt_ThenMinTurnSpeedIsTheDrivesSmallestTurnAndTheTurnGainClearsIt) {
  const std::string root = EXABOT_SOURCE_DIR;
  const DriveConfig drive = drive_of(exabot::load_composition_file(root + "/" + GetParam().robot));
  const auto nav = navigator_of(exabot::load_composition_file(root + "/" + GetParam().replay));
  const double smallest = smallest_turn_radps(drive);
  EXPECT_NEAR(smallest, drive.mps_per_pulse_rate() / drive.track_width_m, 1e-9) << "half a pulse on each wheel";
  EXPECT_GE(nav.min_turn_speed_radps, smallest) << "states a turn that does not move the wheels";
  EXPECT_LT(nav.min_turn_speed_radps, smallest * 1.05) << "states the drive's value, rounded";
  EXPECT_NO_THROW(nav.validate()) << "the shipped turn gain must move the robot";
  auto thesis = nav;
  thesis.turn_gain_per_s = 1.5;
  EXPECT_THROW(thesis.validate(), exabot::teach_replay::ConfigError) << "the thesis' gain stalls on this drive";
}

INSTANTIATE_TEST_SUITE_P(Compositions, ShippedReplay,
                         ::testing::Values(Pair{"params/sim_park.yaml", "params/replay.yaml"},
                                           Pair{"params/experiments/robot.yaml", "params/experiments/replay.yaml"}));

}  // namespace
