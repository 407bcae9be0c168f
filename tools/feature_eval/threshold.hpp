// The landmark confidence threshold (issue 13): the hybrid mission treats the landmark
// navigator as lost while its status' confidence (teach_replay::status_confidence) is below a
// threshold. exabot_feature_eval --calibrate-threshold chooses it on a development data set by a
// pre-registered rule and writes it as a small YAML file (params/calibration/
// landmark_confidence.yaml); --threshold-file applies a given file to another data set.
// Middleware-free, no OpenCV: unit-tested on constructed samples.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace exabot::feature_eval {

// One comparison as the threshold sees it.
struct ConfidenceSample {
  float confidence = 0.0F;  // teach_replay::status_confidence of its histogram (0 without a mode)
  bool has_mode = false;    // the voting gave an estimate
  bool correct = false;     // ... within the tolerance of the truth (implies has_mode)
};

// The pre-registered rule (tools/feature_eval/README.md, issue 13): the largest threshold t such
// that at least keep_fraction of the correct samples are accepted (confidence >= t), i.e. the
// ceil(keep_fraction x n_correct)-th largest confidence of the correct samples, then rounded
// down to a multiple of step (so every sample accepted at the exact value is still accepted and
// the file holds a short decimal). Throws std::invalid_argument when no sample is correct or
// keep_fraction is not in (0, 1] or step <= 0.
inline constexpr double kKeepCorrectFraction = 0.95;
inline constexpr double kThresholdStep = 0.001;
double threshold_keeping_correct(const std::vector<ConfidenceSample>& samples, double keep_fraction = kKeepCorrectFraction,
                                 double step = kThresholdStep);
// The rule in words (the file's `rule`).
std::string keeping_correct_rule(double keep_fraction = kKeepCorrectFraction, double step = kThresholdStep);

// Counts on one side of the threshold.
struct ThresholdSide {
  int comparisons = 0, correct = 0, incorrect = 0, no_mode = 0;  // incorrect: a mode, not correct
  double pct(int v) const { return comparisons > 0 ? 100.0 * v / comparisons : 0.0; }
};
struct ThresholdTally {
  double threshold = 0.0;
  ThresholdSide accepted;  // confidence >= threshold
  ThresholdSide rejected;  // confidence < threshold (the mission: "slowed", then "lost")
  int correct() const { return accepted.correct + rejected.correct; }
  int wrong() const { return accepted.incorrect + rejected.incorrect + accepted.no_mode + rejected.no_mode; }
};
ThresholdTally apply_threshold(const std::vector<ConfidenceSample>& samples, double threshold);

// Malformed or unreadable threshold file; the message names the file and the key.
class ThresholdFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The file's content. `configuration`: the navigator parameters the confidences were computed
// with (key, value text, as the landmark_navigator declares them), in order.
struct ThresholdFile {
  double value = 0.0;  // accept when confidence >= value; [0, 1]
  std::string rule, dataset, dataset_dir, date, command;
  double tolerance_px = 35.0;  // correct: |estimate - truth| <= tolerance
  ThresholdTally counts;       // on the dataset, at value
  std::vector<std::pair<std::string, std::string>> configuration;
};
// YAML, written atomically (exabot::write_file_atomically; FileWriteError on failure).
void write_threshold_file(const std::filesystem::path& path, const ThresholdFile& file);
// Throws ThresholdFileError naming the file and the key for a missing or malformed entry, a
// value outside [0, 1] or counts that do not add up.
ThresholdFile read_threshold_file(const std::filesystem::path& path);

}  // namespace exabot::feature_eval
