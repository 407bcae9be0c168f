// One phase of an experiment: robot.yaml's simulator and robot_io followed by a phase file of
// params/experiments/ (the components under test and the operator), edited for the run and
// executed in this process through the Executor API.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "exabot/cli/json.hpp"
#include "exabot/executor/executor.hpp"
#include "options.hpp"
#include "report.hpp"

namespace exabot::experiment::app {

// Parameter values as the executor reads them back: the shortest text that parses to exactly
// `v` (the executor parses scalars with strtod), so an edited composition runs the same numbers.
YAML::Node number(double v);
YAML::Node integer(long long v);
YAML::Node numbers(const std::vector<double>& v);

// Editing a loaded composition; a missing component or parameter throws ExperimentError naming it.
bool has_component(const CompositionSpec& spec, const std::string& name);
void set(CompositionSpec& spec, const std::string& component, const std::string& key, const YAML::Node& value);
void set(CompositionSpec& spec, const std::string& component, const std::string& key, const std::string& value);
double get_double(CompositionSpec& spec, const std::string& component, const std::string& key);
YAML::Node get(CompositionSpec& spec, const std::string& component, const std::string& key);
const std::string& class_of(CompositionSpec& spec, const std::string& component);

// robot.yaml followed by the components of `phase_file` (both under --params-dir), with the
// run's port, domain and the command-line overrides applied where their component is.
CompositionSpec load_phase(const Options& o, const std::string& phase_file, const std::string& phase_name);

// The odometry errors of a run, as its simulator has them.
cli::OrderedJson odometry_errors_json(CompositionSpec& spec);

// A loopback UDP port nobody uses now, from the kernel's ephemeral range.
int free_udp_port();
// on: the run's port was a free choice (no --port), so a phase whose simulator finds it taken
// is run again on another free port (twice at most); a given --port is never changed.
void retry_taken_port(bool on);

// Points the phase's outputs into `dir` (<name>_result.json, <name>_true.csv, <name>_odom.csv,
// <name>_sim_stats.json), runs it to its end and records it in `report.phases`; returns the
// operator's result. Throws ExperimentError when the phase fails or leaves no result.
YAML::Node run_phase(CompositionSpec spec, const std::string& name, const std::filesystem::path& dir, Report& report);

}  // namespace exabot::experiment::app
