// Exit statuses and the usage error of every tool.
#pragma once

#include <stdexcept>

namespace exabot::cli {

inline constexpr int kExitOk = 0;      // the run did what was asked
inline constexpr int kExitFailed = 1;  // it ran and failed (missing file, nothing received, ...)
inline constexpr int kExitUsage = 2;   // bad command line; nothing was run

// A usage error found after parsing (a combination of flags, a value only the tool can judge).
// The message names the flag: "--path-classes needs --masks". App::run turns it into exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace exabot::cli
