#include "replay_report.hpp"

#include <algorithm>
#include <limits>

#include "exabot/landmark_shell/frame_input_config.hpp"
#include "exabot/report/html_report.hpp"
#include "exabot/teach_replay/config.hpp"

namespace exabot::replay_eval {

namespace fs = std::filesystem;
namespace rep = exabot::report;

bool WorstFrames::wanted(double score) const {
  if (entries_.size() < keep_) return true;
  const auto least = std::min_element(entries_.begin(), entries_.end(),
                                      [](const Entry& a, const Entry& b) { return a.score < b.score; });
  return score > least->score;
}

void WorstFrames::add(std::size_t index, double score, const cv::Mat& overlay) {
  if (entries_.size() >= keep_ && !entries_.empty()) {
    entries_.erase(std::min_element(entries_.begin(), entries_.end(),
                                    [](const Entry& a, const Entry& b) { return a.score < b.score; }));
  }
  entries_.push_back({index, score, rep::encode_jpeg(overlay, 85)});
}

std::vector<WorstFrames::Entry> WorstFrames::chosen(std::size_t count, std::size_t min_separation) const {
  // worst_indices over the kept entries, by frame index for the separation.
  std::vector<Entry> sorted = entries_;
  std::sort(sorted.begin(), sorted.end(), [](const Entry& a, const Entry& b) { return a.index < b.index; });
  if (sorted.empty()) return {};
  std::vector<double> score(sorted.back().index + 1, std::numeric_limits<double>::quiet_NaN());
  for (const auto& e : sorted) score[e.index] = e.score;
  std::vector<Entry> out;
  for (const std::size_t i : rep::worst_indices(score, count, min_separation)) {
    for (const auto& e : sorted) {
      if (e.index == i) out.push_back(e);
    }
  }
  return out;
}

std::vector<std::pair<std::string, std::vector<ParamDeclaration>>> settings_declarations(const Settings& s) {
  std::vector<ParamDeclaration> navigator = landmark_shell::frame_input_table().describe(s.input);
  for (auto& d : teach_replay::navigator_table().describe(s.navigator)) navigator.push_back(std::move(d));
  return {{"landmark_navigator", std::move(navigator)}, {"landmark_mapper", teach_replay::teach_table().describe(s.teach)}};
}

namespace {

std::string json_text(const cli::OrderedJson& v) {
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

}  // namespace

fs::path write_replay_report(const fs::path& dir, const ReplayReportInput& in) {
  rep::Document doc;
  doc.title = "exabot_replay_eval";
  if (in.json != nullptr && in.json->contains("repeat")) doc.title += " " + (*in.json)["repeat"].get<std::string>();
  doc.subtitle = in.command_line;

  rep::Section summary{"summary", "Result", {}, {}, {}, {}};
  summary.paragraphs.push_back(
      "A one-segment landmark map taught from the teach frames at a nominal distance per frame, the repeat frames replayed "
      "at the same distances through the landmark navigator's core; each frame's horizontal offset estimate (-mode) "
      "scored against the repeat run's displacements.txt.");
  rep::Table result{"result (the JSON's members; per frame below)", {"member", "value"}, {}};
  if (in.json != nullptr) {
    for (const auto& [key, value] : in.json->items()) {
      if (key != "per_frame") result.rows.push_back({key, json_text(value)});
    }
  }
  summary.tables.push_back(std::move(result));

  // The route: the image offset along the way (true: displacements.txt; estimated: -mode).
  rep::Section traj{"trajectories", "Offset along the route (true and estimated)", {}, {}, {}, {}};
  traj.paragraphs.push_back(
      "The repeat run's lateral offset from the teach run as the image shows it: true (displacements.txt) and as the "
      "navigator estimates it (-mode), against the nominal (odometric) distance along the taught segment. Gaps: frames "
      "without a mode.");
  rep::Plot offset;
  offset.title = "horizontal offset";
  offset.x_label = "distance along the segment (nominal, odometric), m";
  offset.y_label = "dx, px";
  rep::Series truth{"true dx (displacements.txt)", "#2ca02c", {}, false}, estimate{"estimated dx (-mode)", "#1f77b4", {}, false};
  for (const auto& f : in.frames) {
    truth.points.push_back({f.distance_m, f.truth_dx_px});
    estimate.points.push_back({f.distance_m, f.estimated_dx_px});
  }
  offset.series = {truth, estimate};
  traj.plots.push_back(std::move(offset));

  rep::Section errors{"errors", "Error along the route", {}, {}, {}, {}};
  rep::Plot err;
  err.title = "|estimated - true dx|";
  err.x_label = "distance along the segment, m";
  err.y_label = "|error|, px";
  err.y_lines = {in.tolerance_px};
  rep::Series e{"|error| (frames without a mode: gaps, marked)", "#d62728", {}, false};
  int failures = 0, within = 0;
  for (const auto& f : in.frames) {
    e.points.push_back({f.distance_m, std::abs(f.error_px)});
    if (std::isnan(f.error_px)) {
      ++failures;
      err.markers.push_back({{f.distance_m, 0.0}, "no mode", "#7f7f7f"});
    } else if (std::abs(f.error_px) <= in.tolerance_px) {
      ++within;
    }
  }
  err.series = {e};
  errors.plots.push_back(std::move(err));
  errors.paragraphs.push_back("Dotted: the tolerance (" + rep::fixed(in.tolerance_px, 0) + " px). One segment (no loops): " +
                              std::to_string(within) + " of " + std::to_string(in.frames.size()) + " frames within it, " +
                              std::to_string(failures) + " without a mode.");

  rep::Section conf{"confidence", "Confidence per frame", {}, {}, {}, {}};
  conf.paragraphs.push_back("The histogram peak's confidence (0..1) of each repeat frame, as landmark_navigator reports it.");
  rep::Plot c;
  c.title = "confidence";
  c.x_label = "distance along the segment, m";
  c.y_label = "confidence";
  rep::Series cs{"confidence", "#1f77b4", {}, false};
  for (const auto& f : in.frames) cs.points.push_back({f.distance_m, f.confidence});
  c.series = {cs};
  conf.plots.push_back(std::move(c));

  rep::Section frames{"frames", "Worst frames", {}, {}, {}, {}};
  frames.paragraphs.push_back(
      "The navigator's debug overlay (thesis Fig. 5.2: features, the correspondences, the vote histogram) of the frames "
      "with the largest error or no mode, with the frame's numbers on top.");
  if (in.worst != nullptr) {
    for (const auto& w : in.worst->chosen(6, 3)) {
      const FrameRecord& f = in.frames.at(w.index);
      frames.frames.push_back({f.frame + " at " + rep::fixed(f.distance_m, 1) + " m: true dx " + rep::fixed(f.truth_dx_px, 0) +
                                   " px, estimated " + rep::fixed(f.estimated_dx_px, 0) + " px, error " +
                                   rep::fixed(f.error_px, 0) + " px, confidence " + rep::fixed(f.confidence, 2) + " (" +
                                   f.status + ")",
                               w.jpeg});
    }
  }

  rep::Section params{"parameters", "Parameters", {}, {}, {}, {}};
  params.paragraphs.push_back(
      "Every parameter as run (the profile, then the flags, then --set), with its default; * marks a value that differs "
      "from the default.");
  if (in.settings != nullptr) {
    for (const auto& [component, decls] : settings_declarations(*in.settings)) {
      rep::Table t{component, {"parameter", "value", "default", "unit", "description"}, {}};
      for (const auto& d : decls) {
        const std::string v = param_to_string(d.value), def = param_to_string(d.default_value);
        t.rows.push_back({d.name, v + (v != def ? " *" : ""), def, d.info.unit, d.info.description});
      }
      params.tables.push_back(std::move(t));
    }
  }
  doc.sections = {summary, traj, errors, conf, frames, params};
  return rep::write_report(dir, doc);
}

}  // namespace exabot::replay_eval
