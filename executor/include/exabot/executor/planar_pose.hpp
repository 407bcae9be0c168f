#pragma once
// Planar poses in ROS messages: the robot moves on the ground plane, so a pose is x, y and a
// yaw about +z (REP 103: x forward, y left, yaw counter-clockwise, radians).
#include <cmath>
#include <string>
#include <utility>

#include "geometry_msgs/msg/Pose.h"
#include "geometry_msgs/msg/Quaternion.h"
#include "geometry_msgs/msg/Twist.h"

namespace exabot {

// Yaw of a quaternion about +z, in (-pi, pi]; exact for planar rotations, the z-axis
// (heading) part of any other rotation.
inline double yaw_of(const geometry_msgs::msg::Quaternion& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

// Writes x, y (m) and yaw (rad) into `pose`: z = 0 and the quaternion (0, 0, sin(yaw/2), cos(yaw/2)).
inline void set_planar_pose(geometry_msgs::msg::Pose& pose, double x_m, double y_m, double yaw_rad) {
  pose.position().x(x_m);
  pose.position().y(y_m);
  pose.position().z(0.0);
  pose.orientation().x(0.0);
  pose.orientation().y(0.0);
  pose.orientation().z(std::sin(yaw_rad / 2));
  pose.orientation().w(std::cos(yaw_rad / 2));
}

// A velocity command on the ground plane: linear.x (m/s, forward) and angular.z (rad/s,
// counter-clockwise), everything else 0.
inline geometry_msgs::msg::Twist planar_twist(double linear_mps, double angular_radps) {
  geometry_msgs::msg::Twist t;
  t.linear().x(linear_mps);
  t.angular().z(angular_radps);
  return t;
}

// Why a received Twist cannot be used, naming the first field that is NaN or infinite
// ("angular.z is NaN"), or "" when all six are finite. Consumers of velocity commands from the
// network (cmd_mux, robot_io) drop such a message, count it and say so (issue 15).
inline std::string twist_problem(const geometry_msgs::msg::Twist& t) {
  const std::pair<const char*, double> fields[] = {{"linear.x", t.linear().x()},   {"linear.y", t.linear().y()},
                                                   {"linear.z", t.linear().z()},   {"angular.x", t.angular().x()},
                                                   {"angular.y", t.angular().y()}, {"angular.z", t.angular().z()}};
  for (const auto& [name, v] : fields) {
    if (std::isnan(v)) return std::string(name) + " is NaN";
    if (std::isinf(v)) return std::string(name) + " is infinite";
  }
  return {};
}

}  // namespace exabot
