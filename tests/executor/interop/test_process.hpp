#pragma once
// Helpers for tests that run exabot_executor as a child process: a temporary folder removed at
// scope exit, a child process killed at scope exit if still running, and result-file polling.
// Shared by tests/executor/interop and tests/executor/netns.
#include <signal.h>
#include <sys/wait.h>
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

// A child process (argv[0] is a path, not searched on PATH); stdout and stderr go to log_file.
class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env,
               const std::string& log_file)
      : log_file_(log_file) {
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      // Child: only async-signal-safe calls until exec.
      FILE* f = std::freopen(log_file.c_str(), "w", stdout);
      if (f != nullptr) ::dup2(::fileno(stdout), 2);
      for (auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~ChildProcess() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool running() {
    if (exited_) return false;
    int st = 0;
    pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      exited_ = true;
      status_ = st;
      return false;
    }
    return true;
  }
  // SIGTERM, then SIGKILL after `grace`; returns the exit code (128+signal if killed).
  int terminate(std::chrono::milliseconds grace = std::chrono::milliseconds(5000)) {
    if (running()) ::kill(pid_, SIGTERM);
    return wait(grace);
  }
  // Waits up to `timeout` for the exit (then SIGKILL); returns the exit code (128+signal).
  int wait(std::chrono::milliseconds timeout) {
    auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (running()) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
      exited_ = true;
      status_ = st;
    }
    if (WIFEXITED(status_)) return WEXITSTATUS(status_);
    if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
    return -1;
  }
  pid_t pid() const { return pid_; }
  // The last `max_chars` characters of the child's output, for failure messages.
  std::string log_tail(std::size_t max_chars = 3000) const {
    std::ifstream in(log_file_);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string s = ss.str();
    return s.size() > max_chars ? s.substr(s.size() - max_chars) : s;
  }

 private:
  std::string log_file_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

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
