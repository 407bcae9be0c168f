// The mission's landmark_min_confidence default is the value calibrated on stromovka and shipped
// in params/calibration/landmark_confidence.yaml (exabot_feature_eval --calibrate-threshold).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "exabot/mission/config.hpp"

TEST(MissionThresholdFile, GivenTheShippedCalibrationThenTheDefaultIsItsValue) {
  const YAML::Node file = YAML::LoadFile(std::string(EXABOT_SOURCE_DIR) + "/params/calibration/landmark_confidence.yaml");
  ASSERT_TRUE(file["value"]) << "no 'value' in the calibration file";
  EXPECT_EQ(file["dataset"].as<std::string>(), "stromovka");
  EXPECT_DOUBLE_EQ(exabot::mission::MissionConfig{}.landmark_min_confidence, file["value"].as<double>());
  const auto& table = exabot::mission::mission_table();
  exabot::mission::MissionConfig c;
  c.landmark_min_confidence = file["value"].as<double>();
  EXPECT_NO_THROW(table.validate(c));
}
