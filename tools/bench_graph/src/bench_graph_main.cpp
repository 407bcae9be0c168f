// exabot_bench_graph: latency through the whole component graph, from a camera frame's stamp to
// the UDP datagram robot_io sends for it (README.md beside this file: the method, the numbers).
// One exabot::Executor in this process runs image_source, the primitive under test, cmd_mux,
// robot_io and GraphProbe; LoopbackRobot plays the robot on a loopback UDP socket.
// Results on stdout (a table) and in --json FILE; progress on stderr.
#include <sys/resource.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "exabot/bench_graph/loopback_robot.hpp"
#include "exabot/bench_graph/matching.hpp"
#include "exabot/cli/cli.hpp"
#include "exabot/executor/executor.hpp"
#include "frame_sets.hpp"
#include "graph_probe.hpp"

namespace fs = std::filesystem;
namespace cli = exabot::cli;
using namespace exabot;
using namespace exabot::bench_graph;

namespace {

const char* kDescription = R"(Latency through the whole component graph, in this one process:
  image_source -> PRIMITIVE -> cmd_mux -> robot_io -> UDP datagram to the robot.
The primitive (path_follower or landmark_navigator) is made active on /mission/active_primitive.
The tool plays the robot on loopback (telemetry as the firmware sends it; the robot stands
still) and times every frame from its header stamp (set by image_source when it publishes) to
the arrival of the first datagram that carries that frame's command. Consecutive frames are
made to command different wheel speeds (path_follower: real frames and their mirror images;
landmark_navigator: a map taught here and its first frame shifted sideways), which is how a
datagram, which has no stamp, is matched to its frame. Compositions:
tools/bench_graph/bench_graph_<primitive>.yaml.)";

const char* kFooter = R"(Results: p50_ms, p90_ms, p99_ms, max_ms of the matched frames; frames (published after the
warm-up), processed (the primitive made a command of them), matched, dropped (never processed),
unchanged (same packet as the frame before: invisible on the wire), superseded, unmatched; the
stages (frame -> primitive cmd_vel -> cmd_mux /cmd_vel -> datagram), the primitive's own time,
CPU seconds per second of this process, the machine.
Examples:
  exabot_bench_graph --primitive path_follower --json pf.json
  exabot_bench_graph --primitive landmark_navigator --set robot_io.command_rate_hz=20
Exit status: 0 ok, 1 a set-up failed, nothing was matched or --json could not be written, 2 bad usage.)";

struct Options {
  std::string primitive;
  double rate_hz = 30.0;
  int frames = 300;
  int warmup_frames = 30;
  double telemetry_hz = 10.0;
  int threads = 0;  // 0: the composition's
  std::vector<std::string> sets;
  std::string images;
  std::string json;
  std::string keep_dir;
  std::uint32_t domain = 0;
  bool domain_given = false;
};

