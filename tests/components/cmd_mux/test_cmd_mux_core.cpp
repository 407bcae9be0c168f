// CmdMux: teleop > active primitive > zero, by freshness.
#include <gtest/gtest.h>

#include <limits>

#include "exabot/cmd_mux/cmd_mux.hpp"
#include "exabot/testkit/param_table_sweep.hpp"

using namespace exabot::cmd_mux;

namespace {
MuxConfig config() {
  MuxConfig c;
  c.teleop_timeout_s = 0.5;
  c.primitive_timeout_s = 0.3;
  c.primitives = {"path_follower", "landmark_navigator"};
  return c;
}
}  // namespace

TEST(CmdMux, GivenNothing_ThenZeroFromNone) {
  CmdMux mux(config());
  const Selection s = mux.select(10.0);
  EXPECT_EQ(s.source, Source::kNone);
  EXPECT_EQ(s.name, "");
  EXPECT_EQ(s.command.linear_mps, 0.0);
  EXPECT_EQ(s.command.angular_radps, 0.0);
}

TEST(CmdMux, GivenAnActivePrimitive_ThenItsFreshCommandIsSelectedAndAStaleOneGivesZero) {
  CmdMux mux(config());
  ASSERT_TRUE(mux.set_active("landmark_navigator"));
  mux.primitive("landmark_navigator", {0.2, 0.1}, 1.0);
  mux.primitive("path_follower", {0.4, -0.3}, 1.0);
  // Sweep ages around the 0.3 s timeout.
  for (double age : {0.0, 0.1, 0.29, 0.31, 1.0}) {
    const Selection s = mux.select(1.0 + age);
    if (age <= 0.3) {
      EXPECT_EQ(s.name, "landmark_navigator") << age;
      EXPECT_EQ(s.command.angular_radps, 0.1) << age;
    } else {
      EXPECT_EQ(s.source, Source::kNone) << age;
      EXPECT_EQ(s.command.linear_mps, 0.0) << age;
    }
  }
  // A non-active primitive never drives.
  ASSERT_TRUE(mux.set_active(""));
  EXPECT_EQ(mux.select(1.0).source, Source::kNone);
}

TEST(CmdMux, GivenTeleopAndAPrimitive_ThenTeleopWinsWhileFresh) {
  CmdMux mux(config());
  mux.set_active("path_follower");
  mux.primitive("path_follower", {0.4, -0.3}, 2.0);
  mux.teleop({0.1, 0.5}, 2.0);
  EXPECT_EQ(mux.select(2.2).name, "teleop");
  EXPECT_EQ(mux.select(2.2).command.angular_radps, 0.5);
  mux.primitive("path_follower", {0.4, -0.3}, 2.6);
  EXPECT_EQ(mux.select(2.55).name, "path_follower") << "teleop stale after 0.5 s: the primitive again";
  EXPECT_EQ(mux.select(2.55).command.linear_mps, 0.4);
  mux.teleop({0.0, 0.0}, 2.7);  // a zero teleop command is still teleop: the person stops the robot
  EXPECT_EQ(mux.select(2.8).name, "teleop");
  EXPECT_EQ(mux.select(2.8).command.linear_mps, 0.0);
}

TEST(CmdMux, GivenUnknownNames_ThenTheyAreRejected) {
  CmdMux mux(config());
  EXPECT_FALSE(mux.set_active("bogus"));
  EXPECT_EQ(mux.active(), "");
  EXPECT_FALSE(mux.primitive("bogus", {1.0, 1.0}, 0.0));
}

TEST(CmdMux, GivenTheDefaults_WhenEachTableEntryLeavesItsRange_ThenConfigErrorNamesTheKey) {
  EXPECT_NO_THROW(MuxConfig{}.validate());
  EXPECT_GE(exabot::testing::expect_table_rejects_out_of_range(mux_table()), 4U);
  EXPECT_EQ(mux_table().entries().size(), 3U) << "every MuxConfig field has an entry";
}

