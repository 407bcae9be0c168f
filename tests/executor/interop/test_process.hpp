#pragma once
// Helpers for tests that run exabot_executor as a child process: a temporary folder removed at
// scope exit, the shared child process, and result-file polling.
// Shared by tests/executor/interop and tests/executor/netns.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "exabot/testkit/child_process.hpp"

namespace exabot::test {

class TempDir {
 public:
  explicit TempDir(const std::string& prefix) {
    std::string tmpl = (std::filesystem::temp_directory_path() / (prefix + "XXXXXX")).string();
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + tmpl);
    path_ = buf.data();
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

using ChildProcess = exabot::testing::ChildProcess;  // exabot/testkit/child_process.hpp

// Options for a child whose stdout and stderr both go to `log_file` (read with output_tail()).
inline exabot::testing::ChildOptions logged_to(const std::filesystem::path& log_file, std::vector<std::string> env) {
  return {std::move(env), log_file.string(), log_file.string()};
}

// Reads key=value lines (as written by exabot::interop::Probe); empty map if absent.
inline std::map<std::string, std::string> read_key_values(const std::filesystem::path& file) {
  std::map<std::string, std::string> kv;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    auto eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return kv;
}

inline long long value_or(const std::map<std::string, std::string>& kv, const std::string& key, long long fallback) {
  auto it = kv.find(key);
  if (it == kv.end()) return fallback;
  try {
    return std::stoll(it->second);
  } catch (const std::exception&) {
    return fallback;
  }
}

// Folder of the programs and component libraries under test.
inline std::filesystem::path build_dir() {
  if (const char* env = std::getenv("EXABOT_BUILD_DIR"); env != nullptr && *env != '\0') return env;
  return EXABOT_BUILD_DIR;
}
inline std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("EXABOT_SHARED_DIR"); env != nullptr && *env != '\0') return env;
  return EXABOT_SHARED_DIR;
}

// The first `n` image files of `folder` in name order (as image_source plays them).
inline std::vector<std::filesystem::path> first_images(const std::filesystem::path& folder, std::size_t n) {
  std::vector<std::filesystem::path> files;
  for (auto& e : std::filesystem::directory_iterator(folder)) {
    auto ext = e.path().extension().string();
    if (ext == ".jpg" || ext == ".png") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.size() > n) files.resize(n);
  return files;
}

}  // namespace exabot::test
