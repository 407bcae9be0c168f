// exabot_bag: record, play and inspect DDS traffic as MCAP (ros2 profile).
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "exabot/bag/dds_support.hpp"
#include "exabot/bag/mcap/reader.hpp"
#include "exabot/bag/msg_definitions.hpp"
#include "exabot/bag/player.hpp"
#include "exabot/bag/recorder.hpp"
#include "exabot/executor/atomic_file.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

const char* kHelp = R"(usage:
  exabot_bag record [-o OUT] [TOPIC ...] [--all] [options]
      Subscribes to the named ROS topics (or to every discovered topic with --all) and writes
      MCAP (ros2 profile). OUT ending in .mcap is the file; otherwise OUT is a directory that
      will hold OUT/<name>_0.mcap (default OUT: exabot_bag_YYYY_MM_DD-HH_MM_SS).
      SIGINT/SIGTERM finish the file. Options:
        --compression none|zstd|lz4   chunk compression (default none)
        --compression-level N         0 = library default
        --chunk-size BYTES            close a chunk at this many bytes (default 4194304)
        --chunk-duration-ms MS        close a chunk when its first message is this old (1000)
        --idl-dir DIR                 also read .msg definitions from DIR/**/*.idl (repeatable)
        --domain N                    DDS domain (default $ROS_DOMAIN_ID or 0)
        --duration S                  stop after S seconds
        --json FILE                   write per-topic statistics as JSON
  exabot_bag play FILE [--rate X] [--loop] [--topics T ...] [--remap a:=b] [--clock [HZ]]
                  [--domain N] [--wait-for-readers S] [--delay S]
      Republishes with the recorded timing and QoS; --clock publishes /clock
      (rosgraph_msgs/Clock) at HZ (default 40) for use_sim_time.
  exabot_bag info FILE [--json FILE]
      Topics, types, message counts, duration, size; says whether the file was recovered
      (not closed properly; read up to the last whole chunk).
  exabot_bag --help
)";

[[noreturn]] void usage_error(const std::string& msg) {
  std::cerr << "exabot_bag: " << msg << "\n(see exabot_bag --help)\n";
  std::exit(2);
}

std::string need_value(const std::vector<std::string>& a, size_t& i) {
  if (i + 1 >= a.size()) usage_error("option " + a[i] + " needs a value");
  return a[++i];
}

double to_double(const std::string& opt, const std::string& v) {
  try {
    size_t n = 0;
    const double d = std::stod(v, &n);
    if (n != v.size()) throw std::invalid_argument(v);
    return d;
  } catch (const std::exception&) {
    usage_error("option " + opt + ": '" + v + "' is not a number");
  }
}

uint64_t to_u64(const std::string& opt, const std::string& v) {
  try {
    size_t n = 0;
    const unsigned long long d = std::stoull(v, &n);
    if (n != v.size() || v[0] == '-') throw std::invalid_argument(v);
    return d;
  } catch (const std::exception&) {
    usage_error("option " + opt + ": '" + v + "' is not a non-negative integer");
  }
}


std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof(b), "\\u%04x", c);
      o += b;
    } else {
      o += c;
    }
  }
  return o;
}

std::string default_name() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char b[64];
  std::strftime(b, sizeof(b), "exabot_bag_%Y_%m_%d-%H_%M_%S", &tm);
  return b;
}

