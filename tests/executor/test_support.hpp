#pragma once
// Helpers of the executor tests: compositions written to temp files, child processes.
#include <signal.h>
#include <sys/wait.h>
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

namespace exabot::testing {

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

// A child process with its stderr and stdout redirected to files.
struct Child {
  pid_t pid = -1;
  std::string out_path, err_path;

  static Child spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env_add = {}) {
    static int counter = 0;
    Child c;
    c.out_path = temp_dir() + "/child" + std::to_string(++counter) + ".out";
    c.err_path = temp_dir() + "/child" + std::to_string(counter) + ".err";
    c.pid = fork();
    if (c.pid == 0) {
      for (const auto& e : env_add) putenv(const_cast<char*>(strdup(e.c_str())));
      if (!freopen(c.out_path.c_str(), "w", stdout) || !freopen(c.err_path.c_str(), "w", stderr)) _exit(126);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    return c;
  }

  // Waits up to timeout; kills on timeout and returns -1. Otherwise the exit status.
  int wait(std::chrono::milliseconds timeout = std::chrono::milliseconds(20000)) {
    auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      pid_t r = waitpid(pid, &status, WNOHANG);
      if (r == pid) {
        pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    pid = -1;
    return -1;
  }
  void signal(int sig) const {
    if (pid > 0) kill(pid, sig);
  }
  std::string err() const { return read_file(err_path); }
  std::string out() const { return read_file(out_path); }
  ~Child() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
};

// Polls `pred` until true or timeout.
inline bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds timeout = std::chrono::milliseconds(10000)) {
  auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

}  // namespace exabot::testing
