// The settings of one exabot_experiment run, as the command line leaves them
// (exabot_experiment.cpp). Unset overrides keep the compositions' values.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace exabot::experiment::app {

struct Options {
  std::string scenario;  // a name of scenarios() (scenarios.hpp)
  std::string json;      // result JSON (atomic)
  std::string out;       // outputs folder; empty: a temporary folder, removed afterwards
  int loops = 3;         // square_convergence: replay loops
  double side_m = 5.0;   // square_convergence: square side
  double route_scale = 1.0;  // long_route: scale of the 32 m route
  double duration_s = 0.0;   // path_recovery: simulated s; 0 = path_recovery.yaml's
  std::string goal;          // route: the goal place ("" = the scenario's)
  bool skip_landmark_only = false;  // hybrid_loop: no landmark-only teach (landmark_only_map_bytes null)
  std::string lost_on = "landmark";  // lost: the camera fault on a landmark edge or a path edge
  std::optional<double> fps, speed_mps, steering_gain_radps_per_px, path_max_angular_radps, path_v_floor;
  double max_error_m = 0.0;  // > 0: exit 1 unless the scenario's checked error is below it
  bool odometry_errors = true;
  std::uint32_t domain = 90;  // DDS domain of every phase
  int port = 0;               // UDP port of the simulated ExaBot; 0 = a free loopback port
  std::string world_dir, params_dir;
  bool check_rerun = false;  // run twice, compare every trajectory file
  std::string report;        // --report DIR: DIR/report.html (run_report.hpp); empty = none
  std::string command_line;  // as typed (the report's subtitle)
};

}  // namespace exabot::experiment::app
