// OdometryHistory (used by landmark_mapper and landmark_navigator): the odometer and heading
// of a frame at its own stamp.
#include <gtest/gtest.h>

#include <cmath>

#include "exabot/teach_replay/odometry_history.hpp"

using exabot::teach_replay::OdometryHistory;

TEST(OdometryHistory, GivenAStraightDrive_ThenTheOdometerIsThePathLengthInterpolatedAtTheStamp) {
  OdometryHistory h(8);
  // 0.2 m per 100 ms along a 30-degree line
  const double a = M_PI / 6;
  for (int i = 0; i <= 5; ++i) ASSERT_TRUE(h.add(i * 100, 0.2 * i * std::cos(a), 0.2 * i * std::sin(a), a));
  EXPECT_NEAR(h.latest().odometer_m, 1.0, 1e-12);
  for (int t : {0, 50, 130, 250, 499}) EXPECT_NEAR(h.at(t).odometer_m, 0.002 * t, 1e-9) << t;
  EXPECT_NEAR(h.at(1000).odometer_m, 1.0, 1e-12) << "after the latest: the latest";
  EXPECT_NEAR(h.at(-50).odometer_m, 0.0, 1e-12) << "before the first: the first";
  EXPECT_NEAR(h.at(250).heading_rad, a, 1e-12);
}

TEST(OdometryHistory, GivenAForwardAndBackDrive_ThenTheOdometerNeverDecreases) {
  OdometryHistory h;
  h.add(0, 0.0, 0.0, 0.0);
  h.add(1, 1.0, 0.0, 0.0);
  h.add(2, 0.5, 0.0, 0.0);
  EXPECT_NEAR(h.latest().odometer_m, 1.5, 1e-12);
}

TEST(OdometryHistory, GivenATurnThroughPi_ThenTheHeadingIsInterpolatedAlongTheShorterArc) {
  OdometryHistory h;
  h.add(0, 0.0, 0.0, 3.0);
  h.add(100, 0.0, 0.0, -3.0);  // 0.283 rad counter-clockwise across +-pi
  const double mid = h.at(50).heading_rad;
  EXPECT_NEAR(std::abs(mid), M_PI, 1e-9);
  EXPECT_NEAR(h.at(25).heading_rad, 3.0 + (2 * M_PI - 6.0) / 4, 1e-9);
}

TEST(OdometryHistory, GivenAnOlderStamp_ThenItIsIgnored_AndTheRingKeepsTheNewest) {
  OdometryHistory h(4);
  for (int i = 0; i < 10; ++i) h.add(i * 10, 0.1 * i, 0.0, 0.0);
  EXPECT_FALSE(h.add(5, 0.0, 0.0, 0.0));
  EXPECT_EQ(h.size(), 4u);
  EXPECT_EQ(h.latest().stamp_ns, 90);
  EXPECT_NEAR(h.at(0).odometer_m, 0.6, 1e-12) << "older than the ring: its oldest sample (stamp 60)";
  EXPECT_NEAR(h.at(75).odometer_m, 0.75, 1e-12);
  h.clear();
  EXPECT_TRUE(h.empty());
}

TEST(OdometryHistory, GivenSamples_ThenCoversOnlyStampsUpToTheLatest) {
  OdometryHistory h(8);
  EXPECT_FALSE(h.covers(0)) << "an empty history covers nothing";
  h.add(1000, 0.0, 0.0, 0.0);
  h.add(2000, 0.1, 0.0, 0.0);
  EXPECT_TRUE(h.covers(1500));
  EXPECT_TRUE(h.covers(2000));
  EXPECT_FALSE(h.covers(2001)) << "a frame newer than the latest pose must wait for odometry";
}