TEST(CmdMux, GivenInvalidPrimitiveNames_ThenConfigErrorNamesPrimitives) {
  auto field_of = [](MuxConfig c) -> std::string {
    try {
      CmdMux mux(c);
    } catch (const ConfigError& e) {
      return e.field();
    }
    return "accepted";
  };
  for (const auto& names : std::vector<std::vector<std::string>>{{"a", "a"}, {"teleop"}, {"none"}, {""}}) {
    MuxConfig c = config();
    c.primitives = names;
    EXPECT_EQ(field_of(c), "primitives") << names.size();
  }
  MuxConfig c = config();
  c.teleop_timeout_s = 0.0;
  EXPECT_EQ(field_of(c), "teleop_timeout_s");
}

TEST(CmdMux, GivenSpeedScales_ThenTheyAreClampedToZeroOneAndNanStops) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    double in, out;
    bool adjusted;
  };
  for (const Case& c : {Case{0.0, 0.0, false}, Case{0.5, 0.5, false}, Case{1.0, 1.0, false}, Case{-0.1, 0.0, true},
                        Case{1.5, 1.0, true}, Case{nan, 0.0, true}, Case{inf, 1.0, true}, Case{-inf, 0.0, true}}) {
    const SpeedScale s = sanitize_speed_scale(c.in);
    EXPECT_EQ(s.scale, c.out) << c.in;
    EXPECT_EQ(s.adjusted, c.adjusted) << c.in;
  }
}

TEST(CmdMux, GivenASpeedScale_ThenOnlyThePrimitivesCommandIsScaled) {
  CmdMux mux(config());
  EXPECT_EQ(mux.speed_scale(), 1.0) << "1 until the mission says otherwise";
  mux.set_active("path_follower");
  mux.primitive("path_follower", {0.4, -0.2}, 1.0);
  mux.set_speed_scale(0.5);
  Selection s = mux.select(1.0);
  EXPECT_EQ(s.name, "path_follower");
  EXPECT_DOUBLE_EQ(s.command.linear_mps, 0.2);
  EXPECT_DOUBLE_EQ(s.command.angular_radps, -0.1);
  mux.set_speed_scale(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(mux.speed_scale(), 0.0);
  EXPECT_EQ(mux.select(1.0).command.linear_mps, 0.0) << "NaN stops the primitive";
  // Teleop is never scaled: a person drives at the speed they chose.
  mux.set_speed_scale(0.25);
  mux.teleop({0.3, 0.6}, 1.0);
  s = mux.select(1.0);
  EXPECT_EQ(s.name, "teleop");
  EXPECT_EQ(s.command.linear_mps, 0.3);
  EXPECT_EQ(s.command.angular_radps, 0.6);
}

// Runtime parameter change (issue 17): set_timeouts takes effect on the next select(); the
// primitives stay; an invalid config changes nothing.
TEST(CmdMux, GivenNewTimeouts_ThenTheNextSelectionUsesThemAndAnInvalidOneChangesNothing) {
  CmdMux mux(config());
  mux.teleop({0.1, 0.2}, 1.0);
  EXPECT_EQ(mux.select(1.8).name, "") << "0.8 s old: stale at 0.5 s";
  MuxConfig longer = config();
  longer.teleop_timeout_s = 1.0;
  longer.primitives = {"other"};
  mux.set_timeouts(longer);
  EXPECT_EQ(mux.select(1.8).name, "teleop") << "fresh at 1.0 s";
  EXPECT_EQ(mux.config().primitives, config().primitives) << "the primitives are those of construction";
  MuxConfig bad = config();
  bad.teleop_timeout_s = 0.0;
  EXPECT_THROW(mux.set_timeouts(bad), ConfigError);
  EXPECT_EQ(mux.config().teleop_timeout_s, 1.0);
}
