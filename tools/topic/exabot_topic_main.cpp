// exabot_topic: list, echo and hz of DDS topics, ROS 2 style (like `ros2 topic`), for writers
// and readers of any vendor on the domain.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "cdr_printer.hpp"
#include "exabot/bag/dds_support.hpp"
#include "exabot/bag/msg_definitions.hpp"
#include "exabot/bag/raw_type.hpp"
#include "exabot/bag/ros2_profile.hpp"
#include "exabot/cli/cli.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace cli = exabot::cli;
using namespace std::chrono;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

struct Endpoint {
  std::string topic, type;
};

// Collects discovered writers and readers (listener thread) for list/echo/hz.
class Discovery : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string key = guid_text(info.info.guid());
    if (info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) {
      writers_[key] = {info.info.topicName().to_string(), info.info.typeName().to_string()};
    } else if (info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
      writers_.erase(key);
    }
    cv_.notify_all();
  }
  void on_subscriber_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string key = guid_text(info.info.guid());
    if (info.status == eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERED_READER) {
      readers_[key] = {info.info.topicName().to_string(), info.info.typeName().to_string()};
    } else if (info.status == eprosima::fastrtps::rtps::ReaderDiscoveryInfo::REMOVED_READER) {
      readers_.erase(key);
    }
  }
  // Waits until a writer of dds_topic is known; returns its DDS type name or "".
  std::string wait_writer_type(const std::string& dds_topic, milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    std::string type;
    cv_.wait_for(lock, timeout, [&] {
      for (auto& [k, e] : writers_) {
        if (e.topic == dds_topic) {
          type = e.type;
          return true;
        }
      }
      return g_stop.load();
    });
    return type;
  }
  std::map<std::string, Endpoint> writers() {
    std::lock_guard<std::mutex> lock(mutex_);
    return writers_;
  }
  std::map<std::string, Endpoint> readers() {
    std::lock_guard<std::mutex> lock(mutex_);
    return readers_;
  }

 private:
  static std::string guid_text(const eprosima::fastrtps::rtps::GUID_t& g) {
    std::ostringstream os;
    os << g;
    return os.str();
  }
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, Endpoint> writers_, readers_;
};

std::string ros_name(const std::string& dds_topic) {
  if (dds_topic.rfind("rt/", 0) == 0) return dds_topic.substr(2);
  return dds_topic;  // not a ROS topic (e.g. ros_discovery_info)
}

std::string ros_type(const std::string& dds_type) {
  auto t = exabot::bag::ros_type_from_dds(dds_type);
  return t ? *t : dds_type;
}

class RawListener : public fdds::DataReaderListener {
 public:
  std::function<void(const exabot::bag::RawSample&, const fdds::SampleInfo&)> on_sample;
  void on_data_available(fdds::DataReader* reader) override {
    exabot::bag::RawSample s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && on_sample) on_sample(s, info);
    }
  }
};

struct Args {
  std::string verb, topic, json;
  double wait_s = -1.0, duration_s = 0.0;  // wait_s < 0: the verb's default
  long count = 0;
  bool full = false;
};

