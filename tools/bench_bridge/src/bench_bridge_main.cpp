// exabot_bench_bridge: what the Foxglove bridge costs and adds for camera frames (issue 14).
// A camera in this process (BenchCamera, typed publisher, 640x480 rgb8 at 30 Hz by default)
// publishes /bench/image; per scenario a fresh exabot_executor child runs the bridge
// (components/foxglove_bridge) and another one a plain DDS reader (bench_transport's
// FrameReceiver: the baseline); N websocketpp clients in this process subscribe to the raw
// channel or to its JPEG channel /bench/image/compressed. Measured over the same frames:
// latency header.stamp -> receive (client and baseline), frames a client missed, CPU of the
// bridge process (/proc/PID/stat utime + stime), the bridge's own drop report from its log.
// Results on stdout (a table) and in --json FILE; progress on stderr.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "bench_camera.hpp"
#include "exabot/bench_transport/latency_stats.hpp"
#include "exabot/cli/cli.hpp"
#include "exabot/executor/executor.hpp"
#include "exabot/testkit/child_process.hpp"
#include "ws_client.hpp"

namespace fs = std::filesystem;
namespace cli = exabot::cli;
using exabot::bench_bridge::BenchCamera;
using exabot::bench_bridge::WsClient;
using exabot::testing::ChildOptions;
using exabot::testing::ChildProcess;

namespace {

const char* kDescription = R"(Measures the Foxglove bridge with camera frames: a camera in this process publishes
/bench/image (rgb8, header.stamp = system time before publish); per scenario a fresh bridge runs in an
exabot_executor child, a plain DDS reader in another (the baseline), and N WebSocket clients here
subscribe to /bench/image (raw CDR) or /bench/image/compressed (JPEG by the bridge).
Latency = receive system time - header.stamp, over the same frames for clients and baseline.)";

const char* kFooter = R"(Per scenario: baseline p50/p99 ms, client p50/p99/max ms, added_p50_ms (client p50 - baseline p50),
missed (frames a client never got, over the measured window), bridge_cpu_percent (of one core),
bytes_per_message, the bridge's drop log lines.
Exit status: 0 ok, 1 a scenario failed (no bridge, a client got nothing) or --json could not be written,
2 bad usage.)";

const char* kTopic = "/bench/image";

struct Options {
  std::string json;
  double duration_s = 10.0;
  double rate_hz = 30.0;
  double warmup_s = 2.0;
  int width = 640, height = 480;
  std::vector<std::string> clients{"1", "3"};
  std::vector<std::string> channels{"raw", "compressed"};
  int jpeg_quality = 80;
  std::string image = EXABOT_SHARED_DIR "/data/season_pair/season_00/000000000.jpg";
  std::uint32_t domain = 0;
  bool domain_given = false;
  std::string keep_dir;
};

void add_flags(cli::App& app, Options& o) {
  auto& r = app.root();
  cli::add_json_flag(r, o.json, "also write the results as JSON (atomically)");
  cli::add_duration_flag(r, o.duration_s, "measured seconds per scenario, 1..3600 (default 10)")
      ->check(cli::in_range(1.0, 3600.0));
  cli::add_rate_flag(r, o.rate_hz, "camera frames per second, 0.1..240 (default 30)")->check(cli::in_range(0.1, 240.0));
  cli::add_number(r, "--warmup-s", o.warmup_s, "S",
                  "seconds after every client got its first frame before measuring (default 2)")
      ->check(cli::in_range(0.0, 60.0));
  cli::add_number(r, "--width", o.width, "PX", "frame width (default 640)")->check(cli::in_range(16, 8192));
  cli::add_number(r, "--height", o.height, "PX", "frame height (default 480)")->check(cli::in_range(16, 8192));
  cli::add_choice_list(r, "--clients", o.clients, "LIST", "comma-separated client counts, each 1..8 (default 1,3)",
                       {"1", "2", "3", "4", "5", "6", "7", "8"});
  cli::add_choice_list(r, "--channels", o.channels, "LIST",
                       "comma-separated subset of raw,compressed (default both)", {"raw", "compressed"});
  cli::add_number(r, "--jpeg-quality", o.jpeg_quality, "Q", "the bridge's jpeg_quality (default 80)")
      ->check(cli::in_range(1, 100));
  r.add_option("--image", o.image, "picture the camera shows, resized (default: the first season_pair frame of "
                                   "../shared; empty: a synthetic gradient)")
      ->type_name("FILE");
  cli::add_domain_flag(r, o.domain, "DDS domain (default: $ROS_DOMAIN_ID, else 60 + pid % 40)");
  r.add_option("--keep", o.keep_dir, "keep the compositions and logs in DIR (default: a temporary folder, removed)")
      ->type_name("DIR");
  app.footer(kFooter);
}

