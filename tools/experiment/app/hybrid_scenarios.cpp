#include "hybrid_scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "exabot/experiment/hybrid_core.hpp"
#include "phase.hpp"

namespace fs = std::filesystem;

namespace exabot::experiment::app {

namespace {

// Slip seeds: hybrid teach 11, landmark-only teach 12, mission phases 21, 22, ...
constexpr long long kTeachSeed = 11, kLandmarkTeachSeed = 12, kFirstDriveSeed = 21;
constexpr const char* kWorld = "hybrid_loop.yaml";

// The places of params/worlds/hybrid_loop.yaml (its header): S, path A east, the plaza's
// corners, path B west, the hall.
constexpr Point2 kStart{0, 0}, kPlazaSw{19, 0}, kPlazaSe{23, 0}, kPlazaNe{23, 8}, kPlazaNw{19, 8}, kHallDoor{1.5, 8},
    kHallNw{-3, 8}, kHallSw{-3, 0};

struct HybridRoute {
  std::string start_place;
  Point2 start;
  std::vector<HybridLeg> legs;
  std::vector<Point2> points() const {
    std::vector<Point2> p{start};
    for (const auto& l : legs) p.push_back(l.to);
    return p;
  }
  double length_m() const { return polyline_length_m(points()); }
};

HybridLeg path(Point2 to, std::string place) { return {LegKind::kPath, to, std::move(place)}; }
HybridLeg landmark(Point2 to, std::string place) { return {LegKind::kLandmark, to, std::move(place)}; }

// thesis 7.4: path A, three plaza legs, path B, three hall legs back to the start: 68 m.
HybridRoute loop_route() {
  return {"start",
          kStart,
          {path(kPlazaSw, "plaza_sw"), landmark(kPlazaSe, "plaza_se"), landmark(kPlazaNe, "plaza_ne"),
           landmark(kPlazaNw, "plaza_nw"), path(kHallDoor, "hall_door"), landmark(kHallNw, "hall_nw"),
           landmark(kHallSw, "hall_sw"), landmark(kStart, "start")}};
}

// The route map: path A, the plaza's edge plaza_sw -> plaza_se -> plaza_ne, back across the
// plaza (plaza_ne -> plaza_sw) and the diagonal shortcut plaza_sw -> plaza_ne (names of existing
// places close the graph's loops), then plaza_nw and path B: 6 places. From plaza_sw the
// shortcut (8.9 m) is shorter than the edge (4 + 8 m). The plaza's edge is taught right after
// path A: landmark azimuths are odometric headings anchored at the last path's end, valid for
// the edges taught in the order driven after it (README, "Limits"); the shortcut, taught after
// 21 m more, is only ever blocked.
HybridRoute route_map_route() {
  return {"start",
          kStart,
          {path(kPlazaSw, "plaza_sw"), landmark(kPlazaSe, "plaza_se"), landmark(kPlazaNe, "plaza_ne"),
           landmark(kPlazaSw, "plaza_sw"), landmark(kPlazaNe, "plaza_ne"), landmark(kPlazaNw, "plaza_nw"),
           path(kHallDoor, "hall_door")}};
}

// lost: path A and two plaza legs.
HybridRoute lost_route() {
  return {"start", kStart, {path(kPlazaSw, "plaza_sw"), landmark(kPlazaSe, "plaza_se"), landmark(kPlazaNe, "plaza_ne")}};
}

// path_entrance: the first 12 m of path A.
constexpr Point2 kPathEntranceEnd{12, 0.1};
HybridRoute path_entrance_route() { return {"start", kStart, {path(kPathEntranceEnd, "path_a_mid")}}; }

// hybrid_demo: from the middle of path A (9, -0.2) to the plaza, two plaza legs.
constexpr Point2 kDemoStart{9.0, -0.2};
HybridRoute demo_route() {
  return {"start", kDemoStart, {path(kPlazaSw, "plaza_sw"), landmark(kPlazaSe, "plaza_se"), landmark(kPlazaNe, "plaza_ne")}};
}

// ---------------------------------------------------------------------------------------------
// The mission CSV (HybridScorer/HybridTeachOperator mission_csv): time and active primitive.

struct MissionRow {
  double time_s = 0;
  std::string state, primitive;
};

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

std::vector<MissionRow> read_mission_csv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw ExperimentError("cannot read '" + file.string() + "': no such file");
  std::string line;
  std::getline(in, line);
  std::vector<MissionRow> rows;
  while (std::getline(in, line)) {
    const auto f = split_csv(line);
    if (f.size() < 3) continue;
    rows.push_back({std::stod(f[0]), f[1], f[2]});
  }
  return rows;
}

// What drives the robot at time t: the mission's active primitive, or (teaching) the operator.
std::string driver_at(const std::vector<MissionRow>& rows, double t, bool teach) {
  std::string p;
  for (const auto& r : rows) {
    if (r.time_s > t + 1e-9) break;
    p = r.primitive;
  }
  if (p.empty() || p == "teleop") return teach ? "teleop" : "none";
  return p;
}

const char* colour_of(const std::string& driver) {
  if (driver == "path_follower") return "#ff7f0e";
  if (driver == "landmark_navigator") return "#1f77b4";
  if (driver == "teleop") return "#2ca02c";
  return "#7f7f7f";
}

// The phase's true trajectory as stretches coloured by what drove them (legend per primitive).
void add_primitive_series(Report& report, const fs::path& dir, const std::string& phase, bool teach) {
  const auto truth = read_trajectory_csv(dir / (phase + "_true.csv"));
  const auto rows = read_mission_csv(dir / (phase + "_mission.csv"));
  PlotSeries cur;
  for (const auto& s : truth) {
    const std::string d = driver_at(rows, s.time_s, teach);
    const std::string name = (teach ? "teach: " : "mission: ") + (d == "teleop" ? std::string("operator (landmark legs)") : d);
    if (!cur.samples.empty() && cur.name != name) {
      const TrajectorySample last = cur.samples.back();
      report.series.push_back(std::move(cur));
      cur = PlotSeries{};
      cur.samples.push_back(last);  // no gap between stretches
    }
    cur.name = name;
    cur.colour = colour_of(d);
    cur.dashed = teach;
    cur.samples.push_back(s);
  }
  if (!cur.samples.empty()) report.series.push_back(std::move(cur));
}

// ---------------------------------------------------------------------------------------------
// Phases

void lockstep_through_operator(CompositionSpec& spec) {
  // cmd_mux republishes /cmd_vel on a wall timer: the gate is the operator's answer (README).
  set(spec, "simulator", "cmd_topic", "/experiment/lockstep");
  set(spec, "simulator", "lockstep_wait_cmd_after_odom", "true");
}

void place(const Options& o, CompositionSpec& spec, Point2 start, double yaw_deg) {
  set(spec, "simulator", "world", o.world_dir + "/" + kWorld);
  set(spec, "simulator", "start_from_world", "false");
  set(spec, "simulator", "start_x_m", number(start.x_m));
  set(spec, "simulator", "start_y_m", number(start.y_m));
  set(spec, "simulator", "start_yaw_deg", number(yaw_deg));
}

// The hybrid teach of `route` into dir/<name>_map; returns the operator's result.
YAML::Node teach_hybrid(const Options& o, const HybridRoute& route, double start_yaw_deg, const fs::path& dir,
                        const std::string& name, Report& report) {
  CompositionSpec spec = load_phase(o, "hybrid_teach.yaml", name);
  place(o, spec, route.start, start_yaw_deg);
  lockstep_through_operator(spec);
  set(spec, "simulator", "slip_seed", integer(kTeachSeed));
  const fs::path map = dir / (name + "_map");
  fs::remove_all(map);
  fs::remove_all(map.string() + "_staging");
  set(spec, "mission", "map_path", map.string());
  set(spec, "operator", "map_dir", map.string());
  set(spec, "operator", "mission_csv", (dir / (name + "_mission.csv")).string());
  std::vector<double> xs, ys;
  YAML::Node kinds(YAML::NodeType::Sequence), places(YAML::NodeType::Sequence);
  for (const auto& p : route.points()) {
    xs.push_back(p.x_m);
    ys.push_back(p.y_m);
  }
  places.push_back(route.start_place);
  for (const auto& l : route.legs) {
    kinds.push_back(to_string(l.kind));
    places.push_back(l.place);
  }
  set(spec, "operator", "route_x_m", numbers(xs));
  set(spec, "operator", "route_y_m", numbers(ys));
  set(spec, "operator", "leg_kinds", kinds);
  set(spec, "operator", "place_names", places);
  const double speed = get_double(spec, "operator", "forward_speed_mps");
  set(spec, "operator", "max_sim_time_s", number(300.0 + 3.0 * route.length_m() / speed));
  YAML::Node r = run_phase(std::move(spec), name, dir, report);
  add_primitive_series(report, dir, name, true);
  return r;
}

// What a mission phase does and scores (HybridScorer's parameters).
struct Drive {
  std::string mode = "replay", goal;
  int loops = 1;
  Point2 target;
  double offset_right_m = 0, offset_yaw_deg = 0;
  std::string fault_from, fault_to;
  double fault_after_m = 0;
  bool fault_latched = true;
  std::string path_region;  // lateral error to this world path (path_entrance)
  double hold_s = 1.0;
  double route_m = 0;  // for the time limit
};

YAML::Node drive_hybrid(const Options& o, const HybridRoute& route, double start_yaw_deg, const fs::path& map,
                        const Drive& d, int index, const fs::path& dir, const std::string& name, Report& report) {
  CompositionSpec spec = load_phase(o, "hybrid_replay.yaml", name);
  place(o, spec, route.start, start_yaw_deg);
  lockstep_through_operator(spec);
  set(spec, "simulator", "start_offset_right_m", number(d.offset_right_m));
  set(spec, "simulator", "start_offset_yaw_deg", number(d.offset_yaw_deg));
  set(spec, "simulator", "slip_seed", integer(kFirstDriveSeed + index));
  if (index == 0 || report.fps == 0) {
    report.odometry_errors = odometry_errors_json(spec);
    report.fps = get_double(spec, "simulator", "fps");
    report.forward_speed_mps = get_double(spec, "landmark_navigator", "forward_speed_mps");
    report.steering_gain_radps_per_px = get_double(spec, "landmark_navigator", "steering_gain_radps_per_px");
  }
  set(spec, "mission", "map_path", map.string());
  set(spec, "mission", "loops", integer(d.loops));
  set(spec, "operator", "mission_csv", (dir / (name + "_mission.csv")).string());
  set(spec, "operator", "mode", d.mode);
  set(spec, "operator", "goal", d.goal);
  set(spec, "operator", "target_x_m", number(d.target.x_m));
  set(spec, "operator", "target_y_m", number(d.target.y_m));
  set(spec, "operator", "hold_s", number(d.hold_s));
  if (!d.fault_from.empty()) {
    set(spec, "operator", "fault_from_place", d.fault_from);
    set(spec, "operator", "fault_to_place", d.fault_to);
    set(spec, "operator", "fault_after_m", number(d.fault_after_m));
    set(spec, "operator", "fault_latched", d.fault_latched ? "true" : "false");
  }
  if (!d.path_region.empty()) {
    set(spec, "operator", "world", o.world_dir + "/" + kWorld);
    set(spec, "operator", "path_region", d.path_region);
  }
  const double speed = get_double(spec, "landmark_navigator", "forward_speed_mps");
  set(spec, "operator", "max_sim_time_s", number(200.0 + 3.0 * d.route_m / speed * d.loops));
  YAML::Node r = run_phase(std::move(spec), name, dir, report);
  add_primitive_series(report, dir, name, false);
  return r;
}

Point2 xy(const YAML::Node& n) { return {n[0].as<double>(), n[1].as<double>()}; }

Point2 taught_place(const YAML::Node& teach, const std::string& name) {
  const YAML::Node p = teach["places"][name];
  if (!p) throw ExperimentError("the teach result has no place '" + name + "'");
  return xy(p);
}

cli::OrderedJson teach_json(const YAML::Node& t) {
  return {{"nodes", t["nodes"].as<int>()},
          {"segments", t["segments"].as<int>()},
          {"path_edges", t["path_edges"].as<int>()},
          {"path_edges_with_appearance", t["path_edges_with_appearance"].as<int>()},
          {"landmarks", t["landmarks"].as<long long>()},
          {"segment_length_m", t["segment_length_m"].as<double>()},
          {"path_length_m", t["path_length_m"].as<double>()},
          {"map_bytes", t["map_bytes"].as<long long>()}};
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void run_hybrid_loop(const Options& o, const fs::path& dir, Report& report) {
  const HybridRoute route = loop_route();
  report.reference = route.points();
  const YAML::Node taught = teach_hybrid(o, route, 0.0, dir, "teach", report);
  std::optional<std::uintmax_t> landmark_bytes;
  if (!o.skip_landmark_only) {
    // The same loop as a pure landmark route (thesis Ch. 5 teach, teach.yaml): the map size.
    CompositionSpec spec = load_phase(o, "teach.yaml", "landmark_teach");
    place(o, spec, route.start, 0.0);
    std::vector<double> xs, ys;
    for (const auto& p : route.points()) {
      xs.push_back(p.x_m);
      ys.push_back(p.y_m);
    }
    const fs::path map = dir / "landmark_teach_map";
    fs::remove_all(map);
    set(spec, "operator", "map_dir", map.string());
    set(spec, "operator", "route_x_m", numbers(xs));
    set(spec, "operator", "route_y_m", numbers(ys));
    set(spec, "simulator", "slip_seed", integer(kLandmarkTeachSeed));
    set(spec, "operator", "max_sim_time_s", number(300.0 + 3.0 * route.length_m() / 0.3));
    run_phase(std::move(spec), "landmark_teach", dir, report);
    landmark_bytes = directory_bytes(map);
  }
  Drive d;
  d.loops = o.loops;
  d.target = xy(taught["end_true"]);
  d.offset_right_m = 0.6;
  d.route_m = route.length_m();
  const YAML::Node r = drive_hybrid(o, route, 0.0, dir / "teach_map", d, 0, dir, "replay", report);
  const auto errors = r["loop_end_error_m"].as<std::vector<double>>();
  const std::vector<double> thesis{0.12, 0.075, 0.03};
  std::vector<bool> met;
  for (std::size_t i = 0; i < errors.size(); ++i) met.push_back(i < thesis.size() && errors[i] <= thesis[i]);
  report.scenario_keys = {{"route_length_m", route.length_m()},
                          {"loops", o.loops},
                          {"start_offset_right_m", d.offset_right_m},
                          {"loop_end_error_m", errors},
                          {"thesis_loop_end_error_m", thesis},
                          {"at_or_below_thesis", met},
                          {"map_bytes", taught["map_bytes"].as<long long>()},
                          {"landmark_only_map_bytes", landmark_bytes ? cli::OrderedJson(*landmark_bytes) : cli::OrderedJson()},
                          {"hybrid_map", teach_json(taught)},
                          {"end_state", r["end_state"].as<std::string>()},
                          {"loop_end_s", r["loop_end_s"].as<std::vector<double>>()},
                          {"distance_slowed_m", r["distance_slowed_m"].as<double>()},
                          {"distance_lost_m", r["distance_lost_m"].as<double>()}};
  report.checked_error_m = errors.size() == static_cast<std::size_t>(o.loops) ? errors.back() : 1e9;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    report.markers.push_back({d.target, "loop " + std::to_string(i + 1) + ": " + fixed(errors[i], 3) + " m", "#d62728"});
  }
}

void run_route_replan(const Options& o, const fs::path& dir, Report& report) {
  const HybridRoute route = route_map_route();
  report.reference = route.points();
  const YAML::Node taught = teach_hybrid(o, route, 0.0, dir, "teach", report);
  Drive d;
  d.mode = "goal";
  d.goal = o.goal.empty() ? "plaza_ne" : o.goal;
  d.target = taught_place(taught, d.goal);
  // The shortcut is blocked: the camera is dark while the mission drives it.
  d.fault_from = "plaza_sw";
  d.fault_to = "plaza_ne";
  d.fault_latched = false;
  d.route_m = route.length_m();
  const YAML::Node r = drive_hybrid(o, route, 0.0, dir / "teach_map", d, 0, dir, "go", report);
  std::vector<double> route_lengths;
  for (const auto& rt : r["routes"]) route_lengths.push_back(rt["length_m"].as<double>());
  report.scenario_keys = {{"places", taught["nodes"].as<int>()},
                          {"goal", d.goal},
                          {"blocked_edge", {d.fault_from, d.fault_to}},
                          {"arrived", r["arrived"].as<bool>()},
                          {"end_state", r["end_state"].as<std::string>()},
                          {"end_message", r["end_message"].as<std::string>()},
                          {"replans", r["replans"].as<int>()},
                          {"end_error_m", r["end_error_m"].as<double>()},
                          // The way the robot went, start to arrival (the blocked edge's start included), true.
                          {"route_m", r["driven_m"].as<double>()},
                          {"planned_route_lengths_m", route_lengths},
                          {"distance_slowed_m", r["distance_slowed_m"].as<double>()},
                          {"distance_lost_m", r["distance_lost_m"].as<double>()},
                          {"hybrid_map", teach_json(taught)}};
  // The check: arrived, and only after the blocked shortcut made the mission plan again.
  report.checked_error_m = r["arrived"].as<bool>() && r["replans"].as<int>() >= 1 ? r["end_error_m"].as<double>() : 1e9;
  report.markers.push_back({d.target, d.goal + ": " + fixed(r["end_error_m"].as<double>(), 3) + " m", "#d62728"});
}

void run_path_entrance(const Options& o, const fs::path& dir, Report& report) {
  const HybridRoute route = path_entrance_route();
  report.reference = route.points();
  const YAML::Node taught = teach_hybrid(o, route, 0.0, dir, "teach", report);
  Drive d;
  d.target = xy(taught["end_true"]);
  d.offset_right_m = 0.5;    // thesis 4.9.2's start: 0.5 m aside, 30 deg away from the path
  d.offset_yaw_deg = -30.0;
  d.path_region = "path_a";
  d.route_m = route.length_m();
  const YAML::Node r = drive_hybrid(o, route, 0.0, dir / "teach_map", d, 0, dir, "entrance", report);
  const double on_path_s = r["on_path_after_s"].as<double>();
  report.scenario_keys = {{"start_offset_right_m", d.offset_right_m},
                          {"start_offset_yaw_deg", d.offset_yaw_deg},
                          {"seeded", taught["path_edges_with_appearance"].as<int>() > 0},
                          {"found_path_after_s", on_path_s},
                          {"first_detection_s", r["first_detection_s"].as<double>()},
                          {"settle_threshold_m", r["settle_threshold_m"].as<double>()},
                          {"max_offset_m", r["max_offset_after_on_path_m"].as<double>()},
                          {"max_offset_from_start_m", r["max_offset_m"].as<double>()},
                          {"lateral_error_m", r["lateral_error_m"].as<std::vector<double>>()},
                          {"time_s", r["lateral_time_s"].as<std::vector<double>>()},
                          {"end_state", r["end_state"].as<std::string>()},
                          {"end_error_m", r["end_error_m"].as<double>()},
                          {"path_half_width_m", 0.8}};
  report.checked_error_m = on_path_s < 0 ? 1e9 : r["max_offset_after_on_path_m"].as<double>();
}

void run_lost(const Options& o, const fs::path& dir, Report& report) {
  const HybridRoute route = lost_route();
  report.reference = route.points();
  const YAML::Node taught = teach_hybrid(o, route, 0.0, dir, "teach", report);
  Drive d;
  d.target = xy(taught["end_true"]);
  if (o.lost_on == "path") {  // the middle of path A
    d.fault_from = "start";
    d.fault_to = "plaza_sw";
    d.fault_after_m = 9.0;
  } else {  // the middle of the plaza's 8 m leg
    d.fault_from = "plaza_se";
    d.fault_to = "plaza_ne";
    d.fault_after_m = 4.0;
  }
  d.hold_s = 3.0;  // standing still (lost) this long before the end is measured
  d.route_m = route.length_m();
  const YAML::Node r = drive_hybrid(o, route, 0.0, dir / "teach_map", d, 0, dir, "replay", report);
  const bool onset = static_cast<bool>(r["fault_onset_s"]);
  report.scenario_keys = {{"fault_on", o.lost_on},
                          {"fault_edge", {d.fault_from, d.fault_to}},
                          {"fault_after_m", d.fault_after_m},
                          {"end_state", r["end_state"].as<std::string>()},
                          {"end_message", r["end_message"].as<std::string>()}};
  if (onset) {
    report.scenario_keys["fault_onset_s"] = r["fault_onset_s"].as<double>();
    report.scenario_keys["slowed_after_s"] = r["slowed_after_s"].as<double>();
    report.scenario_keys["lost_after_s"] = r["lost_after_s"].as<double>();
    report.scenario_keys["stopped_after_s"] = r["stopped_after_s"].as<double>();
    report.scenario_keys["distance_driven_lost_m"] = r["distance_driven_blind_m"].as<double>();
    report.scenario_keys["distance_after_stop_m"] = r["distance_after_stop_m"].as<double>();
    report.markers.push_back({xy(r["fault_onset_true"]), "camera dark", "#000000"});
  }
  // The check: the distance driven blind (a robot that never stops fails).
  const bool stopped = onset && r["stopped_after_s"].as<double>() >= 0 && r["end_state"].as<std::string>() == "lost";
  report.checked_error_m = stopped ? r["distance_driven_blind_m"].as<double>() : 1e9;
}

void run_hybrid_demo(const Options& o, const fs::path& dir, Report& report) {
  const HybridRoute route = demo_route();
  report.reference = route.points();
  const YAML::Node taught = teach_hybrid(o, route, 0.0, dir, "teach", report);
  Drive replay;
  replay.target = xy(taught["end_true"]);
  replay.offset_right_m = 0.3;
  replay.route_m = route.length_m();
  const YAML::Node r = drive_hybrid(o, route, 0.0, dir / "teach_map", replay, 0, dir, "replay", report);
  Drive go;
  go.mode = "goal";
  go.goal = "plaza_se";
  go.target = taught_place(taught, go.goal);
  go.offset_right_m = 0.3;
  go.route_m = route.length_m();
  const YAML::Node g = drive_hybrid(o, route, 0.0, dir / "teach_map", go, 1, dir, "go", report);
  report.scenario_keys = {{"route_length_m", route.length_m()},
                          {"start_offset_right_m", replay.offset_right_m},
                          {"replay_end_error_m", r["end_error_m"].as<double>()},
                          {"replay_end_state", r["end_state"].as<std::string>()},
                          {"goal", go.goal},
                          {"goal_arrived", g["arrived"].as<bool>()},
                          {"goal_end_error_m", g["end_error_m"].as<double>()},
                          {"hybrid_map", teach_json(taught)}};
  report.checked_error_m = std::max(r["end_error_m"].as<double>(), g["arrived"].as<bool>() ? g["end_error_m"].as<double>() : 1e9);
  report.markers.push_back({replay.target, "replay end: " + fixed(r["end_error_m"].as<double>(), 3) + " m", "#d62728"});
  report.markers.push_back({go.target, go.goal + ": " + fixed(g["end_error_m"].as<double>(), 3) + " m", "#9467bd"});
}

}  // namespace exabot::experiment::app
