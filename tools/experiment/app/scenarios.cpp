#include "scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "exabot/maps/map_storage.hpp"
#include "exabot/sim/world.hpp"
#include "exabot/teach_replay/navigator.hpp"
#include "exabot/teach_replay/teacher.hpp"
#include "hybrid_scenarios.hpp"
#include "phase.hpp"

namespace fs = std::filesystem;

namespace exabot::experiment::app {

namespace {

// A different random slip in every phase: teach 11, replays 21, 22, ..., path 31.
constexpr long long kTeachSlipSeed = 11, kFirstReplaySlipSeed = 21, kPathSlipSeed = 31;

// ---------------------------------------------------------------------------------------------
// Teach-and-replay scenarios (teach.yaml, then replay.yaml once per start)

struct ReplayStart {
  std::string name;       // phase name (output files)
  double offset_right_m;  // start to the right of the taught start
};

// What the replays of a route scenario measured.
struct RouteResult {
  double route_length_m = 0;
  std::vector<double> end_error_m;       // one per replay
  std::vector<double> loop_end_error_m;  // the last replay's, one per loop
};

struct RouteScenario {
  std::string world;                                         // file under --world-dir
  std::function<std::vector<Point2>(const Options&)> route;  // teach waypoints, world frame
  bool close_loop;  // a loop replayed --loops times (azimuths shifted by the taught drift)
  std::map<std::string, double> start_pose;  // simulator start (empty: the world's)
  std::vector<ReplayStart> replays;
  // The scenario's JSON members and checked error.
  std::function<void(const Options&, const RouteScenario&, const RouteResult&, Report&)> report;
};

std::vector<double> offsets_right_m(const RouteScenario& sc) {
  std::vector<double> v;
  for (const auto& r : sc.replays) v.push_back(r.offset_right_m);
  return v;
}

double path_length_m(const std::vector<Point2>& route) {
  double len = 0;
  for (std::size_t i = 1; i < route.size(); ++i) len += std::hypot(route[i].x_m - route[i - 1].x_m, route[i].y_m - route[i - 1].y_m);
  return len;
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

std::vector<TrajectorySample> odom_in_world(const std::vector<TrajectorySample>& odom, const TrajectorySample& start) {
  std::vector<TrajectorySample> out;
  const double c = std::cos(start.yaw_rad), s = std::sin(start.yaw_rad);
  for (const auto& p : odom) {
    out.push_back({p.time_s, start.x_m + c * p.x_m - s * p.y_m, start.y_m + s * p.x_m + c * p.y_m, wrap_rad(p.yaw_rad + start.yaw_rad)});
  }
  return out;
}

// The scenario's world and start pose in a phase's simulator.
void place(const Options& o, const RouteScenario& sc, CompositionSpec& spec) {
  set(spec, "simulator", "world", o.world_dir + "/" + sc.world);
  if (!sc.start_pose.empty()) set(spec, "simulator", "start_from_world", "false");
  for (const auto& [k, v] : sc.start_pose) set(spec, "simulator", k, number(v));
}

// The teach phase: the scripted driver teaches `route` into dir/map; returns its result.
YAML::Node teach_route(const Options& o, const RouteScenario& sc, const std::vector<Point2>& route, const fs::path& dir,
                       Report& report) {
  CompositionSpec teach = load_phase(o, "teach.yaml", "teach");
  place(o, sc, teach);
  std::vector<double> xs, ys;
  for (const auto& p : route) {
    xs.push_back(p.x_m);
    ys.push_back(p.y_m);
  }
  set(teach, "operator", "map_dir", (dir / "map").string());
  set(teach, "operator", "close_loop", sc.close_loop ? "true" : "false");
  set(teach, "operator", "route_x_m", numbers(xs));
  set(teach, "operator", "route_y_m", numbers(ys));
  set(teach, "simulator", "slip_seed", integer(kTeachSlipSeed));
  YAML::Node result = run_phase(std::move(teach), "teach", dir, report);
  report.series.push_back({"taught (true)", "#2ca02c", read_trajectory_csv(dir / "teach_true.csv"), false});
  return result;
}

// The replay of dir/replay_map (`loops` x `per_loop` segments) from replay start `i`; the teach
// result `taught` gives the target. Adds the phase's errors to `res`.
void replay_route(const Options& o, const RouteScenario& sc, std::size_t i, const YAML::Node& taught, int loops,
                  int per_loop, const fs::path& dir, RouteResult& res, Report& report) {
  const ReplayStart& start = sc.replays[i];
  CompositionSpec replay = load_phase(o, "replay.yaml", start.name);
  place(o, sc, replay);
  set(replay, "simulator", "start_offset_right_m", number(start.offset_right_m));
  set(replay, "simulator", "slip_seed", integer(kFirstReplaySlipSeed + static_cast<long long>(i)));
  // landmark_navigator answers every /odom too: the simulator gates on it (README).
  set(replay, "simulator", "lockstep_wait_cmd_after_odom", "true");
  const double speed = get_double(replay, "landmark_navigator", "forward_speed_mps");
  if (i == 0) {
    report.odometry_errors = odometry_errors_json(replay);
    report.fps = get_double(replay, "simulator", "fps");
    report.forward_speed_mps = speed;
    report.steering_gain_radps_per_px = get_double(replay, "landmark_navigator", "steering_gain_radps_per_px");
  }
  set(replay, "landmark_navigator", "map_path", (dir / "replay_map").string());
  set(replay, "operator", "loops", integer(loops));
  set(replay, "operator", "segments_per_loop", integer(per_loop));
  set(replay, "operator", "target_x_m", number(taught["end_true"][0].as<double>()));
  set(replay, "operator", "target_y_m", number(taught["end_true"][1].as<double>()));
  set(replay, "operator", "max_sim_time_s", number(200.0 + 3.0 * res.route_length_m / speed * loops));
  const YAML::Node rr = run_phase(std::move(replay), start.name, dir, report);
  res.end_error_m.push_back(rr["end_error_m"].as<double>());
  if (sc.close_loop) res.loop_end_error_m = rr["loop_end_error_m"].as<std::vector<double>>();

  const char* colours[] = {"#d62728", "#1f77b4"};
  const auto truth = read_trajectory_csv(dir / (start.name + "_true.csv"));
  report.series.push_back({start.name + " (true)", colours[i % 2], truth, false});
  if (!truth.empty()) {
    report.series.push_back({start.name + " (odometry, as the robot believes)", colours[i % 2],
                             odom_in_world(read_trajectory_csv(dir / (start.name + "_odom.csv")), truth.front()), true});
  }
}

// Teach, the replay map, then every replay start.
void run_route(const Options& o, const RouteScenario& sc, const fs::path& dir, Report& report) {
  const std::vector<Point2> route = sc.route(o);
  report.reference = route;
  RouteResult res;
  res.route_length_m = path_length_m(route);
  const YAML::Node taught = teach_route(o, sc, route, dir, report);
  const int loops = sc.close_loop ? o.loops : 1;
  const double drift_rad = sc.close_loop ? taught["loop_heading_drift_rad"].as<double>(0.0) : 0.0;
  const int per_loop = write_replay_map(dir / "map", dir / "replay_map", loops, drift_rad);
  for (std::size_t i = 0; i < sc.replays.size(); ++i) replay_route(o, sc, i, taught, loops, per_loop, dir, res, report);
  sc.report(o, sc, res, report);
}

// ---------------------------------------------------------------------------------------------
// Path recovery (path_recovery.yaml)

// Thesis 4.9.2: started off the path and heading away from it.
constexpr double kPathStartOffsetRightM = 0.5, kPathStartOffsetYawDeg = -30.0, kPathHalfWidthM = 0.8;

// The centreline of the world's first path polyline (closed: back to its first point).
std::vector<Point2> path_centreline(const std::string& world) {
  std::vector<Point2> line;
  for (const auto& region : sim::load_world(world).regions) {
    if (region.label != sim::GroundLabel::kPath || region.shape != sim::RegionShape::kPolyline) continue;
    for (const auto& q : region.points_m) line.push_back({q.x, q.y});
    if (region.closed && !region.points_m.empty()) line.push_back({region.points_m[0].x, region.points_m[0].y});
    break;
  }
  return line;
}

void run_path_recovery(const Options& o, const fs::path& dir, Report& report) {
  const std::string world = o.world_dir + "/park.yaml";
  CompositionSpec spec = load_phase(o, "path_recovery.yaml", "path");
  set(spec, "simulator", "world", world);
  set(spec, "operator", "world", world);
  set(spec, "simulator", "start_offset_right_m", number(kPathStartOffsetRightM));
  set(spec, "simulator", "start_offset_yaw_deg", number(kPathStartOffsetYawDeg));
  set(spec, "simulator", "slip_seed", integer(kPathSlipSeed));
  if (o.duration_s > 0) set(spec, "operator", "duration_s", number(o.duration_s));
  const double duration_s = get_double(spec, "operator", "duration_s");
  set(spec, "operator", "max_sim_time_s", number(duration_s + 60));
  const double max_angular = get_double(spec, "path_follower", "max_angular_rad_s");
  const double v_floor = get(spec, "path_follower", "model.classify_min_variance")[2].as<double>();
  report.odometry_errors = odometry_errors_json(spec);
  report.fps = get_double(spec, "simulator", "fps");
  report.forward_speed_mps = get_double(spec, "path_follower", "max_linear_m_s");

  const YAML::Node r = run_phase(std::move(spec), "path", dir, report);
  const double recovered_s = r["recovered_after_s"].as<double>();
  const double max_after_recovery_m = r["max_abs_error_after_recovery_m"].as<double>();
  report.scenario_keys = {
      {"start_offset_right_m", kPathStartOffsetRightM},
      {"start_offset_yaw_deg", kPathStartOffsetYawDeg},
      {"duration_s", duration_s},
      {"path_max_angular_radps", max_angular},
      {"path_v_floor", v_floor},
      {"lateral_error_m", r["lateral_error_m"].as<std::vector<double>>()},
      {"time_s", r["time_s"].as<std::vector<double>>()},
      {"settled_after_s", r["settled_after_s"].as<double>()},
      {"settle_threshold_m", r["settle_threshold_m"].as<double>()},
      {"recovered_after_s", recovered_s},
      {"max_abs_error_after_recovery_m", max_after_recovery_m},
      {"path_half_width_m", kPathHalfWidthM},
  };
  report.checked_error_m = recovered_s < 0 ? 1e9 : max_after_recovery_m;  // never recovering fails
  report.series.push_back({"true", "#d62728", read_trajectory_csv(dir / "path_true.csv"), false});
  report.reference = path_centreline(world);
}

// ---------------------------------------------------------------------------------------------
// The route scenarios' reports

void report_square(const Options& o, const RouteScenario& sc, const RouteResult& r, Report& rep) {
  rep.scenario_keys = {{"loops", o.loops},
                       {"side_m", o.side_m},
                       {"start_offset_right_m", sc.replays.at(0).offset_right_m},
                       {"loop_end_error_m", r.loop_end_error_m},
                       {"thesis_bound_m", 0.05},
                       {"target_m", 0.03}};
  rep.checked_error_m = r.loop_end_error_m.empty() ? 1e9 : r.loop_end_error_m.back();
}

void report_long_route(const Options&, const RouteScenario& sc, const RouteResult& r, Report& rep) {
  std::vector<double> pct;
  for (double v : r.end_error_m) pct.push_back(100.0 * v / r.route_length_m);
  rep.scenario_keys = {{"route_length_m", r.route_length_m},
                       {"start_offsets_right_m", offsets_right_m(sc)},
                       {"end_error_m", r.end_error_m},
                       {"end_error_percent", pct},
                       {"thesis_percent", {1.4, 2.9}},
                       {"target_percent", 1.0}};
  rep.checked_error_m = *std::max_element(r.end_error_m.begin(), r.end_error_m.end());
}

void report_park_demo(const Options&, const RouteScenario& sc, const RouteResult& r, Report& rep) {
  rep.scenario_keys = {{"route_length_m", r.route_length_m},
                       {"start_offsets_right_m", offsets_right_m(sc)},
                       {"end_error_m", r.end_error_m},
                       {"end_error_percent", 100.0 * r.end_error_m.at(0) / r.route_length_m}};
  rep.checked_error_m = r.end_error_m.at(0);
}

// ---------------------------------------------------------------------------------------------
// The route scenarios

const RouteScenario kSquare{
    "square.yaml",
    [](const Options& o) {
      const double a = o.side_m;
      return std::vector<Point2>{{0, 0}, {a, 0}, {a, a}, {0, a}, {0, 0}};
    },
    true, {}, {{"replay", 1.0}}, report_square};

const RouteScenario kLongRoute{
    "indoor_route.yaml",
    [](const Options& o) {
      const double k = o.route_scale;  // 32 m: 10 + 8 + 6 + 8 (params/worlds/indoor_route.yaml)
      return std::vector<Point2>{{0, 0}, {10 * k, 0}, {10 * k, 8 * k}, {4 * k, 8 * k}, {4 * k, 16 * k}};
    },
    false, {}, {{"replay", 0.0}, {"replay_offset", 0.3}}, report_long_route};

const RouteScenario kParkDemo{
    "park.yaml",
    [](const Options&) { return std::vector<Point2>{{10, 0}, {17, 0}, {17, 3}, {14, 3}}; },
    false,
    // On the spur facing the plaza (east), not at the world's loop start.
    {{"start_x_m", 10.0}, {"start_y_m", 0.0}, {"start_yaw_deg", 0.0}},
    {{"replay_offset", 0.3}},
    report_park_demo};

std::function<void(const Options&, const fs::path&, Report&)> route(const RouteScenario& sc) {
  return [&sc](const Options& o, const fs::path& dir, Report& report) { run_route(o, sc, dir, report); };
}

}  // namespace

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> table{
      {"square_convergence",
       "thesis 5.5.3: teach a --side m square, start 1 m to the right, replay --loops loops; JSON loop_end_error_m "
       "(one per loop). Thesis < 0.05 m after 3; target < 0.03 m.",
       route(kSquare)},
      {"path_recovery",
       "thesis 4.9.2: start 0.5 m off and 30 deg away from the park's path loop; JSON lateral_error_m over time, "
       "recovered_after_s (first within 0.25 m of the centreline), settled_after_s (within it for good).",
       run_path_recovery},
      {"long_route",
       "thesis 5.5.1: 32 m indoor route of 4 segments, replayed from the start and from 0.3 m to the right; JSON "
       "end_error_m and end_error_percent.",
       route(kLongRoute)},
      {"park_demo",
       "teach a 13 m route of 3 segments from the park's path spur into the plaza, replay it from 0.3 m to the "
       "right; JSON end_error_m (the landmark-only demo; `make demo` runs hybrid_demo).",
       route(kParkDemo)},
      {"hybrid_loop",
       "thesis 7.4: the 68 m indoor/outdoor loop of hybrid_loop.yaml (path A, plaza legs, path B, hall legs) taught "
       "once, replayed --loops times in a row from 0.6 m to the right; JSON loop_end_error_m (thesis 0.12, 0.075, "
       "0.03 m; goal each at or below), map_bytes (the hybrid map) and landmark_only_map_bytes (the same loop taught "
       "as a pure landmark route; --skip-landmark-only: null).",
       run_hybrid_loop},
      {"route",
       "a hybrid map of 6 places (path A, the plaza's edge and a diagonal shortcut across it, path B), then go from "
       "start to --goal (plaza_ne); the shortcut plaza_sw -> plaza_ne is blocked (camera dark while the mission "
       "drives it), so the mission must mark it and plan again; JSON arrived, replans, end_error_m, route_m.",
       run_route_replan},
      {"path_entrance",
       "the first 12 m of path A taught; the mission replays them started 0.5 m aside and 30 deg off, path_follower seeded with the taught "
       "edge's appearance; JSON found_path_after_s (first within 0.25 m of the centreline), max_offset_m (largest "
       "|lateral| after that, on the edge).",
       run_path_entrance},
      {"lost",
       "path A and two plaza legs taught; replayed, the camera goes dark in the middle of the 8 m plaza leg (--lost-on "
       "path: of path A); the robot must slow and stop, never drive on blind; JSON stopped_after_s, "
       "distance_driven_lost_m (true distance from the fault to the stop).",
       run_lost},
      {"hybrid_demo",
       "`make demo`: teach 22 m from the middle of path A into the plaza (path edge + 2 landmark legs), replay it from "
       "0.3 m to the right, then go to the named place plaza_se; JSON the errors; plot.svg coloured by primitive.",
       run_hybrid_demo},
  };
  return table;
}

std::vector<std::string> scenario_names() {
  std::vector<std::string> names;
  for (const Scenario& s : scenarios()) names.push_back(s.name);
  return names;
}

const Scenario& scenario(const std::string& name) {
  for (const Scenario& s : scenarios()) {
    if (s.name == name) return s;
  }
  throw ExperimentError("unknown scenario '" + name + "'");
}

}  // namespace exabot::experiment::app
