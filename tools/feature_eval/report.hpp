// exabot_feature_eval's results: the Markdown table on stdout (the headings the READMEs quote)
// and the JSON document (--json).
#pragma once

#include <string>
#include <vector>

#include "dataset.hpp"
#include "exabot/cli/json.hpp"
#include "options.hpp"
#include "protocols.hpp"

namespace exabot::feature_eval {

// "%.1f" (the table's precision).
std::string fmt(double v);
// A float as the JSON number of its shortest decimal text (0.8f -> 0.8, not 0.800000011920929).
double json_number(float v);
// {"comparisons": n, "correct": %, "incorrect": %, "failure": %}, percentages to 0.1.
cli::OrderedJson tally_json(const Tally& t);

// One result as JSON: data set, pair, method, tallies (total, per location), timing, the
// protocol's extra members.
cli::OrderedJson result_json(const Dataset& ds, const RunResult& r, const Options& o);
// The --json document: the result itself, or {"results": [...]} for several.
cli::OrderedJson results_json(const Dataset& ds, const std::vector<RunResult>& results, const Options& o);

// The Markdown table (and per-location and by_features tables for one result) on stdout.
void print_table(const Dataset& ds, const std::vector<RunResult>& results, const Options& o);

}  // namespace exabot::feature_eval