void add_flags(cli::App& app, Args& a) {
  auto& root = app.root();
  root.require_subcommand(0, 1);
  auto topic_check = CLI::Validator(
      [](std::string& t) -> std::string {
        return !t.empty() && t[0] == '/' ? "" : "'" + t + "' is not an absolute ROS name such as /cmd_vel";
      },
      "", "ros_name");
  auto* list = root.add_subcommand(
      "list",
      "every topic with a writer or reader on the domain (any DDS vendor): ROS name, ROS type, writer and reader "
      "counts");
  cli::add_number(*list, "--wait-s", a.wait_s, "S", "wait S seconds for discovery (default 2)")
      ->check(cli::in_range(0.0, 3600.0));
  auto* echo = root.add_subcommand(
      "echo",
      "prints each message of TOPIC as YAML, decoded with the project's message definitions (arrays longer than 16 "
      "items are shortened unless --full)");
  echo->add_option("TOPIC", a.topic, "ROS name (/camera/image_raw)")->required()->check(topic_check);
  cli::add_number(*echo, "--count", a.count, "N", "stop after N messages (default: until SIGINT)")
      ->check(cli::in_range(0L, std::numeric_limits<long>::max()));
  cli::add_number(*echo, "--wait-s", a.wait_s, "S", "wait up to S seconds for a writer of TOPIC (default 5)")
      ->check(cli::in_range(0.0, 3600.0));
  echo->add_flag("--full", a.full, "print every array item");
  auto* hz = root.add_subcommand(
      "hz",
      "message rate of TOPIC every second, and the latency from header.stamp to reception (same host clock) for "
      "types that start with a std_msgs/Header");
  hz->add_option("TOPIC", a.topic, "ROS name (/camera/image_raw)")->required()->check(topic_check);
  cli::add_duration_flag(*hz, a.duration_s, "end after S seconds and print a summary (default: until SIGINT)");
  cli::add_number(*hz, "--wait-s", a.wait_s, "S", "wait up to S seconds for a writer of TOPIC (default 5)")
      ->check(cli::in_range(0.0, 3600.0));
  cli::add_json_flag(*hz, a.json, "write the summary to FILE as JSON (with --duration-s)");
  for (CLI::App* sub : {list, echo, hz}) sub->callback([&a, sub] { a.verb = sub->get_name(); });
  app.footer(
      "ROS_DOMAIN_ID selects the domain. `exabot_topic VERB --help` lists a verb's flags.\n"
      "Exit status: 0 ok, 1 runtime error (e.g. topic never appeared), 2 bad usage.");
}

