// exabot_experiment: the thesis' closed-loop experiments in simulation, each a composition of
// the simulator (world, camera, lock-step time, embedded ExaBot firmware on UDP), robot_io
// (the real driver, over loopback UDP), the navigation components under test (landmark_mapper,
// landmark_navigator, path_follower, loaded from their libraries) and a scripted operator that
// only teaches by script and scores, run in this process through the Executor API. Results on
// stdout (JSON), progress on stderr; --json written atomically.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "exabot/executor/executor.hpp"
#include "exabot/experiment/scenario_core.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/sim/world.hpp"
#include "exabot/teach_replay/navigator.hpp"
#include "exabot/teach_replay/teacher.hpp"

namespace fs = std::filesystem;
using namespace exabot;
using namespace exabot::experiment;

namespace {

const char* kUsage = R"(Usage: exabot_experiment --scenario NAME --json FILE [options]

Runs one of the thesis' closed-loop experiments in simulation: simulator (lock-step simulated
time, rendered camera, simulated ExaBot firmware answering on loopback UDP), robot_io over UDP,
the components under test (teach: a scripted driver and landmark_mapper; replay:
landmark_navigator; path_recovery: path_follower) and a scoring operator. Distances used by the
navigators come from /odom.

Scenarios:
  square_convergence  thesis 5.5.3: teach a 5 m square, start 1 m to the right, replay N loops;
                      JSON loop_end_error_m (one per loop). Thesis < 0.05 m after 3; target < 0.03 m.
  path_recovery       thesis 4.9.2: start 0.5 m off and 30 deg away from the park's path loop;
                      JSON lateral_error_m over time, recovered_after_s (first within
                      0.25 m of the centreline), settled_after_s (within it for good).
  long_route          thesis 5.5.1: 32 m indoor route of 4 segments, replayed from the start and
                      from 0.3 m to the right; JSON end_error_m and end_error_percent.
  park_demo           `make demo`: teach a 13 m route of 3 segments from the park's path spur
                      into the plaza, replay it from 0.3 m to the right; JSON end_error_m.

Options:
  --scenario NAME     square_convergence | path_recovery | long_route (required)
  --json FILE         result JSON, written atomically (required)
  --out DIR           trajectories (CSV: taught, replayed (odometry), true) and plot.svg; also the
                      taught map (default: a temporary folder, removed afterwards)
  --loops N           square_convergence: replay loops (default 3)
  --side M            square_convergence: square side, m (default 5)
  --route-scale S     long_route: scale the 32 m route (default 1.0; below 1 the route cuts
                      through the corridor walls, which the simulated robot drives through)
  --duration S        path_recovery: simulated seconds (default 40)
  --fps F             camera frames per simulated second (default 10)
  --speed MPS         forward speed of teach and replay (default 0.3)
  --steering-gain C   replay steering omega = C * mode, rad/s per px (default 0.03; thesis 0.002,
                      see README: at 320 px and whole-pulse wheel speeds 0.002 converges slowly)
  --path-max-angular W  path_recovery: angular command at path_follower output 1, rad/s (default 0.8)
  --path-v-floor V    path_recovery: path_follower's V variance floor model.classify_min_variance[2],
                      grey levels^2 (default 12000: sun shadows across the path stay path; the
                      core's default 800, tuned on camvid_val, loses the shaded path)
  --max-error M       exit 1 unless the scenario's main error is below M (ctest bound):
                      square: last loop_end_error_m; long_route: worst end_error_m;
                      path_recovery: largest |lateral error| after first coming within
                      0.25 m of the centreline (never recovering fails)
  --no-odometry-errors  ideal wheels (default: right wheel 1.5% larger, track 1% wider, slip)
  --domain N          DDS domain (default $ROS_DOMAIN_ID or 90)
  --port P            UDP port of the simulated ExaBot (default: a free loopback port)
  --world-dir DIR     folder of the world YAMLs (default params/worlds of the source tree)
  --repeat N          run the scenario N times (into DIR/run_K, default a temporary folder)
                      and compare every phase's true and odometric trajectory with the first
                      run's, byte for byte; JSON: identical, differing_files, runs; exit 1
                      unless all are identical (lock-step runs are repeatable)
  -h, --help          this text
)";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  std::string scenario, json, out;
  int loops = 3;
  double side_m = 5.0, route_scale = 1.0, duration_s = 40.0, fps = 10.0, speed_mps = 0.3;
  double max_error_m = -1.0;
  double steering_gain = 0.03;  // rad/s per px; the square converges faster than with 0.02 (README)
  double path_max_angular_radps = 0.8;
  // path_follower's V variance floor (grey levels^2): the park's hard sun shadows darken the
  // path by 35 %, which the core's default 800 (tuned on camvid_val) classifies as not path.
  double path_v_floor = 12000.0;
  bool odometry_errors = true;
  int domain = 90;
  int port = 0;
  std::string world_dir;
  int repeat = 1;
};

