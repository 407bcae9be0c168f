// HostLink: the host's link to the robot, UDP or RS232 chosen by configuration, so the
// robot_io component can say `link->send(driver.tick(now))` and `link->poll(...)` without
// knowing which. No allocation and no exceptions after open_host_link().
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <type_traits>

#include "exabot/robot_io/serial_transport.hpp"
#include "exabot/robot_io/udp_transport.hpp"

namespace exabot::robot_io {

enum class LinkKind : std::uint8_t { udp, serial };

struct HostLinkConfig {
  LinkKind kind = LinkKind::udp;
  UdpLinkConfig udp;    // used when kind == udp
  SerialConfig serial;  // used when kind == serial
  void validate() const { kind == LinkKind::udp ? udp.validate() : serial.validate(); }
};

LinkKind parse_link_kind(const std::string& text);  // "udp" | "serial"; throws TransportError

// Receives each telemetry payload (18 bytes when well-formed; UDP datagrams of other sizes are
// passed on so that the decoder counts them as wrong_length).
using PayloadSink = void (*)(void* context, std::span<const std::uint8_t> payload);

class HostLink {
 public:
  virtual ~HostLink() = default;
  // Sends one command packet (UDP datagram or RS232 frame).
  virtual IoStatus send(std::span<const std::uint8_t> command) noexcept = 0;
  // Hands every telemetry payload available now to sink; returns how many.
  virtual int poll(PayloadSink sink, void* context) noexcept = 0;
  virtual bool wait_readable(int timeout_ms) const noexcept = 0;
  // Datagrams dropped since the start because they came from another source than the robot
  // (UDP only; 0 for serial), and the latest such source ("10.0.0.7:5555", "" if none).
  virtual std::uint64_t rejected_source_count() const noexcept { return 0; }
  virtual std::string last_rejected_source() const { return {}; }
  // Convenience for lambdas: link.poll_each([&](std::span<const uint8_t> p) { ... }).
  template <typename F>
  int poll_each(F&& f) noexcept {
    using Fn = std::remove_reference_t<F>;
    return poll([](void* c, std::span<const std::uint8_t> p) { (*static_cast<Fn*>(c))(p); },
                const_cast<void*>(static_cast<const void*>(std::addressof(f))));
  }
};

// Opens the configured link; throws TransportError (bad address, missing device...).
std::unique_ptr<HostLink> open_host_link(const HostLinkConfig& config);

}  // namespace exabot::robot_io
