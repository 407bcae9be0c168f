// exabot_experiment: the thesis' closed-loop experiments in simulation. Each phase is a
// composition loaded from params/experiments/: robot.yaml (the simulator: world, camera,
// lock-step time, embedded ExaBot firmware on UDP; robot_io, the real driver over loopback UDP)
// followed by the phase's file (the navigation components under test, loaded from their
// libraries, and a scripted operator that only teaches by script and scores), run in this process
// through the Executor API. This program sets only what a run must (paths, port, domain, the
// scenario's world, start pose, route and seeds, and the command-line overrides). Results on
// stdout (JSON), progress on stderr; --json written atomically.
//
// This file is the command line and the run around a scenario (output folder, plot, JSON,
// --max-error, --check-rerun, --report); the scenarios and their protocols are app/scenarios.cpp,
// a phase is app/phase.cpp, the JSON app/report.cpp, the HTML report app/run_report.cpp.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/options.hpp"
#include "app/phase.hpp"
#include "app/report.hpp"
#include "app/run_report.hpp"
#include "app/scenarios.hpp"
#include "exabot/cli/cli.hpp"

namespace fs = std::filesystem;
namespace cli = exabot::cli;
using namespace exabot::experiment;
using namespace exabot::experiment::app;

namespace {

// ---------------------------------------------------------------------------------------------
// Command line

const char* kDescription =
    "Runs one of the thesis' closed-loop experiments in simulation: simulator (lock-step simulated\n"
    "time, rendered camera, simulated ExaBot firmware answering on loopback UDP), robot_io over UDP,\n"
    "the components under test (teach: a scripted driver and landmark_mapper; replay:\n"
    "landmark_navigator; path_recovery: path_follower; hybrid scenarios: the mission, cmd_mux,\n"
    "path_follower and landmark_mapper/landmark_navigator) and a scoring operator, as written in the\n"
    "compositions of params/experiments/. Distances used by the navigators come from /odom.\n"
    "The defaults of the overrides (--fps, --speed, --steering-gain, --path-*, --duration-s) are the\n"
    "compositions' values.";

// A number flag that overrides a composition value only when given.
CLI::Option* add_override(CLI::App& app, const std::string& name, std::optional<double>& target,
                          const std::string& value_name, const std::string& help, double lo, double hi) {
  return app.add_option_function<double>(name, [&target](const double& v) { target = v; }, help)
      ->type_name(value_name)
      ->check(cli::number_check<double>())
      ->check(cli::in_range(lo, hi));
}

std::string scenarios_help() {
  std::string text = "Scenarios:\n";
  for (const Scenario& s : scenarios()) text += "  " + s.name + ": " + s.summary + "\n";
  return text;
}

// Every flag of the program, bound to `o`; returns --domain (absent: $ROS_DOMAIN_ID or 90).
CLI::Option* add_flags(cli::App& app, Options& o) {
  auto& r = app.root();
  cli::add_choice(r, "--scenario", o.scenario, "NAME", "the experiment (below)", scenario_names())->required();
  cli::add_json_flag(r, o.json, "result JSON, written atomically (also printed on stdout)")->required();
  r.add_option("--out", o.out,
               "keep the outputs here: trajectories (CSV: taught, replayed (odometry), true), plot.svg, the taught "
               "map (default: a temporary folder, removed afterwards)")
      ->type_name("DIR");
  cli::add_number(r, "--loops", o.loops, "N", "square_convergence, hybrid_loop: replay loops, 1..100 (default 3)")
      ->check(cli::in_range(1, 100));
  cli::add_number(r, "--side", o.side_m, "M", "square_convergence: square side, 1..20 m (default 5)")
      ->check(cli::in_range(1.0, 20.0));
  cli::add_number(r, "--route-scale", o.route_scale, "S",
                  "long_route: scale the 32 m route, 0.2..1 (default 1; below 1 the route cuts through the corridor "
                  "walls, which the simulated robot drives through)")
      ->check(cli::in_range(0.2, 1.0));
  cli::add_duration_flag(r, o.duration_s, "path_recovery: simulated seconds, 2..3600 (path_recovery.yaml: 40)")
      ->check(cli::in_range(2.0, 3600.0));
  r.add_option("--goal", o.goal, "route: the place to go to (default plaza_ne; the map's places: start, plaza_sw, "
                                 "plaza_se, plaza_ne, plaza_nw, hall_door)")
      ->type_name("NAME");
  r.add_flag("--skip-landmark-only", o.skip_landmark_only,
             "hybrid_loop: do not teach the loop as a pure landmark route (landmark_only_map_bytes null)");
  cli::add_choice(r, "--lost-on", o.lost_on, "KIND", "lost: the camera goes dark in the middle of a landmark edge "
                  "(default) or of a path edge", {"landmark", "path"});
  add_override(r, "--fps", o.fps, "F", "camera frames per simulated second, 1..60 (robot.yaml: 10)", 1, 60);
  add_override(r, "--speed", o.speed_mps, "MPS",
               "forward speed of teach and replay, path_follower's maximum, 0.05..1 m/s (0.3)", 0.05, 1.0);
  add_override(r, "--steering-gain", o.steering_gain_radps_per_px, "C",
               "replay steering omega = C * mode, 0..0.1 rad/s per px (replay.yaml: 0.03; thesis 0.002, see README: "
               "at 320 px and whole-pulse wheel speeds 0.002 converges slowly)",
               0, 0.1);
  add_override(r, "--path-max-angular", o.path_max_angular_radps, "W",
               "path_recovery: angular command at path_follower output 1, 0.01..5 rad/s (0.8)", 0.01, 5.0);
  add_override(r, "--path-v-floor", o.path_v_floor, "V",
               "path_recovery: path_follower's V variance floor model.classify_min_variance[2], 1..1e6 grey "
               "levels^2 (path_recovery.yaml: 12000: sun shadows across the path stay path; the core's default "
               "800, tuned on camvid_val, loses the shaded path)",
               1, 1e6);
  cli::add_number(r, "--max-error", o.max_error_m, "M",
                  "exit 1 unless the scenario's main error is below M, 0.001..1000 m (ctest bound): square, "
                  "hybrid_loop: last loop_end_error_m; long_route: worst end_error_m; path_recovery: largest "
                  "|lateral error| after first coming within 0.25 m of the centreline (never recovering fails); "
                  "route: end_error_m (not arriving, or arriving without a replan, fails); path_entrance: max_offset_m (never on the path fails); "
                  "lost: distance_driven_lost_m (not stopping fails); hybrid_demo: the larger end error")
      ->check(cli::in_range(0.001, 1000.0));
  r.add_flag("--no-odometry-errors", [&o](std::int64_t) { o.odometry_errors = false; },
             "ideal wheels (default: robot.yaml's right wheel 1.5% larger, track 1% wider, slip)");
  auto* domain = cli::add_domain_flag(r, o.domain, "DDS domain of every phase (default $ROS_DOMAIN_ID, else 90)");
  cli::add_number(r, "--port", o.port, "P", "UDP port of the simulated ExaBot, 1024..65535 (default: a free loopback port)")
      ->check(cli::in_range(1024, 65535));
  r.add_option("--world-dir", o.world_dir, "folder of the world YAMLs (default params/worlds of the source tree)")
      ->type_name("DIR");
  r.add_option("--params-dir", o.params_dir,
               "folder of the experiment compositions (default params/experiments of the source tree)")
      ->type_name("DIR");
  cli::add_report_flag(r, o.report,
               "write the run as one self-contained HTML page DIR/report.html: trajectories, error along the route "
               "and per loop, confidence over time, frames of the worst moments, every parameter (not with "
               "--check-rerun)");
  cli::add_check_rerun_flag(r, o.check_rerun,
                            "run the scenario twice (into DIR/run_0 and run_1) and compare every phase's true and "
                            "odometric trajectory byte for byte; JSON: identical, differing_files, runs; exit 1 "
                            "unless identical (lock-step runs are repeatable)");
  app.footer(scenarios_help() +
             "Exit status: 0 ok, 1 failed (a phase failed, a file, --max-error not met, --check-rerun found a\n"
             "difference), 2 bad usage.");
  return domain;
}

// $ROS_DOMAIN_ID, else 90 (the experiments' own domain).
std::uint32_t domain_from_env() {
  const char* text = std::getenv("ROS_DOMAIN_ID");
  if (text == nullptr || *text == '\0') return 90;
  const auto d = cli::parse_number<std::uint32_t>(text);
  if (!d || *d > 232) throw cli::UsageError(std::string("ROS_DOMAIN_ID: '") + text + "' is not a domain 0..232");
  return *d;
}

// ---------------------------------------------------------------------------------------------
// One run, and the rerun check

// The outputs' folder: --out, or a temporary one removed at the end.
class OutputDir {
 public:
  OutputDir(const std::string& out, const std::string& temp_name)
      : temporary_(out.empty()),
        path_(temporary_ ? fs::temp_directory_path() / (temp_name + std::to_string(::getpid())) : fs::path(out)) {
    fs::create_directories(path_);
    path_ = fs::absolute(path_);
  }
  ~OutputDir() {
    std::error_code ec;
    if (temporary_) fs::remove_all(path_, ec);
  }
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  const fs::path& path() const { return path_; }
  bool kept() const { return !temporary_; }

