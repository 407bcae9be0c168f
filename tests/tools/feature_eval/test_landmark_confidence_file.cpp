// The shipped landmark confidence threshold, params/calibration/landmark_confidence.yaml (issue
// 13): a well-formed threshold file (read by the tool's own reader), calibrated on stromovka's 660
// comparisons by the pre-registered rule, for the configuration the navigator runs with in
// params/replay.yaml (its thesis profile over the component's defaults). The hybrid mission's
// landmark_min_confidence default must equal `value` (the lead's check against the mission's table).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <string>

#include "exabot/teach_replay/config.hpp"
#include "threshold.hpp"

namespace exabot::feature_eval {
namespace {

const std::string kRoot = EXABOT_SOURCE_DIR;

bool is_number(const std::string& s, double* v) {
  try {
    std::size_t used = 0;
    *v = std::stod(s, &used);
    return used == s.size();
  } catch (const std::exception&) {
    return false;
  }
}

// Two parameter texts mean the same value ("20.0" and "20", "0.8" and "0.8").
bool same_value(const std::string& a, const std::string& b) {
  double x = 0, y = 0;
  if (is_number(a, &x) && is_number(b, &y)) return std::abs(x - y) <= 1e-6 * std::max(1.0, std::abs(x));
  return a == b;
}

TEST(LandmarkConfidenceFile, GivenTheShippedFile_ThenItIsAThresholdOfStromovkaByTheRegisteredRule) {
  const ThresholdFile f = read_threshold_file(kRoot + "/params/calibration/landmark_confidence.yaml");
  EXPECT_GT(f.value, 0.0) << "0 would never report a frame as lost";
  EXPECT_LT(f.value, 1.0);
  EXPECT_DOUBLE_EQ(f.value * 1000.0, std::round(f.value * 1000.0)) << "three decimals";
  EXPECT_EQ(f.dataset, "stromovka") << "calibrated on the development set only";
  EXPECT_EQ(f.rule, keeping_correct_rule());
  EXPECT_DOUBLE_EQ(f.tolerance_px, 35.0);
  const ThresholdTally& c = f.counts;
  EXPECT_EQ(c.accepted.comparisons + c.rejected.comparisons, 660) << "every ordered month pair";
  EXPECT_GT(c.correct(), 0);
  // The rule's guarantee: at least 95 % of the correct estimates accepted.
  EXPECT_GE(c.accepted.correct, std::ceil(kKeepCorrectFraction * c.correct() - 1e-9));
  EXPECT_NE(f.command.find("--calibrate-threshold"), std::string::npos) << f.command;
  EXPECT_NE(f.command.find("stromovka"), std::string::npos) << f.command;
  EXPECT_EQ(f.date.size(), 10u) << "YYYY-MM-DD: " << f.date;
}

TEST(LandmarkConfidenceFile, GivenTheShippedFile_ThenItsConfigurationIsTheNavigatorsInParamsReplayYaml) {
  const ThresholdFile f = read_threshold_file(kRoot + "/params/calibration/landmark_confidence.yaml");
  // What the navigator runs with in params/replay.yaml: the component's defaults, its profile
  // (params/profiles/thesis.yaml), then the composition's own parameters.
  std::map<std::string, std::string> expected = {{"detector", "star"},     {"extractor", "brief"},
                                                 {"extractor2", "none"},   {"max_features", "1000"},
                                                 {"clahe_clip", "0"},      {"clahe_tiles", "8"}};
  teach_replay::ReplayConfig replay;
  for (const auto& d : teach_replay::replay_table().describe(replay)) expected[d.name] = param_to_string(d.value);
  const YAML::Node composition = YAML::LoadFile(kRoot + "/params/replay.yaml");
  std::vector<YAML::Node> layers;
  for (const auto& p : composition["profiles"]) {
    layers.push_back(YAML::LoadFile(kRoot + "/params/profiles/" + p.as<std::string>() + ".yaml")["landmark_navigator"]);
  }
  for (const auto& c : composition["components"]) {
    if (c["name"].as<std::string>() == "landmark_navigator") layers.push_back(c["parameters"]);
  }
  ASSERT_GE(layers.size(), 2u) << "a profile and the navigator's parameters";
  for (const YAML::Node& layer : layers) {
    for (const auto& kv : layer) {
      const std::string key = kv.first.as<std::string>();
      if (expected.count(key) != 0) expected[key] = kv.second.Scalar();
    }
  }
  std::map<std::string, std::string> got(f.configuration.begin(), f.configuration.end());
  EXPECT_EQ(got.size(), f.configuration.size()) << "no key twice";
  for (const auto& [key, value] : expected) {
    ASSERT_TRUE(got.count(key) != 0) << key << " missing from the file's configuration";
    EXPECT_TRUE(same_value(got[key], value)) << key << ": file " << got[key] << ", params/replay.yaml " << value;
  }
  EXPECT_EQ(got.size(), expected.size());
}

}  // namespace
}  // namespace exabot::feature_eval
