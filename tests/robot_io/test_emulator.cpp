// Firmware emulator: thesis PID settling (Fig. 3.10), motion, sensors, odometry errors, world.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "exabot/robot_io/firmware_emulator.hpp"
#include "exabot/robot_io/robot_driver.hpp"
#include "exabot/testkit/param_table_sweep.hpp"

using namespace exabot::robot_io;

namespace {
// First period after which the true speed stays within max(0.5 pulse, 5 %) of the set-point
// for the rest of the run; -1 if it never settles.
int settling_periods(int from, int to, int periods = 400) {
  MotorConfig config;
  MotorPid pid(config);
  pid.set_target(from);
  for (int i = 0; i < 400; ++i) pid.step();
  pid.set_target(to);
  std::vector<double> speed;
  for (int i = 0; i < periods; ++i) speed.push_back(pid.step());
  const double tol = std::max(0.5, 0.05 * std::abs(to));
  for (int k = 0; k < periods; ++k) {
    bool ok = true;
    for (int j = k; j < periods && ok; ++j) ok = std::abs(speed[static_cast<std::size_t>(j)] - to) <= tol;
    if (ok) return k;
  }
  return -1;
}
}  // namespace

TEST(MotorPid, GivenSetPoints5To30FromRest_WhenStepped_ThenSettlesInUnder100Periods) {
  // Thesis Fig. 3.10: < 100 PID periods (810 ms) for 5..30 pulses/period.
  for (int sp = 5; sp <= 30; sp += 5) {
    const int k = settling_periods(0, sp);
    EXPECT_GE(k, 0) << "set-point " << sp << " never settles";
    EXPECT_LT(k, 100) << "set-point " << sp;
  }
}

TEST(MotorPid, GivenReversalsAndNegativeSetPoints_WhenStepped_ThenSettlesInUnderOneSecond) {
  for (auto [from, to] : {std::pair{30, -30}, std::pair{-10, 20}, std::pair{25, 0}, std::pair{0, -15}}) {
    const int k = settling_periods(from, to);
    EXPECT_GE(k, 0) << from << "->" << to;
    EXPECT_LT(k * 0.0081, 1.0) << from << "->" << to;
  }
}

TEST(MotorPid, GivenInvalidGains_WhenValidated_ThenConfigErrorNamesField) {
  MotorConfig c;
  c.pole = 1.0;
  EXPECT_THROW(c.validate(), ConfigError);
  EmulatorConfig e;
  e.errors.left_wheel_scale = 2.0;
  try {
    FirmwareEmulator emu(e);
    ADD_FAILURE();
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("left_wheel_scale"), std::string::npos);
  }
}

// GIVEN the defaults WHEN each entry of the emulator and motor tables takes a value just
// outside its range THEN validate() throws ConfigError naming that entry's key.
TEST(EmulatorConfig, GivenTheDefaults_WhenEachTableEntryLeavesItsRange_ThenConfigErrorNamesTheKey) {
  EXPECT_GE(exabot::testing::expect_table_rejects_out_of_range(motor_table()), 14U);
  EXPECT_GE(exabot::testing::expect_table_rejects_out_of_range(emulator_table()), 40U);
  EXPECT_NE(emulator_table().find("motor.kp"), nullptr);
  EXPECT_NE(emulator_table().find("right_wheel_scale"), nullptr);
  EXPECT_EQ(emulator_table().find("max_speed_m_s"), nullptr) << "the host's limits are not the firmware's";
}

namespace {
void drive(FirmwareEmulator& emu, int right_motor, int left_motor, double seconds) {
  emu.on_command(encode_both_motors(right_motor, left_motor, emu.config().drive.negative_speed_encoding));
  const int steps = static_cast<int>(seconds / emu.period_s());
  for (int i = 0; i < steps; ++i) {
    if (emu.step()) emu.telemetry();
  }
}
}  // namespace

TEST(FirmwareEmulator, GivenMirroredForwardCommand_WhenRun_ThenRobotMovesStraightAlongX) {
  FirmwareEmulator emu(EmulatorConfig{});
  drive(emu, 10, -10, 2.0);
  const TruePose& p = emu.true_pose();
  // 10 pulses/period -> 0.395 m/s; minus the ~0.3 s ramp-up.
  EXPECT_NEAR(p.x_m, 0.395 * 2.0, 0.12);
  EXPECT_NEAR(p.y_m, 0.0, 1e-9);
  EXPECT_NEAR(p.theta_rad, 0.0, 1e-9);
  EXPECT_NEAR(emu.sim_time_s(), 2.0, 0.01);
}