void add_flags(cli::App& app, Options& o) {
  auto& r = app.root();
  cli::add_choice(r, "--primitive", o.primitive, "NAME", "the primitive under test: path_follower or landmark_navigator",
                  {"path_follower", "landmark_navigator"})
      ->required();
  cli::add_rate_flag(r, o.rate_hz, "camera frames per second, 1..240 (default 30)")->check(cli::in_range(1.0, 240.0));
  cli::add_number(r, "--frames", o.frames, "N", "frames measured after the warm-up, 1..1000000 (default 300)")
      ->check(cli::in_range(1, 1000000));
  cli::add_number(r, "--warmup-frames", o.warmup_frames, "N",
                  "frames published first and left out of the numbers (default 30: start-up, first telemetry, "
                  "the navigator's turn to the azimuth)")
      ->check(cli::in_range(0, 100000));
  cli::add_number(r, "--telemetry-hz", o.telemetry_hz, "HZ",
                  "telemetry packets per second the robot sends, 1..100 (default 10, the ExaBot's; every packet "
                  "is one /odom, which the landmark navigator waits for)")
      ->check(cli::in_range(1.0, 100.0));
  cli::add_threads_flag(r, o.threads, "executor threads, 1..64 (default: the composition's, 3)")->check(cli::in_range(1, 64));
  cli::add_set_flag(r, o.sets,
                    "override a composition parameter, COMPONENT.PARAM=VALUE as exabot_executor --set "
                    "(repeatable; e.g. robot_io.command_rate_hz=20)");
  r.add_option("--images", o.images,
               "input images (default: ../shared/data/camvid_val/images for path_follower, "
               "../shared/data/season_pair/season_00 for landmark_navigator)")
      ->type_name("DIR");
  cli::add_json_flag(r, o.json, "also write the results as JSON (atomically)");
  cli::add_domain_flag(r, o.domain, "DDS domain (default: $ROS_DOMAIN_ID, else 60 + pid % 40)");
  r.add_option("--keep", o.keep_dir,
               "keep the frames played, the map, and the per-frame and per-datagram records (frames.csv, "
               "datagrams.csv) in DIR (default: a temporary folder, removed)")
      ->type_name("DIR");
  app.footer(kFooter);
}

// ---- composition access ----------------------------------------------------------------------

YAML::Node& params_of(CompositionSpec& spec, const std::string& component) {
  for (auto& c : spec.components) {
    if (c.name == component) return c.parameters;
  }
  throw std::runtime_error(spec.source + ": no component '" + component + "'");
}

std::string text_of(const YAML::Node& n) {
  if (!n.IsSequence()) return n.Scalar();
  std::string t = "[";
  for (std::size_t i = 0; i < n.size(); ++i) t += (i ? ", " : "") + n[i].Scalar();
  return t + "]";
}

// The configuration a component builds from its parameters, for the keys of `table` the
// composition sets (the rest keep the defaults), validated by the table.
template <class Config>
Config config_from(const YAML::Node& params, const config::ParamTable<Config>& table, const std::string& component) {
  Config c{};
  try {
    for (const auto& e : table.entries()) {
      if (const YAML::Node v = params[e.key]; v) table.set_text(c, e.key, text_of(v));
    }
    table.validate(c);
  } catch (const config::ConfigError& e) {
    throw std::runtime_error("component '" + component + "': parameter '" + e.field() + "': " + e.reason());
  }
  return c;
}

double double_param(const YAML::Node& params, const std::string& key, double fallback) {
  const YAML::Node v = params[key];
  return v ? v.as<double>() : fallback;
}

std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string t(buf, r.ptr);
  if (t.find_first_of(".e") == std::string::npos) t += ".0";  // a double parameter, not an int
  return t;
}

// ---- machine and CPU -------------------------------------------------------------------------

cli::OrderedJson machine_json(double load_at_start) {
  cli::OrderedJson j;
  utsname u{};
  if (uname(&u) == 0) {
    j["kernel"] = std::string(u.sysname) + " " + u.release + " " + u.machine;
    j["host"] = u.nodename;
  }
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      j["cpu_model"] = line.substr(line.find(':') + 2);
      break;
    }
  }
  j["cores"] = std::thread::hardware_concurrency();
  j["load_average_1min_at_start"] = load_at_start;
  return j;
}

struct CpuSample {
  double user_s = 0, sys_s = 0;
  std::chrono::steady_clock::time_point wall;
};
CpuSample cpu_now() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  CpuSample s;
  s.user_s = static_cast<double>(r.ru_utime.tv_sec) + 1e-6 * static_cast<double>(r.ru_utime.tv_usec);
  s.sys_s = static_cast<double>(r.ru_stime.tv_sec) + 1e-6 * static_cast<double>(r.ru_stime.tv_usec);
  s.wall = std::chrono::steady_clock::now();
  return s;
}

// ---- the analysis ----------------------------------------------------------------------------

