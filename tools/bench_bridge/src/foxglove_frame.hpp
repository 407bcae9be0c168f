#pragma once
// What the benchmark's clients read from a Foxglove WebSocket binary message (middleware-free):
// the MESSAGE_DATA header (opcode 0x01, uint32 subscription id, uint64 receive timestamp, little
// endian; foxglove.websocket.v1) and, in its CDR payload, the std_msgs/Header that both
// sensor_msgs/Image and sensor_msgs/CompressedImage begin with: stamp and frame_id (the
// benchmark camera writes its sequence number there).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace exabot::bench_bridge {

struct FrameHeader {
  uint32_t subscription_id = 0;
  int64_t stamp_ns = 0;          // header.stamp of the message, ns since the epoch
  std::optional<uint64_t> seq;   // header.frame_id as a number; nullopt when it is not one
  std::size_t payload_bytes = 0; // CDR bytes (encapsulation header included)
};

// nullopt when `bytes` is not a MESSAGE_DATA message carrying a little-endian CDR payload with
// a whole header.
std::optional<FrameHeader> parse_message_data(std::string_view bytes);

}  // namespace exabot::bench_bridge
