#pragma once
// Time as ROS 2 has it: nanoseconds since the clock's epoch. The context clock follows system
// time, or /clock (rosgraph_msgs/Clock) when the composition sets use_sim_time: true.
#include <builtin_interfaces/msg/Time.h>

#include <atomic>
#include <chrono>
#include <cstdint>

namespace exabot {

struct Time {
  int64_t ns = 0;  // nanoseconds since the epoch of the clock

  double seconds() const { return static_cast<double>(ns) * 1e-9; }
  static Time from_seconds(double s) { return Time{static_cast<int64_t>(s * 1e9)}; }
  builtin_interfaces::msg::Time to_msg() const {
    builtin_interfaces::msg::Time t;
    int64_t sec = ns / 1000000000;
    int64_t rem = ns % 1000000000;
    if (rem < 0) {
      rem += 1000000000;
      --sec;
    }
    t.sec(static_cast<int32_t>(sec));
    t.nanosec(static_cast<uint32_t>(rem));
    return t;
  }
  static Time from_msg(const builtin_interfaces::msg::Time& t) {
    return Time{static_cast<int64_t>(t.sec()) * 1000000000 + t.nanosec()};
  }
  friend bool operator==(Time a, Time b) { return a.ns == b.ns; }
  friend auto operator<=>(Time a, Time b) { return a.ns <=> b.ns; }
};

inline Time system_now() {
  return Time{std::chrono::duration_cast<std::chrono::nanoseconds>(
                  std::chrono::system_clock::now().time_since_epoch())
                  .count()};
}

// The clock every component reads. With simulated time, now() is the last /clock value (zero
// until the first one arrives, as in ROS 2).
class Clock {
 public:
  explicit Clock(bool use_sim_time = false) : use_sim_time_(use_sim_time) {}
  bool use_sim_time() const { return use_sim_time_; }
  Time now() const { return use_sim_time_ ? Time{sim_ns_.load(std::memory_order_acquire)} : system_now(); }
  // Called by the runtime for each /clock sample.
  void set_sim_time(Time t) { sim_ns_.store(t.ns, std::memory_order_release); }

 private:
  bool use_sim_time_;
  std::atomic<int64_t> sim_ns_{0};
};

}  // namespace exabot
