#pragma once
// A program in a terminal for walkthrough tests: its stdin is a pseudo-terminal (teleop reads
// the keys a person would type), stdout and stderr go to a log file. Used by the README
// walkthroughs (tests/params/test_walkthrough.cpp, test_hybrid_walkthrough.cpp).
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace exabot::testing {

// Polls `f` every 20 ms until it is true or `timeout` passed; returns its last value.
inline bool eventually_true(const std::function<bool()>& f, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return f();
}

// The last 3000 characters of a file (a child's log for a failure message).
inline std::string log_tail(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  const std::string t = s.str();
  return t.size() > 3000 ? t.substr(t.size() - 3000) : t;
}

class TerminalExecutor {
 public:
  // Runs `program` with `args` in a new pseudo-terminal.
  TerminalExecutor(const std::string& program, const std::vector<std::string>& args, const std::filesystem::path& log)
      : log_(log) {
    pid_ = ::forkpty(&master_, nullptr, nullptr, nullptr);
    if (pid_ < 0) throw std::runtime_error("forkpty failed");
    if (pid_ == 0) {
      if (!std::freopen(log.c_str(), "w", stdout)) ::_exit(126);
      ::dup2(1, 2);
      std::vector<char*> argv{const_cast<char*>(program.c_str())};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~TerminalExecutor() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (master_ >= 0) ::close(master_);
  }
  TerminalExecutor(const TerminalExecutor&) = delete;
  TerminalExecutor& operator=(const TerminalExecutor&) = delete;

  // The teleop switched the terminal to raw mode: single keys act.
  bool raw() const {
    termios t{};
    return ::tcgetattr(master_, &t) == 0 && (t.c_lflag & (ICANON | ECHO)) == 0;
  }
  void type(char c) const {
    if (::write(master_, &c, 1) != 1) throw std::runtime_error("cannot write to the terminal");
  }
  bool running() {
    if (exited_) return false;
    if (::waitpid(pid_, &status_, WNOHANG) == pid_) exited_ = true;
    return !exited_;
  }
  // Ctrl-C, as a person ends it; the exit code (-1 when it had to be killed).
  int interrupt(std::chrono::milliseconds grace = std::chrono::seconds(15)) {
    if (running()) type('\x03');
    if (!eventually_true([&] { return !running(); }, grace)) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
      exited_ = true;
      return -1;
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
  }
  std::string output() const { return log_tail(log_); }

 private:
  std::filesystem::path log_;
  int master_ = -1;
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

}  // namespace exabot::testing
