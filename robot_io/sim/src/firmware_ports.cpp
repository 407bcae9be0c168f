#include "exabot/robot_io/firmware_ports.hpp"

namespace exabot::robot_io {

UdpFirmwarePort::UdpFirmwarePort(const std::string& bind_address, int port) : socket_(bind_address, port) {}

int UdpFirmwarePort::poll(FirmwareEmulator& emulator) noexcept {
  std::array<std::uint8_t, 64> buffer{};
  int received = 0;
  for (;;) {
    std::size_t n = 0;
    UdpEndpoint from;
    const IoStatus s = socket_.receive(buffer, n, from);
    if (s == IoStatus::would_block || s == IoStatus::error) return received;
    ++received;
    peer_ = from;  // the PC104 answers whoever sent the latest command
    if (s == IoStatus::ok) {
      emulator.on_command(std::span<const std::uint8_t>(buffer.data(), n));
    } else {
      emulator.on_command(std::span<const std::uint8_t>(buffer.data(), buffer.size()));  // counted wrong_length
    }
  }
}

bool UdpFirmwarePort::send(const TelemetryBytes& telemetry) noexcept {
  if (!peer_) return false;
  return socket_.send_to(telemetry, *peer_) == IoStatus::ok;
}

int StreamFirmwarePort::poll(FirmwareEmulator& emulator) noexcept {
  int frames = 0;
  link_.poll([&](std::span<const std::uint8_t> payload) {
    emulator.on_command(payload);
    ++frames;
  });
  return frames;
}

}  // namespace exabot::robot_io
