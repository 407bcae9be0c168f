#include "exabot/bench_graph/loopback_robot.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <chrono>
#include <cstring>

namespace exabot::bench_graph {

namespace {
std::int64_t system_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

LoopbackRobot::LoopbackRobot(double telemetry_hz)
    : socket_("127.0.0.1", 0), telemetry_period_s_(kClockRatio / telemetry_hz) {
  const int on = 1;
  if (setsockopt(socket_.fd(), SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
    throw robot_io::TransportError("loopback robot: SO_TIMESTAMPNS: " + std::string(std::strerror(errno)));
  }
  commands_.reserve(1 << 16);
}

LoopbackRobot::~LoopbackRobot() { stop(); }

void LoopbackRobot::start() {
  stop_ = false;
  thread_ = std::thread([this] { run(); });
}

void LoopbackRobot::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::vector<Datagram> LoopbackRobot::motor_commands() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return commands_;
}

void LoopbackRobot::receive_all() {
  while (true) {
    std::uint8_t buffer[64];
    sockaddr_in from{};
    iovec iov{buffer, sizeof buffer};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    msg.msg_name = &from;
    msg.msg_namelen = sizeof from;
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = recvmsg(socket_.fd(), &msg, MSG_DONTWAIT);
    if (n < 0) return;  // EAGAIN: drained
    const std::int64_t user_ns = system_ns();
    std::int64_t arrival_ns = user_ns;  // fallback when the kernel gave no stamp
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        arrival_ns = static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
      }
    }
    ++datagrams_;
    have_host_ = true;
    host_ = robot_io::UdpEndpoint{ntohl(from.sin_addr.s_addr), ntohs(from.sin_port)};
    if (n == static_cast<ssize_t>(robot_io::kCommandSize) &&
        buffer[0] == static_cast<std::uint8_t>(robot_io::Opcode::both_motors)) {
      Datagram d;
      d.arrival_ns = arrival_ns;
      std::memcpy(d.bytes.data(), buffer, robot_io::kCommandSize);
      std::lock_guard<std::mutex> lock(mutex_);
      commands_.push_back(d);
    }
  }
}

void LoopbackRobot::run() {
  robot_io::Telemetry t;
  t.right_encoder = robot_io::encode_encoder_delta(0);
  t.left_encoder = robot_io::encode_encoder_delta(0);
  t.line = {255, 255};  // never seen
  const robot_io::TelemetryBytes telemetry = robot_io::encode_telemetry(t);
  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(telemetry_period_s_));
  auto next = clock::now() + period;
  while (!stop_) {
    // Wake for the next datagram or the next telemetry packet, whichever comes first.
    const auto wait_ms = std::chrono::ceil<std::chrono::milliseconds>(next - clock::now()).count();
    pollfd p{socket_.fd(), POLLIN, 0};
    poll(&p, 1, static_cast<int>(std::clamp<long long>(wait_ms, 0, 50)));
    receive_all();
    if (clock::now() >= next) {
      next += period;
      if (have_host_ && socket_.send_to(telemetry, host_) == robot_io::IoStatus::ok) ++telemetry_sent_;
    }
  }
}

}  // namespace exabot::bench_graph
