#include "common.hpp"

#include <algorithm>
#include <cctype>

namespace exabot::path_follower::tools {

void apply_override(PathFollowerConfig& config, const std::string& assignment) {
  try {
    path_follower_table().set_assignment(config, assignment);
  } catch (const ConfigError& e) {
    throw UsageError("--set " + e.field() + ": " + e.reason());
  }
}

std::string describe_parameters(const PathFollowerConfig& config) {
  return exabot::config::describe_text(path_follower_table().describe(config));
}

std::string override_keys() {
  std::string out;
  for (const auto& e : path_follower_table().entries()) out += "    " + e.key + "\n";
  return out;
}

std::vector<std::filesystem::path> list_images(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw UsageError("'" + dir.string() + "' is not a directory");
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (entry.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".ppm")) {
      out.push_back(entry.path());
    }
  }
  if (ec) throw UsageError("cannot read directory '" + dir.string() + "': " + ec.message());
  if (out.empty()) throw UsageError("'" + dir.string() + "' holds no images (png, jpg, bmp, ppm)");
  std::sort(out.begin(), out.end());
  return out;
}


}  // namespace exabot::path_follower::tools
