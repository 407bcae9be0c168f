#include "exabot/foxglove_bridge/bridge_config.hpp"

namespace exabot::foxglove_bridge {

const config::ParamTable<BridgeConfig>& bridge_table() {
  static const auto table =
      config::ParamTable<BridgeConfig>()
          .add("port", [](auto& c) -> auto& { return c.port; },
               {"", "TCP port of the WebSocket server and the operator page (0: a free port, logged)", 0, 65535})
          .add("address", [](auto& c) -> auto& { return c.address; },
               {"", "IP address to listen on (0.0.0.0: every interface; whoever reaches it can drive the robot)"})
          .add("client_publish_topics", [](auto& c) -> auto& { return c.client_publish_topics; },
               {"", "topics clients may publish on (absolute names); anything else is refused"})
          .add("jpeg_quality", [](auto& c) -> auto& { return c.jpeg_quality; },
               {"", "JPEG quality of the T/compressed channel of each sensor_msgs/msg/Image topic T", 1, 100})
          .add("client_queue_bytes", [](auto& c) -> auto& { return c.client_queue_bytes; },
               {"B", "messages waiting for one client, in bytes; a full queue drops its oldest", 65536, 1073741824})
          .add("client_queue_messages", [](auto& c) -> auto& { return c.client_queue_messages; },
               {"", "messages waiting for one client; a full queue drops its oldest", 1, 100000})
          .check([](const BridgeConfig& c) {
            if (c.address.empty()) throw config::ConfigError("address", "is empty (127.0.0.1, 0.0.0.0 or ::1)");
            for (const auto& t : c.client_publish_topics) {
              if (t.empty() || t[0] != '/') {
                throw config::ConfigError("client_publish_topics", "'" + t + "' is not an absolute topic name");
              }
            }
          });
  return table;
}

void BridgeConfig::validate() const { bridge_table().validate(*this); }

}  // namespace exabot::foxglove_bridge
