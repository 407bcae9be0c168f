#pragma once
// The DDS domain of a test process: one that no other test process on this machine holds.
//
// Every test that creates a DDS participant, in its own process or in a child it starts, runs in
// the domain claim_domain() gives it. Fixed ids per test file collided as soon as two files chose
// the same number, and `pid % n` collides too: two bag tests with pids 7572 and 7612 both got
// domain 112 and recorded each other's images. Instead every test process claims one domain of a
// single pool with an exclusive flock on /tmp/exabot-test-domain-<id>.lock, held until the
// process exits (the kernel releases it even after SIGKILL). So two test processes never meet,
// whatever ctest -j runs beside them, and the tests of one process share its domain one after
// the other (each shuts its participants down before the next starts).
//
// The claim's descriptor is close-on-exec: children started by a test (executors, recorders) do
// not keep it alive; they get the domain through their environment (TestDomain::env()).
// Commands that ctest runs directly go through exabot_with_test_domain (with_test_domain.cpp),
// which keeps the claim across exec.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace exabot::testing {

// The pool: 100..229. Fast DDS and Cyclone DDS map a domain to UDP ports 7400 + 250 * id + ...,
// so ids above 232 do not fit; ids below 100 are left to people running the programs by hand.
inline constexpr uint32_t kFirstTestDomain = 100;
inline constexpr uint32_t kTestDomainCount = 130;

struct TestDomain {
  uint32_t id = 0;
  int lock_fd = -1;  // the flock'ed file; open for the life of the process

  std::string text() const { return std::to_string(id); }
  // "ROS_DOMAIN_ID=<id>", for the environment of a child process.
  std::string env() const { return "ROS_DOMAIN_ID=" + text(); }
};

// Claims a domain of the pool for the life of this process (the same one on every call) and sets
// ROS_DOMAIN_ID to it in this process's environment (again on every call, so a test that changed
// the variable gets it back). Throws std::runtime_error when every domain of the pool is held.
inline const TestDomain& claim_domain() {
  static const TestDomain claimed = [] {
    const uint32_t start = static_cast<uint32_t>(::getpid()) % kTestDomainCount;
    for (uint32_t i = 0; i < kTestDomainCount; ++i) {
      const uint32_t id = kFirstTestDomain + (start + i) % kTestDomainCount;
      const std::string path = "/tmp/exabot-test-domain-" + std::to_string(id) + ".lock";
      const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return TestDomain{id, fd};  // fd stays open: the claim
      ::close(fd);
    }
    throw std::runtime_error("claim_domain: every DDS domain in " + std::to_string(kFirstTestDomain) + ".." +
                             std::to_string(kFirstTestDomain + kTestDomainCount - 1) +
                             " is held by another test process");
  }();
  ::setenv("ROS_DOMAIN_ID", claimed.text().c_str(), 1);
  return claimed;
}

}  // namespace exabot::testing
