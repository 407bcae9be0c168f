#pragma once
// The true horizontal displacements of season_pair's season_01 frames against season_00 (px,
// full size; the data set's displacements.txt: a point at column x in season_00 frame i is at
// x + dx[i] in season_01 frame i, so the navigator's mode p_x - u_x is -dx[i]).
#include <fstream>
#include <string>
#include <vector>

namespace exabot::testing {

inline std::vector<double> season_01_dx() {
  std::ifstream in(std::string(EXABOT_SHARED_DIR) + "/data/season_pair/season_01/displacements.txt");
  std::vector<double> dx;
  double x = 0, y = 0;
  while (in >> x >> y) dx.push_back(x);
  return dx;
}

}  // namespace exabot::testing