 private:
  bool temporary_;
  fs::path path_;
};

// Runs the scenario with its outputs in `dir`; writes plot.svg there when `keep`, and the JSON to
// o.json. Returns the JSON and whether --max-error passed.
std::pair<cli::OrderedJson, bool> run_scenario(const Options& o, const fs::path& dir, bool keep) {
  const auto t_start = std::chrono::steady_clock::now();
  Report report;
  scenario(o.scenario).run(o, dir, report);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  cli::OrderedJson json = run_json(o, report, wall_s, keep ? &dir : nullptr);
  if (keep) write_file_atomic(dir / "plot.svg", svg_plot("exabot_experiment " + o.scenario, report.series, report.reference, report.markers));
  if (!o.report.empty()) {
    const auto t_report = std::chrono::steady_clock::now();
    const fs::path page = write_run_report(o, report, json, dir);
    std::cerr << "exabot_experiment: report " << fs::absolute(page).string() << " (written in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t_report).count() << " s)\n";
    json["report"] = fs::absolute(page).string();
  }
  cli::write_json(o.json, json);
  const bool pass = passes(o, report);
  if (!pass) {
    std::cerr << "exabot_experiment: " << o.scenario << " error " << report.checked_error_m
              << " m is not below --max-error " << o.max_error_m << "\n";
  }
  return {json, pass};
}

