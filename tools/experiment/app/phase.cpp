#include "phase.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <iostream>

namespace fs = std::filesystem;

namespace exabot::experiment::app {

// A loopback UDP port nobody uses now, from the kernel's ephemeral range (above the DDS ports
// of domains 0..100, which a pid-derived port could hit). Released before the simulator binds
// it: another process may take it before (a DDS participant's ephemeral socket did, once in a
// CI run), so run_phase retries on another one when retry_taken_port(true) was called.
int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok) throw std::runtime_error(std::string("no free loopback UDP port: ") + std::strerror(err));
  return ntohs(addr.sin_port);
}

namespace {
bool g_retry_taken_port = false;
// The simulator could not bind its port: another process holds it.
bool port_taken(const std::string& what) {
  return what.find("bind(") != std::string::npos && what.find(std::strerror(EADDRINUSE)) != std::string::npos;
}
}  // namespace

void retry_taken_port(bool on) { g_retry_taken_port = on; }

namespace {

ComponentSpec& component(CompositionSpec& spec, const std::string& name) {
  for (auto& c : spec.components) {
    if (c.name == name) return c;
  }
  throw ExperimentError(spec.source + ": no component '" + name + "'");
}

// The command-line overrides (their defaults are the compositions' values).
void apply_overrides(const Options& o, CompositionSpec& spec) {
  if (o.fps) set(spec, "simulator", "fps", number(*o.fps));
  if (!o.odometry_errors) {
    for (const char* k : {"right_wheel_scale", "left_wheel_scale", "track_width_scale"}) set(spec, "simulator", k, number(1.0));
    set(spec, "simulator", "slip_stddev", number(0.0));
  }
  if (o.speed_mps) {
    if (has_component(spec, "landmark_navigator")) set(spec, "landmark_navigator", "forward_speed_mps", number(*o.speed_mps));
    if (has_component(spec, "path_follower")) set(spec, "path_follower", "max_linear_m_s", number(*o.speed_mps));
    if (class_of(spec, "operator") == "exabot::experiment::TeachOperator" ||
        class_of(spec, "operator") == "exabot::experiment::HybridTeachOperator") {
      set(spec, "operator", "forward_speed_mps", number(*o.speed_mps));
    }
  }
  if (o.steering_gain_radps_per_px && has_component(spec, "landmark_navigator")) {
    set(spec, "landmark_navigator", "steering_gain_radps_per_px", number(*o.steering_gain_radps_per_px));
  }
  if (has_component(spec, "path_follower")) {
    if (o.path_max_angular_radps) set(spec, "path_follower", "max_angular_rad_s", number(*o.path_max_angular_radps));
    if (o.path_v_floor) {
      YAML::Node floor = get(spec, "path_follower", "model.classify_min_variance");
      if (!floor.IsSequence() || floor.size() != 3) {
        throw ExperimentError(spec.source + ": path_follower.model.classify_min_variance needs 3 values");
      }
      floor[2] = number(*o.path_v_floor);
    }
  }
}

// Every component parameter of the phase as it runs, in the composition's order.
PhaseRecord parameters_of(const CompositionSpec& spec, const std::string& name) {
  PhaseRecord r{name, {}};
  for (const auto& c : spec.components) {
    for (const auto& kv : c.parameters) {
      YAML::Emitter e;
      e.SetSeqFormat(YAML::Flow);
      e.SetMapFormat(YAML::Flow);
      e << kv.second;
      r.parameters.push_back({c.name, kv.first.as<std::string>(), e.c_str()});
    }
  }
  return r;
}

}  // namespace

YAML::Node number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return YAML::Node(std::string(buf, r.ptr));
}
YAML::Node integer(long long v) { return YAML::Node(std::to_string(v)); }
YAML::Node numbers(const std::vector<double>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double d : v) n.push_back(number(d));
  return n;
}

bool has_component(const CompositionSpec& spec, const std::string& name) {
  return std::any_of(spec.components.begin(), spec.components.end(), [&](const auto& c) { return c.name == name; });
}
void set(CompositionSpec& spec, const std::string& comp, const std::string& key, const YAML::Node& value) {
  component(spec, comp).parameters[key] = value;
}
void set(CompositionSpec& spec, const std::string& comp, const std::string& key, const std::string& value) {
  set(spec, comp, key, YAML::Node(value));
}
YAML::Node get(CompositionSpec& spec, const std::string& comp, const std::string& key) {
  return component(spec, comp).parameters[key];
}
double get_double(CompositionSpec& spec, const std::string& comp, const std::string& key) {
  const YAML::Node n = get(spec, comp, key);
  if (!n || !n.IsScalar()) throw ExperimentError(spec.source + ": " + comp + "." + key + " is not set");
  return n.as<double>();
}
const std::string& class_of(CompositionSpec& spec, const std::string& comp) { return component(spec, comp).class_name; }

