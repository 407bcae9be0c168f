// Transports of the simulated firmware: a UDP port like the PC104 (answers the sender of the
// latest command) and a framed byte stream (pseudo-terminal master) like the sensor PIC on RS232.
// run_firmware() drives an emulator in (scaled) real time over either.
#pragma once

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <thread>

#include "exabot/robot_io/firmware_emulator.hpp"
#include "exabot/robot_io/serial_transport.hpp"
#include "exabot/robot_io/udp_transport.hpp"

namespace exabot::robot_io {

class UdpFirmwarePort {
 public:
  UdpFirmwarePort(const std::string& bind_address, int port);  // throws TransportError
  // Applies every pending datagram to the emulator; returns how many were received.
  int poll(FirmwareEmulator& emulator) noexcept;
  // Sends to the sender of the latest command; false while none is known.
  bool send(const TelemetryBytes& telemetry) noexcept;
  bool wait_readable(int timeout_ms) const noexcept { return socket_.wait_readable(timeout_ms); }
  std::uint16_t port() const noexcept { return socket_.local_port(); }

 private:
  UdpSocket socket_;
  std::optional<UdpEndpoint> peer_;
};

class StreamFirmwarePort {
 public:
  explicit StreamFirmwarePort(SerialPort port) : link_(std::move(port), kCommandSize) {}
  int poll(FirmwareEmulator& emulator) noexcept;
  bool send(const TelemetryBytes& telemetry) noexcept { return link_.send(telemetry) == IoStatus::ok; }
  bool wait_readable(int timeout_ms) const noexcept { return link_.wait_readable(timeout_ms); }
  const Deframer& deframer() const noexcept { return link_.deframer(); }

 private:
  FramedSerialLink link_;
};

// Runs the emulator until `stop` is set or max_sim_s of simulated time passed (<= 0: forever).
// time_scale > 1 runs faster than real time. Returns the simulated seconds run.
template <typename Port>
double run_firmware(FirmwareEmulator& emulator, Port& port, const std::atomic<bool>& stop,
                    double time_scale = 1.0, double max_sim_s = 0.0) {
  using namespace std::chrono;
  const auto wall_period = duration_cast<steady_clock::duration>(duration<double>(emulator.period_s() / time_scale));
  auto next = steady_clock::now();
  const double start_s = emulator.sim_time_s();
  while (!stop.load(std::memory_order_relaxed)) {
    if (max_sim_s > 0 && emulator.sim_time_s() - start_s >= max_sim_s) break;
    port.poll(emulator);
    if (emulator.step()) port.send(emulator.telemetry());
    next += wall_period;
    for (;;) {
      const auto now = steady_clock::now();
      if (now >= next) break;
      const int wait_ms = static_cast<int>(duration_cast<milliseconds>(next - now).count());
      if (wait_ms <= 0) {
        std::this_thread::sleep_until(next);
        break;
      }
      if (port.wait_readable(wait_ms)) port.poll(emulator);
    }
  }
  return emulator.sim_time_s() - start_s;
}

}  // namespace exabot::robot_io
