#pragma once
// Little-endian record encoding helpers shared by the writer and the reader.
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "exabot/bag/mcap/records.hpp"

namespace exabot::bag::mcap::detail {

inline void put_u8(std::vector<uint8_t>& b, uint8_t v) { b.push_back(v); }
inline void put_u16(std::vector<uint8_t>& b, uint16_t v) {
  b.push_back(static_cast<uint8_t>(v));
  b.push_back(static_cast<uint8_t>(v >> 8));
}
inline void put_u32(std::vector<uint8_t>& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
inline void put_u64(std::vector<uint8_t>& b, uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
inline void put_bytes(std::vector<uint8_t>& b, const void* p, size_t n) {
  if (n == 0) return;
  // resize + memcpy rather than insert(): GCC 12 flags insert() of a small constant
  // (-Wstringop-overflow, a false positive).
  const size_t at = b.size();
  b.resize(at + n);
  std::memcpy(b.data() + at, p, n);
}
inline void put_string(std::vector<uint8_t>& b, const std::string& s) {
  put_u32(b, static_cast<uint32_t>(s.size()));
  put_bytes(b, s.data(), s.size());
}
inline void set_u64(std::vector<uint8_t>& b, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (8 * i));
}
inline void set_u32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (8 * i));
}
// Starts a record: opcode + placeholder length. Returns the position of the length field.
inline size_t begin_record(std::vector<uint8_t>& b, Opcode op) {
  put_u8(b, static_cast<uint8_t>(op));
  const size_t at = b.size();
  put_u64(b, 0);
  return at;
}
inline void end_record(std::vector<uint8_t>& b, size_t length_at) {
  set_u64(b, length_at, b.size() - length_at - 8);
}

// Bounds-checked little-endian cursor over a record's content; throws FormatError on overrun.
class Cursor {
 public:
  Cursor(const uint8_t* p, size_t n) : p_(p), n_(n) {}
  size_t remaining() const { return n_ - pos_; }
  size_t position() const { return pos_; }
  const uint8_t* here() const { return p_ + pos_; }
  void need(size_t k) const {
    if (k > n_ - pos_) throw FormatError("record truncated");
  }
  uint8_t u8() { need(1); return p_[pos_++]; }
  uint16_t u16() { return static_cast<uint16_t>(le(2)); }
  uint32_t u32() { return static_cast<uint32_t>(le(4)); }
  uint64_t u64() { return le(8); }
  std::string str() {
    const uint32_t len = u32();
    need(len);
    std::string s(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return s;
  }
  const uint8_t* skip(size_t k) {
    need(k);
    const uint8_t* at = p_ + pos_;
    pos_ += k;
    return at;
  }
  std::map<std::string, std::string> string_map() {
    const uint32_t len = u32();
    need(len);
    Cursor sub(p_ + pos_, len);
    pos_ += len;
    std::map<std::string, std::string> m;
    while (sub.remaining() > 0) {
      std::string k = sub.str();
      m[k] = sub.str();
    }
    return m;
  }
  std::map<uint16_t, uint64_t> u16_u64_map() {
    const uint32_t len = u32();
    need(len);
    Cursor sub(p_ + pos_, len);
    pos_ += len;
    std::map<uint16_t, uint64_t> m;
    while (sub.remaining() > 0) {
      const uint16_t k = sub.u16();
      m[k] = sub.u64();
    }
    return m;
  }

 private:
  uint64_t le(int k) {
    need(static_cast<size_t>(k));
    uint64_t v = 0;
    for (int i = 0; i < k; ++i) v |= static_cast<uint64_t>(p_[pos_ + static_cast<size_t>(i)]) << (8 * i);
    pos_ += static_cast<size_t>(k);
    return v;
  }
  const uint8_t* p_;
  size_t n_;
  size_t pos_ = 0;
};

}  // namespace exabot::bag::mcap::detail
