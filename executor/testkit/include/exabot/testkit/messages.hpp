#pragma once
// Messages a test publishes as the rest of the system would (the DDS probe's publishers):
// one line each instead of a block of setters.
#include <cmath>
#include <cstdint>
#include <string>

#include "exabot/executor/messages.hpp"
#include "exabot/executor/time.hpp"

namespace exabot::testing {

inline geometry_msgs::msg::Twist twist_message(double linear_x_mps, double angular_z_radps) {
  geometry_msgs::msg::Twist m;
  m.linear().x(linear_x_mps);
  m.angular().z(angular_z_radps);
  return m;
}

inline std_msgs::msg::String string_message(const std::string& text) {
  std_msgs::msg::String m;
  m.data(text);
  return m;
}

// Pose (x, y, yaw) in frame "odom", child "base_link", stamped `stamp_ns`.
inline nav_msgs::msg::Odometry odom_message(int64_t stamp_ns, double x_m, double y_m, double yaw_rad) {
  nav_msgs::msg::Odometry m;
  m.header().stamp(Time{stamp_ns}.to_msg());
  m.header().frame_id("odom");
  m.child_frame_id("base_link");
  m.pose().pose().position().x(x_m);
  m.pose().pose().position().y(y_m);
  m.pose().pose().orientation().z(std::sin(yaw_rad / 2.0));
  m.pose().pose().orientation().w(std::cos(yaw_rad / 2.0));
  return m;
}

// exabot_msgs/TeachCommand (exabot_msgs::msg::TeachCommand_Constants: START_SEGMENT, ...).
inline exabot_msgs::msg::TeachCommand teach_message(uint8_t command, const std::string& argument = "") {
  exabot_msgs::msg::TeachCommand m;
  m.command(command);
  m.argument(argument);
  return m;
}

inline rosgraph_msgs::msg::Clock clock_message(int64_t time_ns) {
  rosgraph_msgs::msg::Clock m;
  m.clock(Time{time_ns}.to_msg());
  return m;
}

}  // namespace exabot::testing