CompositionSpec load_phase(const Options& o, const std::string& phase_file, const std::string& phase_name) {
  CompositionSpec spec = load_composition_file((fs::path(o.params_dir) / "robot.yaml").string());
  const CompositionSpec phase = load_composition_file((fs::path(o.params_dir) / phase_file).string());
  spec.components.insert(spec.components.end(), phase.components.begin(), phase.components.end());
  spec.source += " + " + phase.source;
  spec.options.name = "exabot_experiment_" + phase_name;
  spec.options.domain_id = static_cast<int>(o.domain);
  set(spec, "simulator", "port", integer(o.port));
  set(spec, "robot_io", "robot_port", integer(o.port));
  // The simulator waits at every robot_io tick: both must say the same period.
  if (std::abs(get_double(spec, "simulator", "lockstep_command_period_ms") * get_double(spec, "robot_io", "command_rate_hz") -
               1000.0) > 1e-9) {
    throw ExperimentError(spec.source + ": simulator.lockstep_command_period_ms must be 1000 / robot_io.command_rate_hz");
  }
  apply_overrides(o, spec);
  return spec;
}

cli::OrderedJson odometry_errors_json(CompositionSpec& spec) {
  return {{"right_wheel_scale", get_double(spec, "simulator", "right_wheel_scale")},
          {"left_wheel_scale", get_double(spec, "simulator", "left_wheel_scale")},
          {"track_width_scale", get_double(spec, "simulator", "track_width_scale")},
          {"slip_stddev_per_pid_period", get_double(spec, "simulator", "slip_stddev")},
          {"note", "true/nominal; robot_io and the navigators use the nominal geometry"}};
}

YAML::Node run_phase(CompositionSpec spec, const std::string& name, const fs::path& dir, Report& report) {
  const fs::path result = dir / (name + "_result.json");
  const fs::path stats = dir / (name + "_sim_stats.json");
  fs::remove(result);
  set(spec, "simulator", "stats_path", stats.string());
  set(spec, "operator", "result_path", result.string());
  set(spec, "operator", "truth_csv", (dir / (name + "_true.csv")).string());
  set(spec, "operator", "odom_csv", (dir / (name + "_odom.csv")).string());
  set(spec, "operator", "confidence_csv", (dir / (name + "_confidence.csv")).string());
  report.phase_records.push_back(parameters_of(spec, name));
  std::cerr << "exabot_experiment: phase '" << name << "' (" << spec.source << ", world "
            << get(spec, "simulator", "world").as<std::string>() << ", offset "
            << get_double(spec, "simulator", "start_offset_right_m") << " m right, "
            << get_double(spec, "simulator", "start_offset_yaw_deg") << " deg)\n";
  const auto t0 = std::chrono::steady_clock::now();
  int rc = 0;
  for (int attempt = 1;; ++attempt) {
    try {
      Executor ex(spec);
      ex.load();
      ex.start();
      rc = ex.spin();
      ex.shutdown();
      break;
    } catch (const std::exception& e) {
      if (!g_retry_taken_port || attempt == 3 || !port_taken(e.what())) throw;
      const int port = free_udp_port();
      std::cerr << "exabot_experiment: phase '" << name << "': " << e.what() << "; again on port " << port << "\n";
      set(spec, "simulator", "port", integer(port));
      set(spec, "robot_io", "robot_port", integer(port));
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!fs::exists(result)) throw ExperimentError("phase '" + name + "' ended (code " + std::to_string(rc) + ") without a result");
  YAML::Node r = YAML::LoadFile(result.string());
  if (rc != 0) throw ExperimentError("phase '" + name + "' failed: " + r["reason"].as<std::string>("?"));
  std::cerr << "exabot_experiment: phase '" << name << "' done in " << std::fixed << std::setprecision(1) << wall_s
            << " s wall, " << r["sim_time_s"].as<double>(0) << " s simulated\n";
  std::cerr.unsetf(std::ios::fixed);
  std::cerr << std::setprecision(6);
  report.phases[name] = {{"wall_s", wall_s}, {"result", read_json_file(result)}, {"simulator", read_json_file(stats)}};
  return r;
}

}  // namespace exabot::experiment::app
