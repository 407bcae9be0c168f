// exabot_feature_eval --calibrate-threshold FILE and --threshold-file FILE (issue 13), run as a
// user runs them on a small stromovka subset (months 1-4 of locations 1 and 2: 24 ordered
// comparisons): the calibration writes a threshold file whose counts are the run's; applying that
// file to the same images gives the same accepted / rejected tallies; a run with another
// configuration, or with a protocol the threshold does not apply to, is a usage error (exit 2).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "exabot/testkit/child_process.hpp"
#include "threshold.hpp"

namespace exabot::feature_eval {
namespace {

namespace fs = std::filesystem;

const std::string kTool = EXABOT_FEATURE_EVAL;
const std::string kStromovka = std::string(EXABOT_SOURCE_DIR) + "/../shared/data/stromovka";

struct ToolRun {
  int status;
  std::string out, err;
};

class ThresholdFlags : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("exabot_threshold_flags_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    const fs::path data = dir_ / "stromovka_subset";
    fs::create_directories(data / "images");
    fs::create_directories(data / "ground_truth");
    for (int location : {1, 2}) {
      for (int month = 1; month <= 4; ++month) {
        const std::string name = "0" + std::to_string(month) + "0" + std::to_string(location) + ".png";
        fs::create_symlink(fs::absolute(kStromovka + "/images/" + name), data / "images" / name);
      }
      const std::string gt = "location_" + std::to_string(location) + ".txt";
      fs::create_symlink(fs::absolute(kStromovka + "/ground_truth/" + gt), data / "ground_truth" / gt);
    }
    data_ = data.string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The navigator's default configuration (params/profiles/thesis.yaml), as the shipped file.
  std::vector<std::string> thesis(int features = 1000) const {
    return {"--dataset", data_, "--method", "vote", "--features", std::to_string(features), "--threads", "2",
            "--set", "vote_weight=none", "--set", "weight_exponent=1", "--set", "vertical_bin_width_px=0",
            "--set", "peak_by_window=false"};
  }
  ToolRun run(std::vector<std::string> args) {
    args.insert(args.begin(), kTool);
    const std::string base = (dir_ / ("run" + std::to_string(n_++))).string();
    exabot::testing::ChildProcess child(args, {.stdout_path = base + ".out", .stderr_path = base + ".err"});
    return ToolRun{child.wait(std::chrono::seconds(60)), child.out(), child.err()};
  }
  nlohmann::json json(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
  }
  static std::vector<std::string> plus(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }

  fs::path dir_;
  std::string data_;
  int n_ = 0;
};

TEST_F(ThresholdFlags, GivenACalibration_WhenItsFileIsAppliedToTheSameImages_ThenTheTalliesAreTheFilesCounts) {
  // WHEN the threshold is calibrated on the subset
  const fs::path file = dir_ / "threshold.yaml", cal_json = dir_ / "cal.json";
  const ToolRun cal = run(plus(thesis(), {"--calibrate-threshold", file.string(), "--json", cal_json.string()}));
  ASSERT_EQ(cal.status, 0) << cal.err;
  // THEN the file holds the rule, the data set, the command and the run's counts
  const ThresholdFile f = read_threshold_file(file);
  EXPECT_EQ(f.dataset, "stromovka_subset");
  EXPECT_EQ(f.rule, keeping_correct_rule());
  EXPECT_NE(f.command.find("--calibrate-threshold " + file.string()), std::string::npos) << f.command;
  EXPECT_EQ(f.counts.accepted.comparisons + f.counts.rejected.comparisons, 24);
  EXPECT_GE(f.counts.accepted.correct, 0.95 * f.counts.correct());
  const nlohmann::json c = json(cal_json)["threshold"];
  EXPECT_DOUBLE_EQ(c["value"].get<double>(), f.value);
  EXPECT_EQ(c["accepted"]["correct"].get<int>(), f.counts.accepted.correct);
  EXPECT_EQ(c["rejected"]["incorrect"].get<int>(), f.counts.rejected.incorrect);
  EXPECT_NE(cal.out.find("| accepted | " + std::to_string(f.counts.accepted.comparisons) + " |"), std::string::npos)
      << cal.out;
  std::map<std::string, std::string> config(f.configuration.begin(), f.configuration.end());
  EXPECT_EQ(config["max_features"], "1000");
  EXPECT_EQ(config["vote_weight"], "none");
  EXPECT_EQ(json(cal_json)["vote"]["orientation"], "navigator");

  // WHEN the file is applied to the same images THEN the same accepted / rejected tallies
  const fs::path apply_json = dir_ / "apply.json";
  const ToolRun apply = run(plus(thesis(), {"--threshold-file", file.string(), "--json", apply_json.string()}));
  ASSERT_EQ(apply.status, 0) << apply.err;
  const nlohmann::json a = json(apply_json)["threshold"];
  EXPECT_DOUBLE_EQ(a["value"].get<double>(), f.value);
  for (const auto& [side, counts] : {std::pair<const char*, ThresholdSide>{"accepted", f.counts.accepted},
                                     std::pair<const char*, ThresholdSide>{"rejected", f.counts.rejected}}) {
    EXPECT_EQ(a[side]["comparisons"].get<int>(), counts.comparisons) << side;
    EXPECT_EQ(a[side]["correct"].get<int>(), counts.correct) << side;
    EXPECT_EQ(a[side]["incorrect"].get<int>(), counts.incorrect) << side;
    EXPECT_EQ(a[side]["no_mode"].get<int>(), counts.no_mode) << side;
  }
  EXPECT_NE(a["origin"].get<std::string>().find("chosen on stromovka_subset"), std::string::npos) << a["origin"];

  // WHEN it is applied with another configuration THEN a usage error naming the parameter
  const ToolRun other = run(plus(thesis(500), {"--threshold-file", file.string()}));
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("calibrated with max_features 1000, this run has 500"), std::string::npos) << other.err;
}

TEST_F(ThresholdFlags, GivenAProtocolTheThresholdDoesNotApplyTo_ThenUsageError) {
  const std::string file = (dir_ / "x.yaml").string();
  for (const auto& extra : std::vector<std::vector<std::string>>{
           {"--calibrate-threshold", file, "--cross-validate", "--extractor", "brief"},
           {"--calibrate-threshold", file, "--two-way", "35"},
           {"--calibrate-threshold", file, "--threshold-file", file}}) {
    const ToolRun r = run(plus(thesis(), extra));
    EXPECT_EQ(r.status, 2) << extra[2] << ": " << r.err;
    EXPECT_FALSE(fs::exists(file)) << "nothing written";
  }
  const ToolRun histogram = run({"--dataset", data_, "--method", "histogram", "--threshold-file", file});
  EXPECT_EQ(histogram.status, 2);
  EXPECT_NE(histogram.err.find("--threshold-file needs --method vote"), std::string::npos) << histogram.err;
  // A missing file: a file error (exit 1) naming it.
  const ToolRun missing = run(plus(thesis(), {"--threshold-file", file}));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find(file), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace exabot::feature_eval
