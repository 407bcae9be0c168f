#pragma once
// A DDS domain id that no other test process on this machine holds at the same time.
//
// Tests that start several processes (recorder, publisher, executor) cannot use a fixed domain
// when ctest runs them in parallel with each other, and `pid % n` collides: two bag tests with
// pids 7572 and 7612 both got domain 112 and recorded each other's images. Instead each domain
// of the range is claimed with an exclusive flock on /tmp/exabot-test-domain-<id>.lock, held
// until the process exits (the kernel releases it even after SIGKILL). The descriptor is
// close-on-exec, so children started by the test do not keep the claim alive.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdint>
#include <stdexcept>
#include <string>

namespace exabot::testing {

// Claims one domain of [first, first + count) for the life of this process and returns it; the
// same domain on every call from this process. Throws std::runtime_error when all are held.
inline uint32_t claim_test_domain(uint32_t first, uint32_t count) {
  static int claimed = -1;
  if (claimed >= 0) return static_cast<uint32_t>(claimed);
  const uint32_t start = static_cast<uint32_t>(::getpid()) % count;
  for (uint32_t i = 0; i < count; ++i) {
    const uint32_t domain = first + (start + i) % count;
    const std::string path = "/tmp/exabot-test-domain-" + std::to_string(domain) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      claimed = static_cast<int>(domain);  // fd stays open: the claim lasts until exit
      return domain;
    }
    ::close(fd);
  }
  throw std::runtime_error("claim_test_domain: every DDS domain in " + std::to_string(first) + ".." +
                           std::to_string(first + count - 1) + " is held by another test process");
}

}  // namespace exabot::testing
