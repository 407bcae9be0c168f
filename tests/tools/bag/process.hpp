#pragma once
// Programs of the build tree for the end-to-end tests, and a DDS domain of their own.
#include <unistd.h>

#include <cstdint>
#include <string>

#include "exabot/testkit/child_process.hpp"
#include "exabot/testkit/test_domain.hpp"

namespace exabot::bag::test {

inline std::string bin(const std::string& name) { return std::string(EXABOT_BUILD_DIR) + "/bin/" + name; }

// A DDS domain no other test process holds (exabot/testkit/test_domain.hpp).
inline uint32_t test_domain() { return exabot::testing::claim_domain().id; }

using Child = exabot::testing::ChildProcess;  // exabot/testkit/child_process.hpp

}  // namespace exabot::bag::test
