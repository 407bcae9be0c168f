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
#include "exabot/cli/cli.hpp"

namespace cli = exabot::cli;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::string default_name() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char b[64];
  std::strftime(b, sizeof(b), "exabot_bag_%Y_%m_%d-%H_%M_%S", &tm);
  return b;
}

struct RecordArgs {
  exabot::bag::RecorderOptions opt;
  std::string out = default_name();
  std::string json, compression = "none";
  std::vector<std::string> idl_dirs;
  double duration_s = 0;
  std::uint32_t domain = 0;
  bool domain_given = false;
  bool overwrite = false;
};

struct PlayArgs {
  exabot::bag::PlayerOptions opt;
  std::vector<std::string> remaps;
  std::vector<double> clock_hz;  // --clock [HZ]: empty when given without a value
  bool clock_given = false;
  bool domain_given = false;
};

struct InfoArgs {
  std::string file, json;
};

void add_record_flags(CLI::App& app, RecordArgs& r) {
  app.add_option("TOPIC", r.opt.topics, "ROS topics to record")->type_name("TOPIC ...");
  app.add_option("-o,--output", r.out,
                 "OUT ending in .mcap is the file; otherwise OUT is a directory that will hold OUT/<name>_0.mcap "
                 "(default OUT: exabot_bag_YYYY_MM_DD-HH_MM_SS)")
      ->type_name("OUT");
  app.add_flag("-a,--all", r.opt.all, "record every discovered topic");
  app.add_flag("--overwrite", r.overwrite,
               "replace the output file when it exists (without it, an existing file is refused, as ros2 bag does)");
  cli::add_choice(app, "--compression", r.compression, "none|zstd|lz4", "chunk compression (default none)",
                  {"none", "zstd", "lz4"});
  cli::add_number(app, "--compression-level", r.opt.writer.compression_level, "N", "0 = library default")
      ->check(cli::in_range(0, 22));
  cli::add_number(app, "--chunk-size", r.opt.writer.chunk_size_bytes, "BYTES",
                  "close a chunk at this many bytes (default 4194304)");
  cli::add_number(app, "--chunk-duration-ms", r.opt.writer.chunk_duration_ms, "MS",
                  "close a chunk when its first message is this old (1000)");
  cli::add_repeatable(app, "--idl-dir", r.idl_dirs, "DIR",
                      "also read .msg definitions from DIR/**/*.idl (repeatable)");
  cli::add_domain_flag(app, r.domain, "DDS domain (default $ROS_DOMAIN_ID or 0)");
  cli::add_duration_flag(app, r.duration_s, "stop after S seconds (default: at SIGINT/SIGTERM)");
  cli::add_json_flag(app, r.json, "write per-topic statistics as JSON");
}

void add_play_flags(CLI::App& app, PlayArgs& p) {
  app.add_option("FILE", p.opt.input_file, "the .mcap file")->required();
  cli::add_number(app, "-r,--rate", p.opt.rate, "X", "playback speed factor (default 1)");
  app.add_flag("-l,--loop", p.opt.loop, "start again at the end until stopped");
  app.add_option("--topics", p.opt.topics, "play only these topics")->type_name("T");
  cli::add_repeatable(app, "-m,--remap", p.remaps, "FROM:=TO", "publish topic FROM as TO (repeatable)");
  app.add_option("--clock", p.clock_hz, "publish /clock (rosgraph_msgs/Clock) at HZ (default 40) for use_sim_time")
      ->type_name("[HZ]")
      ->expected(0, 1)
      ->check(cli::number_check<double>());
  cli::add_domain_flag(app, p.opt.domain_id, "DDS domain (default $ROS_DOMAIN_ID or 0)");
  cli::add_number(app, "--wait-for-readers", p.opt.wait_for_readers_s, "S",
                  "wait until every writer has a reader, at most S s (default 0)");
  cli::add_number(app, "--delay", p.opt.start_delay_s, "S", "pause after creating the writers (default 0.3)");
}

void add_info_flags(CLI::App& app, InfoArgs& i) {
  app.add_option("FILE", i.file, "an .mcap file or a directory holding one")->type_name("FILE|DIR")->required();
  cli::add_json_flag(app, i.json, "write the summary as JSON");
}

int cmd_record(RecordArgs& r) {
  auto& opt = r.opt;
  opt.domain_id = r.domain_given ? r.domain : exabot::bag::domain_from_env();
  opt.writer.compression = exabot::bag::mcap::parse_compression(r.compression);
  const std::string& out = r.out;
  if (!opt.all && opt.topics.empty()) throw cli::UsageError("record: name at least one TOPIC or use --all");
  if (opt.all && !opt.topics.empty()) throw cli::UsageError("record: give TOPICs or --all, not both");
  namespace fs = std::filesystem;
  if (out.size() > 5 && out.substr(out.size() - 5) == ".mcap") {
    opt.output_file = out;
  } else {
    fs::create_directories(out);
    opt.output_file = (fs::path(out) / (fs::path(out).filename().string() + "_0.mcap")).string();
  }
  if (!r.overwrite && fs::exists(opt.output_file)) {
    throw cli::UsageError("record: output file '" + opt.output_file + "' already exists (pass --overwrite to replace it)");
  }
  exabot::bag::MsgDefinitions defs;
  defs.add_embedded();
  for (const auto& d : r.idl_dirs) defs.add_directory(d);
  try {
    opt.validate();
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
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
    if (r.duration_s > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= r.duration_s) break;
  }
  rec.stop();
  const auto stats = rec.stats();
  uint64_t drops = 0;
  cli::OrderedJson js;
  js["file"] = opt.output_file;
  js["bytes"] = rec.writer_stats().bytes_written;
  js["topics"] = cli::OrderedJson::array();
  for (const auto& st : stats) {
    drops += st.dropped + st.lost;
    std::cout << st.topic << " [" << st.type << "]: received " << st.received << ", written " << st.written
              << ", dropped " << st.dropped << ", lost " << st.lost << "\n";
    js["topics"].push_back({{"topic", st.topic},
                            {"type", st.type},
                            {"received", st.received},
                            {"written", st.written},
                            {"dropped", st.dropped},
                            {"lost", st.lost},
                            {"bytes", st.bytes}});
  }
  js["drops"] = drops;
  std::cout << "wrote " << opt.output_file << " (" << rec.writer_stats().messages << " messages, "
            << rec.writer_stats().bytes_written << " bytes); drops: " << drops << "\n";
  if (!r.json.empty()) cli::write_json(r.json, js);
  return 0;
}

