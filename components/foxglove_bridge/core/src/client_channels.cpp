#include "exabot/foxglove_bridge/client_channels.hpp"

#include <algorithm>

namespace exabot::foxglove_bridge {

std::string normalized_type_name(const std::string& schema_name) {
  const auto slash = schema_name.find('/');
  if (slash == std::string::npos || slash == 0 || schema_name.find('/', slash + 1) != std::string::npos ||
      slash + 1 == schema_name.size()) {
    return schema_name;
  }
  return schema_name.substr(0, slash) + "/msg/" + schema_name.substr(slash + 1);
}

std::string check_client_channel(const ClientChannel& channel, const std::vector<std::string>& allowed,
                                 const std::optional<std::string>& graph_type,
                                 const std::function<bool(const std::string&)>& known_type) {
  const std::string what = "client channel " + std::to_string(channel.id) + " on topic '" + channel.topic + "': ";
  if (std::find(allowed.begin(), allowed.end(), channel.topic) == allowed.end()) {
    std::string list;
    for (const auto& t : allowed) list += (list.empty() ? "" : ", ") + t;
    return what + "the topic is not on the bridge's client_publish_topics (" + (list.empty() ? "none" : list) + ")";
  }
  if (channel.encoding != "cdr") {
    return what + "encoding '" + channel.encoding + "' is not cdr (the bridge forwards CDR bytes unchanged)";
  }
  const std::string type = normalized_type_name(channel.schema_name);
  if (graph_type) {
    if (type != *graph_type) {
      return what + "schemaName '" + channel.schema_name + "' is not the topic's type " + *graph_type;
    }
  } else if (!known_type(type)) {
    return what + "schemaName '" + channel.schema_name + "' is not a message type the bridge knows";
  }
  return "";
}

}  // namespace exabot::foxglove_bridge