double to_double(const std::string& flag, const std::string& v) {
  try {
    std::size_t n = 0;
    const double d = std::stod(v, &n);
    if (n != v.size() || !std::isfinite(d)) throw std::invalid_argument(v);
    return d;
  } catch (const std::exception&) {
    throw UsageError(flag + ": expected a number, got '" + v + "'");
  }
}

// A loopback UDP port nobody uses now, from the kernel's ephemeral range (above the DDS ports
// of domains 0..100, which a pid-derived port could hit). Released before the simulator binds
// it; the window in which another process could take it is a few milliseconds.
int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok) throw std::runtime_error(std::string("no free loopback UDP port: ") + std::strerror(err));
  return ntohs(addr.sin_port);
}

Options parse(int argc, char** argv) {
  Options o;
  if (const char* d = std::getenv("ROS_DOMAIN_ID"); d && *d) o.domain = std::atoi(d);
  o.port = 0;  // 0: a free port chosen by the kernel (free_udp_port)
  o.world_dir = std::string(EXABOT_SOURCE_DIR) + "/params/worlds";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(a + ": missing value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (a == "--scenario") {
      o.scenario = value();
    } else if (a == "--json") {
      o.json = value();
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--loops") {
      const double v = to_double(a, value());
      if (v < 1 || v > 100 || v != std::floor(v)) throw UsageError("--loops: expected an integer 1..100");
      o.loops = static_cast<int>(v);
    } else if (a == "--side") {
      o.side_m = to_double(a, value());
      if (o.side_m < 1 || o.side_m > 20) throw UsageError("--side: expected 1..20 m");
    } else if (a == "--route-scale") {
      o.route_scale = to_double(a, value());
      if (o.route_scale < 0.2 || o.route_scale > 1.0) throw UsageError("--route-scale: expected 0.2..1 (the world is 32 m)");
    } else if (a == "--duration") {
      o.duration_s = to_double(a, value());
      if (o.duration_s < 2 || o.duration_s > 3600) throw UsageError("--duration: expected 2..3600 s");
    } else if (a == "--fps") {
      o.fps = to_double(a, value());
      if (o.fps < 1 || o.fps > 60) throw UsageError("--fps: expected 1..60");
    } else if (a == "--speed") {
      o.speed_mps = to_double(a, value());
      if (o.speed_mps < 0.05 || o.speed_mps > 1.0) throw UsageError("--speed: expected 0.05..1 m/s");
    } else if (a == "--max-error") {
      o.max_error_m = to_double(a, value());
      if (o.max_error_m <= 0) throw UsageError("--max-error: expected > 0 m");
    } else if (a == "--steering-gain") {
      o.steering_gain = to_double(a, value());
      if (o.steering_gain < 0 || o.steering_gain > 0.1) throw UsageError("--steering-gain: expected 0..0.1 rad/s per px");
    } else if (a == "--path-max-angular") {
      o.path_max_angular_radps = to_double(a, value());
      if (o.path_max_angular_radps <= 0 || o.path_max_angular_radps > 5) throw UsageError("--path-max-angular: expected (0, 5] rad/s");
    } else if (a == "--path-v-floor") {
      o.path_v_floor = to_double(a, value());
      if (o.path_v_floor <= 0 || o.path_v_floor > 1e6) throw UsageError("--path-v-floor: expected (0, 1e6] grey levels^2");
    } else if (a == "--no-odometry-errors") {
      o.odometry_errors = false;
    } else if (a == "--domain") {
      o.domain = static_cast<int>(to_double(a, value()));
      if (o.domain < 0 || o.domain > 232) throw UsageError("--domain: expected 0..232");
    } else if (a == "--port") {
      o.port = static_cast<int>(to_double(a, value()));
      if (o.port < 1024 || o.port > 65535) throw UsageError("--port: expected 1024..65535");
    } else if (a == "--world-dir") {
      o.world_dir = value();
    } else if (a == "--repeat") {
      const double v = to_double(a, value());
      if (v < 1 || v > 10 || v != std::floor(v)) throw UsageError("--repeat: expected an integer 1..10");
      o.repeat = static_cast<int>(v);
    } else {
      throw UsageError("unknown argument '" + a + "' (see --help)");
    }
  }
  if (o.scenario.empty()) throw UsageError("--scenario is required (see --help)");
  if (o.scenario != "square_convergence" && o.scenario != "path_recovery" && o.scenario != "long_route" &&
      o.scenario != "park_demo") {
    throw UsageError("--scenario: unknown scenario '" + o.scenario +
                     "' (square_convergence, path_recovery, long_route, park_demo)");
  }
  if (o.json.empty()) throw UsageError("--json FILE is required");
  if (o.port == 0) o.port = free_udp_port();
  return o;
}

