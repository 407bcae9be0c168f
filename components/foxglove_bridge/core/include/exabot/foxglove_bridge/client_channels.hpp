#pragma once
// Which channels a client may publish on: the allow-list (bridge parameter
// client_publish_topics) and the schema check. C++17 (included by the WebSocket server).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "exabot/foxglove_bridge/protocol.hpp"

namespace exabot::foxglove_bridge {

// "geometry_msgs/Twist" (ROS 1 style, as some clients write it) -> "geometry_msgs/msg/Twist";
// anything else unchanged.
std::string normalized_type_name(const std::string& schema_name);

// "" when a client may publish `channel`, else the reason, naming the topic:
//   - the topic is on `allowed` (absolute ROS names),
//   - the encoding is "cdr" (what DDS carries; the bridge does not convert JSON),
//   - the schemaName (normalized) equals `graph_type`, the topic's type in the DDS graph, when
//     the topic exists there; otherwise `known_type(schemaName)` holds (a message definition
//     the bridge has, so that its writer has a type on the wire).
std::string check_client_channel(const ClientChannel& channel, const std::vector<std::string>& allowed,
                                 const std::optional<std::string>& graph_type,
                                 const std::function<bool(const std::string&)>& known_type);

}  // namespace exabot::foxglove_bridge
