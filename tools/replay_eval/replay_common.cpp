#include "replay_common.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>


#include <yaml-cpp/yaml.h>

namespace exabot::replay_eval {
namespace fs = std::filesystem;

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

}  // namespace exabot::replay_eval
