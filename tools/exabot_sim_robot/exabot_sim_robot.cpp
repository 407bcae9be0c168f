// exabot_sim_robot: a simulated ExaBot that speaks the real wire protocol, over UDP (like the
// PC104, answering the sender of the latest command) or over a pseudo-terminal (like the sensor
// PIC on RS232, with our framing). Results on stdout, progress and errors on stderr.
#include <pty.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "exabot/robot_io/firmware_ports.hpp"
#include "exabot/executor/atomic_file.hpp"

using namespace exabot::robot_io;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

const char* kUsage = R"(usage: exabot_sim_robot [--udp PORT | --pty] [options]

A simulated ExaBot firmware: per motor the thesis PID (Kp 8, Ki 4, Kd 400) on a DC-motor model
every 8.1 ms, true pose with optional odometry errors, telemetry at 10 Hz, IR/sonar/bumpers
against an obstacle map. Speaks robot_io/PROTOCOL.md.

transport (one of):
  --udp PORT               listen on UDP PORT (default 7654; 0 = ephemeral, printed on stdout)
  --bind ADDR              UDP bind address (default 0.0.0.0)
  --pty                    open a pseudo-terminal pair; prints "pty: /dev/pts/N" on stdout
                           (framed RS232 variant: sync 0xA5, length, payload, CRC-16)
simulation:
  --world FILE             obstacle map YAML (obstacles: [{type: circle|segment, ...}])
  --start X Y THETA        initial true pose, m m rad (default 0 0 0)
  --right-wheel-scale S    true/nominal right wheel diameter, 0.5..1.5 (default 1)
  --left-wheel-scale S     true/nominal left wheel diameter, 0.5..1.5 (default 1)
  --track-width-scale S    true/nominal track width, 0.5..1.5 (default 1)
  --slip SIGMA             relative random slip per PID period and wheel, 0..0.5 (default 0)
  --seed N                 random seed (default 1)
  --track-width M          nominal track width, m (default 0.18)
  --telemetry-hz HZ        telemetry rate, 1..33 (default 10)
wire choices (must match the host, see PROTOCOL.md):
  --negative-encoding E    twos | ones (default twos)
  --encoder-meaning M      delta | counter (default delta)
  --right-sign S           +1 | -1 (default +1)
  --left-sign S            +1 | -1 (default -1)
running:
  --time-scale X           simulated seconds per wall second, 0.1..100 (default 1)
  --duration S             stop after S simulated seconds (default 0 = until SIGINT/SIGTERM)
  --print-truth            print "truth T X Y THETA DIST" on stdout with every telemetry packet
  --json FILE              write a summary (final true pose, counters) as JSON, atomically
  --pid-step-test          print the PID step responses 0 -> 5..30 (thesis Fig. 3.10) as JSON, exit
  --help                   this text
)";

struct Options {
  bool pty = false;
  int udp_port = 7654;
  std::string bind = "0.0.0.0";
  std::string world;
  double time_scale = 1.0;
  double duration_s = 0.0;
  bool print_truth = false;
  std::string json;
  bool pid_test = false;
  EmulatorConfig emulator;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double to_double(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0) throw UsageError(flag + ": '" + text + "' is not a number");
  return v;
}

int to_int(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0) throw UsageError(flag + ": '" + text + "' is not an integer");
  return static_cast<int>(v);
}

Options parse(int argc, char** argv) {
  Options o;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](int k = 0) -> std::string {
      if (i + 1 + static_cast<std::size_t>(k) >= args.size()) throw UsageError(a + ": missing value");
      return args[i + 1 + static_cast<std::size_t>(k)];
    };
    auto& e = o.emulator;
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else if (a == "--udp") {
      o.udp_port = to_int(a, value());
      ++i;
      if (o.udp_port < 0 || o.udp_port > 65535) throw UsageError("--udp: port outside 0..65535");
    } else if (a == "--bind") {
      o.bind = value();
      ++i;
    } else if (a == "--pty") {
      o.pty = true;
    } else if (a == "--world") {
      o.world = value();
      ++i;
    } else if (a == "--start") {
      e.start_x_m = to_double(a, value(0));
      e.start_y_m = to_double(a, value(1));
      e.start_theta_rad = to_double(a, value(2));
      i += 3;
    } else if (a == "--right-wheel-scale") {
      e.errors.right_wheel_scale = to_double(a, value());
      ++i;
    } else if (a == "--left-wheel-scale") {
      e.errors.left_wheel_scale = to_double(a, value());
      ++i;
    } else if (a == "--track-width-scale") {
      e.errors.track_width_scale = to_double(a, value());
      ++i;
    } else if (a == "--slip") {
      e.errors.slip_stddev = to_double(a, value());
      ++i;
    } else if (a == "--seed") {
      e.errors.seed = static_cast<std::uint64_t>(to_int(a, value()));
      ++i;
    } else if (a == "--track-width") {
      e.drive.track_width_m = to_double(a, value());
      ++i;
    } else if (a == "--telemetry-hz") {
      const double hz = to_double(a, value());
      ++i;
      if (!(hz >= 1 && hz <= 33)) throw UsageError("--telemetry-hz: " + std::to_string(hz) + " outside 1..33");
      e.telemetry_period_s = 1.0 / hz;
    } else if (a == "--negative-encoding") {
      const std::string v = value();
      ++i;
      if (v == "twos") e.drive.negative_speed_encoding = NegativeSpeedEncoding::twos_complement;
      else if (v == "ones") e.drive.negative_speed_encoding = NegativeSpeedEncoding::ones_complement;
      else throw UsageError("--negative-encoding: '" + v + "' is not twos or ones");
    } else if (a == "--encoder-meaning") {
      const std::string v = value();
      ++i;
      if (v == "delta") e.drive.encoder_meaning = EncoderMeaning::delta_since_last_packet;
      else if (v == "counter") e.drive.encoder_meaning = EncoderMeaning::wrapping_counter;
      else throw UsageError("--encoder-meaning: '" + v + "' is not delta or counter");
    } else if (a == "--right-sign") {
      e.drive.right_wheel_sign = to_int(a, value());
      ++i;
    } else if (a == "--left-sign") {
      e.drive.left_wheel_sign = to_int(a, value());
      ++i;
    } else if (a == "--time-scale") {
      o.time_scale = to_double(a, value());
      ++i;
      if (!(o.time_scale >= 0.1 && o.time_scale <= 100)) throw UsageError("--time-scale: outside 0.1..100");
    } else if (a == "--duration") {
      o.duration_s = to_double(a, value());
      ++i;
      if (!(o.duration_s >= 0)) throw UsageError("--duration: must be >= 0");
    } else if (a == "--print-truth") {
      o.print_truth = true;
    } else if (a == "--json") {
      o.json = value();
      ++i;
    } else if (a == "--pid-step-test") {
      o.pid_test = true;
    } else {
      throw UsageError("unknown argument '" + a + "' (see --help)");
    }
  }
  return o;
}