int run_once(const Options& o) {
  const OutputDir dir(o.out, "exabot_experiment_");
  const auto [json, pass] = run_scenario(o, dir.path(), dir.kept());
  std::cout << cli::to_text(json);
  return pass ? cli::kExitOk : cli::kExitFailed;
}

std::string file_bytes(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The CSV files of run_0 that differ in `other` (or are missing there), as "run_1/NAME".
std::vector<std::string> differing_csv(const fs::path& first, const fs::path& other) {
  std::vector<std::string> differing;
  for (const auto& entry : fs::directory_iterator(first)) {
    if (entry.path().extension() != ".csv") continue;
    const fs::path twin = other / entry.path().filename();
    if (!fs::exists(twin) || file_bytes(entry.path()) != file_bytes(twin)) {
      differing.push_back(other.filename().string() + "/" + entry.path().filename().string());
    }
  }
  return differing;
}

// --check-rerun: the scenario twice; the second run's trajectories must equal the first's.
int run_check_rerun(const Options& o) {
  const OutputDir base(o.out, "exabot_experiment_rerun_");
  std::vector<cli::OrderedJson> runs;
  bool all_pass = true;
  for (int k = 0; k < 2; ++k) {
    Options one = o;
    one.out = (base.path() / ("run_" + std::to_string(k))).string();
    one.json = (base.path() / ("run_" + std::to_string(k) + ".json")).string();
    fs::create_directories(one.out);
    std::cerr << "exabot_experiment: run " << k + 1 << " of 2\n";
    auto [json, pass] = run_scenario(one, one.out, true);
    runs.push_back(std::move(json));
    all_pass = all_pass && pass;
  }
  const std::vector<std::string> differing = differing_csv(base.path() / "run_0", base.path() / "run_1");
  const cli::OrderedJson json = rerun_json(o, differing, runs);
  cli::write_json(o.json, json);
  std::cout << cli::to_text(json);
  if (!differing.empty()) {
    std::cerr << "exabot_experiment: " << differing.size() << " trajectory files differ from the first run's\n";
    return cli::kExitFailed;
  }
  return all_pass ? cli::kExitOk : cli::kExitFailed;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_experiment", kDescription);
  Options o;
  o.world_dir = std::string(EXABOT_SOURCE_DIR) + "/params/worlds";
  o.params_dir = std::string(EXABOT_SOURCE_DIR) + "/params/experiments";
  CLI::Option* domain = add_flags(app, o);
  for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(argv[i]);
  return app.run(argc, argv, [&] {
    if (!o.report.empty() && o.check_rerun) throw cli::UsageError("--report: not with --check-rerun (one run, one report)");
    if (domain->count() == 0) o.domain = domain_from_env();
    if (o.port == 0) {
      o.port = free_udp_port();
      retry_taken_port(true);  // a free choice: another one if it is taken before the simulator binds it
    }
    return o.check_rerun ? run_check_rerun(o) : run_once(o);
  });
}
