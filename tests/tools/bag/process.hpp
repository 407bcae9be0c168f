#pragma once
// Programs of the build tree for the end-to-end tests, and a DDS domain of their own.
#include <unistd.h>

#include <cstdint>
#include <string>

#include "../../support/child_process.hpp"

namespace exabot::bag::test {

inline std::string bin(const std::string& name) { return std::string(EXABOT_BUILD_DIR) + "/bin/" + name; }

// A DDS domain of our own so that parallel test runs of other rooms do not interfere.
// 100..139: disjoint from the interop (150..179) and netns (180..219) tests run beside them.
inline uint32_t test_domain() { return 100 + static_cast<uint32_t>(::getpid()) % 40; }

using Child = exabot::testing::ChildProcess;  // tests/support/child_process.hpp

}  // namespace exabot::bag::test
