// RS232 transport (configuration B, no PC104: the sensor PIC talks RS232, thesis 3.4.2).
// termios, raw mode, non-blocking. Payloads travel in the framing of framing.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "exabot/robot_io/framing.hpp"
#include "exabot/robot_io/transport_error.hpp"

namespace exabot::robot_io {

enum class Parity : std::uint8_t { none, even, odd };
enum class FlowControl : std::uint8_t { none, rts_cts, xon_xoff };

// Serial line parameters. The lab's other serial robot used 9600 8N2 with RTS/CTS; the ExaBot's
// PIC UART setting is undocumented, so everything is a parameter.
struct SerialConfig {
  std::string device = "/dev/ttyS0";         // path of the tty device
  int baud = 9600;                            // one of 1200..230400 (standard termios rates)
  int data_bits = 8;                          // 5..8
  Parity parity = Parity::none;
  int stop_bits = 1;                          // 1 or 2
  FlowControl flow_control = FlowControl::none;
  void validate() const;                      // throws TransportError naming the field
};

Parity parse_parity(const std::string& text);             // "none" | "even" | "odd"
FlowControl parse_flow_control(const std::string& text);  // "none" | "rts_cts" | "xon_xoff"

// A configured tty (or any byte-stream fd). Move-only; closes on destruction.
class SerialPort {
 public:
  SerialPort() = default;
  explicit SerialPort(const SerialConfig& config);  // opens + configures; throws TransportError
  // Takes ownership of an already open fd (e.g. a pty master); sets raw mode and O_NONBLOCK
  // when it is a tty.
  static SerialPort adopt(int fd);
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();

  bool is_open() const noexcept { return fd_ >= 0; }
  int fd() const noexcept { return fd_; }
  int last_errno() const noexcept { return errno_; }

  IoStatus read(std::span<std::uint8_t> buffer, std::size_t& size) noexcept;
  // Writes all bytes unless the line stays blocked (then would_block, `written` says how many).
  IoStatus write(std::span<const std::uint8_t> bytes, std::size_t& written) noexcept;
  bool wait_readable(int timeout_ms) const noexcept;

 private:
  int fd_ = -1;
  int errno_ = 0;
};

// Frames outgoing payloads and deframes incoming bytes over a SerialPort.
class FramedSerialLink {
 public:
  // incoming_payload_size: 18 on the host (telemetry), 4 on the robot side (commands).
  FramedSerialLink(SerialPort port, std::size_t incoming_payload_size);

  IoStatus send(std::span<const std::uint8_t> payload) noexcept;
  // Reads what is available and calls on_payload(span) for every good frame. Returns the read
  // status (ok when bytes were read, would_block when none were available).
  template <typename OnPayload>
  IoStatus poll(OnPayload&& on_payload) noexcept {
    std::array<std::uint8_t, 256> chunk{};
    IoStatus status = IoStatus::would_block;
    for (;;) {
      std::size_t n = 0;
      const IoStatus s = port_.read(chunk, n);
      if (s != IoStatus::ok) return status == IoStatus::ok ? IoStatus::ok : s;
      status = IoStatus::ok;
      deframer_.feed(std::span<const std::uint8_t>(chunk.data(), n), on_payload);
    }
  }
  bool wait_readable(int timeout_ms) const noexcept { return port_.wait_readable(timeout_ms); }
  const Deframer& deframer() const noexcept { return deframer_; }
  SerialPort& port() noexcept { return port_; }

 private:
  SerialPort port_;
  Deframer deframer_;
};

}  // namespace exabot::robot_io
