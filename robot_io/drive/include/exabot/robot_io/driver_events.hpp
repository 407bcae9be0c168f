// Safety and link events of the drive core; each is reported once per transition, not per packet.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "exabot/robot_io/protocol.hpp"

namespace exabot::robot_io {

using Clock = std::chrono::steady_clock;

enum class DriverEventKind : std::uint8_t {
  cmd_timeout,          // no cmd_vel within cmd_timeout_ms: wheels set to zero
  cmd_resumed,          // cmd_vel arrived again after a timeout
  telemetry_lost,       // no valid telemetry within telemetry_timeout_ms: wheels set to zero
  telemetry_recovered,  // valid telemetry again after a loss
  bumper_pressed,       // a bumper closed: forward motion blocked (if configured)
  bumper_released,      // all bumpers free again
  malformed_telemetry,  // first rejected packet after a good one (detail: reason)
};

std::string_view to_string(DriverEventKind kind) noexcept;

struct DriverEvent {
  DriverEventKind kind = DriverEventKind::cmd_timeout;
  Clock::time_point time{};
  DecodeStatus reason = DecodeStatus::ok;  // for malformed_telemetry
};

// Fixed-capacity FIFO; when full the oldest event is dropped (and counted).
class EventQueue {
 public:
  static constexpr std::size_t kCapacity = 32;
  void push(const DriverEvent& event) noexcept;
  bool pop(DriverEvent& out) noexcept;
  std::size_t size() const noexcept { return size_; }
  std::uint64_t dropped() const noexcept { return dropped_; }

 private:
  std::array<DriverEvent, kCapacity> items_{};
  std::size_t head_ = 0, size_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace exabot::robot_io
