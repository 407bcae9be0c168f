// --config-grid: a predeclared grid of voting configurations (voted with BRIEF), every one voted
// on all comparisons; each fold then picks configuration, confidence kind and threshold on its
// training locations only (nested: nothing about the held-out location enters the choice).
#pragma once

#include <string>
#include <vector>

#include "dataset.hpp"
#include "options.hpp"
#include "voting.hpp"

namespace exabot::feature_eval {

struct GridConfig {
  double clahe = 0.0;
  int features = 1000;
  float ratio = 0.8f, vertical_px = 0.0f, exponent = 0.0f;
};

// Candidate vote sets: votes[c][k] is comparison k voted in configuration c, named names[c].
struct Candidates {
  std::vector<std::vector<VoteResult>> votes;
  std::vector<std::string> names;
  std::vector<GridConfig> configs;  // the grid's configurations (empty when not from the grid)
};

// The 32 configurations CLAHE 0/4 x 1000/3000 features x ratio 0.8/1.0 x vertical 0/20 px x
// exponent 0/0.5, in that nesting order, BRIEF votes of every comparison of `raw`.
Candidates grid_votes(const Dataset& raw, const Options& o);

}  // namespace exabot::feature_eval