// The realistic odometry errors of every run (Borenstein's systematic + random classes).
struct Errors {
  double right_wheel_scale = 1.015, left_wheel_scale = 1.0, track_width_scale = 1.01, slip_stddev = 0.05;
};

std::string errors_json(const Errors& e) {
  std::ostringstream s;
  s << "{\"right_wheel_scale\": " << e.right_wheel_scale << ", \"left_wheel_scale\": " << e.left_wheel_scale
    << ", \"track_width_scale\": " << e.track_width_scale << ", \"slip_stddev_per_pid_period\": " << e.slip_stddev
    << ", \"note\": \"true/nominal; robot_io and the navigators use the nominal geometry\"}";
  return s.str();
}

std::string list(const std::vector<double>& v) {
  std::ostringstream s;
  s << std::setprecision(9) << '[';
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << ']';
  return s.str();
}

// One phase: simulator + robot_io + the components under test + a scripted/scoring operator;
// returns the operator's result (parsed JSON).
struct Phase {
  std::string name;        // teach, replay, replay_offset, path
  std::string world;       // file
  double offset_right_m = 0, offset_yaw_deg = 0;
  std::uint64_t slip_seed = 1;
  std::string operator_class;
  std::string operator_params;  // YAML lines, indented 6
  std::string sim_params;       // more simulator YAML lines, indented 6 (e.g. a start pose)
  std::string components;       // the components under test, YAML list entries indented 2
  bool controller_answers_odom = false;  // landmark_navigator: a cmd_vel on every /odom
};

// robot_io's command tick in the lock-step compositions, on simulated time (use_sim_time).
constexpr double kCommandRateHz = 100.0;

