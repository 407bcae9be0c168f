#pragma once
// Worlds built in code for the simulator tests; textures are the committed photo crops.
#include <string>

#include "exabot/sim/world.hpp"

namespace exabot::sim::test {

inline std::string worlds_dir() { return std::string(EXABOT_SOURCE_DIR) + "/params/worlds"; }

// A plain ground (gravel labelled `ground_label`), nothing else, no noise, no backdrop.
inline World plain_world(const std::string& ground_label, double max_distance_m = 1000.0,
                         const std::string& extra = "") {
  const std::string yaml =
      "name: plain\n"
      "ground:\n"
      "  texture: textures/gravel.jpg\n"
      "  texture_size_m: 1.0\n"
      "  label: " + ground_label + "\n"
      "  resolution_m: 0.05\n"
      "  bounds_m: [-20, -20, 20, 20]\n"
      "  max_distance_m: " + std::to_string(max_distance_m) + "\n" + extra;
  return parse_world(yaml, worlds_dir(), "plain.yaml");
}

}  // namespace exabot::sim::test
