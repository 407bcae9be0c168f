// Drive core: kinematics, limits, dead band, odometry, range conversion, watchdog events.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "exabot/robot_io/kinematics.hpp"
#include "exabot/robot_io/odometry.hpp"
#include "exabot/robot_io/range_conversion.hpp"
#include "exabot/robot_io/robot_driver.hpp"
#include "exabot/testkit/param_table_sweep.hpp"

using namespace exabot::robot_io;
using namespace std::chrono_literals;

TEST(DriveConfig, GivenDefaults_WhenValidated_ThenAcceptedAndGeometryMatchesThesis) {
  DriveConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_NEAR(c.meters_per_pulse * 1000, 0.32, 0.005);  // thesis 3.6: ~0.32 mm/pulse
  // thesis 3.7.2: 1 pulse/period ~ 0.043 m/s, 30 ~ 1.30 m/s (the thesis rounds; ours: 0.0395)
  EXPECT_NEAR(c.mps_per_pulse_rate(), 0.04, 0.005);
}

TEST(DriveConfig, GivenInvalidFields_WhenValidated_ThenConfigErrorNamesTheField) {
  auto expect_field = [](DriveConfig c, const std::string& field) {
    try {
      c.validate();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  DriveConfig c;
  c.track_width_m = 0;
  expect_field(c, "track_width_m");
  c = {};
  c.left_wheel_sign = 0;
  expect_field(c, "left_wheel_sign");
  c = {};
  c.max_wheel_pulses = 31;
  expect_field(c, "max_wheel_pulses");
  c = {};
  c.cmd_timeout_ms = -1;
  expect_field(c, "cmd_timeout_ms");
  c = {};
  c.ir_table_raw = {10, 5};
  c.ir_table_distance_m = {0.3, 0.2};
  expect_field(c, "ir_table_raw");
  c = {};
  c.ir_table_distance_m.pop_back();
  expect_field(c, "ir_table_distance_m");
  c = {};
  c.dead_band_pulses = 12;
  c.max_wheel_pulses = 10;
  expect_field(c, "dead_band_pulses");
  c = {};
  c.pid_period_s = std::nan("");
  expect_field(c, "pid_period_s");
  DriveConfig bad;
  bad.dead_band_pulses = -1;
  EXPECT_THROW(RobotDriver{bad}, ConfigError);
}

// GIVEN the defaults WHEN each entry of the drive table takes a value just outside its range
// THEN validate() throws ConfigError naming that entry's key (the parameter key).
TEST(DriveConfig, GivenTheDefaults_WhenEachTableEntryLeavesItsRange_ThenConfigErrorNamesTheKey) {
  EXPECT_GE(exabot::testing::expect_table_rejects_out_of_range(drive_table()), 30U);
  EXPECT_EQ(drive_table().entries().size(), 22U) << "every DriveConfig field has an entry";
  EXPECT_NE(drive_table().find("max_speed_m_s"), nullptr) << "the compositions' key of max_linear_mps";
}

TEST(Kinematics, GivenStraightAndSpinTwists_WhenConverted_ThenWheelRatesFollowDifferentialDrive) {
  DriveConfig c;
  const WheelRates straight = twist_to_wheel_rates(0.2, 0.0, c);
  EXPECT_NEAR(straight.right, 0.2 / c.mps_per_pulse_rate(), 1e-9);
  EXPECT_DOUBLE_EQ(straight.right, straight.left);
  const WheelRates spin = twist_to_wheel_rates(0.0, 1.0, c);
  EXPECT_NEAR(spin.right, 0.5 * c.track_width_m / c.mps_per_pulse_rate(), 1e-9);
  EXPECT_DOUBLE_EQ(spin.right, -spin.left);
}

TEST(Kinematics, GivenWheelOverLimit_WhenQuantized_ThenBothScaledKeepingCurvature) {
  DriveConfig c;
  const WheelSpeeds w = quantize_wheel_rates({40.0, 20.0}, c);
  EXPECT_EQ(w.right_pulses, 30);
  EXPECT_EQ(w.left_pulses, 15);
}

TEST(Kinematics, GivenEachDeadBandMode_WhenSmallSpeedsApplied_ThenMappedAsDocumented) {
  DriveConfig c;
  c.dead_band_pulses = 6;
  struct Case { DeadBandMode mode; int in; int out; };
  const std::vector<Case> cases = {
      {DeadBandMode::nearest, 2, 0},  {DeadBandMode::nearest, 3, 6},  {DeadBandMode::nearest, -4, -6},
      {DeadBandMode::nearest, 7, 7},  {DeadBandMode::zero, 5, 0},     {DeadBandMode::zero, -6, -6},
      {DeadBandMode::minimum, 1, 6},  {DeadBandMode::minimum, -1, -6}, {DeadBandMode::minimum, 0, 0},
  };
  for (const auto& k : cases) {
    c.dead_band_mode = k.mode;
    EXPECT_EQ(apply_dead_band(k.in, c), k.out) << static_cast<int>(k.mode) << " " << k.in;
  }
  c.dead_band_pulses = 0;
  EXPECT_EQ(apply_dead_band(1, c), 1);
}

TEST(Kinematics, GivenMirroredMounting_WhenForwardEncoded_ThenMotorsGetOppositeSigns) {
  DriveConfig c;  // right +1, left -1
  EXPECT_EQ(encode_wheel_speeds({10, 10}, c), (CommandBytes{0x03, 10, 246, 0}));
  c.left_wheel_sign = +1;
  c.negative_speed_encoding = NegativeSpeedEncoding::ones_complement;
  EXPECT_EQ(encode_wheel_speeds({-10, 10}, c), (CommandBytes{0x03, 245, 10, 0}));
}

TEST(TwistLimiter, GivenStepTarget_WhenStepped_ThenRateLimitedAndClampedToSpeedLimits) {
  DriveConfig c;
  c.max_linear_accel_mps2 = 1.0;
  c.max_linear_mps = 0.5;
  TwistLimiter lim(c);
  EXPECT_NEAR(lim.step({2.0, 0.0}, 0.1).linear_mps, 0.1, 1e-12);
  for (int i = 0; i < 20; ++i) lim.step({2.0, 0.0}, 0.1);
  EXPECT_NEAR(lim.current().linear_mps, 0.5, 1e-12);
  EXPECT_NEAR(lim.step({0.0, 100.0}, 0.1).angular_radps, c.max_angular_accel_radps2 * 0.1, 1e-12);
  EXPECT_EQ(lim.step({std::nan(""), 0.0}, 10.0).linear_mps, 0.0);  // NaN means stop
}

TEST(Odometry, GivenStraightThenQuarterTurn_WhenIntegrated_ThenPoseAndDistanceMatchGeometry) {
  DriveConfig c;
  Odometry odo(c);
  // 100 packets of +50 pulses on both wheels (left motor mirrored: its byte carries -50).
  for (int i = 0; i < 100; ++i) odo.update(encode_encoder_delta(50), encode_encoder_delta(-50), 0.1);
  const double expected = 100 * 50 * c.meters_per_pulse;
  EXPECT_NEAR(odo.state().x_m, expected, 1e-9);
  EXPECT_NEAR(odo.state().y_m, 0.0, 1e-12);
  EXPECT_NEAR(odo.state().linear_mps, 50 * c.meters_per_pulse / 0.1, 1e-9);
  // Spin in place by +pi/2: right forward, left backward.
  const double arc = std::numbers::pi / 2 * c.track_width_m / 2;
  const int pulses = static_cast<int>(std::lround(arc / c.meters_per_pulse));
  int done = 0;
  while (done < pulses) {
    const int p = std::min(100, pulses - done);
    odo.update(encode_encoder_delta(p), encode_encoder_delta(p), 0.1);  // left byte +p = backward
    done += p;
  }
  EXPECT_NEAR(odo.state().theta_rad, std::numbers::pi / 2, 2 * c.meters_per_pulse / c.track_width_m * 2);
  EXPECT_NEAR(odo.state().x_m, expected, 1e-6);
}

TEST(Odometry, GivenWrappingCounterMeaning_WhenCounterWraps_ThenDeltaUnwrapped) {
  DriveConfig c;
  c.encoder_meaning = EncoderMeaning::wrapping_counter;
  c.left_wheel_sign = +1;
  Odometry odo(c);
  odo.update(250, 250, 0.1);  // reference
  odo.update(10, 10, 0.1);    // +16 pulses across the wrap
  EXPECT_NEAR(odo.state().x_m, 16 * c.meters_per_pulse, 1e-12);
  odo.update(0, 0, 0.1);  // -10
  EXPECT_NEAR(odo.state().x_m, 6 * c.meters_per_pulse, 1e-12);
}

TEST(Odometry, GivenLongerTravel_WhenIntegrated_ThenCovarianceGrowsMonotonically) {
  DriveConfig c;
  Odometry odo(c);
  double prev_xx = 0, prev_yy = 0, prev_tt = 0;
  for (int i = 0; i < 50; ++i) {
    odo.update(encode_encoder_delta(40), encode_encoder_delta(-30), 0.1);  // curving
    const auto& p = odo.state().covariance;
    EXPECT_GT(p[0] + p[4], prev_xx + prev_yy);
    EXPECT_GT(p[8], prev_tt);
    EXPECT_NEAR(p[1], p[3], 1e-15);  // symmetric
    prev_xx = p[0];
    prev_yy = p[4];
    prev_tt = p[8];
  }
  Odometry still(c);
  still.update(0, 0, 0.1);
  EXPECT_EQ(still.state().covariance[0], 0.0);  // no travel, no growth
}

TEST(RangeConversion, GivenDocumentedIrPoints_WhenLinearised_ThenMatchAndClip) {
  DriveConfig c;
  IrLinearizer ir(c);
  EXPECT_NEAR(ir.range(39).range_m, 0.35, 1e-9);
  EXPECT_NEAR(ir.range(157).range_m, 0.07, 1e-9);
  EXPECT_EQ(ir.range(38).status, RangeStatus::too_far);
  EXPECT_EQ(ir.range(158).status, RangeStatus::too_close);
  double prev = 1.0;
  for (int raw = 39; raw <= 157; ++raw) {
    const double d = ir.range(static_cast<std::uint8_t>(raw)).range_m;
    EXPECT_LT(d, prev);  // monotonic: larger reading = closer
    prev = d;
    EXPECT_NEAR(ir.raw_for_distance(d), raw, 1);
  }
}

TEST(RangeConversion, GivenSonarEndpoints_WhenConverted_ThenLinearOneCmToFourMetres) {
  EXPECT_NEAR(sonar_range(125).range_m, 0.01, 1e-12);
  EXPECT_NEAR(sonar_range(31250).range_m, 4.0, 1e-12);
  EXPECT_EQ(sonar_range(124).status, RangeStatus::too_close);
  EXPECT_EQ(sonar_range(31251).status, RangeStatus::too_far);
  EXPECT_EQ(sonar_range(0).status, RangeStatus::too_far);
  for (double d : {0.05, 0.5, 1.234, 3.9}) EXPECT_NEAR(sonar_range(sonar_raw_for_distance(d)).range_m, d, 1e-3);
}

namespace {
struct DriverFixture {
  DriveConfig config;
  Clock::time_point t0 = Clock::time_point(10s);
  TelemetryBytes telemetry(int right = 0, int left = 0, bool bumper = false) const {
    Telemetry t;
    t.right_encoder = encode_encoder_delta(right);
    t.left_encoder = encode_encoder_delta(left);
    t.bumper = {static_cast<std::uint8_t>(bumper ? 255 : 0), 0};
    return encode_telemetry(t);
  }
  static std::vector<DriverEventKind> drain(RobotDriver& d) {
    std::vector<DriverEventKind> out;
    DriverEvent e;
    while (d.pop_event(e)) out.push_back(e.kind);
    return out;
  }
};
}  // namespace

TEST(RobotDriver, GivenFreshCommandAndTelemetry_WhenTicked_ThenWheelSpeedsSentWithinAccelLimit) {
  DriverFixture f;
  RobotDriver d(f.config);
  d.on_telemetry(f.telemetry(), f.t0);
  d.on_cmd_vel(0.3, 0.0, f.t0);
  d.tick(f.t0);
  CommandBytes last{};
  for (int i = 1; i <= 10; ++i) {
    const auto now = f.t0 + i * 50ms;
    d.on_telemetry(f.telemetry(), now);
    d.on_cmd_vel(0.3, 0.0, now);
    last = d.tick(now);
    if (i == 1) {
      // 50 ms at 1 m/s^2: 0.05 m/s = 1.3 pulses, inside the dead band ("nearest" -> 0).
      EXPECT_EQ(last, d.stop_packet());
    }
  }
  const int expected = static_cast<int>(std::lround(0.3 / f.config.mps_per_pulse_rate()));
  EXPECT_EQ(last, encode_both_motors(expected, -expected, f.config.negative_speed_encoding));
  EXPECT_TRUE(DriverFixture::drain(d).empty());
}

TEST(RobotDriver, GivenCommandsStop_WhenTimeoutElapses_ThenZeroSpeedAndOneEventThenResume) {
  DriverFixture f;
  RobotDriver d(f.config);
  auto now = f.t0;
  for (int i = 0; i < 20; ++i, now += 50ms) {
    d.on_telemetry(f.telemetry(), now);
    d.on_cmd_vel(0.3, 0.0, now);
    d.tick(now);
  }
  const auto last_cmd = now - 50ms;
  Clock::time_point first_zero{};
  for (int i = 0; i < 40; ++i, now += 10ms) {
    d.on_telemetry(f.telemetry(), now);
    if (d.tick(now) == d.stop_packet() && first_zero == Clock::time_point{}) first_zero = now;
  }
  ASSERT_NE(first_zero, Clock::time_point{});
  EXPECT_LE(first_zero - last_cmd, std::chrono::milliseconds(static_cast<int>(f.config.cmd_timeout_ms) + 10));
  EXPECT_GT(first_zero - last_cmd, std::chrono::milliseconds(static_cast<int>(f.config.cmd_timeout_ms)));
  EXPECT_EQ(DriverFixture::drain(d), std::vector<DriverEventKind>{DriverEventKind::cmd_timeout});
  d.on_cmd_vel(0.3, 0.0, now);
  EXPECT_NE(d.tick(now + 100ms), d.stop_packet());  // 0.1 m/s after the acceleration limit
  EXPECT_EQ(DriverFixture::drain(d), std::vector<DriverEventKind>{DriverEventKind::cmd_resumed});
}

TEST(RobotDriver, GivenTelemetryStops_WhenTimeoutElapses_ThenStopsReportsOnceAndRecovers) {
  DriverFixture f;
  RobotDriver d(f.config);
  auto now = f.t0;
  d.on_telemetry(f.telemetry(), now);
  for (int i = 0; i < 30; ++i, now += 50ms) {
    d.on_cmd_vel(0.3, 0.0, now);
    d.tick(now);
  }
  EXPECT_TRUE(d.telemetry_lost());
  EXPECT_EQ(d.tick(now), d.stop_packet());
  EXPECT_EQ(DriverFixture::drain(d), std::vector<DriverEventKind>{DriverEventKind::telemetry_lost});
  d.on_telemetry(f.telemetry(), now);
  d.on_cmd_vel(0.3, 0.0, now);
  d.tick(now + 50ms);
  EXPECT_FALSE(d.telemetry_lost());
  EXPECT_EQ(DriverFixture::drain(d), std::vector<DriverEventKind>{DriverEventKind::telemetry_recovered});
}

TEST(RobotDriver, GivenBumperPressed_WhenForwardCommanded_ThenBlockedButReverseAndSpinAllowed) {
  DriverFixture f;
  RobotDriver d(f.config);
  auto now = f.t0;
  d.on_telemetry(f.telemetry(0, 0, true), now);
  d.on_cmd_vel(0.3, 0.0, now);
  EXPECT_EQ(d.tick(now), d.stop_packet());
  EXPECT_TRUE(d.forward_blocked());
  for (int i = 0; i < 10; ++i) {
    now += 50ms;
    d.on_telemetry(f.telemetry(0, 0, true), now);
    d.on_cmd_vel(-0.2, 0.0, now);
    d.tick(now);
  }
  EXPECT_LT(d.last_wheel_speeds().right_pulses, 0);
  for (int i = 0; i < 10; ++i) {
    now += 50ms;
    d.on_telemetry(f.telemetry(0, 0, true), now);
    d.on_cmd_vel(0.0, 2.0, now);
    d.tick(now);
  }
  EXPECT_GT(d.last_wheel_speeds().right_pulses, 0);
  EXPECT_EQ(d.last_wheel_speeds().right_pulses, -d.last_wheel_speeds().left_pulses);
  now += 50ms;
  d.on_telemetry(f.telemetry(0, 0, false), now);
  EXPECT_FALSE(d.forward_blocked());
  EXPECT_EQ(DriverFixture::drain(d),
            (std::vector<DriverEventKind>{DriverEventKind::bumper_pressed, DriverEventKind::bumper_released}));
}

TEST(RobotDriver, GivenBurstOfMalformedPackets_WhenReceived_ThenCountedPerReasonAndReportedOnce) {
  DriverFixture f;
  RobotDriver d(f.config);
  auto bad = f.telemetry();
  bad[0] = 7;
  for (int i = 0; i < 5; ++i) {
    const auto r = d.on_telemetry(bad, f.t0 + i * 10ms);
    EXPECT_EQ(r.status, DecodeStatus::bad_valid_flag_right);
  }
  d.on_telemetry(std::span<const std::uint8_t>(bad.data(), 3), f.t0 + 60ms);
  EXPECT_EQ(d.telemetry_counters()[DecodeStatus::bad_valid_flag_right], 5u);
  EXPECT_EQ(d.telemetry_counters()[DecodeStatus::wrong_length], 1u);
  EXPECT_EQ(DriverFixture::drain(d), std::vector<DriverEventKind>{DriverEventKind::malformed_telemetry});
  EXPECT_EQ(d.odometry().updates, 0u);
}

TEST(RobotDriver, GivenStartAndShutdown_WhenPacketsRequested_ThenPowerAllGroupsAndStopFirst) {
  DriverFixture f;
  RobotDriver d(f.config);
  EXPECT_NEAR(d.ir_min_range_m(), 0.07, 1e-9);
  EXPECT_NEAR(d.ir_max_range_m(), 0.35, 1e-9);
  Telemetry t;
  t.ir_raw[3] = 39;
  EXPECT_NEAR(d.ir_range(t, 3).range_m, 0.35, 1e-9);
  EXPECT_EQ(d.ir_range(t, 8).status, RangeStatus::too_far);  // no such channel
  const auto on = d.startup_packets();
  const auto off = d.shutdown_packets();
  EXPECT_EQ(off[0], d.stop_packet());
  for (int g = 0; g < kSensorGroupCount; ++g) {
    EXPECT_EQ(on[static_cast<std::size_t>(g)], encode_sensor_power(static_cast<SensorGroup>(g), true));
    EXPECT_EQ(off[static_cast<std::size_t>(g) + 1], encode_sensor_power(static_cast<SensorGroup>(g), false));
  }
}
