#pragma once
// The parameters of the hybrid mission (thesis Ch. 7): one table, mission_table(), declares each
// field once (key = field name, type, default, range, unit, description); the component shell
// declares it with Context::declare_table and adds only its own status_rate_hz and
// shutdown_after_save.

#include <string>

#include "exabot/config/param_table.hpp"

namespace exabot::mission {

using ConfigError = exabot::config::ConfigError;

// What the mission does at start().
enum class Autostart {
  kNone,    // wait for commands and goals (a goal loads map_path when no map is loaded)
  kTeach,   // START_TEACH(start_place) at once
  kReplay,  // START_REPLAY of map_path at once
};

// Ranges, units and descriptions: mission_table() (config.cpp).
struct MissionConfig {
  Autostart autostart = Autostart::kNone;
  std::string map_path;       // hybrid map directory: SAVE_MAP without argument writes it, replay reads it
  std::string staging_dir;    // where the landmark_mapper saves its segments ("" = <map dir>_staging)
  std::string start_place = "start";  // START_TEACH without argument names the first place so; replay starts there
  int loops = 1;              // a loop map (its chain returns to start_place) is replayed this many times
  // Lost handling: below its primitive's threshold the robot slows to slow_factor; continuously
  // below for lost_timeout_s the edge has failed (state lost, or a new route when going to a goal).
  // Calibrated on stromovka only (params/calibration/landmark_confidence.yaml: the largest threshold
  // accepting >= 95 % of the correct heading estimates; season_pair held out: 88.7 % correct among
  // accepted, 79.5 % wrong among rejected). The ctest mission_landmark_threshold_file checks they agree.
  double landmark_min_confidence = 0.189;
  double path_min_confidence = 0.3;
  double slow_factor = 0.5;
  double lost_timeout_s = 3.0;
  double replan_max_progress_m = 0.5;  // an edge that failed after more than this is not replanned
  double teach_input_timeout_s = 2.0;  // no /odom or camera frames for this long: warning
  double mapper_save_timeout_s = 10.0; // the landmark_mapper must report "saved" within this

  void validate() const;  // mission_table().validate(*this): throws ConfigError naming the key
  // The directory the landmark_mapper saves to when the hybrid map goes to `map_dir`:
  // staging_dir, or map_dir + "_staging" (trailing '/' of map_dir dropped).
  std::string staging_for(const std::string& map_dir) const;
};

const config::ParamTable<MissionConfig>& mission_table();

const char* to_string(Autostart autostart);

}  // namespace exabot::mission
