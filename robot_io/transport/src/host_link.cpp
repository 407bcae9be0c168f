#include "exabot/robot_io/host_link.hpp"

namespace exabot::robot_io {

namespace {

class UdpHostLink final : public HostLink {
 public:
  explicit UdpHostLink(const UdpLinkConfig& config) : link_(config) {}
  IoStatus send(std::span<const std::uint8_t> command) noexcept override { return link_.send(command); }
  int poll(PayloadSink sink, void* context) noexcept override {
    int count = 0;
    std::array<std::uint8_t, 64> buffer{};
    for (;;) {
      std::size_t n = 0;
      const IoStatus s = link_.receive(buffer, n);
      if (s == IoStatus::rejected_source) continue;  // counted by the link
      if (s == IoStatus::truncated) {
        sink(context, std::span<const std::uint8_t>(buffer.data(), buffer.size()));  // wrong_length
        ++count;
        continue;
      }
      if (s != IoStatus::ok) return count;
      sink(context, std::span<const std::uint8_t>(buffer.data(), n));
      ++count;
    }
  }
  bool wait_readable(int timeout_ms) const noexcept override { return link_.wait_readable(timeout_ms); }
  std::uint64_t rejected_source_count() const noexcept override { return link_.rejected_source_count(); }
  std::string last_rejected_source() const override {
    return link_.rejected_source_count() == 0 ? std::string() : to_string(link_.last_rejected_source());
  }

 private:
  UdpRobotLink link_;
};

class SerialHostLink final : public HostLink {
 public:
  explicit SerialHostLink(const SerialConfig& config) : link_(SerialPort(config), kTelemetrySize) {}
  IoStatus send(std::span<const std::uint8_t> command) noexcept override { return link_.send(command); }
  int poll(PayloadSink sink, void* context) noexcept override {
    int count = 0;
    link_.poll([&](std::span<const std::uint8_t> p) {
      sink(context, p);
      ++count;
    });
    return count;
  }
  bool wait_readable(int timeout_ms) const noexcept override { return link_.wait_readable(timeout_ms); }

 private:
  FramedSerialLink link_;
};

}  // namespace

LinkKind parse_link_kind(const std::string& text) {
  if (text == "udp") return LinkKind::udp;
  if (text == "serial") return LinkKind::serial;
  throw TransportError("link: '" + text + "' is not udp or serial");
}

std::unique_ptr<HostLink> open_host_link(const HostLinkConfig& config) {
  config.validate();
  if (config.kind == LinkKind::udp) return std::make_unique<UdpHostLink>(config.udp);
  return std::make_unique<SerialHostLink>(config.serial);
}

}  // namespace exabot::robot_io