std::string pid_report(const MotorConfig& motor, double period_s) {
  std::ostringstream s;
  bool all = true;
  s << "{\n  \"kp\": " << motor.kp << ", \"ki\": " << motor.ki << ", \"kd\": " << motor.kd
    << ", \"pid_period_s\": " << period_s << ",\n  \"steps\": [";
  bool first = true;
  for (int sp = 5; sp <= 30; sp += 5) {
    const int k = settling_periods(motor, 0, sp);
    all = all && k >= 0 && k < 100;
    s << (first ? "\n" : ",\n") << "    {\"from\": 0, \"to\": " << sp << ", \"settling_periods\": " << k
      << ", \"settling_s\": " << (k >= 0 ? k * period_s : -1.0) << "}";
    first = false;
  }
  s << "\n  ],\n  \"all_under_100\": " << (all ? "true" : "false") << "\n}\n";
  return s.str();
}

std::string summary_json(const FirmwareEmulator& emu) {
  const TruePose& p = emu.true_pose();
  std::ostringstream s;
  s << "{\"sim_time_s\": " << p.time_s << ", \"x_m\": " << p.x_m << ", \"y_m\": " << p.y_m
    << ", \"theta_rad\": " << p.theta_rad << ", \"distance_m\": " << p.distance_m
    << ", \"commands_ok\": " << emu.command_counters()[DecodeStatus::ok]
    << ", \"commands_rejected\": " << emu.command_counters().rejected() << "}\n";
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Options o = parse(argc, argv);
    if (!o.world.empty()) o.emulator.world = load_world_yaml(o.world);
    if (o.pid_test) {
      o.emulator.validate();
      std::cout << pid_report(o.emulator.motor, o.emulator.drive.pid_period_s);
      return 0;
    }
    FirmwareEmulator emu(o.emulator);
    if (o.print_truth) {
      emu.set_ground_truth_hook([](const TruePose& p) {
        std::printf("truth %.4f %.5f %.5f %.5f %.5f\n", p.time_s, p.x_m, p.y_m, p.theta_rad, p.distance_m);
        std::fflush(stdout);
      });
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    double ran_s = 0;
    if (o.pty) {
      int master = -1, slave = -1;
      char name[256] = {};
      if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) {
        throw std::runtime_error(std::string("--pty: openpty failed: ") + std::strerror(errno));
      }
      StreamFirmwarePort port(SerialPort::adopt(master));
      std::cout << "pty: " << name << std::endl;
      std::cerr << "exabot_sim_robot: RS232 (framed) on " << name << "\n";
      ran_s = run_firmware(emu, port, g_stop, o.time_scale, o.duration_s);
      ::close(slave);
      const auto& c = port.deframer().counters();
      std::cerr << "exabot_sim_robot: frames ok " << c[DecodeStatus::ok] << ", bad_crc " << c[DecodeStatus::bad_crc]
                << ", bad_sync " << c[DecodeStatus::bad_sync] << "\n";
    } else {
      UdpFirmwarePort port(o.bind, o.udp_port);
      std::cout << "udp: " << o.bind << ":" << port.port() << std::endl;
      std::cerr << "exabot_sim_robot: UDP on " << o.bind << ":" << port.port() << "\n";
      ran_s = run_firmware(emu, port, g_stop, o.time_scale, o.duration_s);
    }
    std::cerr << "exabot_sim_robot: stopped after " << ran_s << " s simulated\n";
    std::cout << summary_json(emu);
    if (!o.json.empty()) exabot::write_file_atomically(o.json, summary_json(emu));
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "exabot_sim_robot: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "exabot_sim_robot: " << e.what() << "\n";
    return 1;
  }
}
