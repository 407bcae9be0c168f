#include "exabot/mission/config.hpp"

namespace exabot::mission {

const config::ParamTable<MissionConfig>& mission_table() {
  static const auto table =
      config::ParamTable<MissionConfig>()
          .add_enum("autostart", [](auto& c) -> auto& { return c.autostart; },
                    std::vector<std::pair<std::string, Autostart>>{
                        {"none", Autostart::kNone}, {"teach", Autostart::kTeach}, {"replay", Autostart::kReplay}},
                    ParamInfo("", "at start: none (wait for commands and goals), teach (START_TEACH start_place), "
                                  "replay (START_REPLAY of map_path)"))
          // Written by SAVE_MAP and read by replay and goals: declared as an output (its folder
          // must exist at --check), since a teach composition names a map that does not exist yet.
          .add("map_path", [](auto& c) -> auto& { return c.map_path; },
               ParamInfo("", "hybrid map directory: SAVE_MAP without argument writes it, START_REPLAY without "
                             "argument and goals read it")
                   .names(PathRole::kOutput))
          .add("staging_dir", [](auto& c) -> auto& { return c.staging_dir; },
               ParamInfo("", "directory the landmark_mapper saves its segments to before the merge (empty: "
                             "<map directory>_staging)")
                   .names(PathRole::kOutput))
          .add("start_place", [](auto& c) -> auto& { return c.start_place; },
               ParamInfo("", "name of the first place of START_TEACH without argument; replay starts there"))
          .add("loops", [](auto& c) -> auto& { return c.loops; },
               ParamInfo("", "a loop map (its chain returns to start_place) is replayed this many times", 1, 1000))
          .add("landmark_min_confidence", [](auto& c) -> auto& { return c.landmark_min_confidence; },
               ParamInfo("", "landmark_navigator confidence below this while following: slowed, then lost "
                             "(calibrated on stromovka: params/calibration/landmark_confidence.yaml)",
                         0.0, 1.0))
          .add("path_min_confidence", [](auto& c) -> auto& { return c.path_min_confidence; },
               ParamInfo("", "path_follower confidence below this (found false = 0): slowed, then lost", 0.0, 1.0))
          .add("slow_factor", [](auto& c) -> auto& { return c.slow_factor; },
               ParamInfo("", "speed_scale while the active primitive's confidence is below its threshold")
                   .above(0.0)
                   .at_most(1.0))
          .add("lost_timeout_s", [](auto& c) -> auto& { return c.lost_timeout_s; },
               ParamInfo("s", "confidence continuously below the threshold (or no detection) this long: the edge "
                              "failed")
                   .above(0.0)
                   .at_most(600.0))
          .add("replan_max_progress_m", [](auto& c) -> auto& { return c.replan_max_progress_m; },
               ParamInfo("m", "going to a goal, an edge that failed within this of its start is blocked and the "
                              "route planned again from its start place; farther: stop",
                         0.0, 100.0))
          .add("teach_input_timeout_s", [](auto& c) -> auto& { return c.teach_input_timeout_s; },
               ParamInfo("s", "no /odom (teaching or driving) or no camera frame processed by the landmark_mapper "
                              "(teaching) for this long: warning")
                   .above(0.0)
                   .at_most(600.0))
          .add("mapper_save_timeout_s", [](auto& c) -> auto& { return c.mapper_save_timeout_s; },
               ParamInfo("s", "SAVE_MAP fails when the landmark_mapper has not reported \"saved\" within this")
                   .above(0.0)
                   .at_most(600.0))
          .check([](const MissionConfig& c) {
            if (c.start_place.empty()) throw ConfigError("start_place", "must not be empty");
            if (c.start_place.find('\n') != std::string::npos) throw ConfigError("start_place", "must be one line");
            if (c.autostart == Autostart::kReplay && c.map_path.empty()) {
              throw ConfigError("map_path", "empty, but autostart is replay");
            }
            if (!c.staging_dir.empty() && !c.map_path.empty() && c.staging_dir == c.map_path) {
              throw ConfigError("staging_dir", "must differ from map_path (the merge would overwrite it)");
            }
          });
  return table;
}

void MissionConfig::validate() const { mission_table().validate(*this); }

std::string MissionConfig::staging_for(const std::string& map_dir) const {
  if (!staging_dir.empty()) return staging_dir;
  std::string dir = map_dir;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  return dir + "_staging";
}

const char* to_string(Autostart autostart) {
  switch (autostart) {
    case Autostart::kNone: return "none";
    case Autostart::kTeach: return "teach";
    case Autostart::kReplay: return "replay";
  }
  return "none";
}

}  // namespace exabot::mission
