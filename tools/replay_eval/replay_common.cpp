#include "replay_common.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "exabot/cli/shared_flags.hpp"
#include "exabot/config/config_error.hpp"

namespace exabot::replay_eval {
namespace fs = std::filesystem;
using config::ConfigError;

std::vector<fs::path> list_frames(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw UsageError("'" + dir.string() + "' is not a directory");
  std::vector<fs::path> frames;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".jpg" || ext == ".png") frames.push_back(entry.path());
  }
  std::sort(frames.begin(), frames.end());
  if (frames.empty()) throw UsageError("'" + dir.string() + "' holds no .jpg or .png frames");
  return frames;
}

std::vector<cv::Point2f> read_displacements(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw UsageError("cannot open '" + file.string() + "'");
  std::vector<cv::Point2f> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ls(line);
    float dx = 0.0F;
    float dy = 0.0F;
    if (!(ls >> dx >> dy)) throw UsageError(file.string() + ":" + std::to_string(number) + ": expected 'dx dy'");
    out.emplace_back(dx, dy);
  }
  return out;
}

std::map<std::string, ProfileSection> load_profile(const fs::path& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw UsageError("profile '" + file.string() + "': " + e.what());
  }
  if (!root.IsMap()) throw UsageError("profile '" + file.string() + "': top level must map component names to parameters");
  std::map<std::string, ProfileSection> out;
  for (const auto& component : root) {
    const auto name = component.first.as<std::string>();
    if (!component.second.IsMap()) throw UsageError("profile '" + file.string() + "': " + name + " must be a map");
    ProfileSection& section = out[name];
    for (const auto& kv : component.second) {
      if (!kv.second.IsScalar()) {
        throw UsageError("profile '" + file.string() + "': " + name + "." + kv.first.as<std::string>() + " must be a scalar");
      }
      section[kv.first.as<std::string>()] = kv.second.as<std::string>();
    }
  }
  return out;
}

fs::path profile_file(const std::string& name) {
  if (name.size() > 5 && name.ends_with(".yaml")) return name;
  return fs::path(EXABOT_PROFILE_DIR) / (name + ".yaml");
}

namespace {

// The same features: a map is replayed with the features it was taught with.
bool same_features(const landmark_shell::FrameInputConfig& a, const landmark_shell::FrameInputConfig& b) {
  const features::FramePipelineConfig x = a.pipeline_config(), y = b.pipeline_config();
  return x.detector == y.detector && x.extractors == y.extractors && x.max_features == y.max_features &&
         x.clahe_clip == y.clahe_clip && x.clahe_tiles == y.clahe_tiles;
}

// Sets `key` in the first table that has it; false when none does.
template <class Config, class... Rest>
bool set_in(const std::string& key, const std::string& value, const config::ParamTable<Config>& table, Config& c,
            Rest&&... rest) {
  if (table.find(key) != nullptr) {
    table.set_text(c, key, value);
    return true;
  }
  if constexpr (sizeof...(Rest) > 0) {
    return set_in(key, value, std::forward<Rest>(rest)...);
  } else {
    return false;
  }
}

}  // namespace

void set_navigator_parameter(Settings& s, const std::string& key, const std::string& value) {
  if (!set_in(key, value, landmark_shell::frame_input_table(), s.input, teach_replay::navigator_table(), s.navigator)) {
    throw ConfigError(key, "unknown landmark_navigator parameter");
  }
}

void set_mapper_parameter(Settings& s, const std::string& key, const std::string& value) {
  if (!set_in(key, value, landmark_shell::frame_input_table(), s.input, teach_replay::teach_table(), s.teach)) {
    throw ConfigError(key, "unknown landmark_mapper parameter");
  }
}

features::FramePipelineConfig pipeline_config(const Settings& s) {
  features::FramePipelineConfig p = s.input.pipeline_config();
  p.extractor_config.grief_pairs_file = s.grief_pairs_file;
  return p;
}

Settings load_settings(const fs::path& file) {
  const auto profile = load_profile(file);
  const std::string where = "profile '" + file.string() + "': ";
  for (const auto& [component, section] : profile) {
    if (component != "landmark_mapper" && component != "landmark_navigator") {
      throw UsageError(where + "'" + component + "' is not landmark_mapper or landmark_navigator");
    }
  }
  const auto mapper = profile.find("landmark_mapper");
  const auto navigator = profile.find("landmark_navigator");
  if (mapper == profile.end() || navigator == profile.end()) {
    throw UsageError(where + "needs landmark_mapper and landmark_navigator");
  }
  Settings s;
  Settings taught;  // the mapper's feature input lands here, compared below
  for (const auto& [key, value] : navigator->second) {
    try {
      set_navigator_parameter(s, key, value);
    } catch (const ConfigError& e) {
      throw UsageError(where + "landmark_navigator." + e.field() + ": " + e.reason());
    }
  }
  for (const auto& [key, value] : mapper->second) {
    try {
      set_mapper_parameter(taught, key, value);
    } catch (const ConfigError& e) {
      throw UsageError(where + "landmark_mapper." + e.field() + ": " + e.reason());
    }
  }
  if (!same_features(s.input, taught.input)) {
    throw UsageError(where + "the feature input (detector, extractor, extractor2, max_features, clahe_clip, "
                             "clahe_tiles) differs between landmark_mapper and landmark_navigator");
  }
  s.teach = taught.teach;
  return s;
}

void apply_assignments(Settings& s, const std::vector<std::string>& assignments) {
  for (const auto& a : cli::parse_assignments(assignments)) {
    try {
      set_navigator_parameter(s, a.key, a.value);
    } catch (const ConfigError& e) {
      throw UsageError("--set " + a.key + ": " + e.reason());
    }
  }
}

void validate_settings(const Settings& s) {
  try {
    s.input.validate();
    pipeline_config(s).validate();
    s.teach.validate();
    s.navigator.validate();
  } catch (const std::invalid_argument& e) {  // config::ConfigError (also the features library's)
    throw UsageError(e.what());
  }
}

std::string describe_settings(const Settings& s) {
  std::vector<ParamDeclaration> navigator = landmark_shell::frame_input_table().describe(s.input);
  for (auto& d : teach_replay::navigator_table().describe(s.navigator)) navigator.push_back(std::move(d));
  return "landmark_navigator parameters (--set KEY=VALUE; the feature input is also the teach's):\n" +
         config::describe_text(navigator) + "\nlandmark_mapper parameters (teach; the profile, --ratio, --tracking):\n" +
         config::describe_text(teach_replay::teach_table().describe(s.teach));
}

}  // namespace exabot::replay_eval