int cmd_record(const std::vector<std::string>& a) {
  exabot::bag::RecorderOptions opt;
  opt.domain_id = exabot::bag::domain_from_env();
  std::string out = default_name();
  std::string json;
  std::vector<std::string> idl_dirs;
  double duration_s = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string& s = a[i];
    if (s == "-o" || s == "--output") out = need_value(a, i);
    else if (s == "--all" || s == "-a") opt.all = true;
    else if (s == "--compression") {
      try {
        opt.writer.compression = exabot::bag::mcap::parse_compression(need_value(a, i));
      } catch (const std::invalid_argument& e) {
        usage_error(std::string("--compression: ") + e.what());
      }
    } else if (s == "--compression-level") opt.writer.compression_level = static_cast<int>(to_u64(s, need_value(a, i)));
    else if (s == "--chunk-size") opt.writer.chunk_size_bytes = to_u64(s, need_value(a, i));
    else if (s == "--chunk-duration-ms") opt.writer.chunk_duration_ms = to_u64(s, need_value(a, i));
    else if (s == "--idl-dir") idl_dirs.push_back(need_value(a, i));
    else if (s == "--domain") opt.domain_id = static_cast<uint32_t>(to_u64(s, need_value(a, i)));
    else if (s == "--duration") duration_s = to_double(s, need_value(a, i));
    else if (s == "--json") json = need_value(a, i);
    else if (!s.empty() && s[0] == '-') usage_error("record: unknown option '" + s + "'");
    else opt.topics.push_back(s);
  }
  if (!opt.all && opt.topics.empty()) usage_error("record: name at least one TOPIC or use --all");
  if (opt.all && !opt.topics.empty()) usage_error("record: give TOPICs or --all, not both");
  namespace fs = std::filesystem;
  if (out.size() > 5 && out.substr(out.size() - 5) == ".mcap") {
    opt.output_file = out;
  } else {
    fs::create_directories(out);
    opt.output_file = (fs::path(out) / (fs::path(out).filename().string() + "_0.mcap")).string();
  }
  exabot::bag::MsgDefinitions defs;
  defs.add_embedded();
  for (const auto& d : idl_dirs) defs.add_directory(d);
  try {
    opt.validate();
  } catch (const std::invalid_argument& e) {
    usage_error(e.what());
  }

  exabot::bag::Recorder rec(opt, std::move(defs));
  rec.start();
  std::cerr << "exabot_bag: recording to " << opt.output_file << " (domain " << opt.domain_id << ", "
            << (opt.writer.compression == exabot::bag::mcap::Compression::none ? "uncompressed" : exabot::bag::mcap::compression_name(opt.writer.compression)) << ")\n";
  const auto t0 = std::chrono::steady_clock::now();
  size_t warned = 0;
  while (!g_stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto w = rec.warnings();
    for (; warned < w.size(); ++warned) std::cerr << "exabot_bag: warning: " << w[warned] << "\n";
    if (duration_s > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= duration_s) break;
  }
  rec.stop();
  const auto stats = rec.stats();
  uint64_t drops = 0;
  std::ostringstream js;
  js << "{\n  \"file\": \"" << json_escape(opt.output_file) << "\",\n  \"bytes\": " << rec.writer_stats().bytes_written
     << ",\n  \"topics\": [";
  for (size_t i = 0; i < stats.size(); ++i) {
    const auto& s = stats[i];
    drops += s.dropped + s.lost;
    std::cout << s.topic << " [" << s.type << "]: received " << s.received << ", written " << s.written
              << ", dropped " << s.dropped << ", lost " << s.lost << "\n";
    js << (i ? "," : "") << "\n    {\"topic\": \"" << json_escape(s.topic) << "\", \"type\": \"" << json_escape(s.type)
       << "\", \"received\": " << s.received << ", \"written\": " << s.written << ", \"dropped\": " << s.dropped
       << ", \"lost\": " << s.lost << ", \"bytes\": " << s.bytes << "}";
  }
  js << "\n  ],\n  \"drops\": " << drops << "\n}\n";
  std::cout << "wrote " << opt.output_file << " (" << rec.writer_stats().messages << " messages, "
            << rec.writer_stats().bytes_written << " bytes); drops: " << drops << "\n";
  if (!json.empty()) exabot::write_file_atomically(json, js.str());
  return 0;
}

int cmd_play(const std::vector<std::string>& a) {
  exabot::bag::PlayerOptions opt;
  opt.domain_id = exabot::bag::domain_from_env();
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string& s = a[i];
    if (s == "--rate" || s == "-r") opt.rate = to_double(s, need_value(a, i));
    else if (s == "--loop" || s == "-l") opt.loop = true;
    else if (s == "--topics") {
      while (i + 1 < a.size() && a[i + 1].rfind("--", 0) != 0) opt.topics.push_back(a[++i]);
      if (opt.topics.empty()) usage_error("--topics needs at least one topic");
    } else if (s == "--remap" || s == "-m") {
      const std::string r = need_value(a, i);
      const auto p = r.find(":=");
      if (p == std::string::npos || p == 0 || p + 2 == r.size()) usage_error("--remap: '" + r + "' is not FROM:=TO");
      opt.remaps[r.substr(0, p)] = r.substr(p + 2);
    } else if (s == "--clock") {
      opt.clock = true;
      if (i + 1 < a.size() && !a[i + 1].empty() && std::isdigit(static_cast<unsigned char>(a[i + 1][0]))) {
        opt.clock_hz = to_double(s, a[++i]);
      }
    } else if (s == "--domain") opt.domain_id = static_cast<uint32_t>(to_u64(s, need_value(a, i)));
    else if (s == "--wait-for-readers") opt.wait_for_readers_s = to_double(s, need_value(a, i));
    else if (s == "--delay") opt.start_delay_s = to_double(s, need_value(a, i));
    else if (!s.empty() && s[0] == '-') usage_error("play: unknown option '" + s + "'");
    else if (opt.input_file.empty()) opt.input_file = s;
    else usage_error("play: more than one FILE ('" + s + "')");
  }
  if (opt.input_file.empty()) usage_error("play: FILE missing");
  try {
    opt.validate();
  } catch (const std::invalid_argument& e) {
    usage_error(e.what());
  }
  std::cerr << "exabot_bag: playing " << opt.input_file << " at rate " << opt.rate << "\n";
  const auto st = exabot::bag::play(opt, g_stop);
  for (const auto& [t, n] : st.published) std::cout << t << ": published " << n << "\n";
  if (opt.clock) std::cout << "/clock: published " << st.clock_messages << "\n";
  std::cout << "played for " << st.duration_s << " s\n";
  return 0;
}

