// CmdMux: teleop > active primitive > zero, by freshness.
#include <gtest/gtest.h>

#include "exabot/cmd_mux/cmd_mux.hpp"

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

TEST(CmdMux, GivenInvalidConfig_ThenConfigErrorNamesTheField) {
  auto expect_field = [](MuxConfig c, const std::string& field) {
    try {
      CmdMux mux(c);
      ADD_FAILURE() << field << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(field, 0), 0u) << e.what();
    }
  };
  MuxConfig c = config();
  c.teleop_timeout_s = 0.0;
  expect_field(c, "teleop_timeout_s");
  c = config();
  c.primitive_timeout_s = 61.0;
  expect_field(c, "primitive_timeout_s");
  c = config();
  c.primitives = {"a", "a"};
  expect_field(c, "primitives");
  c.primitives = {"teleop"};
  expect_field(c, "primitives");
  c.primitives = {""};
  expect_field(c, "primitives");
  EXPECT_THROW(CmdMux{c}, ConfigError);
}
