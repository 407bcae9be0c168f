#include "exabot/bag/raw_type.hpp"

#include <cstring>

namespace exabot::bag {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

RawType::RawType(const std::string& dds_type_name, uint32_t bound_bytes) : bounded_(bound_bytes > 0) {
  setName(dds_type_name.c_str());
  // Unbounded: only a hint, readers and writers use dynamic payload pools sized per sample.
  m_typeSize = bounded_ ? bound_bytes : 4096 + 4;
  m_isGetKeyDefined = false;
}

bool RawType::serialize(void* data, SerializedPayload_t* payload) {
  const auto* s = static_cast<RawSample*>(data);
  if (s->bytes.size() < 4 || s->bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
  payload->length = static_cast<uint32_t>(s->bytes.size());
  payload->encapsulation = (s->bytes[1] & 1U) ? CDR_LE : CDR_BE;
  return true;
}

bool RawType::deserialize(SerializedPayload_t* payload, void* data) {
  auto* s = static_cast<RawSample*>(data);
  s->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawType::getSerializedSizeProvider(void* data) {
  const auto n = static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size());
  return [n]() { return n; };
}

void* RawType::createData() { return new RawSample(); }

void RawType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawType::getKey(void*, InstanceHandle_t*, bool) { return false; }

}  // namespace exabot::bag