TEST(FirmwareEmulator, GivenTelemetryPeriod_WhenStepped_ThenPacketsDueAtTenHertz) {
  FirmwareEmulator emu(EmulatorConfig{});
  int due = 0;
  const int steps = static_cast<int>(10.0 / emu.period_s());
  for (int i = 0; i < steps; ++i) due += emu.step() ? 1 : 0;
  EXPECT_NEAR(due / 10.0, 10.0, 0.5);
}

TEST(FirmwareEmulator, GivenDeltaMeaning_WhenFastMotionOverflowsInt8_ThenCarriedNotLost) {
  EmulatorConfig c;
  c.telemetry_period_s = 0.5;  // 30 pulses/period * 62 periods >> 127 per packet
  FirmwareEmulator emu(c);
  emu.on_command(encode_both_motors(30, -30, c.drive.negative_speed_encoding));
  long reported = 0;
  for (int i = 0; i < 400; ++i) {
    if (emu.step()) reported += decode_encoder_delta(emu.telemetry()[1]);
  }
  emu.on_command(encode_both_motors(0, 0, c.drive.negative_speed_encoding));
  for (int i = 0; i < 40000 && emu.motor(0).speed() > 1e-6; ++i) emu.step();
  for (int i = 0; i < 200; ++i) reported += decode_encoder_delta(emu.telemetry()[1]);
  const double shaft_pulses = emu.true_pose().distance_m / c.drive.meters_per_pulse;
  EXPECT_NEAR(static_cast<double>(reported), shaft_pulses, 1.5);
}

TEST(FirmwareEmulator, GivenUnequalWheelDiameters_WhenDrivenStraight_ThenTrueHeadingDrifts) {
  EmulatorConfig c;
  c.errors.right_wheel_scale = 1.02;
  FirmwareEmulator emu(c);
  drive(emu, 10, -10, 3.0);
  EXPECT_GT(emu.true_pose().theta_rad, 0.05);  // right wheel travels further: turns left
  EmulatorConfig s;
  s.errors.slip_stddev = 0.1;
  s.errors.seed = 7;
  FirmwareEmulator a(s), b(s);
  drive(a, 10, -10, 1.0);
  drive(b, 10, -10, 1.0);
  EXPECT_DOUBLE_EQ(a.true_pose().theta_rad, b.true_pose().theta_rad);  // seeded: reproducible
  EXPECT_NE(a.true_pose().theta_rad, 0.0);
}

TEST(FirmwareEmulator, GivenWallAhead_WhenDrivingIntoIt_ThenRangesShrinkBumperPressesAndRobotStops) {
  EmulatorConfig c;
  c.world.segments.push_back({1.0, -1.0, 1.0, 1.0});  // wall at x = 1 m
  FirmwareEmulator emu(c);
  Telemetry t;
  ASSERT_EQ(decode_telemetry(emu.telemetry(), t), DecodeStatus::ok);
  const RangeReading sonar_far = sonar_range(t.sonar_raw);
  EXPECT_NEAR(sonar_far.range_m, 1.0 - c.robot_radius_m, 0.01);
  EXPECT_EQ(IrLinearizer(c.drive).range(t.ir_raw[0]).status, RangeStatus::too_far);
  drive(emu, 8, -8, 6.0);
  EXPECT_NEAR(emu.true_pose().x_m, 1.0 - c.robot_radius_m, 0.02);  // stopped at the wall
  ASSERT_EQ(decode_telemetry(emu.telemetry(), t), DecodeStatus::ok);
  EXPECT_TRUE(t.bumper_pressed(0));
  EXPECT_TRUE(t.bumper_pressed(1));
  EXPECT_EQ(IrLinearizer(c.drive).range(t.ir_raw[0]).status, RangeStatus::too_close);
  EXPECT_EQ(IrLinearizer(c.drive).range(t.ir_raw[4]).status, RangeStatus::too_far);  // rear
}

