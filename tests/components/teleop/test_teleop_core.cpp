// TeleopConfig's parameter table (the teleop core, teach_replay/teleop.hpp; no DDS).
#include <gtest/gtest.h>

#include "exabot/teach_replay/teleop.hpp"
#include "exabot/testkit/param_table_sweep.hpp"

using exabot::config::ConfigError;
using exabot::teach_replay::TeleopConfig;
using exabot::teach_replay::teleop_table;
using exabot::teach_replay::TurnMoveTeleop;

TEST(TeleopConfig, GivenTheDefaults_WhenEachTableEntryLeavesItsRange_ThenConfigErrorNamesTheKey) {
  EXPECT_NO_THROW(TeleopConfig{}.validate());
  EXPECT_EQ(exabot::testing::expect_table_rejects_out_of_range(teleop_table()), 10U);
  EXPECT_EQ(teleop_table().entries().size(), 5U) << "every TeleopConfig field has an entry";
}

// GIVEN a forward speed above the configured maximum THEN the error names forward_speed_mps.
TEST(TeleopConfig, GivenForwardSpeedAboveTheMaximum_ThenConfigErrorNamesForwardSpeed) {
  TeleopConfig c;
  c.max_forward_speed_mps = 0.3;
  c.forward_speed_mps = 0.31;
  try {
    TurnMoveTeleop t(c);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "forward_speed_mps") << e.what();
  }
  c.forward_speed_mps = 0.3;
  EXPECT_NO_THROW(TurnMoveTeleop{c});
}
