#pragma once
// A program in a terminal for walkthrough tests: its stdin is a pseudo-terminal (teleop reads
// the keys a person would type), stdout and stderr go to a log file; in the terminal's
// foreground, or in its background as `program &` from a shell. Used by the README
// walkthroughs (tests/params/test_walkthrough.cpp, test_hybrid_walkthrough.cpp) and the teleop
// keyboard test (tests/components/teleop).
#include <fcntl.h>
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

#include "exabot/testkit/eventually.hpp"

namespace exabot::testing {

// Polls `f` every 20 ms until it is true or `timeout` passed (eventually.hpp).
inline bool eventually_true(const std::function<bool()>& f, std::chrono::milliseconds timeout) {
  return eventually(f, timeout, std::chrono::milliseconds(20));
}

// The last 3000 characters of a file (a child's log for a failure message).
inline std::string log_tail(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  const std::string t = s.str();
  return t.size() > 3000 ? t.substr(t.size() - 3000) : t;
}

// How the program runs in its terminal, as a shell would start it.
enum class TerminalJob {
  kForeground,  // `program`: the terminal's foreground process group (keys reach it, Ctrl-C stops it)
  kBackground,  // `program &`: a process group of its own beside a foreground "shell" (the
                // parent process) that waits for it; touching the terminal would stop it
                // (SIGTTOU / SIGTTIN), Ctrl-C does not reach it (interrupt() sends SIGINT)
};

class TerminalExecutor {
 public:
  // Runs `program` with `args` in a new pseudo-terminal.
  TerminalExecutor(const std::string& program, const std::vector<std::string>& args, const std::filesystem::path& log,
                   TerminalJob job = TerminalJob::kForeground)
      : log_(log), job_(job) {
    int report[2] = {-1, -1};  // the background job's pid, from the "shell" to us
    if (job == TerminalJob::kBackground && ::pipe2(report, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
    pid_ = ::forkpty(&master_, nullptr, nullptr, nullptr);
    if (pid_ < 0) throw std::runtime_error("forkpty failed");
    if (pid_ == 0) {
      std::vector<char*> argv{const_cast<char*>(program.c_str())};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      auto exec_program = [&] {
        if (!std::freopen(log.c_str(), "w", stdout)) ::_exit(126);
        ::dup2(1, 2);
        ::execv(argv[0], argv.data());
        ::_exit(127);
      };
      if (job == TerminalJob::kForeground) exec_program();
      const pid_t background = ::fork();
      if (background == 0) {
        ::setpgid(0, 0);
        exec_program();
      }
      ::setpgid(background, background);  // both sides, as shells do: no race with the exec
      if (::write(report[1], &background, sizeof background) != sizeof background) ::_exit(125);
      int st = 0;
      if (background < 0 || ::waitpid(background, &st, 0) != background) ::_exit(125);
      ::_exit(WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st));
    }
    program_pid_ = pid_;
    if (job == TerminalJob::kBackground) {
      ::close(report[1]);
      pid_t background = -1;
      const bool got = ::read(report[0], &background, sizeof background) == sizeof background;
      ::close(report[0]);
      if (!got || background <= 0) throw std::runtime_error("the background job did not start");
      program_pid_ = background;
    }
  }
  ~TerminalExecutor() {
    if (pid_ > 0 && !exited_) {
      if (program_pid_ != pid_) ::kill(program_pid_, SIGKILL);
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (master_ >= 0) ::close(master_);
  }
  TerminalExecutor(const TerminalExecutor&) = delete;
  TerminalExecutor& operator=(const TerminalExecutor&) = delete;

  // The program's pid (with kBackground: the background job, not its "shell").
  pid_t pid() const { return program_pid_; }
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
  // Ctrl-C, as a person ends it (a background job: SIGINT, as `kill -INT %1`); the exit code
  // (-1 when it had to be killed).
  int interrupt(std::chrono::milliseconds grace = std::chrono::seconds(15)) {
    if (running()) {
      if (job_ == TerminalJob::kForeground) {
        type('\x03');
      } else {
        ::kill(program_pid_, SIGINT);
      }
    }
    if (!eventually_true([&] { return !running(); }, grace)) {
      if (program_pid_ != pid_) ::kill(program_pid_, SIGKILL);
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
  TerminalJob job_;
  int master_ = -1;
  pid_t pid_ = -1;          // our child: the program, or with kBackground its "shell"
  pid_t program_pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

}  // namespace exabot::testing