int cmd_play(PlayArgs& p) {
  auto& opt = p.opt;
  if (!p.domain_given) opt.domain_id = exabot::bag::domain_from_env();
  for (const std::string& r : p.remaps) {
    const auto pos = r.find(":=");
    if (pos == std::string::npos || pos == 0 || pos + 2 == r.size()) {
      throw cli::UsageError("--remap: '" + r + "' is not FROM:=TO");
    }
    opt.remaps[r.substr(0, pos)] = r.substr(pos + 2);
  }
  opt.clock = p.clock_given;
  if (!p.clock_hz.empty()) opt.clock_hz = p.clock_hz.front();
  try {
    opt.validate();
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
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

int cmd_info(const InfoArgs& args) {
  const std::string& file = args.file;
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
  // Every chunk is read as `play` reads it, so that info never calls a file fine that play
  // would stop in (a flipped byte in a chunk fails its CRC or its decompression).
  const auto problems = r.verify();
  const size_t unchecked = r.chunks_without_crc();
  std::cout << "\nverified:    ";
  if (problems.empty()) {
    std::cout << "all " << inf.chunks.size() << " chunks read";
    if (unchecked > 0) std::cout << " (" << unchecked << " without a CRC: their content was not checked)";
  } else {
    std::cout << problems.size() << " of " << inf.chunks.size() << " chunks DAMAGED";
    for (const auto& p : problems) std::cout << "\n  chunk " << p.index << " at offset " << p.offset << ": " << p.reason;
  }
  std::cout << "\ntopics:\n";
  cli::OrderedJson js;
  js["file"] = file;
  js["size_bytes"] = inf.file_size_bytes;
  js["recovered"] = inf.recovered;
  js["recovery_note"] = inf.recovery_note;
  js["duration_s"] = duration_s;
  js["message_count"] = st.message_count;
  js["chunk_count"] = inf.chunks.size();
  js["chunks_without_crc"] = unchecked;
  js["damaged_chunks"] = cli::OrderedJson::array();
  for (const auto& p : problems) {
    js["damaged_chunks"].push_back({{"index", p.index}, {"offset", p.offset}, {"reason", p.reason}});
  }
  js["topics"] = cli::OrderedJson::array();
  for (const auto& [id, ch] : r.channels()) {
    const auto s = r.schemas().find(ch.schema_id);
    const std::string type = s != r.schemas().end() ? s->second.name : "(no schema)";
    const auto n = st.channel_message_counts.count(id) ? st.channel_message_counts.at(id) : 0;
    std::cout << "  " << ch.topic << "  [" << type << "]  " << n << " msgs  (" << ch.message_encoding << ")\n";
    js["topics"].push_back({{"topic", ch.topic}, {"type", type}, {"count", n}});
  }
  if (!args.json.empty()) cli::write_json(args.json, js);
  if (!problems.empty()) {
    std::cerr << "exabot_bag info: " << file << ": " << problems.size() << " damaged chunk(s); play stops at the first\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_bag", "record, play and inspect DDS traffic as MCAP (ros2 profile).");
  auto& root = app.root();
  root.require_subcommand(0, 1);
  RecordArgs rec;
  PlayArgs play;
  InfoArgs info;
  auto* record_cmd = root.add_subcommand(
      "record",
      "subscribes to the named ROS topics (or to every discovered topic with --all) and writes MCAP (ros2 profile); "
      "SIGINT/SIGTERM finish the file");
  add_record_flags(*record_cmd, rec);
  auto* play_cmd = root.add_subcommand("play", "republishes with the recorded timing and QoS");
  add_play_flags(*play_cmd, play);
  auto* info_cmd = root.add_subcommand(
      "info",
      "topics, types, message counts, duration, size; says whether the file was recovered (not closed properly; "
      "read up to the last whole chunk)");
  add_info_flags(*info_cmd, info);
  app.footer("`exabot_bag COMMAND --help` lists a command's flags. ROS_DOMAIN_ID is honoured; --domain overrides it.\n"
             "Exit status: 0 ok, 1 failed (file, DDS), 2 bad usage.");
  return app.run(argc, argv, [&]() -> int {
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    if (record_cmd->parsed()) {
      rec.domain_given = record_cmd->count("--domain") > 0;
      return cmd_record(rec);
    }
    if (play_cmd->parsed()) {
      play.domain_given = play_cmd->count("--domain") > 0;
      play.clock_given = play_cmd->count("--clock") > 0;
      return cmd_play(play);
    }
    if (info_cmd->parsed()) return cmd_info(info);
    throw cli::UsageError("name a command: record, play or info");
  });
}
