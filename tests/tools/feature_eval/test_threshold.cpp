// The landmark confidence threshold of exabot_feature_eval (issue 13): the pre-registered rule
// (largest threshold accepting >= 95 % of the correct estimates, rounded down to 0.001), the
// accepted / rejected tallies, and the YAML file (round trip, refused malformed files).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "threshold.hpp"

namespace exabot::feature_eval {
namespace {

ConfidenceSample correct(float c) { return {c, true, true}; }
ConfidenceSample wrong(float c) { return {c, true, false}; }
ConfidenceSample no_mode() { return {0.0F, false, false}; }

std::filesystem::path temp_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("exabot_threshold_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

TEST(ThresholdRule, GivenTwentyCorrectEstimates_ThenTheNineteenthLargestConfidenceIsTheThreshold) {
  // Correct confidences 0.05, 0.10, ..., 1.00: 95 % of 20 = 19 must be accepted -> 0.10; the
  // wrong and modeless ones do not move it.
  std::vector<ConfidenceSample> s;
  for (int i = 1; i <= 20; ++i) s.push_back(correct(0.05F * static_cast<float>(i)));
  for (float c : {0.9F, 0.08F, 0.02F}) s.push_back(wrong(c));
  s.push_back(no_mode());
  const double t = threshold_keeping_correct(s);
  EXPECT_NEAR(t, 0.100, 1e-12);
  const ThresholdTally tally = apply_threshold(s, t);
  EXPECT_EQ(tally.accepted.correct, 19) << "exactly 95 %";
  EXPECT_EQ(tally.rejected.correct, 1);
  EXPECT_EQ(tally.accepted.incorrect, 1);  // 0.9
  EXPECT_EQ(tally.rejected.incorrect, 2);  // 0.08, 0.02
  EXPECT_EQ(tally.rejected.no_mode, 1);
  EXPECT_EQ(tally.accepted.comparisons + tally.rejected.comparisons, 24);
  EXPECT_EQ(tally.correct(), 20);
  EXPECT_EQ(tally.wrong(), 4);
  // 21 correct: ceil(19.95) = 20 must be accepted -> the 20th largest.
  s.push_back(correct(0.01F));
  EXPECT_NEAR(threshold_keeping_correct(s), 0.050, 1e-12);
  // keep everything: the smallest correct confidence, rounded down.
  EXPECT_NEAR(threshold_keeping_correct(s, 1.0), 0.010, 1e-12);
}

TEST(ThresholdRule, GivenConfidencesBetweenSteps_ThenTheThresholdIsRoundedDownAndStillAcceptsThem) {
  const std::vector<ConfidenceSample> s = {correct(0.2346F)};
  const double t = threshold_keeping_correct(s);
  EXPECT_NEAR(t, 0.234, 1e-12);
  EXPECT_EQ(apply_threshold(s, t).accepted.correct, 1);
  // A confidence exactly on a step stays there; equality is accepted.
  const std::vector<ConfidenceSample> q = {correct(0.25F), correct(0.25F)};
  EXPECT_DOUBLE_EQ(threshold_keeping_correct(q), 0.25);
  EXPECT_EQ(apply_threshold(q, 0.25).accepted.comparisons, 2);
  EXPECT_EQ(apply_threshold(q, 0.2501).rejected.comparisons, 2);
}

TEST(ThresholdRule, GivenNoCorrectEstimateOrABadFraction_ThenItThrows) {
  EXPECT_THROW((void)threshold_keeping_correct({wrong(0.5F), no_mode()}), std::invalid_argument);
  EXPECT_THROW((void)threshold_keeping_correct({correct(0.5F)}, 0.0), std::invalid_argument);
  EXPECT_THROW((void)threshold_keeping_correct({correct(0.5F)}, 1.5), std::invalid_argument);
  EXPECT_THROW((void)threshold_keeping_correct({correct(0.5F)}, 0.95, 0.0), std::invalid_argument);
}

ThresholdFile sample_file() {
  ThresholdFile f;
  f.value = 0.123;
  f.rule = keeping_correct_rule();
  f.dataset = "stromovka";
  f.dataset_dir = "../shared/data/stromovka";
  f.date = "2025-01-02";
  f.command = "exabot_feature_eval --dataset \"a b\" --calibrate-threshold x.yaml";
  f.counts = apply_threshold({correct(0.5F), correct(0.1F), wrong(0.2F), no_mode()}, 0.123);
  f.configuration = {{"detector", "star"}, {"max_features", "1000"}, {"ratio", "0.8"}, {"vote_weight", "none"}};
  return f;
}

TEST(ThresholdFile, GivenAWrittenFile_ThenReadingItGivesTheSameContent) {
  const auto path = temp_file("round_trip.yaml");
  const ThresholdFile f = sample_file();
  write_threshold_file(path, f);
  const ThresholdFile r = read_threshold_file(path);
  EXPECT_DOUBLE_EQ(r.value, 0.123);
  EXPECT_EQ(r.rule, f.rule);
  EXPECT_EQ(r.dataset, "stromovka");
  EXPECT_EQ(r.dataset_dir, f.dataset_dir);
  EXPECT_EQ(r.date, f.date);
  EXPECT_EQ(r.command, f.command);
  EXPECT_DOUBLE_EQ(r.tolerance_px, 35.0);
  EXPECT_EQ(r.configuration, f.configuration);
  EXPECT_EQ(r.counts.accepted.correct, 1);
  EXPECT_EQ(r.counts.accepted.incorrect, 1);
  EXPECT_EQ(r.counts.rejected.correct, 1);
  EXPECT_EQ(r.counts.rejected.no_mode, 1);
  // value is written with three decimals as a plain number
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\nvalue: 0.123\n"), std::string::npos) << text;
}

TEST(ThresholdFile, GivenMalformedFiles_ThenReadingThrowsNamingTheKey) {
  const auto path = temp_file("bad.yaml");
  write_threshold_file(path, sample_file());
  std::ifstream in(path);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    std::ofstream(path) << t;
  };
  const std::vector<std::pair<std::pair<std::string, std::string>, std::string>> cases = {
      {{"value: 0.123", "value: 1.5"}, "value must be within [0, 1]"},
      {{"value: 0.123", "value: high"}, "value 'high' is not a valid value"},
      {{"value: 0.123", "threshold: 0.123"}, "value is missing"},
      {{"accept: confidence >= value", "accept: confidence > value"}, "accept must be"},
      {{"no_mode: 1}", "no_mode: 2}"}, "counts.rejected do not add up"},
      {{"configuration:", "settings:"}, "configuration is missing"},
  };
  for (const auto& [edit, expected] : cases) {
    with(edit.first, edit.second);
    try {
      (void)read_threshold_file(path);
      ADD_FAILURE() << edit.second << " was accepted";
    } catch (const ThresholdFileError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << "names the file: " << e.what();
    }
  }
  EXPECT_THROW((void)read_threshold_file(temp_file("missing.yaml")), ThresholdFileError);
}

}  // namespace
}  // namespace exabot::feature_eval
