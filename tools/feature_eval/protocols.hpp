// The evaluation protocols of exabot_feature_eval (thesis Ch. 6 and the voting of issue 8/12):
// each scores one detector/descriptor on a data set and returns the tallies; report.hpp prints
// and writes them. Progress goes to stderr.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dataset.hpp"
#include "threshold.hpp"
#include "exabot/cli/json.hpp"
#include "options.hpp"

namespace exabot::feature_eval {

struct RunResult {
  std::string detector, descriptor, method;
  int features = 0;
  Tally total;
  std::vector<Tally> per_location;                  // one per ds.locations
  double ms_per_image = 0;                          // detection + description
  std::vector<std::pair<int, double>> by_features;  // features -> percent correct (thesis Fig. 6.18)
  std::string note;                                 // what each fold calibrated
  // --calibrate-threshold / --threshold-file: the threshold's tallies on this data set and where
  // the threshold came from ("chosen here by <rule>" or "<file>: chosen on <dataset> by <rule>").
  std::optional<ThresholdTally> threshold;
  std::string threshold_origin;
  cli::OrderedJson extra = cli::OrderedJson::object();  // further members of the JSON result
};

// Thesis ranking (Tables 6.1/6.2): every comparison matched and scored with histogram or
// epipolar voting; `sweep` adds by_features.
RunResult run_thesis(const Dataset& ds, const Options& o, const std::string& detector, const std::string& extractor,
                     bool sweep);
// --all: every detector/descriptor pair of the thesis' table, without the sweep.
std::vector<RunResult> run_thesis_all(const Dataset& ds, const Options& o);

// Fully held-out GRIEF (histogram/epipolar): each location scored with a pair set evolved on the
// other locations only (and, with --calibrate-e, e chosen on them).
RunResult run_grief_cross_validation(const Dataset& ds, const Options& o);

// --method vote without --cross-validate: every comparison voted, no confidence threshold; with
// --calibrate-threshold / --threshold-file also the landmark confidence threshold (threshold.hpp):
// chosen on ds and written, or read (its configuration must be this run's) and applied.
RunResult run_vote(const Dataset& ds, const Options& o);

// --method vote --cross-validate: leave-one-location-out; per fold the confidence kind, its
// threshold (and with --config-grid the voting configuration) are chosen on the training
// locations; grief pairs are evolved without the held-out location.
RunResult run_vote_cross_validation(const Dataset& ds, const Options& o);

}  // namespace exabot::feature_eval
