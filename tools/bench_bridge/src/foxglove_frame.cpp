#include "foxglove_frame.hpp"

#include <charconv>
#include <cstring>

namespace exabot::bench_bridge {
namespace {

template <class T>
T read_le(const char* p) {
  T v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(static_cast<T>(static_cast<unsigned char>(p[i])) << (8 * i));
  return v;
}

constexpr std::size_t kMessageDataHeader = 1 + 4 + 8;  // opcode, subscription id, timestamp

}  // namespace

std::optional<FrameHeader> parse_message_data(std::string_view bytes) {
  if (bytes.size() < kMessageDataHeader || static_cast<unsigned char>(bytes[0]) != 0x01) return std::nullopt;
  FrameHeader h;
  h.subscription_id = read_le<uint32_t>(bytes.data() + 1);
  const std::string_view cdr = bytes.substr(kMessageDataHeader);
  h.payload_bytes = cdr.size();
  // Encapsulation: 0x00 0x01 = CDR little endian (0x00 0x03: PL_CDR_LE); offsets below are from
  // the end of these 4 bytes, where CDR alignment starts.
  if (cdr.size() < 4 + 12 || cdr[0] != 0 || (cdr[1] != 1 && cdr[1] != 3)) return std::nullopt;
  const char* body = cdr.data() + 4;
  const auto sec = read_le<int32_t>(body);
  const auto nanosec = read_le<uint32_t>(body + 4);
  const auto len = read_le<uint32_t>(body + 8);  // frame_id length, terminating NUL included
  h.stamp_ns = static_cast<int64_t>(sec) * 1000000000 + static_cast<int64_t>(nanosec);
  if (len >= 1 && 4 + 12 + static_cast<std::size_t>(len) <= cdr.size()) {
    const char* s = body + 12;
    uint64_t seq = 0;
    const auto r = std::from_chars(s, s + len - 1, seq);
    if (r.ec == std::errc() && r.ptr == s + len - 1) h.seq = seq;
  }
  return h;
}

}  // namespace exabot::bench_bridge
