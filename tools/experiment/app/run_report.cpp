#include "run_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "exabot/experiment/scenario_core.hpp"
#include "exabot/report/html_report.hpp"
#include "exabot/sim/renderer.hpp"
#include "exabot/sim/world.hpp"
#include "scenarios.hpp"

namespace fs = std::filesystem;

namespace exabot::experiment::app {

namespace {

namespace rep = exabot::report;

constexpr std::size_t kWorstFrames = 4;          // frames at the largest distance from the route
constexpr std::size_t kLowConfidenceFrames = 2;  // and at the lowest confidence
constexpr double kFramesApartS = 3.0;            // two frames of the strip at least this far apart
const char* const kColours[] = {"#d62728", "#1f77b4", "#9467bd", "#8c564b", "#e377c2", "#17becf"};

bool is_teach(const std::string& phase) { return phase.size() >= 5 && phase.compare(phase.size() - 5, 5, "teach") == 0; }

std::vector<TrajectorySample> read_if_there(const fs::path& file) {
  return fs::exists(file) ? read_trajectory_csv(file) : std::vector<TrajectorySample>{};
}

// One driven phase (a replay, a go, path following) with its numbers along the way.
struct Drive {
  std::string name, colour;
  std::vector<TrajectorySample> truth, odom_world;  // odometry placed at the true start
  std::vector<double> along_m;        // true distance driven up to each true sample
  std::vector<double> route_error_m;  // |distance| of each true sample to the reference route
  std::vector<double> odom_error_m;   // |odometric - true position| at each true sample (NaN before the first /odom)
  std::vector<ConfidenceSample> confidence;
  std::vector<double> loop_end_s, loop_end_error_m;
  std::vector<std::pair<double, double>> fault_s;  // camera fault stretches (hybrid scorers), end -1: to the end
  double fault_brightness = 1.0;
  // The brightness factor of the camera at time_s (1: no fault).
  double brightness_at(double time_s) const {
    for (const auto& [on, off] : fault_s) {
      if (time_s + 1e-9 >= on && (off < 0 || time_s < off - 1e-9)) return fault_brightness;
    }
    return 1.0;
  }
};

std::vector<TrajectorySample> odom_in_world(const std::vector<TrajectorySample>& odom, const TrajectorySample& start) {
  std::vector<TrajectorySample> out;
  const double c = std::cos(start.yaw_rad), s = std::sin(start.yaw_rad);
  for (const auto& p : odom) {
    out.push_back({p.time_s, start.x_m + c * p.x_m - s * p.y_m, start.y_m + s * p.x_m + c * p.y_m, wrap_rad(p.yaw_rad + start.yaw_rad)});
  }
  return out;
}

std::vector<double> numbers_of(const cli::OrderedJson& j) {
  std::vector<double> v;
  if (!j.is_array()) return v;
  for (const auto& x : j) {
    if (x.is_number()) v.push_back(x.get<double>());
  }
  return v;
}

Drive make_drive(const std::string& name, const fs::path& dir, const std::vector<Point2>& reference, const Report& r,
                 std::size_t index) {
  Drive d;
  d.name = name;
  d.colour = kColours[index % std::size(kColours)];
  d.truth = read_trajectory_csv(dir / (name + "_true.csv"));
  const auto odom = read_if_there(dir / (name + "_odom.csv"));
  if (!d.truth.empty() && !odom.empty()) d.odom_world = odom_in_world(odom, d.truth.front());
  if (fs::exists(dir / (name + "_confidence.csv"))) d.confidence = read_confidence_csv(dir / (name + "_confidence.csv"));
  double along = 0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < d.truth.size(); ++i) {
    const auto& p = d.truth[i];
    if (i > 0) along += std::hypot(p.x_m - d.truth[i - 1].x_m, p.y_m - d.truth[i - 1].y_m);
    d.along_m.push_back(along);
    d.route_error_m.push_back(reference.size() >= 2 ? std::abs(signed_lateral_error_m(reference, false, {p.x_m, p.y_m}))
                                                    : std::nan(""));
    while (k + 1 < d.odom_world.size() && d.odom_world[k + 1].time_s <= p.time_s + 1e-9) ++k;
    const bool have = !d.odom_world.empty() && d.odom_world[k].time_s <= p.time_s + 1e-9;
    d.odom_error_m.push_back(have ? std::hypot(d.odom_world[k].x_m - p.x_m, d.odom_world[k].y_m - p.y_m) : std::nan(""));
  }
  if (r.phases.contains(name) && r.phases[name].contains("result") && r.phases[name]["result"].is_object()) {
    const auto& res = r.phases[name]["result"];
    if (res.contains("loop_end_s")) d.loop_end_s = numbers_of(res["loop_end_s"]);
    if (res.contains("loop_end_error_m")) d.loop_end_error_m = numbers_of(res["loop_end_error_m"]);
    if (res.contains("camera_fault_s") && res["camera_fault_s"].is_array()) {
      for (const auto& w : res["camera_fault_s"]) {
        const auto v = numbers_of(w);
        if (v.size() == 2) d.fault_s.emplace_back(v[0], v[1]);
      }
      if (res.contains("camera_fault_brightness") && res["camera_fault_brightness"].is_number()) {
        d.fault_brightness = res["camera_fault_brightness"].get<double>();
      }
    }
  }
  return d;
}

std::size_t index_at(const std::vector<TrajectorySample>& truth, double time_s) {
  std::size_t i = 0;
  while (i + 1 < truth.size() && truth[i + 1].time_s <= time_s + 1e-9) ++i;
  return i;
}

// ---------------------------------------------------------------------------------------------
// Sections

std::string json_text(const cli::OrderedJson& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array() && v.size() > 24) return std::to_string(v.size()) + " values (see the JSON)";
  return v.dump();
}

