#pragma once
// The Foxglove WebSocket protocol (subprotocol "foxglove.websocket.v1"), both directions, as
// plain data: JSON text messages through nlohmann::json, binary frames as bytes. No sockets, no
// DDS. Written against the message shapes of @foxglove/ws-protocol (src/types.ts).
//
// Server -> client text: serverInfo, status, advertise, unadvertise, parameterValues.
// Server -> client binary: MESSAGE_DATA (op 1: u32 subscription id, u64 timestamp ns, payload)
// and TIME (op 2: u64 timestamp ns), little-endian.
// Client -> server text: subscribe, unsubscribe, advertise, unadvertise, getParameters,
// setParameters, subscribeParameterUpdates, unsubscribeParameterUpdates.
// Client -> server binary: MESSAGE_DATA (op 1: u32 client channel id, payload).
//
// Malformed client input throws ProtocolError naming the op, the field and the reason; the
// server answers it with a status message of level error and goes on.
//
// This header is C++17 (the WebSocket server, websocketpp 0.8, compiles only as C++17).
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace exabot::foxglove_bridge {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

using ChannelId = uint32_t;
using SubscriptionId = uint32_t;
using ClientChannelId = uint32_t;

enum class StatusLevel : int { info = 0, warning = 1, error = 2 };

enum class BinaryOp : uint8_t { message_data = 1, time = 2 };

// A client message the bridge cannot take: `what()` is "<op>: <field>: <reason>" (or "<reason>"
// when the message is not even JSON), what the status message says.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ---- server -> client

struct Channel {
  ChannelId id = 0;
  std::string topic;           // ROS name, "/camera/image_raw"
  std::string encoding = "cdr";
  std::string schema_name;     // "sensor_msgs/msg/Image"
  std::string schema;          // ros2msg text (message definition and its dependencies)
  std::string schema_encoding = "ros2msg";
};

std::string server_info_json(const std::string& name, const std::vector<std::string>& capabilities,
                             const std::vector<std::string>& supported_encodings,
                             const std::map<std::string, std::string>& metadata, const std::string& session_id);
std::string status_json(StatusLevel level, const std::string& message, const std::string& id = "");
std::string advertise_json(const std::vector<Channel>& channels);
std::string unadvertise_json(const std::vector<ChannelId>& ids);

// The 13 bytes before the payload of a MESSAGE_DATA frame.
inline constexpr std::size_t kMessageDataHeaderBytes = 1 + 4 + 8;
void write_message_data_header(uint8_t* out, SubscriptionId subscription, uint64_t timestamp_ns);
std::vector<uint8_t> message_data_frame(SubscriptionId subscription, uint64_t timestamp_ns, const uint8_t* payload,
                                        std::size_t size);
std::vector<uint8_t> time_frame(uint64_t timestamp_ns);

// ---- parameters (both directions)

// A parameter value as ROS 2 has them (rcl_interfaces/msg/ParameterValue); `none` is "not set".
struct ByteArray {
  std::vector<uint8_t> bytes;
  bool operator==(const ByteArray& o) const { return bytes == o.bytes; }
};
using ParameterValue = std::variant<std::monostate, bool, int64_t, double, std::string, ByteArray, std::vector<bool>,
                                    std::vector<int64_t>, std::vector<double>, std::vector<std::string>>;

struct Parameter {
  std::string name;  // "/image_source.rate_hz": the node's full name, '.', the parameter's name
  ParameterValue value;
};

// Splits "/image_source.rate_hz" at its first '.' (node names have none) into {"/image_source",
// "rate_hz"}; nullopt when there is no '.' or either side is empty or the node is not absolute.
std::optional<std::pair<std::string, std::string>> split_parameter_name(const std::string& name);

// Doubles carry "type": "float64" (and "float64_array"), byte arrays are base64 with
// "type": "byte_array", so that a client sends them back as the same type.
std::string parameter_values_json(const std::vector<Parameter>& parameters, const std::string& id = "");

std::string base64_encode(const std::vector<uint8_t>& bytes);
// Throws ProtocolError("<field>: ...") on a character outside the alphabet or a bad length.
std::vector<uint8_t> base64_decode(const std::string& text, const std::string& field);

// ---- client -> server

struct SubscribeRequest {
  struct Item {
    SubscriptionId id;
    ChannelId channel;
  };
  std::vector<Item> subscriptions;
};
struct UnsubscribeRequest {
  std::vector<SubscriptionId> ids;
};
struct ClientChannel {
  ClientChannelId id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
  std::string schema;           // may be empty
  std::string schema_encoding;  // may be empty
};
struct ClientAdvertiseRequest {
  std::vector<ClientChannel> channels;
};
struct ClientUnadvertiseRequest {
  std::vector<ClientChannelId> ids;
};
struct GetParametersRequest {
  std::vector<std::string> names;  // empty: every parameter
  std::string id;                  // "" when the client gave none
};
struct SetParametersRequest {
  std::vector<Parameter> parameters;
  std::string id;
};
struct ParameterUpdatesRequest {
  bool subscribe = true;  // false: unsubscribeParameterUpdates
  std::vector<std::string> names;
};

using ClientRequest = std::variant<SubscribeRequest, UnsubscribeRequest, ClientAdvertiseRequest,
                                   ClientUnadvertiseRequest, GetParametersRequest, SetParametersRequest,
                                   ParameterUpdatesRequest>;

// Parses one text message. Throws ProtocolError for anything but a well-formed request of the
// ops above (unknown ops included: "op 'fetchAsset' is not supported by this bridge").
ClientRequest parse_client_text(const std::string& text);

struct ClientMessageData {
  ClientChannelId channel = 0;
  const uint8_t* data = nullptr;  // into the frame given to parse_client_binary
  std::size_t size = 0;
};
// Parses one binary message (op 1 only). Throws ProtocolError.
ClientMessageData parse_client_binary(const uint8_t* data, std::size_t size);

}  // namespace exabot::foxglove_bridge
