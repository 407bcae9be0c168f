#include "threshold.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "exabot/executor/atomic_file.hpp"

namespace exabot::feature_eval {
namespace {

std::string three_decimals(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

void emit_side(YAML::Emitter& out, const char* name, const ThresholdSide& s) {
  out << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "comparisons" << YAML::Value << s.comparisons;
  out << YAML::Key << "correct" << YAML::Value << s.correct;
  out << YAML::Key << "incorrect" << YAML::Value << s.incorrect;
  out << YAML::Key << "no_mode" << YAML::Value << s.no_mode;
  out << YAML::EndMap;
}

}  // namespace

double threshold_keeping_correct(const std::vector<ConfidenceSample>& samples, double keep_fraction, double step) {
  if (!(keep_fraction > 0.0 && keep_fraction <= 1.0)) throw std::invalid_argument("keep_fraction must be in (0, 1]");
  if (!(step > 0.0)) throw std::invalid_argument("step must be > 0");
  std::vector<float> correct;
  for (const ConfidenceSample& s : samples) {
    if (s.correct) correct.push_back(s.confidence);
  }
  if (correct.empty()) throw std::invalid_argument("no correct estimate to keep");
  std::sort(correct.begin(), correct.end(), std::greater<>());
  // The k-th largest: k values are >= it; any larger value has fewer than k at or above it.
  const auto k = static_cast<std::size_t>(std::ceil(keep_fraction * static_cast<double>(correct.size()) - 1e-9));
  const double t = correct[std::max<std::size_t>(k, 1) - 1];
  // Rounded down to the step (the small epsilon keeps 0.25 at 0.25 despite 0.25 / 0.001 in binary).
  return std::floor(t / step + 1e-6) * step;
}

std::string keeping_correct_rule(double keep_fraction, double step) {
  char b[256];
  std::snprintf(b, sizeof b,
                "largest threshold accepting (confidence >= threshold) at least %g %% of the correct estimates, "
                "rounded down to %g",
                100.0 * keep_fraction, step);
  return b;
}

ThresholdTally apply_threshold(const std::vector<ConfidenceSample>& samples, double threshold) {
  ThresholdTally t;
  t.threshold = threshold;
  for (const ConfidenceSample& s : samples) {
    ThresholdSide& side = static_cast<double>(s.confidence) >= threshold ? t.accepted : t.rejected;
    ++side.comparisons;
    if (s.correct) {
      ++side.correct;
    } else if (s.has_mode) {
      ++side.incorrect;
    } else {
      ++side.no_mode;
    }
  }
  return t;
}

void write_threshold_file(const std::filesystem::path& path, const ThresholdFile& f) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "value" << YAML::Value << three_decimals(f.value);
  out << YAML::Key << "accept" << YAML::Value << "confidence >= value";
  out << YAML::Key << "rule" << YAML::Value << f.rule;
  out << YAML::Key << "dataset" << YAML::Value << f.dataset;
  out << YAML::Key << "dataset_dir" << YAML::Value << f.dataset_dir;
  out << YAML::Key << "tolerance_px" << YAML::Value << f.tolerance_px;
  out << YAML::Key << "counts" << YAML::Value << YAML::BeginMap;
  const ThresholdTally& c = f.counts;
  out << YAML::Key << "comparisons" << YAML::Value << c.accepted.comparisons + c.rejected.comparisons;
  out << YAML::Key << "correct" << YAML::Value << c.correct();
  out << YAML::Key << "incorrect" << YAML::Value << c.accepted.incorrect + c.rejected.incorrect;
  out << YAML::Key << "no_mode" << YAML::Value << c.accepted.no_mode + c.rejected.no_mode;
  emit_side(out, "accepted", c.accepted);
  emit_side(out, "rejected", c.rejected);
  out << YAML::EndMap;
  out << YAML::Key << "date" << YAML::Value << f.date;
  out << YAML::Key << "command" << YAML::Value << YAML::DoubleQuoted << f.command;
  out << YAML::Key << "configuration" << YAML::Value << YAML::BeginMap;
  for (const auto& [key, value] : f.configuration) out << YAML::Key << key << YAML::Value << value;
  out << YAML::EndMap;
  out << YAML::EndMap;
  if (!out.good()) throw ThresholdFileError("threshold file '" + path.string() + "': " + out.GetLastError());
  const std::string text =
      "# Landmark confidence threshold of the hybrid mission (issue 13), written by exabot_feature_eval\n"
      "# --calibrate-threshold (tools/feature_eval/README.md). The landmark_navigator's status confidence\n"
      "# (teach_replay::status_confidence: window votes / all votes, 0 without a mode) below `value` makes\n"
      "# the mission slow down, then give up; its parameter landmark_min_confidence defaults to `value`.\n"
      "# Valid for the navigator configuration below only.\n" +
      std::string(out.c_str()) + "\n";
  write_file_atomically(path, text);
}

ThresholdFile read_threshold_file(const std::filesystem::path& path) {
  const std::string where = "threshold file '" + path.string() + "'";
  if (!std::filesystem::is_regular_file(path)) throw ThresholdFileError(where + ": cannot open (no such file)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    throw ThresholdFileError(where + ": " + e.what());
  }
  if (!root.IsMap()) throw ThresholdFileError(where + ": expected a map at the top level");
  auto get = [&](const YAML::Node& parent, const std::string& key, const std::string& prefix, auto like) {
    const YAML::Node n = parent[key];
    if (!n || !n.IsScalar()) throw ThresholdFileError(where + ": " + prefix + key + " is missing or not a scalar");
    try {
      return n.as<decltype(like)>();
    } catch (const YAML::Exception&) {
      throw ThresholdFileError(where + ": " + prefix + key + " '" + n.Scalar() + "' is not a valid value");
    }
  };
  ThresholdFile f;
  f.value = get(root, "value", "", 0.0);
  if (!(f.value >= 0.0 && f.value <= 1.0)) throw ThresholdFileError(where + ": value must be within [0, 1]");
  if (get(root, "accept", "", std::string()) != "confidence >= value") {
    throw ThresholdFileError(where + ": accept must be 'confidence >= value'");
  }
  f.rule = get(root, "rule", "", std::string());
  f.dataset = get(root, "dataset", "", std::string());
  f.dataset_dir = get(root, "dataset_dir", "", std::string());
  f.tolerance_px = get(root, "tolerance_px", "", 0.0);
  f.date = get(root, "date", "", std::string());
  f.command = get(root, "command", "", std::string());
  const YAML::Node counts = root["counts"];
  if (!counts || !counts.IsMap()) throw ThresholdFileError(where + ": counts is missing or not a map");
  auto side = [&](const std::string& name) {
    const YAML::Node n = counts[name];
    if (!n || !n.IsMap()) throw ThresholdFileError(where + ": counts." + name + " is missing or not a map");
    ThresholdSide s;
    const std::string prefix = "counts." + name + ".";
    s.comparisons = get(n, "comparisons", prefix, 0);
    s.correct = get(n, "correct", prefix, 0);
    s.incorrect = get(n, "incorrect", prefix, 0);
    s.no_mode = get(n, "no_mode", prefix, 0);
    if (s.correct < 0 || s.incorrect < 0 || s.no_mode < 0 || s.correct + s.incorrect + s.no_mode != s.comparisons) {
      throw ThresholdFileError(where + ": counts." + name + " do not add up to its comparisons");
    }
    return s;
  };
  f.counts.threshold = f.value;
  f.counts.accepted = side("accepted");
  f.counts.rejected = side("rejected");
  const ThresholdTally& c = f.counts;
  if (get(counts, "comparisons", "counts.", 0) != c.accepted.comparisons + c.rejected.comparisons ||
      get(counts, "correct", "counts.", 0) != c.correct() ||
      get(counts, "incorrect", "counts.", 0) != c.accepted.incorrect + c.rejected.incorrect ||
      get(counts, "no_mode", "counts.", 0) != c.accepted.no_mode + c.rejected.no_mode) {
    throw ThresholdFileError(where + ": counts do not equal the sums of accepted and rejected");
  }
  const YAML::Node config = root["configuration"];
  if (!config || !config.IsMap() || config.size() == 0) {
    throw ThresholdFileError(where + ": configuration is missing or not a non-empty map");
  }
  for (auto it = config.begin(); it != config.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (!it->second.IsScalar()) throw ThresholdFileError(where + ": configuration." + key + " is not a scalar");
    f.configuration.emplace_back(key, it->second.Scalar());
  }
  return f;
}

}  // namespace exabot::feature_eval
