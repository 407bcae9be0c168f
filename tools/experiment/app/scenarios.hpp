// The scenarios of exabot_experiment: a table of name, help summary and protocol (the phases it
// runs and what it reports). Route scenarios teach a waypoint route (teach.yaml) and replay it
// from one or more starts (replay.yaml); path_recovery runs path_follower (path_recovery.yaml).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "options.hpp"
#include "report.hpp"

namespace exabot::experiment::app {

struct Scenario {
  std::string name;
  std::string summary;  // for --help: thesis section, set-up, JSON members
  // Runs the scenario's phases with their outputs in `dir`; fills `report`.
  std::function<void(const Options&, const std::filesystem::path& dir, Report&)> run;
};

// Every scenario, in --help order.
const std::vector<Scenario>& scenarios();
std::vector<std::string> scenario_names();
// The scenario called `name`; throws ExperimentError for an unknown name.
const Scenario& scenario(const std::string& name);

}  // namespace exabot::experiment::app
