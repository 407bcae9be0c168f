#pragma once
// Helpers of the executor tests: compositions written to temp files, child processes.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "exabot/testkit/child_process.hpp"
#include "exabot/testkit/eventually.hpp"  // eventually(): waits with a timeout
#include "exabot/testkit/test_domain.hpp"  // claim_domain(): every DDS test's domain

namespace exabot::testing {

// The working directory of this process (and so of the children it starts) for one scope: the
// previous one is restored at the end.
class WorkingDirectory {
 public:
  explicit WorkingDirectory(const std::filesystem::path& dir) : previous_(std::filesystem::current_path()) {
    std::filesystem::current_path(dir);
  }
  ~WorkingDirectory() { std::filesystem::current_path(previous_); }
  WorkingDirectory(const WorkingDirectory&) = delete;
  WorkingDirectory& operator=(const WorkingDirectory&) = delete;

 private:
  std::filesystem::path previous_;
};

inline std::string temp_dir() {
  static std::string dir = [] {
    char tmpl[] = "/tmp/exabot_test_XXXXXX";
    const char* d = mkdtemp(tmpl);
    return std::string(d ? d : "/tmp");
  }();
  return dir;
}

inline std::string write_file(const std::string& name, const std::string& text) {
  std::string path = temp_dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A child process with its stdout and stderr in files of temp_dir().
class Child : public ChildProcess {
 public:
  using ChildProcess::ChildProcess;
  static Child spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env_add = {}) {
    static int counter = 0;
    const std::string base = temp_dir() + "/child" + std::to_string(++counter);
    return Child(argv, ChildOptions{env_add, base + ".out", base + ".err"});
  }
};

}  // namespace exabot::testing
