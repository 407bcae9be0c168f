#include "cli_util.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <vector>

namespace exabot::sim::tools {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) {
    parts.push_back(item);
  }
  return parts;
}

}  // namespace

double parse_double(const std::string& arg, const std::string& value) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(v)) {
    throw ArgError{arg + ": '" + value + "' is not a number"};
  }
  return v;
}

long long parse_int(const std::string& arg, const std::string& value) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size()) {
    throw ArgError{arg + ": '" + value + "' is not an integer"};
  }
  return v;
}

void parse_pose(const std::string& arg, const std::string& value, double& x_m, double& y_m,
                double& yaw_deg) {
  const auto parts = split(value, ',');
  if (parts.size() != 3) {
    throw ArgError{arg + ": '" + value + "' is not x_m,y_m,yaw_deg"};
  }
  x_m = parse_double(arg + " (x)", parts[0]);
  y_m = parse_double(arg + " (y)", parts[1]);
  yaw_deg = parse_double(arg + " (yaw)", parts[2]);
}

void parse_size(const std::string& arg, const std::string& value, int& width, int& height) {
  const auto parts = split(value, 'x');
  if (parts.size() != 2) {
    throw ArgError{arg + ": '" + value + "' is not WIDTHxHEIGHT"};
  }
  width = static_cast<int>(parse_int(arg + " (width)", parts[0]));
  height = static_cast<int>(parse_int(arg + " (height)", parts[1]));
}


}  // namespace exabot::sim::tools
