#pragma once
// The one child-process helper of the tests: a program started with fork + execv (argv[0] is a
// path, not searched on PATH), optional extra environment, stdin from a file, stdout / stderr to
// files; waiting with a timeout (the child is killed when it runs out), signals, and the tail of
// its output for failure messages. Killed on destruction if still running.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace exabot::testing {

struct ChildOptions {
  std::vector<std::string> env{};  // "NAME=value" added to the inherited environment
  std::string stdout_path{};       // empty: inherited
  std::string stderr_path{};       // empty: inherited; equal to stdout_path: both in one file
  std::string stdin_path{};        // empty: inherited; e.g. "/dev/null" (no terminal)
};

class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv, ChildOptions options = {}) : options_(std::move(options)) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      const auto redirect = [](const std::string& path, int target) {
        const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0) ::_exit(126);
        ::dup2(fd, target);
        ::close(fd);
      };
      if (!options_.stdin_path.empty()) {
        const int fd = ::open(options_.stdin_path.c_str(), O_RDONLY);
        if (fd < 0) ::_exit(126);
        ::dup2(fd, 0);
        ::close(fd);
      }
      if (!options_.stdout_path.empty()) redirect(options_.stdout_path, 1);
      if (!options_.stderr_path.empty()) {
        if (options_.stderr_path == options_.stdout_path) {
          ::dup2(1, 2);
        } else {
          redirect(options_.stderr_path, 2);
        }
      }
      for (const auto& e : options_.env) {
        const auto eq = e.find('=');
        if (eq != std::string::npos) ::setenv(e.substr(0, eq).c_str(), e.substr(eq + 1).c_str(), 1);
      }
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ChildProcess(ChildProcess&& o) noexcept
      : options_(std::move(o.options_)), pid_(std::exchange(o.pid_, -1)), exited_(o.exited_), status_(o.status_) {}
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  bool running() {
    if (exited_ || pid_ <= 0) return false;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      exited_ = true;
      status_ = st;
      return false;
    }
    return true;
  }
  void signal(int sig) {
    if (running()) ::kill(pid_, sig);
  }
  // Waits up to `timeout`; returns the exit code (128 + signal when killed by one), or -1 when
  // the child had to be killed because it ran out of time.
  int wait(std::chrono::milliseconds timeout = std::chrono::milliseconds(20000)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (running()) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
      exited_ = true;
      return -1;
    }
    if (WIFEXITED(status_)) return WEXITSTATUS(status_);
    if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
    return -1;
  }
  // SIGTERM, then SIGKILL after `grace`; the exit code as wait() gives it.
  int terminate(std::chrono::milliseconds grace = std::chrono::milliseconds(5000)) {
    signal(SIGTERM);
    return wait(grace);
  }
  pid_t pid() const { return pid_; }
  std::string out() const { return slurp(options_.stdout_path); }
  std::string err() const { return slurp(options_.stderr_path); }
  // The last `max_chars` characters of stdout (with stderr when both go to one file).
  std::string output_tail(std::size_t max_chars = 3000) const {
    const std::string s = out();
    return s.size() > max_chars ? s.substr(s.size() - max_chars) : s;
  }

 private:
  static std::string slurp(const std::string& path) {
    if (path.empty()) return {};
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  ChildOptions options_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

}  // namespace exabot::testing
