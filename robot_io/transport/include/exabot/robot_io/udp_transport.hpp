// UDP transport (configuration A: the PC104 on the robot, thesis 3.4). Non-blocking sockets,
// poll() for waiting; no retransmission ever (a late command is worse than a lost one).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "exabot/robot_io/transport_error.hpp"

namespace exabot::robot_io {

// An IPv4 address and port in host byte order.
struct UdpEndpoint {
  std::uint32_t address = 0;  // e.g. 0x7F000001 for 127.0.0.1
  std::uint16_t port = 0;
  bool operator==(const UdpEndpoint&) const = default;
};

// Parses a dotted IPv4 address ("192.168.0.50"); throws TransportError naming `what` otherwise.
UdpEndpoint parse_endpoint(const std::string& address, int port, std::string_view what = "address");
std::string to_string(const UdpEndpoint& endpoint);

// A bound, non-blocking UDP socket. Move-only; closes on destruction.
class UdpSocket {
 public:
  UdpSocket() = default;
  // Binds local_address:local_port (port 0 = ephemeral). Throws TransportError on failure.
  UdpSocket(const std::string& local_address, int local_port);
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  bool is_open() const noexcept { return fd_ >= 0; }
  int fd() const noexcept { return fd_; }
  std::uint16_t local_port() const noexcept { return local_port_; }
  int last_errno() const noexcept { return errno_; }

  IoStatus send_to(std::span<const std::uint8_t> bytes, const UdpEndpoint& to) noexcept;
  // Receives one datagram into `buffer`; `size` gets its length. A datagram longer than
  // `buffer` is dropped and reported as truncated.
  IoStatus receive(std::span<std::uint8_t> buffer, std::size_t& size, UdpEndpoint& from) noexcept;
  // Waits up to timeout_ms (0 = just check) for a readable datagram.
  bool wait_readable(int timeout_ms) const noexcept;

 private:
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  int errno_ = 0;
};

// Host-side link parameters. Defaults are the lab's Ethernet setup (EXABOT_PROTOCOL.md).
struct UdpLinkConfig {
  std::string robot_address = "192.168.0.50";  // dotted IPv4 of the PC104
  int robot_port = 7654;                       // robot's UDP port, 1..65535
  std::string local_address = "0.0.0.0";       // dotted IPv4 to bind locally
  int local_port = 0;                          // 0 = ephemeral; else 1..65535
  // Telemetry is accepted from robot_address:robot_port only; true accepts any source port of
  // robot_address (a PC104 that answers from another socket than the one it listens on).
  bool accept_any_source_port = false;
  void validate() const;                       // throws TransportError naming the field
};

// Host side: sends commands to the robot, accepts telemetry only from the robot's endpoint
// (address and port; any port of the address with accept_any_source_port). Everything else is
// dropped, counted and its latest source kept, for the component to report.
class UdpRobotLink {
 public:
  explicit UdpRobotLink(const UdpLinkConfig& config);  // throws TransportError

  IoStatus send(std::span<const std::uint8_t> bytes) noexcept;
  // Next datagram from the robot; datagrams from other addresses are dropped (counted) and the
  // call reports rejected_source for them.
  IoStatus receive(std::span<std::uint8_t> buffer, std::size_t& size) noexcept;
  bool wait_readable(int timeout_ms) const noexcept { return socket_.wait_readable(timeout_ms); }

  const UdpEndpoint& robot() const noexcept { return robot_; }
  std::uint16_t local_port() const noexcept { return socket_.local_port(); }
  std::uint64_t rejected_source_count() const noexcept { return rejected_source_; }
  const UdpEndpoint& last_rejected_source() const noexcept { return last_rejected_; }

 private:
  UdpEndpoint robot_;
  UdpSocket socket_;
  bool any_port_ = false;
  std::uint64_t rejected_source_ = 0;
  UdpEndpoint last_rejected_;
};

}  // namespace exabot::robot_io