// One frame the primitive processed, with what the probe saw of it on the way.
struct FrameRecord {
  std::int64_t stamp_ns = 0;
  bool measured = false;             // after the warm-up, among the --frames measured ones
  std::int64_t primitive_cmd_ns = 0;  // the primitive's cmd_vel for it (probe receipt), 0 = none
  std::int64_t mux_cmd_ns = 0;        // cmd_mux's /cmd_vel with the same command, 0 = none seen
  std::int64_t odom_ns = 0;           // receipt of the first /odom stamped at or after the frame, 0 = none
  double linear_mps = 0, angular_radps = 0;
  double processing_ms = 0;
  FrameMatch match;
};

struct Analysis {
  std::size_t frames = 0, processed = 0, dropped = 0;
  std::map<Outcome, std::size_t> outcomes;
  std::vector<FrameRecord> records;  // every processed frame, warm-up included
  std::vector<double> latency_ms, to_primitive_ms, primitive_to_mux_ms, mux_to_datagram_ms, processing_ms;
  std::vector<double> to_odom_ms, odom_to_primitive_ms;  // landmark_navigator: the wait for odometry, the rest
  std::size_t within_period = 0;
};

Analysis analyse(const std::vector<ProbeEvent>& events, const std::vector<Datagram>& datagrams,
                 const robot_io::DriveConfig& drive, std::size_t warmup, std::size_t measured, double period_ms) {
  Analysis a;
  std::set<std::int64_t> measured_stamps;
  std::size_t frame_index = 0;
  for (const ProbeEvent& e : events) {
    if (e.kind != EventKind::kFrame) continue;
    if (frame_index >= warmup && frame_index < warmup + measured) measured_stamps.insert(e.stamp_ns);
    ++frame_index;
  }
  a.frames = measured_stamps.size();
  std::vector<const ProbeEvent*> odoms;  // in arrival order; stamps increase
  for (const ProbeEvent& e : events) {
    if (e.kind == EventKind::kOdom) odoms.push_back(&e);
  }
  // Each result follows its frame's primitive cmd_vel on the probe's strand (the primitive
  // publishes cmd_vel, then the result). cmd_mux's /cmd_vel with that command comes after the
  // primitive's previous cmd_vel: it may reach the probe before the primitive's own copy, since
  // cmd_mux runs on another thread as soon as the command is delivered to it.
  std::optional<std::size_t> last_cmd, previous_cmd;
  std::set<std::int64_t> processed_stamps;
  for (std::size_t k = 0; k < events.size(); ++k) {
    const ProbeEvent& e = events[k];
    if (e.kind == EventKind::kPrimitiveCmd) {
      previous_cmd = last_cmd;
      last_cmd = k;
    }
    if (e.kind != EventKind::kResult || !last_cmd || !processed_stamps.insert(e.stamp_ns).second) continue;
    const ProbeEvent& cmd = events[*last_cmd];
    FrameRecord r;
    r.stamp_ns = e.stamp_ns;
    r.measured = measured_stamps.count(e.stamp_ns) > 0;
    r.primitive_cmd_ns = cmd.receipt_ns;
    r.linear_mps = cmd.linear_mps;
    r.angular_radps = cmd.angular_radps;
    r.processing_ms = e.processing_ms;
    for (std::size_t m = previous_cmd ? *previous_cmd + 1 : 0; m < events.size(); ++m) {
      const ProbeEvent& x = events[m];
      if (x.kind == EventKind::kMuxCmd && x.linear_mps == cmd.linear_mps && x.angular_radps == cmd.angular_radps) {
        r.mux_cmd_ns = x.receipt_ns;
        break;
      }
    }
    for (const ProbeEvent* odom : odoms) {
      if (odom->stamp_ns >= r.stamp_ns) {
        r.odom_ns = odom->receipt_ns;
        break;
      }
    }
    a.records.push_back(r);
  }
  std::vector<ProcessedFrame> frames;
  for (const FrameRecord& r : a.records) {
    frames.push_back(ProcessedFrame{r.stamp_ns, expected_packet(r.linear_mps, r.angular_radps, drive), r.mux_cmd_ns});
  }
  const std::vector<FrameMatch> matches = match_frames(frames, datagrams);
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    FrameRecord& r = a.records[i];
    r.match = matches[i];
    if (!r.measured) continue;
    ++a.processed;
    ++a.outcomes[r.match.outcome];
    a.processing_ms.push_back(r.processing_ms);
    if (r.match.outcome != Outcome::kMatched) continue;
    a.latency_ms.push_back(r.match.latency_ms);
    if (r.match.latency_ms <= period_ms) ++a.within_period;
    const auto ms = [](std::int64_t from, std::int64_t to) { return static_cast<double>(to - from) * 1e-6; };
    a.to_primitive_ms.push_back(ms(r.stamp_ns, r.primitive_cmd_ns));
    if (r.odom_ns != 0) {
      a.to_odom_ms.push_back(ms(r.stamp_ns, r.odom_ns));
      a.odom_to_primitive_ms.push_back(ms(r.odom_ns, r.primitive_cmd_ns));
    }
    if (r.mux_cmd_ns != 0) {
      a.primitive_to_mux_ms.push_back(ms(r.primitive_cmd_ns, r.mux_cmd_ns));
      a.mux_to_datagram_ms.push_back(ms(r.mux_cmd_ns, r.match.datagram_ns));
    }
  }
  a.dropped = a.frames - std::min(a.frames, a.processed);
  return a;
}

