// What a run collects while its phases run, and the JSON made of it (exabot_experiment's
// result: the scenario's numbers, the odometry errors, every phase's result and simulator
// statistics, wall times and the --max-error check).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "exabot/cli/json.hpp"
#include "exabot/experiment/scenario_core.hpp"
#include "options.hpp"

namespace exabot::experiment::app {

// A phase as it ran: its composition's parameters after every edit of the run (the run report's
// parameter table, and the world and camera its frames are rendered with).
struct PhaseRecord {
  std::string name;
  struct Parameter {
    std::string component, key, value;  // value as YAML flow text
  };
  std::vector<Parameter> parameters;
  // The parameter's value, "" when the component or key is not in the composition.
  std::string value(const std::string& component, const std::string& key) const;
};

struct Report {
  cli::OrderedJson scenario_keys = cli::OrderedJson::object();  // the scenario's own members, in order
  cli::OrderedJson phases = cli::OrderedJson::object();         // name -> {wall_s, result, simulator}
  double checked_error_m = 0.0;  // the scenario's main error, checked by --max-error
  std::vector<PlotSeries> series;
  std::vector<Point2> reference;
  std::vector<PlotMarker> markers;
  // As the scenario's controller composition has them (head of the JSON).
  cli::OrderedJson odometry_errors;
  double fps = 0.0, forward_speed_mps = 0.0;
  std::optional<double> steering_gain_radps_per_px;  // landmark scenarios
  std::vector<PhaseRecord> phase_records;  // in the order run
};

// A JSON file's value: null when absent, its text as a string when it is not JSON.
cli::OrderedJson read_json_file(const std::filesystem::path& path);

// Whether the run passes --max-error (always without it).
bool passes(const Options& o, const Report& r);

// The result of a finished run. `out_dir` is named in it when the outputs are kept.
cli::OrderedJson run_json(const Options& o, const Report& r, double wall_s, const std::filesystem::path* out_dir);

// The result of --check-rerun: both runs' results and the trajectory files that differ.
cli::OrderedJson rerun_json(const Options& o, const std::vector<std::string>& differing_files,
                            const std::vector<cli::OrderedJson>& runs);

}  // namespace exabot::experiment::app