rep::Section summary_section(const Options& o, const Report& r, const cli::OrderedJson& json) {
  rep::Section s{"summary", "Result", {}, {}, {}, {}};
  for (const Scenario& sc : scenarios()) {
    if (sc.name == o.scenario) s.paragraphs.push_back(sc.name + ": " + sc.summary);
  }
  rep::Table t{"result (the JSON's members; phases below)", {"member", "value"}, {}};
  for (const auto& [key, value] : json.items()) {
    if (key == "phases" || key == "out") continue;
    if (value.is_object()) {
      for (const auto& [k2, v2] : value.items()) t.rows.push_back({key + "." + k2, json_text(v2)});
    } else {
      t.rows.push_back({key, json_text(value)});
    }
  }
  s.tables.push_back(std::move(t));
  rep::Table phases{"phases", {"phase", "wall s", "simulated s", "result"}, {}};
  for (const auto& [name, p] : r.phases.items()) {
    const auto& res = p.contains("result") ? p["result"] : cli::OrderedJson();
    phases.rows.push_back({name, p.contains("wall_s") ? rep::fixed(p["wall_s"].get<double>(), 1) : "-",
                           res.is_object() && res.contains("sim_time_s") ? rep::fixed(res["sim_time_s"].get<double>(), 1) : "-",
                           res.is_object() && res.contains("reason") ? res["reason"].get<std::string>() : "-"});
  }
  s.tables.push_back(std::move(phases));
  return s;
}

rep::Section trajectory_section(const Options& o, const Report& r, const std::vector<Drive>& drives) {
  rep::Section s{"trajectories", "Trajectories", {}, {}, {}, {}};
  s.paragraphs.push_back(
      "True trajectories solid, the odometry (what the robot believes, placed at its true start) dashed; grey: the taught "
      "route or the path's centreline. The same plot as plot.svg.");
  s.plots.push_back(trajectory_plot("exabot_experiment " + o.scenario, r.series, r.reference, r.markers));
  // The odometric trajectories of every drive (the route scenarios already have them in r.series).
  const bool has_odom = std::any_of(r.series.begin(), r.series.end(), [](const PlotSeries& p) { return p.dashed && p.name.find("odometry") != std::string::npos; });
  if (!has_odom) {
    rep::Plot p;
    p.title = "true and odometric trajectories";
    p.equal_axes = true;
    for (const auto& d : drives) {
      rep::Series t{d.name + " (true)", d.colour, {}, false}, od{d.name + " (odometry)", d.colour, {}, true};
      for (const auto& q : d.truth) t.points.push_back({q.x_m, q.y_m});
      for (const auto& q : d.odom_world) od.points.push_back({q.x_m, q.y_m});
      p.series.push_back(std::move(t));
      p.series.push_back(std::move(od));
    }
    for (const auto& q : r.reference) p.reference.push_back({q.x_m, q.y_m});
    s.plots.push_back(std::move(p));
  }
  return s;
}

