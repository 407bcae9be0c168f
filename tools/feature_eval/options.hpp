// exabot_feature_eval's command line: the options of every protocol, their flags and the
// checks between flags (a flag that only makes sense in another protocol is a usage error).
#pragma once

#include <string>

#include "exabot/cli/cli.hpp"

namespace exabot::feature_eval {

struct Options {
  std::string dataset, pairs_dataset;  // exactly one
  std::string detector = "star", extractor = "brief", method = "histogram";
  std::string json, grief_pairs, dump;
  int features = 1000, threads = 2, generations = 250, e = 2, bin_width = 20;
  float tolerance_px = 35.0f, ratio = 0.8f;
  float max_dy = -1.0f;         // < 0: no vertical-difference limit
  float calibrate_pct = -1.0f;  // < 0: e as given
  bool cross_check = false, all = false, cross_validate = false, no_sweep = false;
  // --method vote
  float weight_exponent = 0.5f, vertical_bin_px = 20.0f, separation_px = 60.0f, max_train_incorrect_pct = 0.5f;
  std::string confidence = "auto";
  float two_way_px = -1.0f;  // >= 0: a comparison and its reverse must agree within this
  bool with_brief = false, config_grid = false;
  double clahe = 0.0;
  int clahe_tiles = 8;
};

// Every flag of the program, bound to `o`, and the help's footer.
void add_flags(cli::App& app, Options& o);

// The checks between flags; throws cli::UsageError naming the flags.
void check(const Options& o);

}  // namespace exabot::feature_eval
