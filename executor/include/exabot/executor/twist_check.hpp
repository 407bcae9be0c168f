#pragma once
// The one check of velocity commands that arrive from the network (issue 15): a Twist with a
// NaN or infinite field is dropped, counted, and reported at most every 5 s per topic. Used by
// every consumer of /cmd_vel-like topics (cmd_mux, robot_io).
#include <chrono>
#include <cstdint>
#include <string>

#include "exabot/executor/logger.hpp"
#include "exabot/executor/planar_pose.hpp"

namespace exabot {

class TwistCheck {
 public:
  // True when every field of `t` is finite; otherwise counts it, logs (throttled, naming the
  // topic and the field) and returns false: the caller drops the message.
  bool accept(const geometry_msgs::msg::Twist& t, const std::string& topic, const Logger& logger) {
    const std::string why = twist_problem(t);
    if (why.empty()) return true;
    ++rejected_;
    logger.throttled(LogLevel::Warn, "rejected " + topic, std::chrono::seconds(5),
                     "rejected a Twist on " + topic + ": " + why + " (" + std::to_string(rejected_) +
                         " rejected since start)");
    return false;
  }
  std::uint64_t rejected() const { return rejected_; }

 private:
  std::uint64_t rejected_ = 0;
};

}  // namespace exabot