rep::Section error_section(const std::vector<Drive>& drives, const std::string& reference_name) {
  rep::Section s{"errors", "Error along the route and per loop", {}, {}, {}, {}};
  s.paragraphs.push_back("Solid: the true position's distance from " + reference_name +
                         "; dashed: the odometry's drift (|odometric - true position|). Circles: loop ends with the "
                         "loop's end error (distance from the taught end).");
  rep::Plot p;
  p.title = "distance from the route";
  p.x_label = "true distance driven, m";
  p.y_label = "error, m";
  rep::Table loops{"per loop", {"phase", "loop", "end error m", "mean from route m", "max from route m"}, {}};
  for (const auto& d : drives) {
    rep::Series e{d.name + ": from the route", d.colour, {}, false}, od{d.name + ": odometry drift", d.colour, {}, true};
    for (std::size_t i = 0; i < d.truth.size(); ++i) {
      e.points.push_back({d.along_m[i], d.route_error_m[i]});
      od.points.push_back({d.along_m[i], d.odom_error_m[i]});
    }
    p.series.push_back(std::move(e));
    p.series.push_back(std::move(od));
    double from_s = d.truth.empty() ? 0 : d.truth.front().time_s;
    for (std::size_t k = 0; k < d.loop_end_s.size(); ++k) {
      double sum = 0, worst = 0;
      int n = 0;
      for (std::size_t i = 0; i < d.truth.size(); ++i) {
        if (d.truth[i].time_s < from_s || d.truth[i].time_s > d.loop_end_s[k] || std::isnan(d.route_error_m[i])) continue;
        sum += d.route_error_m[i];
        worst = std::max(worst, d.route_error_m[i]);
        ++n;
      }
      const double end = k < d.loop_end_error_m.size() ? d.loop_end_error_m[k] : std::nan("");
      loops.rows.push_back({d.name, std::to_string(k + 1), rep::fixed(end, 3), n ? rep::fixed(sum / n, 3) : "-",
                            n ? rep::fixed(worst, 3) : "-"});
      if (!d.truth.empty()) {
        const std::size_t i = index_at(d.truth, d.loop_end_s[k]);
        p.markers.push_back({{d.along_m[i], end}, "loop " + std::to_string(k + 1) + ": " + rep::fixed(end, 3) + " m", d.colour});
      }
      from_s = d.loop_end_s[k];
    }
    if (d.loop_end_s.empty() && !d.truth.empty()) {
      double worst = 0, sum = 0;
      int n = 0;
      for (const double v : d.route_error_m) {
        if (std::isnan(v)) continue;
        sum += v, worst = std::max(worst, v), ++n;
      }
      loops.rows.push_back({d.name, "whole run", "-", n ? rep::fixed(sum / n, 3) : "-", n ? rep::fixed(worst, 3) : "-"});
    }
  }
  s.plots.push_back(std::move(p));
  s.tables.push_back(std::move(loops));
  return s;
}

rep::Section confidence_section(const std::vector<Drive>& drives, const std::vector<Drive>& teaches) {
  rep::Section s{"confidence", "Confidence over time", {}, {}, {}, {}};
  s.paragraphs.push_back(
      "The navigating component's confidence (0..1) at each of its status messages, one plot per phase (each phase has "
      "its own simulated clock): landmark_navigator's histogram peak, path_follower's detection, or (hybrid) the "
      "mission's active primitive's; 0 = no estimate (e.g. the first frame of a segment).");
  auto add = [&](const Drive& d) {
    if (d.confidence.empty()) return;
    rep::Plot p;
    p.title = "confidence: " + d.name;
    p.x_label = "simulated time, s";
    p.y_label = "confidence";
    std::map<std::string, rep::Series> by_source;
    for (const auto& c : d.confidence) {
      auto& ser = by_source[c.source];
      if (ser.name.empty()) {
        ser.name = c.source;
        ser.colour = c.source == "path_follower" ? "#ff7f0e" : c.source == "landmark_navigator" ? "#1f77b4" : d.colour;
      } else if (c.time_s - ser.points.back().x > 1.0) {
        ser.points.push_back({c.time_s, std::nan("")});  // the other primitive drove in between: a gap
      }
      ser.points.push_back({c.time_s, c.confidence});
    }
    for (auto& [source, ser] : by_source) p.series.push_back(std::move(ser));
    s.plots.push_back(std::move(p));
  };
  for (const auto& d : teaches) add(d);
  for (const auto& d : drives) add(d);
  if (s.plots.empty()) s.paragraphs.push_back("No confidence was reported in this run.");
  return s;
}