cli::OrderedJson stats_json(const std::vector<double>& values) {
  const Percentiles p = percentiles(values);
  return {{"count", p.count}, {"p50_ms", p.p50}, {"p90_ms", p.p90}, {"p99_ms", p.p99}, {"max_ms", p.max},
          {"mean_ms", p.mean}};
}

void write_records(const fs::path& dir, const Analysis& a, const std::vector<Datagram>& datagrams) {
  std::ofstream f(dir / "frames.csv");
  f << "stamp_ns,measured,linear_mps,angular_radps,processing_ms,odom_ns,primitive_cmd_ns,mux_cmd_ns,outcome,"
       "datagram_ns,latency_ms\n";
  for (const FrameRecord& r : a.records) {
    f << r.stamp_ns << ',' << r.measured << ',' << r.linear_mps << ',' << r.angular_radps << ',' << r.processing_ms
      << ',' << r.odom_ns << ',' << r.primitive_cmd_ns << ',' << r.mux_cmd_ns << ',' << to_string(r.match.outcome) << ','
      << r.match.datagram_ns << ',' << r.match.latency_ms << '\n';
  }
  std::ofstream d(dir / "datagrams.csv");
  d << "arrival_ns,b0,b1,b2,b3\n";
  for (const Datagram& g : datagrams) {
    d << g.arrival_ns << ',' << int(g.bytes[0]) << ',' << int(g.bytes[1]) << ',' << int(g.bytes[2]) << ','
      << int(g.bytes[3]) << '\n';
  }
  if (!f || !d) throw std::runtime_error("cannot write the records in " + dir.string());
}

// ---- the run ---------------------------------------------------------------------------------

