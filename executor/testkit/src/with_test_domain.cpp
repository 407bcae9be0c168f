// exabot_with_test_domain COMMAND [ARG...]: runs COMMAND in a DDS domain that no other test
// process holds (test_domain.hpp), for the tests that ctest runs as plain commands
// (`exabot_executor --check`, exabot_experiment). The claim is kept across exec (and by the
// command's children), so it lasts exactly as long as the command. Exit status: the command's;
// 2 on a usage error, 127 when the command cannot be started.
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <exception>

#include "exabot/testkit/test_domain.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: exabot_with_test_domain COMMAND [ARG...]\n");
    return 2;
  }
  try {
    const exabot::testing::TestDomain& domain = exabot::testing::claim_domain();
    const int flags = ::fcntl(domain.lock_fd, F_GETFD);
    if (flags < 0 || ::fcntl(domain.lock_fd, F_SETFD, flags & ~FD_CLOEXEC) != 0) {
      std::perror("exabot_with_test_domain: fcntl");
      return 127;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "exabot_with_test_domain: %s\n", e.what());
    return 127;
  }
  ::execvp(argv[1], argv + 1);
  std::perror("exabot_with_test_domain: exec");
  return 127;
}
