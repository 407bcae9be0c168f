#pragma once
// The robot side of exabot_bench_graph: a UDP socket on loopback that robot_io drives as it would
// the PC104. It records every datagram with the kernel's arrival time (SO_TIMESTAMPNS, system
// time) and answers telemetry at a fixed rate to the address commands come from, as the firmware
// emulator does: valid encoders reporting no motion (the robot stands still), no IR or sonar
// echo, line followers "never seen", bumpers free. Standing still keeps the odometry at the
// segment start, where the landmark frames of the benchmark were taught.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "exabot/bench_graph/matching.hpp"
#include "exabot/robot_io/udp_transport.hpp"

namespace exabot::bench_graph {

class LoopbackRobot {
 public:
  // The robot's clock is not the host's: its telemetry period is kClockRatio / telemetry_hz.
  // With exactly 1 the packets would keep one phase against image_source's timer for the whole
  // run (both run on this host's clock), and a landmark frame would wait the same time for its
  // odometry every frame; 1 % slow sweeps every phase within 100 packets, as two free-running
  // clocks do.
  static constexpr double kClockRatio = 1.01;

  // Binds 127.0.0.1 on an ephemeral port; throws robot_io::TransportError.
  explicit LoopbackRobot(double telemetry_hz);
  ~LoopbackRobot();
  LoopbackRobot(const LoopbackRobot&) = delete;
  LoopbackRobot& operator=(const LoopbackRobot&) = delete;

  std::uint16_t port() const { return socket_.local_port(); }
  void start();  // the receive / telemetry thread
  void stop();   // joins it; idempotent

  // The 0x03 (both motors) datagrams received so far, in arrival order.
  std::vector<Datagram> motor_commands() const;
  std::uint64_t datagrams() const { return datagrams_.load(); }
  std::uint64_t telemetry_sent() const { return telemetry_sent_.load(); }

 private:
  void run();
  void receive_all();

  robot_io::UdpSocket socket_;
  double telemetry_period_s_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::vector<Datagram> commands_;
  bool have_host_ = false;
  robot_io::UdpEndpoint host_{};
  std::atomic<std::uint64_t> datagrams_{0}, telemetry_sent_{0};
};

}  // namespace exabot::bench_graph