int run(Options& o) {
  if (!o.domain_given) {
    const char* env = std::getenv("ROS_DOMAIN_ID");
    if (env != nullptr && *env != '\0') {
      const auto d = cli::parse_number<std::uint32_t>(env);
      if (!d || *d > 232) throw cli::UsageError(std::string("ROS_DOMAIN_ID: '") + env + "' is not a domain 0..232");
      o.domain = *d;
    } else {
      o.domain = 60 + static_cast<std::uint32_t>(getpid() % 40);
    }
  }
  setenv("ROS_DOMAIN_ID", std::to_string(o.domain).c_str(), 1);  // overrides the composition's
  if (!std::getenv("EXABOT_LOG_LEVEL")) Logger::set_level(LogLevel::Warn);
  double load_at_start = -1.0;
  std::ifstream("/proc/loadavg") >> load_at_start;

  const fs::path composition =
      fs::path(EXABOT_SOURCE_DIR) / "tools/bench_graph" / ("bench_graph_" + o.primitive + ".yaml");
  CompositionSpec spec = load_composition_file(composition.string());
  try {
    apply_set_override(spec, "image_source.rate_hz=" + number_text(o.rate_hz));
    for (const std::string& s : o.sets) apply_set_override(spec, s);
  } catch (const std::exception& e) {
    throw cli::UsageError(e.what());  // names the --set text
  }
  if (o.threads > 0) spec.options.threads = o.threads;

  std::error_code ec;
  const fs::path dir = o.keep_dir.empty()
                           ? fs::temp_directory_path() / ("exabot_bench_graph_" + std::to_string(getpid()))
                           : fs::path(o.keep_dir);
  fs::remove_all(dir / "frames", ec);
  fs::create_directories(dir / "frames", ec);
  if (ec) throw std::runtime_error("cannot create folder '" + (dir / "frames").string() + "': " + ec.message());
  // The temporary folder goes however the run ends; a --keep folder stays.
  struct RemoveTemporary {
    fs::path dir;
    ~RemoveTemporary() {
      std::error_code ignored;
      if (!dir.empty()) fs::remove_all(dir, ignored);
    }
  } remove_temporary{o.keep_dir.empty() ? dir : fs::path()};

  const robot_io::DriveConfig drive = config_from(params_of(spec, "robot_io"), robot_io::drive_table(), "robot_io");
  const double command_rate_hz = double_param(params_of(spec, "robot_io"), "command_rate_hz", 20.0);
  FrameSet set;
  std::cerr << "exabot_bench_graph: preparing the frames ...\n";
  if (o.primitive == "path_follower") {
    const YAML::Node& p = params_of(spec, "path_follower");
    const auto pc = config_from(p, path_follower::path_follower_table(), "path_follower");
    const fs::path images = o.images.empty() ? fs::path(EXABOT_SHARED_DIR) / "data/camvid_val/images" : fs::path(o.images);
    // 320x240: the thesis' resolution and params/path_follower.yaml's.
    set = make_path_frames(images, pc, double_param(p, "max_linear_m_s", 0.3), double_param(p, "max_angular_rad_s", 0.8),
                           drive, 320, 240, 40, dir / "frames");
  } else {
    const auto fic = config_from(params_of(spec, "landmark_navigator"), landmark_shell::frame_input_table(),
                                 "landmark_navigator");
    const fs::path images =
        o.images.empty() ? fs::path(EXABOT_SHARED_DIR) / "data/season_pair/season_00" : fs::path(o.images);
    fs::remove_all(dir / "map", ec);
    set = make_landmark_frames(images, fic, 8, 40, dir / "map", dir / "frames");
    apply_set_override(spec, "landmark_navigator.map_path=" + (dir / "map").string());
  }
  std::cerr << "exabot_bench_graph: " << set.description << "\n";
  apply_set_override(spec, "image_source.path=" + (dir / "frames").string());

  // Nothing outside this process may match the graph's topics: on a shared machine another
  // composition on the same domain (a simulator publishing /odom, /camera/image_raw) would feed
  // the components under test. The participant is a discovery-server client of a port that
  // this process holds and never answers, so it discovers no one (delivery between the
  // components is in-process and needs no discovery).
  const robot_io::UdpSocket silent_discovery("127.0.0.1", 0);
  spec.options.discovery_server = "127.0.0.1:" + std::to_string(silent_discovery.local_port());
  LoopbackRobot robot(o.telemetry_hz);
  apply_set_override(spec, "robot_io.robot_address=127.0.0.1");
  apply_set_override(spec, "robot_io.robot_port=" + std::to_string(robot.port()));
  const int threads = spec.options.threads;
  const std::size_t warmup = static_cast<std::size_t>(o.warmup_frames);
  const std::size_t measured = static_cast<std::size_t>(o.frames);
  std::cerr << "exabot_bench_graph: " << o.primitive << ", " << warmup << " + " << measured << " frames at " << o.rate_hz
            << " Hz, robot_io commands at " << command_rate_hz << " Hz, telemetry " << o.telemetry_hz << " Hz, "
            << threads << " executor threads, domain " << o.domain << " ...\n";

  CpuSample cpu0, cpu1;
  bool finished = false;
  robot.start();
  {
    Executor ex(std::move(spec));
    ex.load();
    auto* probe = dynamic_cast<GraphProbe*>(ex.component("probe"));
    if (probe == nullptr) throw std::runtime_error(composition.string() + ": no GraphProbe named 'probe'");
    Executor::install_signal_handlers();
    ex.start();
    // Ends the run once the measured frames are published, plus time for their commands to
    // reach the wire; samples the CPU time over the measured frames.
    std::atomic<bool> stop_watch{false};
    std::thread watcher([&] {
      const auto deadline = std::chrono::steady_clock::now() +
                            std::chrono::duration<double>(static_cast<double>(warmup + measured) / o.rate_hz + 30.0);
      bool started = false;
      while (!stop_watch && std::chrono::steady_clock::now() < deadline) {
        const std::size_t seen = probe->frames_seen();
        if (!started && seen >= warmup) {
          cpu0 = cpu_now();
          started = true;
        }
        if (started && seen >= warmup + measured) {
          cpu1 = cpu_now();
          finished = true;
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      if (!stop_watch) {
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        ex.request_shutdown(finished ? "measured frames done" : "timed out", finished ? 0 : 1);
      }
    });
    ex.spin();
    stop_watch = true;
    watcher.join();
    // shutdown() destroys the components: take the probe's records first.
    const std::vector<ProbeEvent> events = probe->events();
    const std::size_t frames_seen = probe->frames_seen();
    ex.shutdown();
    robot.stop();
    if (!finished) {
      throw std::runtime_error("only " + std::to_string(frames_seen) + " of " + std::to_string(warmup + measured) +
                               " frames were published in time");
    }
    const std::vector<Datagram> datagrams = robot.motor_commands();
    const double period_ms = 1000.0 / o.rate_hz;
    const Analysis a = analyse(events, datagrams, drive, warmup, measured, period_ms);
    if (!o.keep_dir.empty()) write_records(dir, a, datagrams);

    const double wall_s = std::chrono::duration<double>(cpu1.wall - cpu0.wall).count();
    const Percentiles lat = percentiles(a.latency_ms);
    const auto count = [&](Outcome k) { return a.outcomes.count(k) ? a.outcomes.at(k) : std::size_t{0}; };
    cli::OrderedJson j;
    j["benchmark"] = "exabot_bench_graph";
    j["primitive"] = o.primitive;
    j["rate_hz"] = o.rate_hz;
    j["frame_period_ms"] = period_ms;
    j["command_rate_hz"] = command_rate_hz;
    j["telemetry_hz"] = o.telemetry_hz;
    j["executor_threads"] = threads;
    j["frame_size"] = std::to_string(set.width) + "x" + std::to_string(set.height);
    j["frame_set"] = set.description;
    j["composition"] = composition.string();
    j["set"] = o.sets;
    j["frames"] = a.frames;
    j["processed"] = a.processed;
    j["matched"] = count(Outcome::kMatched);
    j["dropped"] = a.dropped;
    j["unchanged"] = count(Outcome::kUnchanged);
    j["superseded"] = count(Outcome::kSuperseded);
    j["unmatched"] = count(Outcome::kUnmatched);
    j["p50_ms"] = lat.p50;
    j["p90_ms"] = lat.p90;
    j["p99_ms"] = lat.p99;
    j["max_ms"] = lat.max;
    j["mean_ms"] = lat.mean;
    j["within_frame_period"] = lat.count ? static_cast<double>(a.within_period) / static_cast<double>(lat.count) : 0.0;
    // Each stage over the matched frames; the landmark navigator's first one in two parts: the
    // wait for the /odom covering the frame's stamp, then queueing and processing.
    cli::OrderedJson stages;
    stages["frame_to_primitive_cmd"] = stats_json(a.to_primitive_ms);
    if (o.primitive == "landmark_navigator") {
      stages["frame_to_odometry"] = stats_json(a.to_odom_ms);
      stages["odometry_to_primitive_cmd"] = stats_json(a.odom_to_primitive_ms);
    }
    stages["primitive_cmd_to_mux_cmd"] = stats_json(a.primitive_to_mux_ms);
    stages["mux_cmd_to_datagram"] = stats_json(a.mux_to_datagram_ms);
    stages["primitive_processing"] = stats_json(a.processing_ms);
    j["stages"] = stages;
    j["cpu"] = {{"user_s_per_s", wall_s > 0 ? (cpu1.user_s - cpu0.user_s) / wall_s : 0.0},
                {"sys_s_per_s", wall_s > 0 ? (cpu1.sys_s - cpu0.sys_s) / wall_s : 0.0},
                {"total_s_per_s", wall_s > 0 ? (cpu1.user_s + cpu1.sys_s - cpu0.user_s - cpu0.sys_s) / wall_s : 0.0},
                {"wall_s", wall_s},
                {"what", "getrusage(RUSAGE_SELF) over the measured frames: every component, the probe and the "
                         "loopback robot"}};
    j["robot"] = {{"datagrams", robot.datagrams()}, {"motor_commands", datagrams.size()},
                  {"telemetry_sent", robot.telemetry_sent()}};
    j["machine"] = machine_json(load_at_start);

    std::printf("%-20s %6s %9s %7s %7s %8s %8s %8s %8s %8s\n", "primitive", "frames", "processed", "matched", "dropped",
                "p50_ms", "p90_ms", "p99_ms", "max_ms", "cpu/s");
    std::printf("%-20s %6zu %9zu %7zu %7zu %8.2f %8.2f %8.2f %8.2f %8.3f\n", o.primitive.c_str(), a.frames, a.processed,
                count(Outcome::kMatched), a.dropped, lat.p50, lat.p90, lat.p99, lat.max,
                j["cpu"]["total_s_per_s"].get<double>());
    const auto stage = [&](const char* name, const std::vector<double>& v) {
      const Percentiles p = percentiles(v);
      std::printf("  %-26s p50 %7.2f  p90 %7.2f  p99 %7.2f  max %7.2f ms\n", name, p.p50, p.p90, p.p99, p.max);
    };
    stage("frame -> primitive cmd_vel", a.to_primitive_ms);
    if (!a.to_odom_ms.empty()) {
      stage("  frame -> /odom covering it", a.to_odom_ms);
      stage("  /odom -> primitive cmd_vel", a.odom_to_primitive_ms);
    }
    stage("primitive -> cmd_mux", a.primitive_to_mux_ms);
    stage("cmd_mux -> datagram", a.mux_to_datagram_ms);
    stage("primitive processing", a.processing_ms);
    std::printf("  unchanged %zu, superseded %zu, unmatched %zu\n", count(Outcome::kUnchanged),
                count(Outcome::kSuperseded), count(Outcome::kUnmatched));
    int rc = 0;
    if (!o.json.empty()) {
      try {
        cli::write_json(o.json, j);
      } catch (const std::exception& e) {
        std::cerr << "exabot_bench_graph: " << e.what() << "\n";
        rc = 1;
      }
    }
    if (count(Outcome::kMatched) == 0) {
      std::cerr << "exabot_bench_graph: no frame was matched to a datagram\n";
      rc = 1;
    }
    return rc;
  }
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_bench_graph", kDescription);
  Options o;
  add_flags(app, o);
  return app.run(argc, argv, [&] {
    o.domain_given = app.root().count("--domain") > 0;
    return run(o);
  });
}