// The camera of a phase's simulator: CameraConfig with the composition's keys.
sim::CameraConfig camera_of(const PhaseRecord& rec) {
  sim::CameraConfig c;
  for (const auto& e : sim::camera_table().entries()) {
    const std::string v = rec.value("simulator", e.key);
    if (!v.empty()) sim::camera_table().set_text(c, e.key, v);
  }
  return c;
}

// One frame of the strip: the view at the true pose, the reference route drawn on the ground
// ahead (green), and the numbers.
struct Moment {
  const Drive* drive;
  std::size_t index;
  std::string why;
};

rep::Frame render_moment(const Moment& m, const PhaseRecord& rec, const std::vector<Point2>& reference,
                         std::map<std::string, std::unique_ptr<sim::Renderer>>& renderers) {
  const std::string world = rec.value("simulator", "world");
  auto& renderer = renderers[world];
  if (!renderer) {
    const std::string seed = rec.value("simulator", "render_seed");
    renderer = std::make_unique<sim::Renderer>(sim::load_world(world), camera_of(rec), seed.empty() ? 1 : std::stoull(seed));
  }
  const TrajectorySample& p = m.drive->truth[m.index];
  const sim::Pose2D pose{p.x_m, p.y_m, p.yaw_rad};
  const std::string fps = rec.value("simulator", "fps");
  const auto frame_index = static_cast<std::uint64_t>(std::llround(p.time_s * (fps.empty() ? 10.0 : std::stod(fps))));
  cv::Mat bgr;
  if (renderer->render(pose, p.time_s, frame_index, bgr) != sim::RenderStatus::kOk) {
    throw ExperimentError("report: cannot render " + m.drive->name + " at t " + std::to_string(p.time_s) + " s");
  }
  // The scenario's camera fault, as the operator's relay applied it (every byte x the factor).
  const double brightness = m.drive->brightness_at(p.time_s);
  if (brightness < 1.0) bgr.convertTo(bgr, -1, brightness);
  // The reference route on the ground, where it is ahead within 12 m.
  std::vector<cv::Point> run;
  auto flush = [&] {
    if (run.size() >= 2) cv::polylines(bgr, run, false, cv::Scalar(60, 220, 60), 2, cv::LINE_AA);
    run.clear();
  };
  for (std::size_t i = 0; i < reference.size(); ++i) {
    // Densify each leg so that a long straight leg also shows.
    const Point2 a = reference[i], b = reference[std::min(i + 1, reference.size() - 1)];
    const int steps = std::max(1, static_cast<int>(std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) / 0.2));
    for (int k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      const double x = a.x_m + t * (b.x_m - a.x_m), y = a.y_m + t * (b.y_m - a.y_m);
      const double dx = x - p.x_m, dy = y - p.y_m;
      const double ahead = dx * std::cos(p.yaw_rad) + dy * std::sin(p.yaw_rad);
      cv::Point2d px;
      if (ahead < 0.3 || std::hypot(dx, dy) > 12.0 || !renderer->camera().project(pose, {x, y, 0.0}, px) ||
          std::abs(px.x) > 4 * bgr.cols || std::abs(px.y) > 4 * bgr.rows) {
        flush();
        continue;
      }
      run.emplace_back(static_cast<int>(std::lround(px.x)), static_cast<int>(std::lround(px.y)));
    }
    if (i + 1 >= reference.size()) break;
  }
  flush();
  // The confidence reported last before this frame.
  std::string confidence = "no confidence reported";
  for (const auto& c : m.drive->confidence) {
    if (c.time_s > p.time_s + 1e-9) break;
    confidence = "confidence " + rep::fixed(c.confidence, 2) + " (" + c.source + ")";
  }
  // Short lines: the 320 px frame is shown 480 px wide (about 50 characters a line).
  const std::vector<std::string> lines{
      m.drive->name + "  t " + rep::fixed(p.time_s, 1) + " s  driven " + rep::fixed(m.drive->along_m[m.index], 1) + " m",
      m.why,
      "off the route " + rep::fixed(m.drive->route_error_m[m.index], 3) + " m  odometry drift " +
          rep::fixed(m.drive->odom_error_m[m.index], 3) + " m",
      confidence, brightness < 1.0 ? "camera fault: image x " + rep::fixed(brightness, 2) + "; green: the route"
                                   : "green: the route on the ground"};
  const cv::Mat annotated = rep::annotate_frame(bgr, lines, cv::Scalar(40, 40, 220));
  std::string caption = m.drive->name + " at t " + rep::fixed(p.time_s, 1) + " s (" + m.why + "): " +
                        rep::fixed(m.drive->route_error_m[m.index], 3) + " m off the route, " + confidence +
                        "; true pose (" + rep::fixed(p.x_m, 2) + ", " + rep::fixed(p.y_m, 2) + ") m";
  return {caption, rep::encode_jpeg(annotated, 85)};
}

