#pragma once
// Small helpers shared by the sim_render programs (argument parsing, atomic file writes).

#include <string>

namespace exabot::sim::tools {

// Thrown for a bad command-line value; the message names the argument and the reason.
struct ArgError {
  std::string message;
};

// "x,y,yaw_deg" -> numbers; throws ArgError naming `arg`.
void parse_pose(const std::string& arg, const std::string& value, double& x_m, double& y_m,
                double& yaw_deg);
// "WxH" -> numbers; throws ArgError naming `arg`.
void parse_size(const std::string& arg, const std::string& value, int& width, int& height);
double parse_double(const std::string& arg, const std::string& value);
long long parse_int(const std::string& arg, const std::string& value);

}  // namespace exabot::sim::tools