TEST(FirmwareEmulator, GivenObstacleAtSideRange_WhenSensed_ThenIrReadsItsDistance) {
  EmulatorConfig c;
  c.world.circles.push_back({0.0, 0.15 + 0.2 + 0.05, 0.05});  // 0.2 m left of the AN2 sensor
  FirmwareEmulator emu(c);
  Telemetry t;
  ASSERT_EQ(decode_telemetry(emu.telemetry(), t), DecodeStatus::ok);
  const RangeReading r = IrLinearizer(c.drive).range(t.ir_raw[2]);
  EXPECT_EQ(r.status, RangeStatus::ok);
  EXPECT_NEAR(r.range_m, 0.2, 0.01);
}

TEST(FirmwareEmulator, GivenSensorsPoweredOff_WhenTelemetryBuilt_ThenReadingsBlank) {
  EmulatorConfig c;
  c.world.circles.push_back({0.3, 0.0, 0.05});
  FirmwareEmulator emu(c);
  for (int g = 0; g < kSensorGroupCount; ++g) emu.on_command(encode_sensor_power(static_cast<SensorGroup>(g), false));
  EXPECT_FALSE(emu.sensor_powered(SensorGroup::sonar));
  Telemetry t;
  ASSERT_EQ(decode_telemetry(emu.telemetry(), t), DecodeStatus::ok);
  for (auto v : t.ir_raw) EXPECT_EQ(v, 0);
  EXPECT_EQ(t.sonar_raw, 0);
  emu.on_command(encode_sensor_power(SensorGroup::sonar, true));
  ASSERT_EQ(decode_telemetry(emu.telemetry(), t), DecodeStatus::ok);
  EXPECT_NEAR(sonar_range(t.sonar_raw).range_m, 0.3 - 0.05 - c.robot_radius_m, 0.01);
  EXPECT_EQ(emu.on_command(std::vector<std::uint8_t>{9, 9}), DecodeStatus::wrong_length);
  EXPECT_EQ(emu.command_counters()[DecodeStatus::wrong_length], 1u);
}

TEST(FirmwareEmulator, GivenGroundTruthHook_WhenTelemetrySent_ThenHookSeesTruePose) {
  FirmwareEmulator emu(EmulatorConfig{});
  int calls = 0;
  TruePose seen;
  emu.set_ground_truth_hook([&](const TruePose& p) {
    ++calls;
    seen = p;
  });
  drive(emu, 10, -10, 1.0);
  EXPECT_GE(calls, 9);
  EXPECT_LE(seen.time_s, emu.true_pose().time_s);
  EXPECT_GT(seen.time_s, emu.true_pose().time_s - 0.11);
  EXPECT_GT(seen.x_m, 0.1);
}

TEST(SimWorld, GivenYamlObstacles_WhenParsed_ThenCirclesAndSegmentsLoaded) {
  const SimWorld w = parse_world_yaml(
      "obstacles:\n  - {type: circle, x: 1.0, y: 0.5, radius: 0.1}\n"
      "  - {type: segment, x0: 0, y0: 2, x1: 3, y1: 2}\n");
  ASSERT_EQ(w.circles.size(), 1u);
  ASSERT_EQ(w.segments.size(), 1u);
  EXPECT_NEAR(w.ray_distance(0, 0.5, 0, 10), 0.9, 1e-9);
  EXPECT_NEAR(w.ray_distance(1, 0, std::numbers::pi / 2, 10), 0.4, 1e-9);
  EXPECT_NEAR(w.ray_distance(0, 0, -std::numbers::pi / 2, 10), 10, 1e-9);
  EXPECT_NEAR(w.clearance(1.0, 1.0), 0.4, 1e-9);
}

TEST(SimWorld, GivenBadYaml_WhenParsed_ThenWorldErrorNamesEntry) {
  EXPECT_THROW(parse_world_yaml("obstacles: 3"), WorldError);
  try {
    parse_world_yaml("obstacles:\n  - {type: circle, x: 1, y: 0}\n");
    ADD_FAILURE();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("obstacles[0]"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos);
  }
  EXPECT_THROW(parse_world_yaml("obstacles:\n  - {type: box}\n"), WorldError);
  EXPECT_THROW(load_world_yaml("/nonexistent/world.yaml"), WorldError);
}
