// exabot_feature_eval's command line: the options of every protocol, their flags and the
// checks between flags (a flag that only makes sense in another protocol is a usage error).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "exabot/cli/cli.hpp"
#include "exabot/teach_replay/config.hpp"

namespace exabot::feature_eval {

struct Options {
  std::string dataset, pairs_dataset;  // exactly one
  std::string detector = "star", extractor = "brief", method = "histogram";
  std::string json, grief_pairs, dump;
  int features = 1000, threads = 2, generations = 250, e = 2;
  float tolerance_px = 35.0f;
  float calibrate_pct = -1.0f;  // < 0: e as given
  bool cross_check = false, all = false, cross_validate = false, no_sweep = false;
  // The voting configuration (the teach_replay core's ReplayConfig, keys of replay_table()):
  // vote_defaults(), then the alias flags, then --set in order (resolve()). Its ratio,
  // bin_width_px and max_vertical_difference_px are also the histogram/epipolar protocols'
  // ratio, bin width and vertical-difference limit (the same flags).
  teach_replay::ReplayConfig vote;
  std::vector<std::string> sets;
  bool describe = false;
  cli::ParamAliases aliases;  // flags that are short names for one replay_table() key
  // --method vote
  float max_train_incorrect_pct = 0.5f;
  std::string confidence = "auto";
  float two_way_px = -1.0f;  // >= 0: a comparison and its reverse must agree within this
  bool with_brief = false, config_grid = false;
  double clahe = 0.0;
  int clahe_tiles = 8;
  // --method vote, issue 13: the landmark confidence threshold (threshold.hpp).
  std::string calibrate_threshold;  // write the threshold chosen on this data set here
  std::string threshold_file;       // apply this file's threshold
  std::string command_line;         // the program's arguments as given (recorded in the file)
};

// The navigator parameters (landmark_navigator keys: detector .. clahe_tiles and every
// replay_table() key, value as text) that a vote run's confidences depend on; what a threshold
// file records and --threshold-file compares.
std::vector<std::pair<std::string, std::string>> navigator_configuration(const Options& o);

// Every flag of the program, bound to `o`, and the help's footer.
void add_flags(cli::App& app, Options& o);

// o.vote from vote_defaults(), the alias flags given and --set (in order); a ConfigError is a
// cli::UsageError naming the flag or key.
void resolve(Options& o);

// The checks between flags; throws cli::UsageError naming the flags.
void check(const Options& o);

}  // namespace exabot::feature_eval
