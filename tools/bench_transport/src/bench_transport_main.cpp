// exabot_bench_transport: latency, loss and CPU of camera frames through the component runtime.
//   (a) in_process:       FramePublisher and FrameReceiver in one exabot::Executor (this process)
//   (b) inter_process:    FramePublisher in a child exabot_executor, receiver here, camera profile
//   (c) fastdds_default:  as (b) with Fast DDS' built-in transports ("default" profile)
// Results on stdout (a table) and in --json FILE; progress on stderr.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "exabot/bench_transport/latency_stats.hpp"
#include "exabot/executor/executor.hpp"
#include "exabot/cli/cli.hpp"

namespace fs = std::filesystem;
using exabot::bench_transport::LatencySummary;
namespace cli = exabot::cli;

namespace {

const char* kDescription = R"(Publishes numbered rgb8 frames (header.stamp = system time) and measures latency
(receive time - stamp), loss and CPU time in three set-ups:
  in_process       publisher and receiver in one executor in this process (zero-copy path)
  inter_process    publisher in a child exabot_executor, camera transport (UDPv4, frames by data sharing)
  fastdds_default  publisher in a child exabot_executor, Fast DDS built-in transports
Both sides use the camera QoS preset (RELIABLE writer, BEST_EFFORT reader, depth 2);
--reader reliable makes the receiver RELIABLE (lost fragments are resent: less loss, more latency).)";

const char* kFooter = R"(Results: p50_ms, p99_ms, max_ms (latency percentiles), lost (frames never received),
copies_per_frame, cpu_s (user + system CPU of every process involved).
Exit status: 0 ok, 1 a set-up failed or --json could not be written, 2 bad usage.)";

struct Options {
  std::string json;
  double duration_s = 10.0;
  double rate_hz = 30.0;
  int width = 640, height = 480;
  std::vector<std::string> modes{"in_process", "inter_process", "fastdds_default"};
  std::uint32_t domain = 0;
  bool domain_given = false;
  std::string reader = "best_effort";
  bool reliable_reader = false;
  std::string keep_dir;
  int warmup_frames = 10;
};

void add_flags(cli::App& app, Options& o) {
  auto& r = app.root();
  cli::add_json_flag(r, o.json, "also write the results as JSON (atomically)");
  cli::add_duration_flag(r, o.duration_s, "seconds of frames per set-up, 0.1..3600 (default 10)")
      ->check(cli::in_range(0.1, 3600.0));
  cli::add_rate_flag(r, o.rate_hz, "frames per second, 0.1..1000 (default 30)")->check(cli::in_range(0.1, 1000.0));
  cli::add_number(r, "--width", o.width, "PX", "frame width (default 640)")->check(cli::in_range(1, 8192));
  cli::add_number(r, "--height", o.height, "PX", "frame height (default 480)")->check(cli::in_range(1, 8192));
  cli::add_choice_list(r, "--modes", o.modes, "LIST",
                       "comma-separated subset of in_process,inter_process,fastdds_default (default: all)",
                       {"in_process", "inter_process", "fastdds_default"});
  cli::add_domain_flag(r, o.domain, "DDS domain (default: $ROS_DOMAIN_ID, else 60 + pid % 40)");
  cli::add_choice(r, "--reader", o.reader, "KIND", "best_effort (default, the camera preset) or reliable",
                  {"best_effort", "reliable"});
  cli::add_number(r, "--warmup-frames", o.warmup_frames, "N",
                  "frames published before the measured ones and left out of the numbers (default 10: the first "
                  "frames pay for segment set-up, first allocations and history growth; their worst latency is "
                  "reported as warmup_max_ms)")
      ->check(cli::in_range(0, 100000));
  r.add_option("--keep", o.keep_dir,
               "keep the per-frame records (\"seq latency_ns same_pointer intact\" lines) and the publisher logs in "
               "DIR (default: a temporary folder, removed)")
      ->type_name("DIR");
  app.footer(kFooter);
}

double cpu_seconds(const rusage& r) {
  return static_cast<double>(r.ru_utime.tv_sec + r.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(r.ru_utime.tv_usec + r.ru_stime.tv_usec);
}
double self_cpu() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return cpu_seconds(r);
}
double children_cpu() {
  rusage r{};
  getrusage(RUSAGE_CHILDREN, &r);
  return cpu_seconds(r);
}

struct ModeResult {
  std::string name;
  LatencySummary s;
  double warmup_max_ms = 0;  // worst latency of the warm-up frames (left out of s)
  double copies_per_frame = 0;
  std::string copies_note;
  double cpu_s = 0;
  double wall_s = 0;
};

std::string component_yaml(const std::string& name, const std::string& cls, const std::string& params) {
  return "  - name: " + name + "\n    plugin: {library: exabot_bench_transport_component, class: exabot::bench_transport::" +
         cls + "}\n    parameters: {" + params + "}\n    remappings: {image: /bench/image}\n";
}

