#include "exabot/robot_io/serial_transport.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

namespace exabot::robot_io {

namespace {

speed_t to_speed(int baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default: return 0;
  }
}

void make_raw(int fd, const SerialConfig* config) {
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    throw TransportError(std::string("tcgetattr: ") + std::strerror(errno));
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (config != nullptr) {
    const speed_t speed = to_speed(config->baud);
    ::cfsetispeed(&tio, speed);
    ::cfsetospeed(&tio, speed);
    tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE);
    switch (config->data_bits) {
      case 5: tio.c_cflag |= CS5; break;
      case 6: tio.c_cflag |= CS6; break;
      case 7: tio.c_cflag |= CS7; break;
      default: tio.c_cflag |= CS8; break;
    }
    tio.c_cflag &= ~static_cast<tcflag_t>(PARENB | PARODD);
    if (config->parity == Parity::even) tio.c_cflag |= PARENB;
    if (config->parity == Parity::odd) tio.c_cflag |= PARENB | PARODD;
    if (config->stop_bits == 2) {
      tio.c_cflag |= CSTOPB;
    } else {
      tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB);
    }
    tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS);
    tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
    if (config->flow_control == FlowControl::rts_cts) tio.c_cflag |= CRTSCTS;
    if (config->flow_control == FlowControl::xon_xoff) tio.c_iflag |= IXON | IXOFF;
  }
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    throw TransportError(std::string("tcsetattr: ") + std::strerror(errno));
  }
}

}  // namespace

void SerialConfig::validate() const {
  if (device.empty()) throw TransportError("serial device: empty path");
  if (to_speed(baud) == 0) {
    throw TransportError("serial baud: " + std::to_string(baud) +
                         " is not one of 1200 2400 4800 9600 19200 38400 57600 115200 230400");
  }
  if (data_bits < 5 || data_bits > 8) {
    throw TransportError("serial data_bits: " + std::to_string(data_bits) + " outside 5..8");
  }
  if (stop_bits != 1 && stop_bits != 2) {
    throw TransportError("serial stop_bits: " + std::to_string(stop_bits) + " is not 1 or 2");
  }
}

Parity parse_parity(const std::string& text) {
  if (text == "none") return Parity::none;
  if (text == "even") return Parity::even;
  if (text == "odd") return Parity::odd;
  throw TransportError("serial parity: '" + text + "' is not none, even or odd");
}

FlowControl parse_flow_control(const std::string& text) {
  if (text == "none") return FlowControl::none;
  if (text == "rts_cts") return FlowControl::rts_cts;
  if (text == "xon_xoff") return FlowControl::xon_xoff;
  throw TransportError("serial flow_control: '" + text + "' is not none, rts_cts or xon_xoff");
}

SerialPort::SerialPort(const SerialConfig& config) {
  config.validate();
  fd_ = ::open(config.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    throw TransportError("serial device '" + config.device + "': " + std::strerror(errno));
  }
  try {
    make_raw(fd_, &config);
  } catch (const TransportError& e) {
    ::close(fd_);
    fd_ = -1;
    throw TransportError("serial device '" + config.device + "': " + e.what());
  }
}

SerialPort SerialPort::adopt(int fd) {
  SerialPort port;
  port.fd_ = fd;
  const int flags = ::fcntl(fd, F_GETFL);
  ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
  if (::isatty(fd)) make_raw(fd, nullptr);
  return port;
}

SerialPort::SerialPort(SerialPort&& other) noexcept : fd_(other.fd_), errno_(other.errno_) {
  other.fd_ = -1;
}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    errno_ = other.errno_;
    other.fd_ = -1;
  }
  return *this;
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

IoStatus SerialPort::read(std::span<std::uint8_t> buffer, std::size_t& size) noexcept {
  size = 0;
  if (fd_ < 0) return IoStatus::error;
  const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
  if (n < 0) {
    errno_ = errno;
    return (errno_ == EAGAIN || errno_ == EWOULDBLOCK || errno_ == EINTR) ? IoStatus::would_block
                                                                          : IoStatus::error;
  }
  if (n == 0) return buffer.empty() ? IoStatus::would_block : IoStatus::error;  // EOF: peer closed
  size = static_cast<std::size_t>(n);
  return IoStatus::ok;
}

IoStatus SerialPort::write(std::span<const std::uint8_t> bytes, std::size_t& written) noexcept {
  written = 0;
  if (fd_ < 0) return IoStatus::error;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      errno_ = errno;
      if (errno_ == EINTR) continue;
      return (errno_ == EAGAIN || errno_ == EWOULDBLOCK) ? IoStatus::would_block : IoStatus::error;
    }
    written += static_cast<std::size_t>(n);
  }
  return IoStatus::ok;
}

bool SerialPort::wait_readable(int timeout_ms) const noexcept {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN) != 0;
}

FramedSerialLink::FramedSerialLink(SerialPort port, std::size_t incoming_payload_size)
    : port_(std::move(port)), deframer_(incoming_payload_size) {}

IoStatus FramedSerialLink::send(std::span<const std::uint8_t> payload) noexcept {
  std::array<std::uint8_t, kMaxFrameSize> frame{};
  const std::size_t n = encode_frame(payload, frame);
  if (n == 0) return IoStatus::error;
  std::size_t written = 0;
  return port_.write(std::span<const std::uint8_t>(frame.data(), n), written);
}

}  // namespace exabot::robot_io
