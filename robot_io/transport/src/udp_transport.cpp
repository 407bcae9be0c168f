#include "exabot/robot_io/udp_transport.hpp"

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fcntl.h>

namespace exabot::robot_io {

std::string_view to_string(IoStatus status) noexcept {
  switch (status) {
    case IoStatus::ok: return "ok";
    case IoStatus::would_block: return "would_block";
    case IoStatus::rejected_source: return "rejected_source";
    case IoStatus::truncated: return "truncated";
    case IoStatus::error: return "error";
  }
  return "unknown";
}

namespace {

sockaddr_in to_sockaddr(const UdpEndpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(e.address);
  a.sin_port = htons(e.port);
  return a;
}

}  // namespace

UdpEndpoint parse_endpoint(const std::string& address, int port, std::string_view what) {
  in_addr addr{};
  if (inet_pton(AF_INET, address.c_str(), &addr) != 1) {
    throw TransportError(std::string(what) + ": '" + address + "' is not a dotted IPv4 address");
  }
  if (port < 0 || port > 65535) {
    throw TransportError(std::string(what) + ": port " + std::to_string(port) + " outside 0..65535");
  }
  return UdpEndpoint{ntohl(addr.s_addr), static_cast<std::uint16_t>(port)};
}

std::string to_string(const UdpEndpoint& e) {
  char text[INET_ADDRSTRLEN] = {};
  in_addr addr{};
  addr.s_addr = htonl(e.address);
  inet_ntop(AF_INET, &addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(e.port);
}

UdpSocket::UdpSocket(const std::string& local_address, int local_port) {
  const UdpEndpoint local = parse_endpoint(local_address, local_port, "local_address");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw TransportError(std::string("socket(): ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  const sockaddr_in a = to_sockaddr(local);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw TransportError("bind(" + to_string(local) + "): " + std::strerror(err));
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  local_port_ = ntohs(bound.sin_port);
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept
    : fd_(other.fd_), local_port_(other.local_port_), errno_(other.errno_) {
  other.fd_ = -1;
}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    local_port_ = other.local_port_;
    errno_ = other.errno_;
    other.fd_ = -1;
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

IoStatus UdpSocket::send_to(std::span<const std::uint8_t> bytes, const UdpEndpoint& to) noexcept {
  if (fd_ < 0) return IoStatus::error;
  const sockaddr_in a = to_sockaddr(to);
  const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&a), sizeof a);
  if (n < 0) {
    errno_ = errno;
    return (errno_ == EAGAIN || errno_ == EWOULDBLOCK) ? IoStatus::would_block : IoStatus::error;
  }
  return IoStatus::ok;
}

IoStatus UdpSocket::receive(std::span<std::uint8_t> buffer, std::size_t& size, UdpEndpoint& from) noexcept {
  if (fd_ < 0) return IoStatus::error;
  sockaddr_in a{};
  socklen_t len = sizeof a;
  // MSG_TRUNC makes Linux return the real datagram length, so oversize datagrams are detected.
  const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&a), &len);
  if (n < 0) {
    errno_ = errno;
    // ECONNREFUSED: an ICMP port-unreachable from an earlier send (peer not running yet).
    if (errno_ == EAGAIN || errno_ == EWOULDBLOCK || errno_ == ECONNREFUSED) return IoStatus::would_block;
    return IoStatus::error;
  }
  from = UdpEndpoint{ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
  size = static_cast<std::size_t>(n);
  if (size > buffer.size()) return IoStatus::truncated;
  return IoStatus::ok;
}

bool UdpSocket::wait_readable(int timeout_ms) const noexcept {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN) != 0;
}

void UdpLinkConfig::validate() const {
  if (robot_port < 1 || robot_port > 65535) {
    throw TransportError("robot_port: " + std::to_string(robot_port) + " outside 1..65535");
  }
  if (local_port < 0 || local_port > 65535) {
    throw TransportError("local_port: " + std::to_string(local_port) + " outside 0..65535");
  }
  parse_endpoint(robot_address, robot_port, "robot_address");
  parse_endpoint(local_address, local_port, "local_address");
}

UdpRobotLink::UdpRobotLink(const UdpLinkConfig& config) {
  config.validate();
  robot_ = parse_endpoint(config.robot_address, config.robot_port, "robot_address");
  any_port_ = config.accept_any_source_port;
  socket_ = UdpSocket(config.local_address, config.local_port);
}

IoStatus UdpRobotLink::send(std::span<const std::uint8_t> bytes) noexcept {
  return socket_.send_to(bytes, robot_);
}

IoStatus UdpRobotLink::receive(std::span<std::uint8_t> buffer, std::size_t& size) noexcept {
  UdpEndpoint from;
  const IoStatus s = socket_.receive(buffer, size, from);
  if ((s == IoStatus::ok || s == IoStatus::truncated) &&
      (from.address != robot_.address || (!any_port_ && from.port != robot_.port))) {
    ++rejected_source_;
    last_rejected_ = from;
    return IoStatus::rejected_source;
  }
  return s;
}

}  // namespace exabot::robot_io
