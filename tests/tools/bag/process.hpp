#pragma once
// Child processes for the end-to-end tests: spawn a program of the build tree, signal it,
// wait for it with a timeout, read its stdout.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace exabot::bag::test {

inline std::string bin(const std::string& name) { return std::string(EXABOT_BUILD_DIR) + "/bin/" + name; }

// A DDS domain of our own so that parallel test runs of other rooms do not interfere.
inline uint32_t test_domain() { return 100 + static_cast<uint32_t>(::getpid()) % 100; }

class Child {
 public:
  // Starts argv[0] with argv; stdout goes to stdout_path (if not empty).
  Child(const std::vector<std::string>& argv, const std::string& stdout_path = "") {
    pid_ = ::fork();
    if (pid_ == 0) {
      if (!stdout_path.empty()) {
        const int fd = ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(fd, 1);
        ::close(fd);
      }
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !done_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  void signal(int sig) { ::kill(pid_, sig); }
  // Waits up to timeout_s; returns the raw wait status, or -1 on timeout (child then killed).
  int wait(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        done_ = true;
        return status;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    done_ = true;
    return -1;
  }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
};

inline bool exited_ok(int status) { return status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0; }

}  // namespace exabot::bag::test