fs::path program_beside(const std::string& name) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path p = exe.parent_path() / name;
  if (ec || !fs::exists(p)) throw std::runtime_error(name + " not found beside this program (" + p.string() + ")");
  return p;
}

// utime + stime of a process, in seconds (/proc/PID/stat fields 14 and 15).
double process_cpu_s(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto paren = text.rfind(')');
  if (paren == std::string::npos) throw std::runtime_error("cannot read /proc/" + std::to_string(pid) + "/stat");
  std::istringstream fields(text.substr(paren + 2));
  std::string f;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stoull(f);
    if (i == 15) stime = std::stoull(f);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <class Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

struct Latency {
  std::size_t received = 0, missed = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0, mean_ms = 0;
};

// Latencies of the frames [first, last) in `by_seq` (seq -> latency ns).
Latency summarize(const std::vector<std::pair<uint64_t, int64_t>>& by_seq, uint64_t first, uint64_t last) {
  std::set<uint64_t> seen;
  std::vector<double> ms;
  for (const auto& [seq, ns] : by_seq) {
    if (seq < first || seq >= last || !seen.insert(seq).second) continue;
    ms.push_back(static_cast<double>(ns) * 1e-6);
  }
  Latency l;
  l.received = ms.size();
  l.missed = static_cast<std::size_t>(last - first) - ms.size();
  if (ms.empty()) return l;
  l.p50_ms = exabot::bench_transport::percentile(ms, 0.5);
  l.p99_ms = exabot::bench_transport::percentile(ms, 0.99);
  l.max_ms = *std::max_element(ms.begin(), ms.end());
  double sum = 0;
  for (double v : ms) sum += v;
  l.mean_ms = sum / static_cast<double>(ms.size());
  return l;
}

cli::OrderedJson to_json(const Latency& l) {
  return cli::OrderedJson{{"received", l.received}, {"missed", l.missed}, {"p50_ms", l.p50_ms},
                          {"p99_ms", l.p99_ms},     {"max_ms", l.max_ms}, {"mean_ms", l.mean_ms}};
}

struct Scenario {
  std::string channel;  // raw | compressed
  int clients = 1;
  std::string name() const { return channel + "_x" + std::to_string(clients); }
};

struct ScenarioResult {
  Scenario s;
  uint64_t first = 0, last = 0;  // measured frames [first, last)
  double wall_s = 0;
  Latency baseline;
  std::vector<Latency> per_client;
  Latency clients_all;  // every client's frames together
  double bytes_per_message = 0;
  double bridge_cpu_s = 0, bridge_cpu_percent = 0;
  std::vector<std::string> drop_log;
  uint64_t bridge_dropped = 0;  // sum of "dropped K" of the bridge's client-left lines
};

// The bridge is the shipped composition (what ships is what is measured), on a free port and
// with the benchmark's JPEG quality.
const fs::path kBridgeComposition = EXABOT_SOURCE_DIR "/params/foxglove_bridge.yaml";

std::string baseline_yaml(const fs::path& records, std::size_t expected) {
  return "name: bench_bridge_baseline\nthreads: 2\ntransport: camera\ncomponents:\n"
         "  - name: receiver\n"
         "    plugin: {library: exabot_bench_transport_component, class: exabot::bench_transport::FrameReceiver}\n"
         "    parameters: {result_file: \"" +
         records.string() + "\", expected_frames: " + std::to_string(expected) +
         "}\n    remappings: {image: " + kTopic + "}\n";
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

std::optional<std::string> bridge_url(const std::string& log) {
  static const std::regex line("listening on (ws://[0-9A-Za-z.\\-]+:[0-9]+)");
  std::smatch m;
  if (std::regex_search(log, m, line)) return m[1].str();
  return std::nullopt;
}

ScenarioResult run_scenario(const Options& o, const Scenario& s, BenchCamera& camera, const fs::path& dir) {
  ScenarioResult r;
  r.s = s;
  const std::string executor = program_beside("exabot_executor").string();
  const fs::path bridge_log = dir / (s.name() + "_bridge.log");
  const fs::path base_file = dir / (s.name() + "_baseline.yaml"), base_log = dir / (s.name() + "_baseline.log");
  const fs::path records = dir / (s.name() + "_baseline.records");
  const auto expected = static_cast<std::size_t>(o.rate_hz * (o.duration_s + o.warmup_s + 60.0));
  write_text(base_file, baseline_yaml(records, expected));

  ChildProcess baseline({executor, base_file.string()}, ChildOptions{{}, base_log.string(), base_log.string(), "/dev/null"});
  ChildProcess bridge({executor, kBridgeComposition.string(), "--set", "foxglove_bridge.port=0", "--set",
                       "foxglove_bridge.jpeg_quality=" + std::to_string(o.jpeg_quality)},
                      ChildOptions{{}, bridge_log.string(), bridge_log.string(), "/dev/null"});
  std::optional<std::string> url;
  if (!wait_until([&] { return (url = bridge_url(slurp(bridge_log))).has_value() || !bridge.running(); },
                  std::chrono::seconds(30)) || !url) {
    throw std::runtime_error(s.name() + ": the bridge never logged its address (log: " + bridge_log.string() + ")");
  }
  const std::string topic = s.channel == "raw" ? std::string(kTopic) : std::string(kTopic) + "/compressed";
  std::vector<std::unique_ptr<WsClient>> clients;
  for (int i = 0; i < s.clients; ++i) clients.push_back(std::make_unique<WsClient>(*url, topic, expected));
  const bool started = wait_until([&] {
    for (const auto& c : clients)
      if (c->received() == 0 || !c->error().empty()) return false;
    return true;
  }, std::chrono::seconds(30));
  if (!started) {
    std::string why;
    for (const auto& c : clients) why += " [" + std::to_string(c->received()) + " frames" + (c->error().empty() ? "" : ", " + c->error()) + "]";
    throw std::runtime_error(s.name() + ": not every client got a frame of " + topic + ":" + why +
                             " (bridge log: " + bridge_log.string() + ")");
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(o.warmup_s));

  r.first = camera.published();
  const double cpu0 = process_cpu_s(bridge.pid());
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(o.duration_s));
  r.last = camera.published();
  const double cpu1 = process_cpu_s(bridge.pid());
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.bridge_cpu_s = cpu1 - cpu0;
  r.bridge_cpu_percent = 100.0 * r.bridge_cpu_s / r.wall_s;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the window's last frames in flight

  std::vector<std::pair<uint64_t, int64_t>> all;
  double bytes = 0;
  std::size_t counted = 0;
  for (auto& c : clients) {
    c->stop();
    std::vector<std::pair<uint64_t, int64_t>> mine;
    for (const auto& rec : c->records()) {
      mine.emplace_back(rec.seq, rec.latency_ns);
      if (rec.seq >= r.first && rec.seq < r.last) {
        bytes += static_cast<double>(rec.bytes);
        ++counted;
      }
    }
    r.per_client.push_back(summarize(mine, r.first, r.last));
    all.insert(all.end(), mine.begin(), mine.end());
  }
  r.bytes_per_message = counted == 0 ? 0 : bytes / static_cast<double>(counted);
  // Every client's frames in one distribution: summarize() counts a frame once, so take each
  // client's latencies separately.
  {
    std::vector<double> ms;
    for (const auto& [seq, ns] : all)
      if (seq >= r.first && seq < r.last) ms.push_back(static_cast<double>(ns) * 1e-6);
    r.clients_all.received = ms.size();
    r.clients_all.missed = static_cast<std::size_t>(r.last - r.first) * clients.size() - ms.size();
    if (!ms.empty()) {
      r.clients_all.p50_ms = exabot::bench_transport::percentile(ms, 0.5);
      r.clients_all.p99_ms = exabot::bench_transport::percentile(ms, 0.99);
      r.clients_all.max_ms = *std::max_element(ms.begin(), ms.end());
      double sum = 0;
      for (double v : ms) sum += v;
      r.clients_all.mean_ms = sum / static_cast<double>(ms.size());
    }
  }
  clients.clear();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the bridge logs the clients' leaving
  const int bridge_code = bridge.terminate(std::chrono::seconds(10));
  const int baseline_code = baseline.terminate(std::chrono::seconds(10));
  for (std::istringstream log(slurp(bridge_log)); log;) {
    std::string line;
    std::getline(log, line);
    // Queue drops ("dropped K") and frames the JPEG encoder skipped ("... skipped so far").
    if (line.find("drop") == std::string::npos && line.find("skipped") == std::string::npos) continue;
    r.drop_log.push_back(line);
    static const std::regex left("left after .*dropped ([0-9]+)");
    std::smatch m;
    if (std::regex_search(line, m, left)) r.bridge_dropped += std::stoull(m[1].str());
  }
  if (bridge_code != 0) std::cerr << "exabot_bench_bridge: " << s.name() << ": the bridge ended with code " << bridge_code << "\n";
  if (baseline_code != 0) {
    throw std::runtime_error(s.name() + ": the baseline reader ended with code " + std::to_string(baseline_code) +
                             " (log: " + base_log.string() + ")");
  }
  std::vector<std::pair<uint64_t, int64_t>> base;
  for (const auto& rec : exabot::bench_transport::parse_records(slurp(records))) base.emplace_back(rec.seq, rec.latency_ns);
  r.baseline = summarize(base, r.first, r.last);
  return r;
}

cli::OrderedJson to_json(const Options& o, const std::vector<ScenarioResult>& results) {
  cli::OrderedJson j;
  j["tool"] = "exabot_bench_bridge";
  j["camera"] = {{"topic", kTopic}, {"width", o.width}, {"height", o.height}, {"encoding", "rgb8"}, {"rate_hz", o.rate_hz},
                 {"image", o.image}};
  j["duration_s"] = o.duration_s;
  j["jpeg_quality"] = o.jpeg_quality;
  j["scenarios"] = cli::OrderedJson::array();
  for (const auto& r : results) {
    cli::OrderedJson s{{"name", r.s.name()},
                       {"channel", r.s.channel == "raw" ? std::string(kTopic) : std::string(kTopic) + "/compressed"},
                       {"clients", r.s.clients},
                       {"frames_published", r.last - r.first},
                       {"wall_s", r.wall_s},
                       {"baseline_dds_reader", to_json(r.baseline)},
                       {"clients_all", to_json(r.clients_all)},
                       {"added_p50_ms", r.clients_all.p50_ms - r.baseline.p50_ms},
                       {"added_p99_ms", r.clients_all.p99_ms - r.baseline.p99_ms},
                       {"bytes_per_message", r.bytes_per_message},
                       {"bridge_cpu_s", r.bridge_cpu_s},
                       {"bridge_cpu_percent", r.bridge_cpu_percent}};
    s["per_client"] = cli::OrderedJson::array();
    for (const auto& c : r.per_client) s["per_client"].push_back(to_json(c));
    s["bridge_dropped"] = r.bridge_dropped;
    s["bridge_drop_log"] = r.drop_log;
    j["scenarios"].push_back(s);
  }
  return j;
}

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
  setenv("ROS_DOMAIN_ID", std::to_string(o.domain).c_str(), 1);  // this process and the children
  if (!o.image.empty() && !fs::exists(o.image)) throw cli::UsageError("--image: no file '" + o.image + "'");
  if (!std::getenv("EXABOT_LOG_LEVEL")) exabot::Logger::set_level(exabot::LogLevel::Warn);
  std::error_code ec;
  const fs::path dir = o.keep_dir.empty() ? fs::temp_directory_path() / ("exabot_bench_bridge_" + std::to_string(getpid()))
                                          : fs::path(o.keep_dir);
  fs::create_directories(dir, ec);
  if (ec) throw cli::UsageError("--keep: cannot create folder '" + dir.string() + "': " + ec.message());

  std::ostringstream cam;
  cam << "name: bench_bridge_camera\nthreads: 2\ntransport: camera\ncomponents:\n"
      << "  - name: camera\n    plugin: {library: builtin, class: exabot::bench_bridge::BenchCamera}\n"
      << "    parameters: {width: " << o.width << ", height: " << o.height << ", rate_hz: " << o.rate_hz
      << ", image: \"" << o.image << "\"}\n    remappings: {image: " << kTopic << "}\n";
  exabot::Executor camera_ex(exabot::parse_composition(cam.str(), "bench_bridge_camera"));
  camera_ex.load();
  camera_ex.start();
  auto* camera = dynamic_cast<BenchCamera*>(camera_ex.component("camera"));
  if (camera == nullptr) throw std::runtime_error("the camera component did not load");

  std::vector<Scenario> scenarios;
  for (const auto& ch : o.channels)
    for (const auto& n : o.clients) scenarios.push_back({ch, std::stoi(n)});
  std::vector<ScenarioResult> results;
  int rc = 0;
  try {
    for (const auto& s : scenarios) {
      std::cerr << "exabot_bench_bridge: " << s.name() << ": " << o.width << "x" << o.height << " rgb8 at " << o.rate_hz
                << " Hz, " << s.clients << " client(s), " << o.duration_s << " s, domain " << o.domain << " ...\n";
      results.push_back(run_scenario(o, s, *camera, dir));
    }
  } catch (const std::exception& e) {
    std::cerr << "exabot_bench_bridge: " << e.what() << "\n";
    rc = 1;
  }
  camera_ex.shutdown();

  std::printf("%-14s %7s %9s %9s %9s %9s %9s %9s %7s %8s %10s %7s\n", "scenario", "frames", "base_p50", "base_p99",
              "cli_p50", "cli_p99", "cli_max", "added_p50", "missed", "br_drop", "bytes/msg", "cpu_%");
  for (const auto& r : results) {
    std::printf("%-14s %7llu %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %7zu %8llu %10.0f %7.1f\n", r.s.name().c_str(),
                static_cast<unsigned long long>(r.last - r.first), r.baseline.p50_ms, r.baseline.p99_ms,
                r.clients_all.p50_ms, r.clients_all.p99_ms, r.clients_all.max_ms,
                r.clients_all.p50_ms - r.baseline.p50_ms, r.clients_all.missed,
                static_cast<unsigned long long>(r.bridge_dropped), r.bytes_per_message, r.bridge_cpu_percent);
    for (const auto& line : r.drop_log) std::printf("    bridge: %s\n", line.c_str());
  }
  if (!o.json.empty()) {
    try {
      cli::write_json(o.json, to_json(o, results));
    } catch (const std::exception& e) {
      std::cerr << "exabot_bench_bridge: " << e.what() << "\n";
      rc = 1;
    }
  }
  if (rc == 0 && o.keep_dir.empty()) fs::remove_all(dir, ec);
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_bench_bridge", kDescription);
  Options o;
  add_flags(app, o);
  return app.run(argc, argv, [&] {
    o.domain_given = app.root().count("--domain") > 0;
    return run(o);
  });
}
