#pragma once
// Helpers shared by the robot_io component tests: compositions built in code, a free UDP port,
// and a "wire recorder" robot (the firmware emulator behind a UDP port that logs every command
// packet with its arrival time).
#include <atomic>
#include <chrono>
#include <memory>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "exabot/executor/executor.hpp"
#include "exabot/robot_io/firmware_ports.hpp"
#include "probe_component.hpp"
#include "test_support.hpp"  // tests/executor: Child, eventually, write_file

namespace exabot::robot_io::testing {

using SteadyClock = std::chrono::steady_clock;

inline std::string component_entry(const std::string& name, const std::string& library, const std::string& cls,
                                   const std::string& params = "{}") {
  return "  - name: " + name + "\n    plugin: {library: " + library + ", class: " + cls + "}\n    parameters: " + params +
         "\n";
}
inline std::string robot_io_entry(const std::string& params) {
  return component_entry("robot_io", EXABOT_ROBOT_IO_LIB, "exabot::robot_io::RobotIo", params);
}
inline std::string sim_entry(const std::string& params) {
  return component_entry("sim_exabot", EXABOT_SIM_EXABOT_LIB, "exabot::robot_io::SimExaBot", params);
}
inline std::string probe_entry() {
  return component_entry("probe", EXABOT_PROBE_LIB, "exabot::robot_io::testing::Probe");
}
inline std::string composition(const std::string& entries) {
  return "threads: 3\ntransport: default\ncomponents:\n" + entries;
}

// A UDP port that was free a moment ago on 127.0.0.1.
inline int free_udp_port() {
  UdpSocket s("127.0.0.1", 0);
  return s.local_port();
}

struct WirePacket {
  SteadyClock::time_point received;
  Command command;
};

// run_firmware() port: UdpFirmwarePort's behaviour (answer the sender of the latest command),
// plus a log of every decoded command.
class RecordingUdpPort {
 public:
  explicit RecordingUdpPort(int port) : socket_("127.0.0.1", port) {}
  int poll(FirmwareEmulator& emu) noexcept {
    std::array<std::uint8_t, 64> buf{};
    int n_received = 0;
    for (;;) {
      std::size_t n = 0;
      UdpEndpoint from;
      if (socket_.receive(buf, n, from) != IoStatus::ok) return n_received;
      ++n_received;
      peer_ = from;
      const auto bytes = std::span<const std::uint8_t>(buf.data(), n);
      emu.on_command(bytes);
      Command c;
      if (decode_command(bytes, emu.config().drive.negative_speed_encoding, c) == DecodeStatus::ok) {
        std::lock_guard<std::mutex> lock(mutex_);
        packets_.push_back({SteadyClock::now(), c});
      }
    }
  }
  bool send(const TelemetryBytes& t) noexcept { return have_peer() && socket_.send_to(t, peer_) == IoStatus::ok; }
  bool wait_readable(int timeout_ms) const noexcept { return socket_.wait_readable(timeout_ms); }
  int port() const { return socket_.local_port(); }
  std::vector<WirePacket> packets() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return packets_;
  }

 private:
  bool have_peer() const noexcept { return peer_.port != 0; }
  UdpSocket socket_;
  UdpEndpoint peer_{};
  mutable std::mutex mutex_;
  std::vector<WirePacket> packets_;
};

// The emulator behind a RecordingUdpPort, in real time on its own thread.
class WireRecorderRobot {
 public:
  WireRecorderRobot() : port_(0), emulator_(EmulatorConfig{}) {
    thread_ = std::thread([this] { run_firmware(emulator_, port_, stop_, 1.0); });
  }
  ~WireRecorderRobot() { halt(); }
  void halt() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  int port() const { return port_.port(); }
  std::vector<WirePacket> packets() const { return port_.packets(); }
  const FirmwareEmulator& emulator() const { return emulator_; }  // read after halt()

 private:
  RecordingUdpPort port_;
  FirmwareEmulator emulator_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

inline double planar_distance(const PoseRecord& a, const PoseRecord& b) {
  return std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
}

// A child process on the heap, so that a test can replace it (restart the simulator).
inline std::unique_ptr<exabot::testing::Child> spawn_owned(const std::vector<std::string>& argv) {
  return std::make_unique<exabot::testing::Child>(exabot::testing::Child::spawn(argv));
}

inline Probe* probe_of(const Executor& ex) { return dynamic_cast<Probe*>(ex.component("probe")); }

}  // namespace exabot::robot_io::testing
