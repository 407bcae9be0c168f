// exabot_sim_robot: a simulated ExaBot that speaks the real wire protocol, over UDP (like the
// PC104, answering the sender of the latest command) or over a pseudo-terminal (like the sensor
// PIC on RS232, with our framing). Results on stdout, progress and errors on stderr.
#include <pty.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <iostream>
#include <string>
#include <vector>

#include "exabot/robot_io/firmware_ports.hpp"
#include "exabot/cli/cli.hpp"

using namespace exabot::robot_io;
namespace cli = exabot::cli;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

const char* kDescription =
    "A simulated ExaBot firmware: per motor the thesis PID (Kp 8, Ki 4, Kd 400) on a DC-motor model\n"
    "every 8.1 ms, true pose with optional odometry errors, telemetry at 10 Hz, IR/sonar/bumpers\n"
    "against an obstacle map. Speaks robot_io/PROTOCOL.md. Transport: --udp PORT (default) or --pty.";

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
  std::vector<double> start;  // X Y THETA when given
  double telemetry_hz = 10.0;
  std::string negative_encoding = "twos", encoder_meaning = "delta";
  EmulatorConfig emulator;
};

// Every flag of the program, bound to `o`.
void add_flags(cli::App& app, Options& o) {
  auto& r = app.root();
  auto& e = o.emulator;
  auto* udp = cli::add_number(r, "--udp", o.udp_port, "PORT",
                              "listen on UDP PORT (default 7654; 0 = ephemeral, printed on stdout)")
                  ->check(cli::in_range(0, 65535));
  r.add_option("--bind", o.bind, "UDP bind address (default 0.0.0.0)")->type_name("ADDR");
  r.add_flag("--pty", o.pty,
             "open a pseudo-terminal pair; prints \"pty: /dev/pts/N\" on stdout (framed RS232 variant: sync 0xA5, "
             "length, payload, CRC-16)")
      ->excludes(udp);
  r.add_option("--world", o.world, "obstacle map YAML (obstacles: [{type: circle|segment, ...}])")->type_name("FILE");
  r.add_option("--start", o.start, "initial true pose X Y THETA, m m rad (default 0 0 0)")
      ->type_name("NUM")
      ->expected(3)
      ->check(cli::number_check<double>());
  cli::add_number(r, "--right-wheel-scale", e.errors.right_wheel_scale, "S",
                  "true/nominal right wheel diameter, 0.5..1.5 (default 1)");
  cli::add_number(r, "--left-wheel-scale", e.errors.left_wheel_scale, "S",
                  "true/nominal left wheel diameter, 0.5..1.5 (default 1)");
  cli::add_number(r, "--track-width-scale", e.errors.track_width_scale, "S",
                  "true/nominal track width, 0.5..1.5 (default 1)");
  cli::add_number(r, "--slip", e.errors.slip_stddev, "SIGMA",
                  "relative random slip per PID period and wheel, 0..0.5 (default 0)");
  cli::add_seed_flag(r, e.errors.seed, "random seed of the slip (default 1)");
  cli::add_number(r, "--track-width", e.drive.track_width_m, "M", "nominal track width, m (default 0.18)");
  cli::add_number(r, "--telemetry-hz", o.telemetry_hz, "HZ", "telemetry rate, 1..33 (default 10)")
      ->check(cli::in_range(1.0, 33.0));
  cli::add_choice(r, "--negative-encoding", o.negative_encoding, "E",
                  "wire choice (must match the host, see PROTOCOL.md): twos | ones (default twos)", {"twos", "ones"});
  cli::add_choice(r, "--encoder-meaning", o.encoder_meaning, "M", "delta | counter (default delta)",
                  {"delta", "counter"});
  cli::add_number(r, "--right-sign", e.drive.right_wheel_sign, "S", "+1 | -1 (default +1)");
  cli::add_number(r, "--left-sign", e.drive.left_wheel_sign, "S", "+1 | -1 (default -1)");
  cli::add_number(r, "--time-scale", o.time_scale, "X", "simulated seconds per wall second, 0.1..100 (default 1)")
      ->check(cli::in_range(0.1, 100.0));
  cli::add_duration_flag(r, o.duration_s, "stop after S simulated seconds (default 0 = until SIGINT/SIGTERM)");
  r.add_flag("--print-truth", o.print_truth,
             "print \"truth T X Y THETA DIST\" on stdout with every telemetry packet");
  cli::add_json_flag(r, o.json, "write a summary (final true pose, counters) as JSON, atomically");
  r.add_flag("--pid-step-test", o.pid_test,
             "print the PID step responses 0 -> 5..30 (thesis Fig. 3.10) as JSON, exit");
  app.footer(
      "Exit status: 0 ok, 1 failed (a configuration value the firmware model refuses, a world file, the\n"
      "transport), 2 bad usage (a flag, a value that is not a number or outside the flag's range).");
}

// Applies the flags that need translating into the emulator's configuration.
void finish(Options& o) {
  auto& e = o.emulator;
  if (o.start.size() == 3) {
    e.start_x_m = o.start[0];
    e.start_y_m = o.start[1];
    e.start_theta_rad = o.start[2];
  }
  e.telemetry_period_s = 1.0 / o.telemetry_hz;
  e.drive.negative_speed_encoding = o.negative_encoding == "ones" ? NegativeSpeedEncoding::ones_complement
                                                                  : NegativeSpeedEncoding::twos_complement;
  e.drive.encoder_meaning =
      o.encoder_meaning == "counter" ? EncoderMeaning::wrapping_counter : EncoderMeaning::delta_since_last_packet;
}

cli::OrderedJson pid_report(const MotorConfig& motor, double period_s) {
  cli::OrderedJson j;
  bool all = true;
  j["kp"] = motor.kp;
  j["ki"] = motor.ki;
  j["kd"] = motor.kd;
  j["pid_period_s"] = period_s;
  j["steps"] = cli::OrderedJson::array();
  for (int sp = 5; sp <= 30; sp += 5) {
    const int k = settling_periods(motor, 0, sp);
    all = all && k >= 0 && k < 100;
    j["steps"].push_back(
        {{"from", 0}, {"to", sp}, {"settling_periods", k}, {"settling_s", k >= 0 ? k * period_s : -1.0}});
  }
  j["all_under_100"] = all;
  return j;
}

cli::OrderedJson summary_json(const FirmwareEmulator& emu) {
  const TruePose& p = emu.true_pose();
  return {{"sim_time_s", p.time_s},
          {"x_m", p.x_m},
          {"y_m", p.y_m},
          {"theta_rad", p.theta_rad},
          {"distance_m", p.distance_m},
          {"commands_ok", emu.command_counters()[DecodeStatus::ok]},
          {"commands_rejected", emu.command_counters().rejected()}};
}

int run(Options& o) {
  finish(o);
  if (!o.world.empty()) o.emulator.world = load_world_yaml(o.world);
  if (o.pid_test) {
    o.emulator.validate();
    std::cout << cli::to_text(pid_report(o.emulator.motor, o.emulator.drive.pid_period_s));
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
  std::cout << cli::to_text(summary_json(emu));
  if (!o.json.empty()) cli::write_json(o.json, summary_json(emu));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_sim_robot", kDescription);
  Options o;
  add_flags(app, o);
  return app.run(argc, argv, [&] { return run(o); });
}
