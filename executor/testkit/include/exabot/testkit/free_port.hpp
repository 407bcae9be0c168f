#pragma once
// Ports for tests that start servers in child processes: a UDP or TCP port on the loopback
// interface that nobody holds right now (the kernel picks it; it is free again once this returns,
// so a racing process may still take it: tests that must not fail then retry, see
// tools/experiment's retry_taken_port()).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace exabot::testing {

inline int free_loopback_port(int socket_type) {
  const char* what = socket_type == SOCK_DGRAM ? "free_udp_port" : "free_tcp_port";
  const int fd = ::socket(AF_INET, socket_type, 0);
  if (fd < 0) throw std::runtime_error(std::string(what) + ": socket failed");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof(a);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    ::close(fd);
    throw std::runtime_error(std::string(what) + ": bind failed");
  }
  const int port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

inline int free_udp_port() { return free_loopback_port(SOCK_DGRAM); }
inline int free_tcp_port() { return free_loopback_port(SOCK_STREAM); }

}  // namespace exabot::testing
