#pragma once
// The bridge's parameters, declared once (the shell declares them with declare_table).
#include <cstdint>
#include <string>
#include <vector>

#include "exabot/config/param_table.hpp"

namespace exabot::foxglove_bridge {

struct BridgeConfig {
  // 8765 as Foxglove's own bridge; 0: a free port chosen by the OS (logged).
  int port = 8765;
  // 127.0.0.1 by default: whoever reaches the port can drive the robot (client publishing).
  std::string address = "127.0.0.1";
  // Teleop, teach commands, the goal place: the operator page's and Foxglove's teleop topics.
  std::vector<std::string> client_publish_topics{"/teleop/cmd_vel", "/teach/command", "/mission/goal"};
  int jpeg_quality = 80;
  int64_t client_queue_bytes = int64_t{16} << 20;
  int client_queue_messages = 64;
  // Throws config::ConfigError naming the key.
  void validate() const;
};

const config::ParamTable<BridgeConfig>& bridge_table();

}  // namespace exabot::foxglove_bridge