int run(Args& a) {
  if (a.verb.empty()) throw cli::UsageError("name a verb: list, echo or hz");
  if (a.wait_s < 0.0) a.wait_s = a.verb == "list" ? 2.0 : 5.0;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  fdds::DomainParticipant* participant = nullptr;
  Discovery discovery;
  try {
    participant = exabot::bag::create_participant(exabot::bag::domain_from_env(), 16 * 1024 * 1024, "exabot_topic");
  } catch (const std::exception& e) {
    std::cerr << "exabot_topic: " << e.what() << "\n";
    return 1;
  }
  participant->set_listener(&discovery, fdds::StatusMask::none());
  int rc = 0;
  if (a.verb == "list") {
    std::this_thread::sleep_for(duration<double>(a.wait_s));
    std::map<std::pair<std::string, std::string>, std::pair<int, int>> table;
    for (auto& [k, e] : discovery.writers()) table[{ros_name(e.topic), ros_type(e.type)}].first++;
    for (auto& [k, e] : discovery.readers()) table[{ros_name(e.topic), ros_type(e.type)}].second++;
    for (auto& [key, counts] : table) {
      if (key.first.rfind("exabot_topic", 0) == 0) continue;
      std::printf("%-40s %-40s writers %d, readers %d\n", key.first.c_str(), key.second.c_str(), counts.first,
                  counts.second);
    }
  } else {
    std::string dds_topic = exabot::bag::dds_topic_from_ros(a.topic);
    std::string type = discovery.wait_writer_type(dds_topic, milliseconds(static_cast<long>(a.wait_s * 1000)));
    if (type.empty()) {
      std::cerr << "exabot_topic: no writer of " << a.topic << " appeared within " << a.wait_s << " s\n";
      exabot::bag::destroy_participant(participant);
      return 1;
    }
    exabot::bag::MsgDefinitions defs;
    defs.add_embedded();
    std::string full_type = ros_type(type);
    bool known = defs.has(full_type);
    bool has_header = known && defs.own_text(full_type).rfind("std_msgs/Header header", 0) == 0;
    fdds::TypeSupport ts(new exabot::bag::RawType(type));
    ts.register_type(participant);
    fdds::Topic* topic = participant->create_topic(dds_topic, type, fdds::TOPIC_QOS_DEFAULT);
    fdds::Subscriber* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;  // matches reliable and best-effort writers
    rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = 5;
    rq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    RawListener listener;
    std::mutex m;
    long received = 0, window_count = 0;
    std::vector<double> latencies_ms, window_lat;
    if (a.verb == "echo") {
      if (!known) std::cerr << "exabot_topic: type " << full_type << " is not one of the project's; printing sizes only\n";
      exabot::topic::PrintOptions po;
      if (a.full) po.max_array_items = SIZE_MAX;
      listener.on_sample = [&](const exabot::bag::RawSample& s, const fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(m);
        if (a.count > 0 && received >= a.count) return;
        ++received;
        if (known) {
          std::ostringstream os;
          if (!exabot::topic::print_cdr(defs, full_type, s.bytes, os, po)) os << "# (truncated message)\n";
          std::cout << os.str() << "---\n" << std::flush;
        } else {
          std::cout << "# " << s.bytes.size() << " bytes\n---\n" << std::flush;
        }
        if (a.count > 0 && received >= a.count) g_stop = true;
      };
    } else {
      listener.on_sample = [&](const exabot::bag::RawSample& s, const fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(m);
        ++received;
        ++window_count;
        if (has_header && s.bytes.size() >= 12) {
          int32_t sec;
          uint32_t nsec;
          std::memcpy(&sec, s.bytes.data() + 4, 4);
          std::memcpy(&nsec, s.bytes.data() + 8, 4);
          double stamp = sec + nsec * 1e-9;
          double now = duration<double>(system_clock::now().time_since_epoch()).count();
          if (stamp > 0) {
            latencies_ms.push_back((now - stamp) * 1e3);
            window_lat.push_back((now - stamp) * 1e3);
          }
        }
      };
    }
    fdds::DataReader* reader = sub->create_datareader(topic, rq, &listener);
    auto start = steady_clock::now();
    auto last = start;
    while (!g_stop) {
      std::this_thread::sleep_for(milliseconds(50));
      auto now = steady_clock::now();
      if (a.verb == "hz" && now - last >= seconds(1)) {
        std::lock_guard<std::mutex> lock(m);
        double dt = duration<double>(now - last).count();
        std::printf("%s: %.2f Hz", a.topic.c_str(), window_count / dt);
        if (!window_lat.empty()) {
          double mean = 0;
          for (double l : window_lat) mean += l;
          std::printf(", latency mean %.3f ms, max %.3f ms", mean / window_lat.size(),
                      *std::max_element(window_lat.begin(), window_lat.end()));
        }
        std::printf("\n");
        std::fflush(stdout);
        window_count = 0;
        window_lat.clear();
        last = now;
      }
      if (a.duration_s > 0 && now - start >= duration<double>(a.duration_s)) break;
    }
    sub->delete_datareader(reader);
    if (a.verb == "hz") {
      std::lock_guard<std::mutex> lock(m);
      double total_s = duration<double>(steady_clock::now() - start).count();
      std::sort(latencies_ms.begin(), latencies_ms.end());
      auto pct = [&](double p) {
        return latencies_ms.empty() ? 0.0 : latencies_ms[std::min(latencies_ms.size() - 1, static_cast<std::size_t>(p * latencies_ms.size()))];
      };
      const cli::OrderedJson js = {{"topic", a.topic},
                                   {"type", full_type},
                                   {"messages", received},
                                   {"duration_s", total_s},
                                   {"rate_hz", received / total_s},
                                   {"latency_p50_ms", pct(0.5)},
                                   {"latency_p99_ms", pct(0.99)}};
      std::printf("summary: %ld messages in %.2f s (%.2f Hz)\n", received, total_s, received / total_s);
      if (!a.json.empty()) {
        try {
          cli::write_json(a.json, js);
        } catch (const std::exception& e) {
          std::cerr << "exabot_topic: " << e.what() << "\n";
          rc = 1;
        }
      }
      if (received == 0) rc = 1;
    }
  }
  participant->set_listener(nullptr);
  exabot::bag::destroy_participant(participant);
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_topic", "list, echo and hz of DDS topics, like `ros2 topic`.");
  Args a;
  add_flags(app, a);
  return app.run(argc, argv, [&] { return run(a); });
}
