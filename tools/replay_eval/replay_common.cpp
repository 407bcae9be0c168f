#include "replay_common.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "exabot/cli/flags.hpp"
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

// INTERIM (until the cores' parameter tables exist): the component keys mapped by hand.
template <class T>
T number(const std::string& key, const std::string& text) {
  const auto v = cli::parse_number<T>(text);
  if (!v) throw ConfigError(key, "'" + text + "' is not " + cli::kind_of_number<T>());
  return *v;
}
bool boolean(const std::string& key, const std::string& text) {
  if (text == "true") return true;
  if (text == "false") return false;
  throw ConfigError(key, "'" + text + "' is not true or false");
}

bool set_input(features::FramePipelineConfig& p, const std::string& k, const std::string& v) {
  if (k == "detector") p.detector = v;
  else if (k == "extractor") p.extractors.front() = v;
  else if (k == "extractor2") {
    p.extractors.resize(1);
    if (v != "none") p.extractors.push_back(v);
  } else if (k == "max_features") p.max_features = number<int>(k, v);
  else if (k == "clahe_clip") p.clahe_clip = number<double>(k, v);
  else if (k == "clahe_tiles") p.clahe_tiles = number<int>(k, v);
  else return false;
  return true;
}

bool set_navigator(teach_replay::NavigatorConfig& n, const std::string& k, const std::string& v) {
  teach_replay::ReplayConfig& r = n.replay;
  if (k == "ratio") r.ratio = number<float>(k, v);
  else if (k == "histogram_bins") r.histogram_bins = number<int>(k, v);
  else if (k == "bin_width_px") r.bin_width_px = number<float>(k, v);
  else if (k == "mode_window_px") r.mode_window_px = number<float>(k, v);
  else if (k == "min_votes") r.min_votes = number<int>(k, v);
  else if (k == "min_landmark_count") r.min_landmark_count = number<unsigned>(k, v);
  else if (k == "vertical_bin_width_px") r.vertical_bin_width_px = number<float>(k, v);
  else if (k == "vertical_bins") r.vertical_bins = number<int>(k, v);
  else if (k == "peak_by_window") r.peak_by_window = boolean(k, v);
  else if (k == "mutual_check") r.mutual_check = boolean(k, v);
  else if (k == "max_vertical_difference_px") r.max_vertical_difference_px = number<float>(k, v);
  else if (k == "vote_weight") {
    if (!teach_replay::parse_vote_weight(v, &r.vote_weight)) throw ConfigError(k, "'" + v + "' is not none or ratio");
  } else if (k == "weight_exponent") r.weight_exponent = number<float>(k, v);
  else if (k == "visibility_margin_m") r.visibility_margin_m = number<double>(k, v);
  else return false;
  return true;
}

bool set_teach(teach_replay::TeachConfig& t, const std::string& k, const std::string& v) {
  if (k == "ratio") t.ratio = number<float>(k, v);
  else if (k == "track_landmarks") t.track_landmarks = boolean(k, v);
  else if (k == "keyframe_spacing_m") t.keyframe_spacing_m = number<double>(k, v);
  else if (k == "min_count_to_keep") t.min_count_to_keep = number<unsigned>(k, v);
  else return false;
  return true;
}

bool same_input(const features::FramePipelineConfig& a, const features::FramePipelineConfig& b) {
  return a.detector == b.detector && a.extractors == b.extractors && a.max_features == b.max_features &&
         a.clahe_clip == b.clahe_clip && a.clahe_tiles == b.clahe_tiles;
}

}  // namespace

void set_navigator_parameter(Settings& s, const std::string& key, const std::string& value) {
  if (!set_input(s.pipeline, key, value) && !set_navigator(s.navigator, key, value)) {
    throw ConfigError(key, "unknown parameter");
  }
}

void set_mapper_parameter(Settings& s, const std::string& key, const std::string& value) {
  if (!set_input(s.pipeline, key, value) && !set_teach(s.teach, key, value)) throw ConfigError(key, "unknown parameter");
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
  if (!same_input(s.pipeline, taught.pipeline)) {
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
    s.pipeline.validate();
    s.teach.validate();
    s.navigator.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

}  // namespace exabot::replay_eval
