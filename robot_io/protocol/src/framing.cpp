#include "exabot/robot_io/framing.hpp"

#include <cstring>

namespace exabot::robot_io {

std::uint16_t crc16_ccitt(std::span<const std::uint8_t> bytes, std::uint16_t crc) noexcept {
  for (std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>(crc ^ (b << 8));
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021)
                           : static_cast<std::uint16_t>(crc << 1);
    }
  }
  return crc;
}

std::size_t encode_frame(std::span<const std::uint8_t> payload, std::span<std::uint8_t> out) noexcept {
  const std::size_t n = payload.size();
  if (n == 0 || n > kMaxFramePayload || out.size() < n + kFrameOverhead) return 0;
  out[0] = kFrameSync;
  out[1] = static_cast<std::uint8_t>(n);
  std::memcpy(out.data() + 2, payload.data(), n);
  const std::uint16_t crc = crc16_ccitt(out.subspan(1, n + 1));
  out[n + 2] = static_cast<std::uint8_t>(crc >> 8);
  out[n + 3] = static_cast<std::uint8_t>(crc & 0xFF);
  return n + kFrameOverhead;
}

Deframer::Deframer(std::size_t expected_payload_size) noexcept
    : expected_(expected_payload_size == 0 || expected_payload_size > kMaxFramePayload
                    ? kMaxFramePayload
                    : expected_payload_size) {}

void Deframer::reset() noexcept {
  size_ = 0;
  has_payload_ = false;
}

void Deframer::drop_front(std::size_t n) noexcept {
  if (n >= size_) {
    size_ = 0;
    return;
  }
  std::memmove(buf_.data(), buf_.data() + n, size_ - n);
  size_ -= n;
}

void Deframer::push(std::uint8_t byte) noexcept {
  // Invariant: after resume() returns without a frame, size_ < expected_ + kFrameOverhead.
  buf_[size_++] = byte;
  resume();
}

void Deframer::resume() noexcept {
  const std::size_t frame_size = expected_ + kFrameOverhead;
  while (size_ > 0 && !has_payload_) {
    if (buf_[0] != kFrameSync) {
      counters_.count(DecodeStatus::bad_sync);
      drop_front(1);
      continue;
    }
    if (size_ < 2) return;
    if (buf_[1] != expected_) {
      counters_.count(DecodeStatus::bad_length_field);
      drop_front(1);  // the 0xA5 was garbage; rescan from the next byte
      continue;
    }
    if (size_ < frame_size) return;
    const std::uint16_t crc = crc16_ccitt(std::span<const std::uint8_t>(buf_.data() + 1, expected_ + 1));
    const std::uint16_t got = static_cast<std::uint16_t>((buf_[expected_ + 2] << 8) | buf_[expected_ + 3]);
    if (crc != got) {
      counters_.count(DecodeStatus::bad_crc);
      drop_front(1);
      continue;
    }
    std::memcpy(payload_.data(), buf_.data() + 2, expected_);
    counters_.count(DecodeStatus::ok);
    drop_front(frame_size);
    has_payload_ = true;
  }
}

}  // namespace exabot::robot_io