rep::Section frames_section(const std::vector<Drive>& drives, const Report& r, const std::vector<Point2>& reference) {
  rep::Section s{"frames", "Worst moments", {}, {}, {}, {}};
  s.paragraphs.push_back(
      "The camera's view at the moments farthest from the route and of the lowest confidence, re-rendered from the world "
      "at the true pose (the simulator's renderer and camera; darkened where the scenario's camera fault was on, as the "
      "components saw it), with the route drawn on the ground (green) and the numbers of that moment.");
  // All drives' samples in one list: the worst of the whole run, at least kFramesApartS apart.
  std::vector<Moment> all;
  std::vector<double> error_score, confidence_score;
  for (const auto& d : drives) {
    std::vector<double> lowest(d.truth.size(), std::nan(""));
    for (const auto& c : d.confidence) {
      if (d.truth.empty()) break;
      const std::size_t i = index_at(d.truth, c.time_s);
      lowest[i] = std::isnan(lowest[i]) ? -c.confidence : std::max(lowest[i], -c.confidence);
    }
    for (std::size_t i = 0; i < d.truth.size(); ++i) {
      all.push_back({&d, i, ""});
      error_score.push_back(d.route_error_m[i]);
      confidence_score.push_back(lowest[i]);
    }
  }
  if (all.empty() || r.phase_records.empty()) {
    s.paragraphs.push_back("No driven phase: no frames.");
    return s;
  }
  // Frames per second of the truth (one sample per camera frame) for the separation in samples.
  const Drive& first = *all.front().drive;
  const double span_s = first.truth.size() > 1 ? first.truth.back().time_s - first.truth.front().time_s : 1.0;
  const double rate = first.truth.size() > 1 ? (first.truth.size() - 1) / std::max(span_s, 1e-9) : 10.0;
  const auto apart = static_cast<std::size_t>(std::max(1.0, kFramesApartS * rate));
  std::vector<Moment> chosen;
  auto taken_near = [&](const Moment& m) {
    return std::any_of(chosen.begin(), chosen.end(), [&](const Moment& c) {
      return c.drive == m.drive && (c.index > m.index ? c.index - m.index : m.index - c.index) < apart;
    });
  };
  std::size_t rank = 0;
  for (const std::size_t i : rep::worst_indices(error_score, kWorstFrames, apart)) {
    Moment m = all[i];
    m.why = "worst " + std::to_string(++rank) + " from the route";
    chosen.push_back(m);
  }
  rank = 0;
  for (const std::size_t i : rep::worst_indices(confidence_score, kLowConfidenceFrames + kWorstFrames, apart)) {
    if (rank >= kLowConfidenceFrames) break;
    Moment m = all[i];
    if (taken_near(m)) continue;
    m.why = "lowest confidence " + std::to_string(++rank);
    chosen.push_back(m);
  }
  // And the first frame after each camera fault's onset (what the components saw then).
  for (const auto& d : drives) {
    for (const auto& [on, off] : d.fault_s) {
      if (d.truth.empty() || on > d.truth.back().time_s) continue;
      std::size_t i = index_at(d.truth, on);
      if (d.truth[i].time_s < on - 1e-9 && i + 1 < d.truth.size()) ++i;
      chosen.push_back({&d, i, "camera fault on"});
    }
  }
  std::map<std::string, std::unique_ptr<sim::Renderer>> renderers;
  for (const auto& m : chosen) {
    const PhaseRecord* rec = nullptr;
    for (const auto& pr : r.phase_records) {
      if (pr.name == m.drive->name) rec = &pr;
    }
    if (rec == nullptr || rec->value("simulator", "world").empty()) continue;
    s.frames.push_back(render_moment(m, *rec, reference, renderers));
  }
  return s;
}