YAML::Node run_phase(const Options& o, const Errors& e, const Phase& p, const fs::path& dir, double& wall_s,
                     YAML::Node& sim_stats) {
  const fs::path result = dir / (p.name + "_result.json");
  const fs::path stats = dir / (p.name + "_sim_stats.json");
  fs::remove(result);
  std::ostringstream y;
  y << std::setprecision(9);
  y << "name: exabot_experiment_" << p.name << "\ndomain: " << o.domain
    << "\nthreads: 3\ntransport: default\nuse_sim_time: true\nannounce_ros_graph: false\ncomponents:\n";
  y << "  - name: simulator\n    plugin: {library: exabot_simulator_component, class: exabot::sim::Simulator}\n"
    << "    parameters:\n      world: \"" << p.world << "\"\n      fps: " << o.fps
    // A generous gate: a loaded machine may take far longer than 200 ms to answer a frame, and a
    // gate that opens without the answer changes the run (issue 6: same result under load).
    << "\n      mode: lockstep\n      lockstep_timeout_ms: 3000\n      lockstep_command_period_ms: " << 1000.0 / kCommandRateHz
    << "\n      lockstep_wait_cmd_after_odom: " << (p.controller_answers_odom ? "true" : "false")
    << "\n      bind_address: 127.0.0.1\n      port: " << o.port
    << "\n      start_offset_right_m: " << p.offset_right_m << "\n      start_offset_yaw_deg: " << p.offset_yaw_deg
    << "\n      right_wheel_scale: " << e.right_wheel_scale << "\n      left_wheel_scale: " << e.left_wheel_scale
    << "\n      track_width_scale: " << e.track_width_scale << "\n      slip_stddev: " << e.slip_stddev
    << "\n      slip_seed: " << p.slip_seed << "\n      stats_path: \"" << stats.string() << "\"\n" << p.sim_params;
  // robot_io ticks and watches on simulated time here (use_sim_time), so its timeouts are
  // simulated seconds; the acceleration limits stay at their maxima and leave the dynamics
  // to the emulated PID and motors, as before.
  y << "  - name: robot_io\n    plugin: {library: exabot_robot_io_component, class: exabot::robot_io::RobotIo}\n"
    << "    parameters:\n      link: udp\n      robot_address: 127.0.0.1\n      robot_port: " << o.port
    << "\n      command_rate_hz: " << kCommandRateHz << "\n      poll_period_ms: 1.0\n      max_accel_m_s2: 50.0"
    << "\n      max_angular_accel_rad_s2: 500.0\n      dead_band_pulses: 1\n      dead_band_mode: minimum"
    << "\n      cmd_timeout_ms: 1000.0\n      telemetry_timeout_ms: 1000.0\n";
  y << p.components;
  y << "  - name: operator\n    plugin: {library: exabot_experiment_component, class: " << p.operator_class << "}\n"
    << "    parameters:\n      result_path: \"" << result.string() << "\"\n      truth_csv: \""
    << (dir / (p.name + "_true.csv")).string() << "\"\n      odom_csv: \"" << (dir / (p.name + "_odom.csv")).string()
    << "\"\n" << p.operator_params;
  std::cerr << "exabot_experiment: phase '" << p.name << "' (world " << p.world << ", offset " << p.offset_right_m
            << " m right, " << p.offset_yaw_deg << " deg)\n";
  const auto t0 = std::chrono::steady_clock::now();
  int rc = 0;
  {
    Executor ex(parse_composition(y.str(), "exabot_experiment:" + p.name));
    ex.load();
    ex.start();
    rc = ex.spin();
    ex.shutdown();
  }
  wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!fs::exists(result)) throw ExperimentError("phase '" + p.name + "' ended (code " + std::to_string(rc) + ") without a result");
  YAML::Node r = YAML::LoadFile(result.string());
  if (rc != 0) throw ExperimentError("phase '" + p.name + "' failed: " + r["reason"].as<std::string>("?"));
  sim_stats = fs::exists(stats) ? YAML::LoadFile(stats.string()) : YAML::Node();
  std::cerr << "exabot_experiment: phase '" << p.name << "' done in " << std::fixed << std::setprecision(1) << wall_s
            << " s wall, " << r["sim_time_s"].as<double>(0) << " s simulated\n";
  std::cerr.unsetf(std::ios::fixed);
  return r;
}

// landmark_mapper teaching from the camera and /odom; the TeachOperator tells it when.
std::string mapper_entry() {
  return "  - name: landmark_mapper\n    plugin: {library: exabot_landmark_mapper_component, class: "
         "exabot::landmark_mapper::LandmarkMapper}\n"
         "    parameters:\n      save_on_stop: false\n      max_features: 1000\n"
         // lock-step: the latest /odom is the pose of the frame (time stands still until the
         // frame is answered), so waiting for a newer one would only wait for the wall clock
         "      odom_wait_ms: 0.0\n"
         "    remappings: {image_raw: /camera/image_raw, odom: /odom}\n";
}

