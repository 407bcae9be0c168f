#pragma once
// A generated (fastddsgen) message to and from the bytes RawServiceClient sends and receives:
// serialized CDR with the encapsulation header, as the type's own PubSubType writes it.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

namespace exabot::service {

template <class PubSubType, class Msg>
std::vector<uint8_t> to_bytes(const Msg& msg) {
  PubSubType type;
  Msg copy = msg;  // serialize takes a non-const pointer
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &payload)) return {};
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

// nullopt when `bytes` are not a Msg (too short, bad encapsulation).
template <class PubSubType, class Msg>
std::optional<Msg> from_bytes(const std::vector<uint8_t>& bytes) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  Msg msg;
  try {
    if (!type.deserialize(&payload, &msg)) return std::nullopt;
  } catch (...) {  // fastcdr throws NotEnoughMemoryException on short data
    return std::nullopt;
  }
  return msg;
}

}  // namespace exabot::service