rep::Section parameter_section(const Report& r) {
  rep::Section s{"parameters", "Parameters", {}, {}, {}, {}};
  s.paragraphs.push_back(
      "Every parameter each phase's composition gave its components (params/experiments/ as edited for this run: the "
      "scenario's world, start, route, seeds, paths and the command-line overrides); a component's other parameters "
      "are its defaults (exabot_executor --describe-class CLASS).");
  rep::Table t{"composition parameters per phase", {"component.parameter"}, {}};
  for (const auto& rec : r.phase_records) t.header.push_back(rec.name);
  std::vector<std::pair<std::string, std::string>> keys;  // first-seen order
  for (const auto& rec : r.phase_records) {
    for (const auto& p : rec.parameters) {
      if (std::find(keys.begin(), keys.end(), std::make_pair(p.component, p.key)) == keys.end()) keys.emplace_back(p.component, p.key);
    }
  }
  for (const auto& [component, key] : keys) {
    std::vector<std::string> row{component + "." + key};
    for (const auto& rec : r.phase_records) {
      bool found = false;
      for (const auto& p : rec.parameters) {
        if (p.component == component && p.key == key) {
          row.push_back(p.value);
          found = true;
          break;
        }
      }
      if (!found) row.push_back("");
    }
    t.rows.push_back(std::move(row));
  }
  s.tables.push_back(std::move(t));
  return s;
}

}  // namespace

fs::path write_run_report(const Options& o, const Report& r, const cli::OrderedJson& json, const fs::path& out_dir) {
  // The reference route: the taught true trajectory, else the scenario's reference line.
  std::vector<Point2> reference;
  std::string reference_name = "the reference line";
  std::vector<Drive> drives, teaches;
  std::size_t colour = 0;
  for (const auto& rec : r.phase_records) {
    if (!fs::exists(out_dir / (rec.name + "_true.csv"))) continue;
    if (is_teach(rec.name)) {
      if (reference.empty()) {
        for (const auto& q : read_trajectory_csv(out_dir / (rec.name + "_true.csv"))) reference.push_back({q.x_m, q.y_m});
        reference_name = "the taught route (the " + rec.name + "'s true trajectory)";
      }
    }
  }
  if (reference.empty()) {
    reference = r.reference;
    reference_name = "the route's reference line (grey in the trajectory plot)";
  }
  for (const auto& rec : r.phase_records) {
    if (!fs::exists(out_dir / (rec.name + "_true.csv"))) continue;
    if (is_teach(rec.name)) {
      teaches.push_back(make_drive(rec.name, out_dir, reference, r, colour));
    } else {
      drives.push_back(make_drive(rec.name, out_dir, reference, r, colour++));
    }
  }
  rep::Document doc;
  doc.title = "exabot_experiment " + o.scenario;
  doc.subtitle = o.command_line.empty() ? "exabot_experiment --scenario " + o.scenario : o.command_line;
  doc.sections.push_back(summary_section(o, r, json));
  doc.sections.push_back(trajectory_section(o, r, drives));
  doc.sections.push_back(error_section(drives, reference_name));
  doc.sections.push_back(confidence_section(drives, teaches));
  doc.sections.push_back(frames_section(drives, r, reference));
  doc.sections.push_back(parameter_section(r));
  return rep::write_report(o.report, doc);
}

}  // namespace exabot::experiment::app
