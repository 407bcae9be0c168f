// exabot_bench_bag: records 640x480 rgb8 at 30 Hz from a separate Fast DDS writer process
// (exabot_bag_test_pub, real frames) with each chunk compression and reports the recorder's
// CPU time, throughput and drops.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "exabot/bag/mcap/reader.hpp"
#include "exabot/bag/recorder.hpp"
#include "exabot/cli/cli.hpp"

namespace fs = std::filesystem;
using namespace exabot::bag;
namespace cli = exabot::cli;

namespace {
const char* kDescription = R"(Records W x H rgb8 frames at F Hz (default 640 x 480 at 30 Hz, 10 s) published by
exabot_bag_test_pub in another process, once per compression (default none,lz4,zstd).
Prints one JSON object per run on stdout; --json writes them all atomically.)";

struct Options {
  std::string json;
  double duration_s = 10;
  int width = 640, height = 480;
  double hz = 30;
  uint32_t domain = 90 + static_cast<uint32_t>(::getpid()) % 50;
  std::vector<std::string> comps = {"none", "lz4", "zstd"};
};

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

std::string self_dir() { return fs::read_symlink("/proc/self/exe").parent_path().string(); }


int bench(const Options& o) {
  const double seconds = o.duration_s;
  const int width = o.width, height = o.height;
  const double hz = o.hz;
  const uint32_t domain = o.domain;
  const std::string pub_bin = self_dir() + "/exabot_bag_test_pub";
  if (::access(pub_bin.c_str(), X_OK) != 0) {
    throw std::runtime_error("publisher program '" + pub_bin + "' not found (build exabot_bag_test_pub)");
  }
  const fs::path tmp = fs::temp_directory_path() / ("exabot_bench_bag_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const int count = static_cast<int>(seconds * hz);

  cli::OrderedJson results = cli::OrderedJson::array();
  for (const auto& comp : o.comps) {
    RecorderOptions opt;
    opt.output_file = (tmp / ("bench_" + comp + ".mcap")).string();
    opt.topics = {"/camera/image_raw"};
    opt.domain_id = domain;
    opt.writer.compression = mcap::parse_compression(comp);
    MsgDefinitions defs;
    defs.add_embedded();
    Recorder rec(opt, defs);
    rec.start();
    const double cpu0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    const std::string out_path = (tmp / ("pub_" + comp + ".txt")).string();
    const pid_t pid = fork();
    if (pid == 0) {
      const int fd = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      const std::string d = std::to_string(domain), w = std::to_string(width), h = std::to_string(height),
                        n = std::to_string(count), f = std::to_string(hz);
      ::execl(pub_bin.c_str(), pub_bin.c_str(), "--domain", d.c_str(), "--width", w.c_str(), "--height", h.c_str(),
              "--count", n.c_str(), "--rate-hz", f.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::cerr << "exabot_bench_bag: " << comp << ": recording " << count << " frames...\n";
    int status = 0;
    ::waitpid(pid, &status, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    rec.stop();
    const double cpu = cpu_seconds() - cpu0;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    int published = 0;
    {
      std::ifstream in(out_path);
      std::string word;
      in >> word >> published;
    }
    uint64_t written = 0, received = 0, bytes = 0, lost = 0, dropped = 0;
    for (const auto& s : rec.stats()) {
      written += s.written;
      received += s.received;
      bytes += s.bytes;
      lost += s.lost;
      dropped += s.dropped;
    }
    mcap::Reader r(opt.output_file);
    const double span_s = static_cast<double>(r.info().statistics.message_end_time_ns -
                                              r.info().statistics.message_start_time_ns) * 1e-9 + 1.0 / hz;
    const uint64_t file_bytes = r.info().file_size_bytes;
    const int64_t drops = static_cast<int64_t>(published) - static_cast<int64_t>(written);
    const cli::OrderedJson js = {{"compression", comp},
                                 {"width", width},
                                 {"height", height},
                                 {"hz", hz},
                                 {"frames_published", published},
                                 {"frames_recorded", written},
                                 {"drops", drops},
                                 {"dds_lost", lost},
                                 {"queue_dropped", dropped},
                                 {"recorder_cpu_s", cpu},
                                 {"wall_s", wall},
                                 {"recorder_cpu_percent_of_recording", 100.0 * cpu / span_s},
                                 {"input_MBps", static_cast<double>(bytes) / span_s / 1e6},
                                 {"file_MBps", static_cast<double>(file_bytes) / span_s / 1e6},
                                 {"file_bytes", file_bytes},
                                 {"compression_ratio", static_cast<double>(bytes) / static_cast<double>(file_bytes)}};
    std::cout << js.dump() << std::endl;
    results.push_back(js);
    fs::remove(opt.output_file);
    (void)received;
  }
  if (!o.json.empty()) cli::write_json(o.json, results);
  fs::remove_all(tmp);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_bench_bag", kDescription);
  Options o;
  auto& r = app.root();
  cli::add_json_flag(r, o.json, "write every run's JSON object (atomically)");
  cli::add_duration_flag(r, o.duration_s, "seconds of frames per compression (default 10)")
      ->check(cli::in_range(0.1, 3600.0));
  cli::add_choice_list(r, "--compressions", o.comps, "LIST", "comma-separated chunk compressions (default none,lz4,zstd)",
                       {"none", "lz4", "zstd"});
  cli::add_number(r, "--width", o.width, "W", "frame width (default 640)")->check(cli::in_range(1, 8192));
  cli::add_number(r, "--height", o.height, "H", "frame height (default 480)")->check(cli::in_range(1, 8192));
  cli::add_rate_flag(r, o.hz, "frames per second (default 30)");
  cli::add_domain_flag(r, o.domain, "DDS domain (default 90 + pid % 50)");
  app.footer("Exit status: 0 ok, 1 failed, 2 bad usage.");
  return app.run(argc, argv, [&] { return bench(o); });
}