std::string publisher_params(const Options& o, uint64_t frames) {
  std::ostringstream os;
  os << "width: " << o.width << ", height: " << o.height << ", rate_hz: " << o.rate_hz
     << ", frames: " << frames + static_cast<uint64_t>(o.warmup_frames)
     << ", wait_for_subscribers: 1, settle_s: 1.0, linger_s: 0.5";
  return os.str();
}

std::string receiver_params(const Options& o, const fs::path& records, uint64_t frames) {
  return "result_file: \"" + records.string() + "\", expected_frames: " + std::to_string(frames + static_cast<uint64_t>(o.warmup_frames)) +
         ", reliable: " + (o.reliable_reader ? "true" : "false");
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("the receiver wrote no results to " + p.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Summary of the measured frames (seq >= warm-up, renumbered from 0); the warm-up frames'
// worst latency goes to r.warmup_max_ms.
void summarize_measured(ModeResult& r, const Options& o, const fs::path& records, uint64_t frames) {
  const uint64_t warm = static_cast<uint64_t>(o.warmup_frames);
  std::vector<exabot::bench_transport::FrameRecord> measured;
  for (auto rec : exabot::bench_transport::parse_records(read_file(records))) {
    if (rec.seq < warm) {
      r.warmup_max_ms = std::max(r.warmup_max_ms, static_cast<double>(rec.latency_ns) * 1e-6);
      continue;
    }
    rec.seq -= warm;
    measured.push_back(rec);
  }
  r.s = exabot::bench_transport::summarize(measured, frames);
}

fs::path executor_program() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  fs::path p = exe.parent_path() / "exabot_executor";
  if (ec || !fs::exists(p)) throw std::runtime_error("exabot_executor not found beside this program (" + p.string() + ")");
  return p;
}

ModeResult run_in_process(const Options& o, uint64_t frames, const fs::path& dir) {
  const fs::path records = dir / "in_process.records";
  std::string yaml = "name: bench_in_process\nthreads: 2\ntransport: camera\nannounce_ros_graph: false\ncomponents:\n" +
                     component_yaml("publisher", "FramePublisher", publisher_params(o, frames)) +
                     component_yaml("receiver", "FrameReceiver",
                                    receiver_params(o, records, frames));
  const double cpu0 = self_cpu();
  const auto t0 = std::chrono::steady_clock::now();
  {
    exabot::Executor ex(exabot::parse_composition(yaml, "in_process"));
    ex.load();
    ex.start();
    int code = ex.spin();  // the publisher asks for the shutdown after its last frame
    ex.shutdown();
    if (code != 0) throw std::runtime_error("in_process: the publisher ended with code " + std::to_string(code));
  }
  ModeResult r;
  r.name = "in_process";
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_s = self_cpu() - cpu0;
  summarize_measured(r, o, records, frames);
  if (r.s.pointer_known != r.s.received + r.s.duplicates)
    throw std::runtime_error("in_process: the receiver could not check " +
                             std::to_string(r.s.received + r.s.duplicates - r.s.pointer_known) + " frames' pointers");
  // A frame that reached the receiver as another object was copied at least once.
  r.copies_per_frame = r.s.pointer_known == 0 ? 0 : static_cast<double>(r.s.copied) / static_cast<double>(r.s.pointer_known);
  r.copies_note = "frames whose pointer differs from the published one / frames received";
  return r;
}

ModeResult run_inter_process(const Options& o, uint64_t frames, const fs::path& dir, const std::string& name,
                             const std::string& transport) {
  const fs::path records = dir / (name + ".records");
  const fs::path child_yaml = dir / (name + "_publisher.yaml");
  const fs::path child_log = dir / (name + "_publisher.log");
  {
    std::ofstream y(child_yaml);
    y << "name: bench_publisher\nthreads: 2\ntransport: " << transport << "\nannounce_ros_graph: false\ncomponents:\n"
      << component_yaml("publisher", "FramePublisher", publisher_params(o, frames));
    if (!y) throw std::runtime_error("cannot write " + child_yaml.string());
  }
  std::string yaml = "name: bench_receiver\nthreads: 2\ntransport: " + transport +
                     "\nannounce_ros_graph: false\ncomponents:\n" +
                     component_yaml("receiver", "FrameReceiver",
                                    receiver_params(o, records, frames));
  const std::string program = executor_program().string();
  const double cpu0 = self_cpu();
  const double child_cpu0 = children_cpu();
  const auto t0 = std::chrono::steady_clock::now();
  int child_code = -1;
  {
    exabot::Executor ex(exabot::parse_composition(yaml, name));
    ex.load();
    ex.start();
    pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed: " + std::string(std::strerror(errno)));
    if (pid == 0) {
      FILE* f = std::freopen(child_log.c_str(), "w", stdout);
      if (f != nullptr) dup2(fileno(stdout), 2);
      execl(program.c_str(), program.c_str(), child_yaml.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    // The child ends itself after its last frame; give it the run time plus discovery slack.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.duration_s + 30.0);
    int status = 0;
    while (true) {
      pid_t w = waitpid(pid, &status, WNOHANG);
      if (w == pid) break;
      if (std::chrono::steady_clock::now() > deadline) {
        std::cerr << name << ": the publisher did not finish in time; killing it\n";
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    child_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // frames still in flight
    ex.shutdown();
  }
  if (child_code != 0) {
    throw std::runtime_error(name + ": the publisher process ended with code " + std::to_string(child_code) +
                             " (log: " + child_log.string() + ")");
  }
  ModeResult r;
  r.name = name;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_s = (self_cpu() - cpu0) + (children_cpu() - child_cpu0);
  summarize_measured(r, o, records, frames);
  // What this path does to each frame's bytes: the runtime serializes the message once into the
  // DataWriter's CDR payload and the reader deserializes it once into a new message. Copies
  // inside Fast DDS' transports (into the shared-memory segment; UDP sockets and fragment
  // reassembly) are not counted.
  r.copies_per_frame = 2;
  r.copies_note = "1 serialization (publish -> DataWriter::write) + 1 deserialization (take_next_sample); transport-internal copies not counted";
  return r;
}

cli::OrderedJson to_json(const Options& o, const std::vector<ModeResult>& results) {
  cli::OrderedJson j;
  j["frames_per_run"] = static_cast<uint64_t>(std::llround(o.duration_s * o.rate_hz));
  j["width"] = o.width;
  j["height"] = o.height;
  j["rate_hz"] = o.rate_hz;
  j["reader"] = o.reliable_reader ? "reliable" : "best_effort";
  j["warmup_frames"] = o.warmup_frames;
  for (const auto& r : results) {
    j[r.name] = {{"p50_ms", r.s.p50_ms},
                 {"p99_ms", r.s.p99_ms},
                 {"max_ms", r.s.max_ms},
                 {"mean_ms", r.s.mean_ms},
                 {"lost", r.s.lost},
                 {"received", r.s.received},
                 {"duplicates", r.s.duplicates},
                 {"corrupt", r.s.corrupt},
                 {"copies_per_frame", r.copies_per_frame},
                 {"copies_counted", r.copies_note},
                 {"cpu_s", r.cpu_s},
                 {"warmup_max_ms", r.warmup_max_ms},
                 {"wall_s", r.wall_s}};
  }
  return j;
}

int run(Options& o) {
  o.reliable_reader = o.reader == "reliable";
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
  // Both this process and the child executor read it (it overrides the compositions' domain).
  setenv("ROS_DOMAIN_ID", std::to_string(o.domain).c_str(), 1);
  if (!std::getenv("EXABOT_LOG_LEVEL")) exabot::Logger::set_level(exabot::LogLevel::Warn);
  const uint64_t frames = static_cast<uint64_t>(std::llround(o.duration_s * o.rate_hz));
  std::error_code ec;
  fs::path dir = o.keep_dir.empty() ? fs::temp_directory_path() / ("exabot_bench_transport_" + std::to_string(getpid()))
                                    : fs::path(o.keep_dir);
  fs::create_directories(dir, ec);
  if (ec) throw cli::UsageError("--keep: cannot create folder '" + dir.string() + "': " + ec.message());
  std::vector<ModeResult> results;
  int rc = 0;
  try {
    for (const auto& m : o.modes) {
      std::cerr << "exabot_bench_transport: " << m << ": " << frames << " frames " << o.width << "x" << o.height
                << " rgb8 at " << o.rate_hz << " Hz, domain " << o.domain << " ...\n";
      if (m == "in_process") results.push_back(run_in_process(o, frames, dir));
      else if (m == "inter_process") results.push_back(run_inter_process(o, frames, dir, m, "camera"));
      else results.push_back(run_inter_process(o, frames, dir, m, "default"));
    }
  } catch (const std::exception& e) {
    std::cerr << "exabot_bench_transport: " << e.what() << "\n";
    rc = 1;
  }
  std::printf("%-16s %9s %9s %9s %9s %6s %7s %7s\n", "mode", "p50_ms", "p99_ms", "max_ms", "mean_ms", "lost", "copies", "cpu_s");
  for (const auto& r : results) {
    std::printf("%-16s %9.3f %9.3f %9.3f %9.3f %6llu %7.2f %7.2f\n", r.name.c_str(), r.s.p50_ms, r.s.p99_ms, r.s.max_ms,
                r.s.mean_ms, static_cast<unsigned long long>(r.s.lost), r.copies_per_frame, r.cpu_s);
  }
  if (!o.json.empty()) {
    try {
      cli::write_json(o.json, to_json(o, results));
    } catch (const std::exception& e) {
      std::cerr << "exabot_bench_transport: " << e.what() << "\n";
      rc = 1;
    }
  }
  if (rc == 0 && o.keep_dir.empty()) fs::remove_all(dir, ec);
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_bench_transport", kDescription);
  Options o;
  add_flags(app, o);
  return app.run(argc, argv, [&] {
    o.domain_given = app.root().count("--domain") > 0;
    return run(o);
  });
}
