#pragma once
// Waiting for something that happens on other threads (a message arriving, a file written):
// poll a condition until it holds or a timeout passes. The timeout is a bound on a hang, never
// a timed assertion: a test states what must happen, and a slow machine only makes it wait
// longer.
#include <chrono>
#include <functional>
#include <thread>

namespace exabot::testing {

// Polls `pred` every `poll` until it is true or `timeout` passed; returns its last value (so a
// condition that became true at the very end still counts).
inline bool eventually(const std::function<bool()>& pred,
                       std::chrono::milliseconds timeout = std::chrono::milliseconds(10000),
                       std::chrono::milliseconds poll = std::chrono::milliseconds(10)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(poll);
  }
  return pred();
}

}  // namespace exabot::testing