// landmark_navigator replaying `map_dir` at once (autostart), cmd_vel on /cmd_vel.
std::string navigator_entry(const Options& o, const fs::path& map_dir) {
  std::ostringstream s;
  s << std::setprecision(9) << "  - name: landmark_navigator\n    plugin: {library: exabot_landmark_navigator_component, class: "
    << "exabot::landmark_navigator::LandmarkNavigator}\n    parameters:\n      map_path: \"" << map_dir.string()
    << "\"\n      autostart: true\n      max_features: 1000\n      odom_wait_ms: 0.0\n      forward_speed_mps: " << o.speed_mps
    << "\n      steering_gain_radps_per_px: " << o.steering_gain
    // Wheel speeds are whole pulses per PID period (0.0395 m/s): below 0.22 rad/s a turn in
    // place rounds to zero, so the thesis' 1.5/s stalls 0.15 rad short of the azimuth; 10/s
    // stalls below 0.022 rad, inside the 0.03 rad tolerance.
    << "\n      turn_gain_per_s: 10.0\n"
    << "    remappings: {image_raw: /camera/image_raw, odom: /odom, cmd_vel: /cmd_vel}\n";
  return s.str();
}

// path_follower on the camera, cmd_vel on /cmd_vel.
std::string path_follower_entry(const Options& o) {
  std::ostringstream s;
  s << std::setprecision(9) << "  - name: path_follower\n    plugin: {library: exabot_path_follower_component, class: "
    << "exabot::path_follower::PathFollower}\n    parameters:\n      max_linear_m_s: " << o.speed_mps
    << "\n      max_angular_rad_s: " << o.path_max_angular_radps << "\n      model.classify_min_variance: [400.0, 400.0, "
    << o.path_v_floor << "]\n"
    << "    remappings: {image_raw: /camera/image_raw, cmd_vel: /cmd_vel}\n";
  return s.str();
}

// The map replayed: the taught map `loops` times in a row. The map's azimuths are odometric
// headings of one teach loop; on loop k the odometry has drifted k times the loop's drift
// (measured at the teach's loop closure), so that loop's azimuths are shifted by it (with a
// 1.5 % wheel error the odometry turns ~94 degrees per 20 m loop). Returns segments per loop.
int write_replay_map(const fs::path& taught, const fs::path& out, int loops, double loop_drift_rad) {
  const maps::TopologicalMap map = maps::load_map(taught);
  const std::vector<maps::LandmarkSegment> segments = teach_replay::landmark_segments(map);
  if (segments.empty()) throw ExperimentError("the taught map '" + taught.string() + "' has no segment");
  maps::TopologicalMap replay(map.descriptor_type());
  for (int k = 0; k < loops; ++k) {
    for (maps::LandmarkSegment seg : segments) {
      seg.azimuth_rad = teach_replay::wrap_angle_rad(seg.azimuth_rad + k * loop_drift_rad);
      replay.append_edge(std::move(seg));
    }
  }
  maps::save_map(replay, out);
  return static_cast<int>(segments.size());
}

// A small JSON file's text, without the trailing newline ("null" when absent).
std::string file_text(const fs::path& path) {
  std::ifstream f(path);
  if (!f) return "null";
  std::stringstream ss;
  ss << f.rdbuf();
  std::string t = ss.str();
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  return t.empty() ? "null" : t;
}

std::vector<TrajectorySample> odom_in_world(const std::vector<TrajectorySample>& odom, const TrajectorySample& start) {
  std::vector<TrajectorySample> out;
  const double c = std::cos(start.yaw_rad), s = std::sin(start.yaw_rad);
  for (const auto& p : odom) {
    out.push_back({p.time_s, start.x_m + c * p.x_m - s * p.y_m, start.y_m + s * p.x_m + c * p.y_m, wrap_rad(p.yaw_rad + start.yaw_rad)});
  }
  return out;
}

std::string route_params(const std::vector<Point2>& route) {
  std::ostringstream s;
  s << std::setprecision(9) << "      route_x_m: [";
  for (std::size_t i = 0; i < route.size(); ++i) s << (i ? ", " : "") << route[i].x_m;
  s << "]\n      route_y_m: [";
  for (std::size_t i = 0; i < route.size(); ++i) s << (i ? ", " : "") << route[i].y_m;
  s << "]\n";
  return s.str();
}

