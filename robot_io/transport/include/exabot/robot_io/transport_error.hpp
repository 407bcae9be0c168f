#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace exabot::robot_io {

// Opening or configuring a transport failed (bad address, device missing, bind refused...).
// Thrown only at open/configure time; the I/O calls return IoStatus instead.
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Result of one non-blocking I/O call.
enum class IoStatus : std::uint8_t {
  ok,
  would_block,      // nothing to read / kernel buffer full
  rejected_source,  // UDP datagram from an address other than the configured robot (dropped)
  truncated,        // datagram larger than the caller's buffer (dropped)
  error,            // any other OS error (errno kept by the object)
};

std::string_view to_string(IoStatus status) noexcept;

}  // namespace exabot::robot_io
