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
#include "exabot/executor/atomic_file.hpp"

namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono;

namespace {

const char* kUsage = R"(usage: exabot_topic list [--wait-s S]
       exabot_topic echo TOPIC [--count N] [--wait-s S] [--full]
       exabot_topic hz TOPIC [--duration-s S] [--wait-s S] [--json FILE]
       exabot_topic --help

list  every topic with a writer or reader on the domain (any DDS vendor): ROS name, ROS type,
      writer and reader counts. Waits S seconds (default 2) for discovery; echo and hz wait
      up to S seconds (default 5) for a writer of TOPIC.
echo  prints each message of TOPIC as YAML, decoded with the project's message definitions
      (arrays longer than 16 items are shortened unless --full). Stops after N messages.
hz    message rate of TOPIC every second, and the latency from header.stamp to reception
      (same host clock) for types that start with a std_msgs/Header; with --duration-s it ends
      after S seconds and prints a summary (and writes it to FILE as JSON with --json).

TOPIC is a ROS name (/camera/image_raw). ROS_DOMAIN_ID selects the domain.
exit status: 0 ok, 1 runtime error (e.g. topic never appeared), 2 bad usage.)";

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

int usage_error(const std::string& msg) {
  std::cerr << "exabot_topic: " << msg << " (see --help)\n";
  return 2;
}


}  // namespace

int main(int argc, char** argv) {
  Args a;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& s = args[i];
    auto need = [&](const char* what) -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(std::string(what) + " needs a value");
      return args[++i];
    };
    try {
      if (s == "--help" || s == "-h") {
        std::cout << kUsage << "\n";
        return 0;
      } else if (s == "--wait-s") a.wait_s = std::stod(need("--wait-s"));
      else if (s == "--duration-s") a.duration_s = std::stod(need("--duration-s"));
      else if (s == "--count") a.count = std::stol(need("--count"));
      else if (s == "--json") a.json = need("--json");
      else if (s == "--full") a.full = true;
      else if (!s.empty() && s[0] == '-') return usage_error("unknown option '" + s + "'");
      else if (a.verb.empty()) a.verb = s;
      else if (a.topic.empty()) a.topic = s;
      else return usage_error("unexpected argument '" + s + "'");
    } catch (const std::invalid_argument& e) {
      return usage_error(std::string("bad value: ") + e.what());
    }
  }
  if (a.verb != "list" && a.verb != "echo" && a.verb != "hz") return usage_error("expected list, echo or hz");
  if (a.wait_s < 0.0) a.wait_s = a.verb == "list" ? 2.0 : 5.0;
  if (a.verb != "list" && (a.topic.empty() || a.topic[0] != '/')) return usage_error(a.verb + " needs an absolute TOPIC such as /cmd_vel");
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
      std::ostringstream js;
      js << "{\"topic\": \"" << a.topic << "\", \"type\": \"" << full_type << "\", \"messages\": " << received
         << ", \"duration_s\": " << total_s << ", \"rate_hz\": " << received / total_s
         << ", \"latency_p50_ms\": " << pct(0.5) << ", \"latency_p99_ms\": " << pct(0.99) << "}\n";
      std::printf("summary: %ld messages in %.2f s (%.2f Hz)\n", received, total_s, received / total_s);
      if (!a.json.empty()) {
        try {
          exabot::write_file_atomically(a.json, js.str());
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