std::string resolve_bag_file(const std::string& p) {
  namespace fs = std::filesystem;
  if (fs::is_directory(p)) {
    for (const auto& e : fs::directory_iterator(p)) {
      if (e.path().extension() == ".mcap") return e.path().string();
    }
    throw std::runtime_error("directory '" + p + "' holds no .mcap file");
  }
  return p;
}

int cmd_info(const std::vector<std::string>& a) {
  std::string file;
  std::string json;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] == "--json") json = need_value(a, i);
    else if (!a[i].empty() && a[i][0] == '-') usage_error("info: unknown option '" + a[i] + "'");
    else file = a[i];
  }
  if (file.empty()) usage_error("info: FILE missing");
  exabot::bag::mcap::Reader r(resolve_bag_file(file));
  const auto& inf = r.info();
  const auto& st = inf.statistics;
  const double duration_s =
      st.message_count > 0 ? static_cast<double>(st.message_end_time_ns - st.message_start_time_ns) * 1e-9 : 0.0;
  std::map<std::string, int> compressions;
  for (const auto& c : inf.chunks) ++compressions[c.compression.empty() ? "none" : c.compression];
  std::cout << "file:        " << file << "\n"
            << "size:        " << inf.file_size_bytes << " bytes (" << inf.file_size_bytes / 1e6 << " MB)\n"
            << "profile:     " << inf.profile << "  library: " << inf.library << "\n"
            << "recovered:   " << (inf.recovered ? "yes (" + inf.recovery_note + ")" : std::string("no")) << "\n"
            << "duration:    " << duration_s << " s\n"
            << "start, end:  " << st.message_start_time_ns << ", " << st.message_end_time_ns << " ns\n"
            << "messages:    " << st.message_count << "\n"
            << "chunks:      " << inf.chunks.size();
  for (const auto& [c, n] : compressions) std::cout << " (" << c << ": " << n << ")";
  std::cout << "\ntopics:\n";
  std::ostringstream js;
  js << "{\n  \"file\": \"" << json_escape(file) << "\",\n  \"size_bytes\": " << inf.file_size_bytes
     << ",\n  \"recovered\": " << (inf.recovered ? "true" : "false") << ",\n  \"recovery_note\": \""
     << json_escape(inf.recovery_note) << "\",\n  \"duration_s\": " << duration_s
     << ",\n  \"message_count\": " << st.message_count << ",\n  \"chunk_count\": " << inf.chunks.size()
     << ",\n  \"topics\": [";
  bool first = true;
  for (const auto& [id, ch] : r.channels()) {
    const auto s = r.schemas().find(ch.schema_id);
    const std::string type = s != r.schemas().end() ? s->second.name : "(no schema)";
    const auto n = st.channel_message_counts.count(id) ? st.channel_message_counts.at(id) : 0;
    std::cout << "  " << ch.topic << "  [" << type << "]  " << n << " msgs  (" << ch.message_encoding << ")\n";
    js << (first ? "" : ",") << "\n    {\"topic\": \"" << json_escape(ch.topic) << "\", \"type\": \"" << json_escape(type)
       << "\", \"count\": " << n << "}";
    first = false;
  }
  js << "\n  ]\n}\n";
  if (!json.empty()) exabot::write_file_atomically(json, js.str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kHelp;
    return args.empty() ? 2 : 0;
  }
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << kHelp;
      return 0;
    }
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const std::string cmd = args[0];
  args.erase(args.begin());
  try {
    if (cmd == "record") return cmd_record(args);
    if (cmd == "play") return cmd_play(args);
    if (cmd == "info") return cmd_info(args);
  } catch (const std::exception& e) {
    std::cerr << "exabot_bag " << cmd << ": error: " << e.what() << "\n";
    return 1;
  }
  usage_error("unknown command '" + cmd + "' (record, play, info)");
}
