// exabot_experiment --report DIR: the run as one self-contained HTML page (exabot_report,
// tools/report): the trajectories (true and odometric), each drive's distance from the taught
// route along the way and per loop, the navigating component's confidence over time, the frames
// of the worst moments (re-rendered at the true pose with the route and the numbers drawn on
// them), the result and every composition parameter of every phase.
#pragma once

#include <filesystem>

#include "exabot/cli/json.hpp"
#include "options.hpp"
#include "report.hpp"

namespace exabot::experiment::app {

// Reads the phases' files in `out_dir` (<phase>_true.csv, _odom.csv, _confidence.csv) and writes
// o.report/report.html; returns the file. Throws ExperimentError or report::ReportError naming
// the file.
std::filesystem::path write_run_report(const Options& o, const Report& r, const cli::OrderedJson& json,
                                       const std::filesystem::path& out_dir);

}  // namespace exabot::experiment::app
