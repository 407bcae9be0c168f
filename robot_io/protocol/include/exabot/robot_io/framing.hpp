// RS232 framing for the ExaBot protocol (our definition; PROTOCOL.md "RS232 framing").
//
//   byte 0      sync 0xA5
//   byte 1      payload length N (4 for commands, 18 for telemetry)
//   2..N+1      payload, unchanged (the UDP packet)
//   N+2, N+3    CRC-16/CCITT-FALSE over bytes 1..N+1 (length and payload), high byte first
//
// The deframer is a byte-at-a-time state machine with a fixed buffer: no allocation, no
// exceptions. On a bad length or a bad CRC it rescans the bytes it already holds (after the
// rejected sync byte) so a real frame hidden behind garbage is never lost.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "exabot/robot_io/protocol.hpp"

namespace exabot::robot_io {

inline constexpr std::uint8_t kFrameSync = 0xA5;
inline constexpr std::size_t kFrameOverhead = 4;  // sync + length + 2 CRC bytes
inline constexpr std::size_t kMaxFramePayload = kTelemetrySize;
inline constexpr std::size_t kMaxFrameSize = kMaxFramePayload + kFrameOverhead;

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor ("123456789" -> 0x29B1).
std::uint16_t crc16_ccitt(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0xFFFF) noexcept;

// Writes the frame of `payload` (1..18 bytes) into `out`; returns the frame size, or 0 when the
// payload is empty/too long or `out` is too small.
std::size_t encode_frame(std::span<const std::uint8_t> payload, std::span<std::uint8_t> out) noexcept;

template <std::size_t N>
std::array<std::uint8_t, N + kFrameOverhead> make_frame(const std::array<std::uint8_t, N>& payload) noexcept {
  static_assert(N >= 1 && N <= kMaxFramePayload);
  std::array<std::uint8_t, N + kFrameOverhead> frame{};
  encode_frame(payload, frame);
  return frame;
}

class Deframer {
 public:
  // expected_payload_size: 4 on the robot side (commands), 18 on the host side (telemetry).
  explicit Deframer(std::size_t expected_payload_size) noexcept;

  // Consumes bytes; calls on_payload(std::span<const uint8_t>) for each frame with a good CRC.
  // Rejections (bad_sync per discarded byte, bad_length_field, bad_crc) are counted.
  template <typename OnPayload>
  void feed(std::span<const std::uint8_t> bytes, OnPayload&& on_payload) noexcept {
    for (std::uint8_t b : bytes) {
      push(b);
      while (has_payload_) {
        has_payload_ = false;
        on_payload(std::span<const std::uint8_t>(payload_.data(), expected_));
        resume();
      }
    }
  }

  const DecodeCounters& counters() const noexcept { return counters_; }
  std::uint64_t frames() const noexcept { return counters_[DecodeStatus::ok]; }
  void reset() noexcept;

 private:
  void push(std::uint8_t byte) noexcept;  // append one byte and run the state machine
  void resume() noexcept;                 // examine buf_[0..size_) until it needs more bytes
  void drop_front(std::size_t n) noexcept;

  std::size_t expected_;
  std::array<std::uint8_t, kMaxFrameSize> buf_{};
  std::size_t size_ = 0;
  std::array<std::uint8_t, kMaxFramePayload> payload_{};
  bool has_payload_ = false;
  DecodeCounters counters_{};
};

}  // namespace exabot::robot_io
