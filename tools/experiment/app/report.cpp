#include "report.hpp"

#include <fstream>
#include <sstream>

namespace exabot::experiment::app {

cli::OrderedJson read_json_file(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) return nullptr;
  std::stringstream text;
  text << f.rdbuf();
  cli::OrderedJson value = cli::OrderedJson::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  return value.is_discarded() ? cli::OrderedJson(text.str()) : value;
}

std::string PhaseRecord::value(const std::string& component, const std::string& key) const {
  for (const auto& p : parameters) {
    if (p.component == component && p.key == key) return p.value;
  }
  return "";
}

bool passes(const Options& o, const Report& r) { return o.max_error_m <= 0 || r.checked_error_m < o.max_error_m; }

cli::OrderedJson run_json(const Options& o, const Report& r, double wall_s, const std::filesystem::path* out_dir) {
  cli::OrderedJson j;
  j["scenario"] = o.scenario;
  j["odometry_errors"] = r.odometry_errors;
  j["fps"] = r.fps;
  j["forward_speed_mps"] = r.forward_speed_mps;
  if (r.steering_gain_radps_per_px) j["steering_gain_radps_per_px"] = *r.steering_gain_radps_per_px;
  for (const auto& [key, value] : r.scenario_keys.items()) j[key] = value;
  j["phases"] = r.phases;
  j["wall_s"] = wall_s;
  if (o.max_error_m > 0) {
    j["max_error_m"] = o.max_error_m;
    j["checked_error_m"] = r.checked_error_m;
    j["pass"] = passes(o, r);
  }
  if (out_dir != nullptr) j["out"] = out_dir->string();
  return j;
}

cli::OrderedJson rerun_json(const Options& o, const std::vector<std::string>& differing_files,
                            const std::vector<cli::OrderedJson>& runs) {
  cli::OrderedJson j;
  j["scenario"] = o.scenario;
  j["check_rerun"] = true;
  j["identical"] = differing_files.empty();
  j["differing_files"] = differing_files;
  j["runs"] = runs;
  return j;
}

}  // namespace exabot::experiment::app