int run(const Options& o) {
  const auto t_start = std::chrono::steady_clock::now();
  Errors e;
  if (!o.odometry_errors) e = Errors{1.0, 1.0, 1.0, 0.0};
  bool temp_dir = o.out.empty();
  fs::path dir = temp_dir ? fs::temp_directory_path() / ("exabot_experiment_" + std::to_string(::getpid())) : fs::path(o.out);
  fs::create_directories(dir);
  dir = fs::absolute(dir);
  std::ostringstream json;
  json << std::setprecision(9) << "{\"scenario\": \"" << o.scenario << "\", \"odometry_errors\": " << errors_json(e)
       << ", \"fps\": " << o.fps << ", \"forward_speed_mps\": " << o.speed_mps
       << ", \"steering_gain_radps_per_px\": " << o.steering_gain;
  double main_error = 0;
  std::vector<PlotSeries> series;
  std::vector<Point2> reference;
  std::vector<std::string> phase_json;
  auto add_phase = [&](const std::string& name, const YAML::Node&, double wall, const YAML::Node&) {
    phase_json.push_back("\"" + name + "\": {\"wall_s\": " + std::to_string(wall) +
                         ", \"result\": " + file_text(dir / (name + "_result.json")) +
                         ", \"simulator\": " + file_text(dir / (name + "_sim_stats.json")) + "}");
  };
  const fs::path map_dir = dir / "map";

  if (o.scenario == "square_convergence" || o.scenario == "long_route" || o.scenario == "park_demo") {
    const bool square = o.scenario == "square_convergence";
    const bool park = o.scenario == "park_demo";
    const std::string world =
        o.world_dir + (square ? "/square.yaml" : park ? "/park.yaml" : "/indoor_route.yaml");
    // The park demo starts on the spur facing the plaza (east), not at the world's loop start.
    const std::string start_params =
        park ? "      start_from_world: false\n      start_x_m: 10.0\n      start_y_m: 0.0\n      start_yaw_deg: 0.0\n" : "";
    std::vector<Point2> route;
    if (park) {
      route = {{10, 0}, {17, 0}, {17, 3}, {14, 3}};
    } else if (square) {
      const double a = o.side_m;
      route = {{0, 0}, {a, 0}, {a, a}, {0, a}, {0, 0}};
    } else {
      const double k = o.route_scale;  // 32 m: 10 + 8 + 6 + 8 (params/worlds/indoor_route.yaml)
      route = {{0, 0}, {10 * k, 0}, {10 * k, 8 * k}, {4 * k, 8 * k}, {4 * k, 16 * k}};
    }
    reference = route;
    double route_len = 0;
    for (std::size_t i = 1; i < route.size(); ++i) route_len += std::hypot(route[i].x_m - route[i - 1].x_m, route[i].y_m - route[i - 1].y_m);
    std::ostringstream tp;
    tp << std::setprecision(9) << "      map_dir: \"" << map_dir.string() << "\"\n      forward_speed_mps: " << o.speed_mps
       << "\n      max_sim_time_s: 900\n      close_loop: " << (square ? "true" : "false") << "\n" << route_params(route);
    Phase teach{"teach", world, 0, 0, 11, "exabot::experiment::TeachOperator", tp.str(), start_params, mapper_entry(), false};
    double wall = 0;
    YAML::Node st;
    const YAML::Node tr = run_phase(o, e, teach, dir, wall, st);
    add_phase("teach", tr, wall, st);
    const double tx = tr["end_true"][0].as<double>(), ty = tr["end_true"][1].as<double>();
    series.push_back({"taught (true)", "#2ca02c", read_trajectory_csv(dir / "teach_true.csv"), false});
    const int loops = square ? o.loops : 1;
    const fs::path replay_map = dir / "replay_map";
    const int per_loop =
        write_replay_map(map_dir, replay_map, loops, square ? tr["loop_heading_drift_rad"].as<double>(0.0) : 0.0);
    std::vector<std::pair<std::string, double>> replays;
    if (square) {
      replays = {{"replay", 1.0}};
    } else if (park) {
      replays = {{"replay_offset", 0.3}};
    } else {
      replays = {{"replay", 0.0}, {"replay_offset", 0.3}};
    }
    std::vector<double> end_errors, loop_errors;
    const char* colours[] = {"#d62728", "#1f77b4"};
    int ci = 0;
    for (const auto& [name, offset] : replays) {
      std::ostringstream rp;
      rp << std::setprecision(9) << "      loops: " << loops << "\n      segments_per_loop: " << per_loop
         << "\n      target_x_m: " << tx << "\n      target_y_m: " << ty
         << "\n      max_sim_time_s: " << (200.0 + 3.0 * route_len / o.speed_mps * loops) << "\n";
      Phase replay{name, world, offset, 0, static_cast<std::uint64_t>(21 + ci), "exabot::experiment::ReplayScorer",
                   rp.str(), start_params, navigator_entry(o, replay_map), true};
      const YAML::Node rr = run_phase(o, e, replay, dir, wall, st);
      add_phase(name, rr, wall, st);
      end_errors.push_back(rr["end_error_m"].as<double>());
      if (square) loop_errors = rr["loop_end_error_m"].as<std::vector<double>>();
      const auto truth = read_trajectory_csv(dir / (name + "_true.csv"));
      series.push_back({name + " (true)", colours[ci], truth, false});
      if (!truth.empty()) {
        series.push_back({name + " (odometry, as the robot believes)", colours[ci],
                          odom_in_world(read_trajectory_csv(dir / (name + "_odom.csv")), truth.front()), true});
      }
      ++ci;
    }
    if (square) {
      json << ", \"loops\": " << o.loops << ", \"side_m\": " << o.side_m << ", \"start_offset_right_m\": 1.0"
           << ", \"loop_end_error_m\": " << list(loop_errors) << ", \"thesis_bound_m\": 0.05, \"target_m\": 0.03";
      main_error = loop_errors.empty() ? 1e9 : loop_errors.back();
    } else if (park) {
      json << ", \"route_length_m\": " << route_len << ", \"start_offsets_right_m\": [0.3]"
           << ", \"end_error_m\": " << list(end_errors) << ", \"end_error_percent\": " << 100.0 * end_errors[0] / route_len;
      main_error = end_errors[0];
    } else {
      std::vector<double> pct;
      for (double v : end_errors) pct.push_back(100.0 * v / route_len);
      json << ", \"route_length_m\": " << route_len << ", \"start_offsets_right_m\": [0.0, 0.3]"
           << ", \"end_error_m\": " << list(end_errors) << ", \"end_error_percent\": " << list(pct)
           << ", \"thesis_percent\": [1.4, 2.9], \"target_percent\": 1.0";
      main_error = *std::max_element(end_errors.begin(), end_errors.end());
    }
  } else {
    const std::string world = o.world_dir + "/park.yaml";
    std::ostringstream pp;
    pp << "      world: \"" << world << "\"\n      duration_s: " << o.duration_s
       << "\n      max_sim_time_s: " << o.duration_s + 60 << "\n";
    Phase path{"path", world, 0.5, -30.0, 31, "exabot::experiment::PathScorer", pp.str(), "", path_follower_entry(o), false};
    double wall = 0;
    YAML::Node st;
    const YAML::Node r = run_phase(o, e, path, dir, wall, st);
    add_phase("path", r, wall, st);
    const auto lat = r["lateral_error_m"].as<std::vector<double>>();
    json << ", \"start_offset_right_m\": 0.5, \"start_offset_yaw_deg\": -30, \"duration_s\": " << o.duration_s
         << ", \"path_max_angular_radps\": " << o.path_max_angular_radps << ", \"path_v_floor\": " << o.path_v_floor
         << ", \"lateral_error_m\": " << list(lat) << ", \"time_s\": " << list(r["time_s"].as<std::vector<double>>())
         << ", \"settled_after_s\": " << r["settled_after_s"].as<double>()
         << ", \"settle_threshold_m\": " << r["settle_threshold_m"].as<double>();
    const double recovered_s = r["recovered_after_s"].as<double>();
    json << ", \"recovered_after_s\": " << recovered_s
         << ", \"max_abs_error_after_recovery_m\": " << r["max_abs_error_after_recovery_m"].as<double>()
         << ", \"path_half_width_m\": 0.8";
    main_error = recovered_s < 0 ? 1e9 : r["max_abs_error_after_recovery_m"].as<double>();
    series.push_back({"true", "#d62728", read_trajectory_csv(dir / "path_true.csv"), false});
    for (const auto& region : sim::load_world(world).regions) {
      if (region.label != sim::GroundLabel::kPath || region.shape != sim::RegionShape::kPolyline) continue;
      for (const auto& q : region.points_m) reference.push_back({q.x, q.y});
      if (region.closed && !region.points_m.empty()) reference.push_back({region.points_m[0].x, region.points_m[0].y});
      break;
    }
  }
  const double total_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  json << ", \"phases\": {";
  for (std::size_t i = 0; i < phase_json.size(); ++i) json << (i ? ", " : "") << phase_json[i];
  json << "}, \"wall_s\": " << total_wall;
  const bool pass = o.max_error_m <= 0 || main_error < o.max_error_m;
  if (o.max_error_m > 0) json << ", \"max_error_m\": " << o.max_error_m << ", \"checked_error_m\": " << main_error << ", \"pass\": " << (pass ? "true" : "false");
  if (!temp_dir) json << ", \"out\": \"" << dir.string() << "\"";
  json << "}\n";
  if (!temp_dir) write_file_atomic(dir / "plot.svg", svg_plot("exabot_experiment " + o.scenario, series, reference));
  write_file_atomic(o.json, json.str());
  std::cout << json.str();
  if (temp_dir) {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  if (!pass) {
    std::cerr << "exabot_experiment: " << o.scenario << " error " << main_error << " m is not below --max-error " << o.max_error_m << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

// --repeat N: the scenario N times; every run's trajectories must equal the first run's.
int run_repeated(const Options& o) {
  const bool temp_dir = o.out.empty();
  const fs::path base =
      fs::absolute(temp_dir ? fs::temp_directory_path() / ("exabot_experiment_repeat_" + std::to_string(::getpid())) : fs::path(o.out));
  fs::create_directories(base);
  std::vector<std::string> runs, differing;
  int worst_rc = 0;
  for (int k = 0; k < o.repeat; ++k) {
    Options one = o;
    one.repeat = 1;
    one.out = (base / ("run_" + std::to_string(k))).string();
    one.json = (base / ("run_" + std::to_string(k) + ".json")).string();
    std::cerr << "exabot_experiment: run " << k + 1 << " of " << o.repeat << "\n";
    worst_rc = std::max(worst_rc, run(one));
    runs.push_back(file_text(one.json));
    if (k == 0) continue;
    for (const auto& entry : fs::directory_iterator(base / "run_0")) {
      const std::string name = entry.path().filename().string();
      if (entry.path().extension() != ".csv") continue;
      if (file_text(entry.path()) != file_text(fs::path(one.out) / name)) {
        differing.push_back("run_" + std::to_string(k) + "/" + name);
      }
    }
  }
  std::ostringstream json;
  json << "{\"scenario\": \"" << o.scenario << "\", \"repeat\": " << o.repeat
       << ", \"identical\": " << (differing.empty() ? "true" : "false") << ", \"differing_files\": [";
  for (std::size_t i = 0; i < differing.size(); ++i) json << (i ? ", " : "") << "\"" << differing[i] << "\"";
  json << "], \"runs\": [";
  for (std::size_t i = 0; i < runs.size(); ++i) json << (i ? ", " : "") << runs[i];
  json << "]}\n";
  write_file_atomic(o.json, json.str());
  std::cout << json.str();
  if (temp_dir) {
    std::error_code ec;
    fs::remove_all(base, ec);
  }
  if (!differing.empty()) {
    std::cerr << "exabot_experiment: " << differing.size() << " trajectory files differ from the first run's\n";
    return 1;
  }
  return worst_rc;
}

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    return o.repeat > 1 ? run_repeated(o) : run(o);
  } catch (const UsageError& e) {
    std::cerr << "exabot_experiment: " << e.what() << "\n";
    return 64;
  } catch (const std::exception& e) {
    std::cerr << "exabot_experiment: " << e.what() << "\n";
    return 2;
  }
}
