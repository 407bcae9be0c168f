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
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "exabot/bag/mcap/reader.hpp"
#include "exabot/bag/recorder.hpp"
#include "exabot/executor/atomic_file.hpp"

namespace fs = std::filesystem;
using namespace exabot::bag;

namespace {
const char* kHelp = R"(usage: exabot_bench_bag [--json FILE] [--seconds S] [--compressions LIST]
                        [--width W] [--height H] [--hz F] [--domain N]
Records W x H rgb8 frames at F Hz (default 640 x 480 at 30 Hz, 10 s) published by
exabot_bag_test_pub in another process, once per compression (default none,lz4,zstd).
Prints one JSON object per run on stdout; --json writes them all atomically.
)";

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

std::string self_dir() { return fs::read_symlink("/proc/self/exe").parent_path().string(); }

[[noreturn]] void bad(const std::string& m) {
  std::cerr << "exabot_bench_bag: " << m << "\n";
  std::exit(2);
}
}  // namespace

int main(int argc, char** argv) {
  std::string json;
  double seconds = 10;
  int width = 640, height = 480;
  double hz = 30;
  uint32_t domain = 90 + static_cast<uint32_t>(::getpid()) % 50;
  std::vector<std::string> comps = {"none", "lz4", "zstd"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) bad("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kHelp;
      return 0;
    } else if (a == "--json") json = val();
    else if (a == "--seconds") seconds = std::atof(val().c_str());
    else if (a == "--width") width = std::atoi(val().c_str());
    else if (a == "--height") height = std::atoi(val().c_str());
    else if (a == "--hz") hz = std::atof(val().c_str());
    else if (a == "--domain") domain = static_cast<uint32_t>(std::atoi(val().c_str()));
    else if (a == "--compressions") {
      comps.clear();
      std::stringstream ss(val());
      std::string c;
      while (std::getline(ss, c, ',')) comps.push_back(c);
    } else bad("unknown option '" + a + "'");
  }
  if (!(seconds > 0) || width <= 0 || height <= 0 || !(hz > 0)) bad("--seconds, --width, --height, --hz must be positive");
  const std::string pub_bin = self_dir() + "/exabot_bag_test_pub";
  if (::access(pub_bin.c_str(), X_OK) != 0) bad("publisher program '" + pub_bin + "' not found (build exabot_bag_test_pub)");
  const fs::path tmp = fs::temp_directory_path() / ("exabot_bench_bag_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const int count = static_cast<int>(seconds * hz);

  std::vector<std::string> results;
  for (const auto& comp : comps) {
    RecorderOptions opt;
    opt.output_file = (tmp / ("bench_" + comp + ".mcap")).string();
    opt.topics = {"/camera/image_raw"};
    opt.domain_id = domain;
    try {
      opt.writer.compression = mcap::parse_compression(comp);
    } catch (const std::invalid_argument& e) {
      bad(e.what());
    }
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
              "--count", n.c_str(), "--hz", f.c_str(), static_cast<char*>(nullptr));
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
    std::ostringstream js;
    js << "{\"compression\": \"" << comp << "\", \"width\": " << width << ", \"height\": " << height
       << ", \"hz\": " << hz << ", \"frames_published\": " << published << ", \"frames_recorded\": " << written
       << ", \"drops\": " << drops << ", \"dds_lost\": " << lost << ", \"queue_dropped\": " << dropped
       << ", \"recorder_cpu_s\": " << cpu << ", \"wall_s\": " << wall << ", \"recorder_cpu_percent_of_recording\": " << 100.0 * cpu / span_s
       << ", \"input_MBps\": " << static_cast<double>(bytes) / span_s / 1e6
       << ", \"file_MBps\": " << static_cast<double>(file_bytes) / span_s / 1e6 << ", \"file_bytes\": " << file_bytes
       << ", \"compression_ratio\": " << static_cast<double>(bytes) / static_cast<double>(file_bytes) << "}";
    std::cout << js.str() << std::endl;
    results.push_back(js.str());
    fs::remove(opt.output_file);
    (void)received;
  }
  if (!json.empty()) {
    std::string text = "[\n";
    for (size_t i = 0; i < results.size(); ++i) text += "  " + results[i] + (i + 1 < results.size() ? ",\n" : "\n");
    text += "]\n";
    exabot::write_file_atomically(json, text);
  }
  fs::remove_all(tmp);
  return 0;
}
