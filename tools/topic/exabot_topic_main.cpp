// exabot_topic: `ros2 topic` for this tree, for writers and readers of any vendor on the domain:
// list, info, type, find, echo, hz, bw, pub. Messages are decoded and encoded with the project's
// .msg definitions (exabot_cdr_text), so every type of idl/ works without compiled-in code.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "exabot/bag/dds_support.hpp"
#include "exabot/bag/msg_definitions.hpp"
#include "exabot/bag/raw_type.hpp"
#include "exabot/bag/ros2_profile.hpp"
#include "exabot/cdr_text/cdr_text.hpp"
#include "exabot/cdr_text/ros_name.hpp"
#include "exabot/cli/cli.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
namespace cli = exabot::cli;
using namespace std::chrono;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using Guid16 = std::array<uint8_t, 16>;  // GUID prefix (12) + entity id (4)

Guid16 guid_bytes(const rtps::GUID_t& g) {
  Guid16 b{};
  std::memcpy(b.data(), g.guidPrefix.value, 12);
  std::memcpy(b.data() + 12, g.entityId.value, 4);
  return b;
}

// One discovered writer or reader with the QoS it announced (discovery carries no history/depth).
struct Endpoint {
  bool writer = false;
  Guid16 guid{};
  std::string dds_topic, dds_type;
  bool reliable = true, transient_local = false, manual_by_topic = false;
  eprosima::fastrtps::Duration_t deadline, lifespan, lease;
};

struct NodeName {
  std::string ns, name;
};

// The graph: endpoints from DDS discovery, node names from ros_discovery_info (the
// rmw_dds_common/msg/ParticipantEntitiesInfo each ROS 2 participant publishes, latched).
class Graph : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    const auto& q = info.info.m_qos;
    update(info.info.guid(),
           info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER ||
               info.status == rtps::WriterDiscoveryInfo::CHANGED_QOS_WRITER,
           info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER, [&](Endpoint& e) {
             e.writer = true;
             e.dds_topic = info.info.topicName().to_string();
             e.dds_type = info.info.typeName().to_string();
             e.reliable = q.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
             e.transient_local = q.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
             e.manual_by_topic = q.m_liveliness.kind == fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
             e.deadline = q.m_deadline.period;
             e.lifespan = q.m_lifespan.duration;
             e.lease = q.m_liveliness.lease_duration;
           });
  }
  void on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    const auto& q = info.info.m_qos;
    update(info.info.guid(),
           info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER ||
               info.status == rtps::ReaderDiscoveryInfo::CHANGED_QOS_READER,
           info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER, [&](Endpoint& e) {
             e.writer = false;
             e.dds_topic = info.info.topicName().to_string();
             e.dds_type = info.info.typeName().to_string();
             e.reliable = q.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
             e.transient_local = q.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
             e.manual_by_topic = q.m_liveliness.kind == fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
             e.deadline = q.m_deadline.period;
             e.lifespan = q.m_lifespan.duration;
             e.lease = q.m_liveliness.lease_duration;
           });
  }

  // ros_discovery_info samples.
  void take_node_names(fdds::DataReader* reader) {
    exabot::bag::RawSample s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      try {
        const YAML::Node msg = exabot::cdr_text::decode_cdr(*defs_, kEntitiesInfoType, s.bytes);
        std::map<Guid16, NodeName> nodes;
        for (const auto& node : msg["node_entities_info_seq"]) {
          const NodeName n{node["node_namespace"].as<std::string>(), node["node_name"].as<std::string>()};
          for (const char* seq : {"reader_gid_seq", "writer_gid_seq"}) {
            for (const auto& gid : node[seq]) nodes[gid_bytes(gid["data"])] = n;
          }
        }
        std::lock_guard<std::mutex> lock(mutex_);
        node_of_participant_[gid_bytes(msg["gid"]["data"])] = std::move(nodes);
      } catch (const std::exception&) {
        // Not the layout this tree knows (another ROS 2 release): names stay unknown.
      }
    }
  }

  // Starts reading ros_discovery_info on `p` (needs the project's definitions in `defs`).
  void read_node_names(fdds::DomainParticipant* p, const exabot::bag::MsgDefinitions& defs) {
    defs_ = &defs;
    self_ = guid_bytes(p->guid());
    const std::string dds_type = exabot::bag::dds_type_from_ros(kEntitiesInfoType);
    fdds::TypeSupport ts(new exabot::bag::RawType(dds_type));
    ts.register_type(p);
    fdds::Topic* topic = p->create_topic("ros_discovery_info", dds_type, fdds::TOPIC_QOS_DEFAULT);
    fdds::Subscriber* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 100;  // one instance for every participant's announcement
    q.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    sub->create_datareader(topic, q, &node_names_);
  }
  void set_self(const rtps::GUID_t& participant) { self_ = guid_bytes(participant); }

  // Endpoints of other participants on ROS topics ("rt/..."), by GUID.
  std::vector<Endpoint> endpoints() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Endpoint> out;
    for (const auto& [g, e] : endpoints_) {
      if (std::memcmp(g.data(), self_.data(), 12) == 0) continue;  // this tool's own
      if (!exabot::bag::ros_topic_from_dds(e.dds_topic)) continue;
      out.push_back(e);
    }
    return out;
  }
  std::vector<Endpoint> endpoints_of(const std::string& ros_topic) {
    std::vector<Endpoint> out;
    const std::string dds_topic = exabot::bag::dds_topic_from_ros(ros_topic);
    for (const Endpoint& e : endpoints()) {
      if (e.dds_topic == dds_topic) out.push_back(e);
    }
    return out;
  }
  // Waits until `pred` holds for the endpoints, at most `timeout`; returns whether it held.
  bool wait_until(const std::function<bool(const std::vector<Endpoint>&)>& pred, duration<double> timeout) {
    const auto end = steady_clock::now() + duration_cast<steady_clock::duration>(timeout);
    while (!g_stop) {
      if (pred(endpoints())) return true;
      const auto now = steady_clock::now();
      if (now >= end) break;
      std::unique_lock<std::mutex> lock(mutex_);  // woken by discovery; 100 ms slices cover a missed wake-up
      cv_.wait_for(lock, std::min<steady_clock::duration>(end - now, milliseconds(100)));
    }
    return pred(endpoints());
  }
  std::optional<NodeName> node_of(const Guid16& endpoint) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [participant, nodes] : node_of_participant_) {
      if (std::memcmp(participant.data(), endpoint.data(), 12) != 0) continue;
      auto it = nodes.find(endpoint);
      if (it != nodes.end()) return it->second;
    }
    return std::nullopt;
  }

 private:
  static constexpr const char* kEntitiesInfoType = "rmw_dds_common/msg/ParticipantEntitiesInfo";

  struct NodeNamesListener : fdds::DataReaderListener {
    explicit NodeNamesListener(Graph& g) : graph(g) {}
    void on_data_available(fdds::DataReader* reader) override { graph.take_node_names(reader); }
    Graph& graph;
  };
  NodeNamesListener node_names_{*this};

  static Guid16 gid_bytes(const YAML::Node& data) {
    Guid16 b{};
    for (std::size_t i = 0; i < b.size() && i < data.size(); ++i) b[i] = static_cast<uint8_t>(data[i].as<int>());
    return b;
  }

  void update(const rtps::GUID_t& guid, bool discovered, bool removed, const std::function<void(Endpoint&)>& fill) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const Guid16 key = guid_bytes(guid);
      if (discovered) {
        Endpoint& e = endpoints_[key];
        e.guid = key;
        fill(e);
      } else if (removed) {
        endpoints_.erase(key);
      }
    }
    cv_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<Guid16, Endpoint> endpoints_;
  std::map<Guid16, std::map<Guid16, NodeName>> node_of_participant_;
  const exabot::bag::MsgDefinitions* defs_ = nullptr;
  Guid16 self_{};
};

std::string ros_type(const std::string& dds_type) {
  auto t = exabot::bag::ros_type_from_dds(dds_type);
  return t ? *t : dds_type;
}

// The ROS types seen on a topic, sorted, each once.
std::vector<std::string> types_of(const std::vector<Endpoint>& eps) {
  std::set<std::string> types;
  for (const Endpoint& e : eps) types.insert(ros_type(e.dds_type));
  return {types.begin(), types.end()};
}

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : sep) + i;
  return s;
}

// rclpy's text for a QoS duration: "Infinite" or "<n> nanoseconds".
std::string duration_text(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return "Infinite";
  return std::to_string(static_cast<long long>(d.seconds) * 1000000000LL + d.nanosec) + " nanoseconds";
}

class RawListener : public fdds::DataReaderListener {
 public:
  std::function<void(const exabot::bag::RawSample&)> on_sample;
  void on_data_available(fdds::DataReader* reader) override {
    exabot::bag::RawSample s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && on_sample) on_sample(s);
    }
  }
};

struct Args {
  std::string verb, topic, type, values = "{}", json, field, reliability, durability;
  double wait_s = -1.0, duration_s = 0.0, rate_hz = 1.0;
  long count = 0, times = 0, window = 0, print_every = 1, wait_matching = -1, depth = 10;
  bool full = false, once = false, show_types = false, count_topics = false, verbose = false;
};

// Name of a topic as typed: resolved as ROS 2 does ("odom" -> "/odom"; "~" refused).
CLI::Validator ros_name_transform() {
  return CLI::Validator(
      [](std::string& t) -> std::string {
        std::string reason;
        const auto name = exabot::cdr_text::resolve_cli_name(t, &reason);
        if (!name) return reason;
        t = *name;
        return {};
      },
      "", "ros_name");
}

void add_wait(CLI::App& app, Args& a, const std::string& what) {
  cli::add_number(app, "--wait-s", a.wait_s, "S", what)->check(cli::in_range(0.0, 3600.0));
}

void add_qos_flags(CLI::App& app, Args& a, const std::string& reliability_default,
                   const std::string& durability_default) {
  cli::add_choice(app, "--qos-reliability", a.reliability, "KIND",
                  "reliable or best_effort (default: " + reliability_default + ")", {"reliable", "best_effort"});
  cli::add_choice(app, "--qos-durability", a.durability, "KIND",
                  "volatile or transient_local (default: " + durability_default + ")", {"volatile", "transient_local"});
}

void add_flags(cli::App& app, Args& a) {
  auto& root = app.root();
  root.require_subcommand(0, 1);
  const std::string topic_help = "topic name: /camera/image_raw, or relative (camera/image_raw = /camera/image_raw)";

  auto* list = root.add_subcommand("list", "the topics on the domain (writers or readers of any DDS vendor), sorted");
  list->add_flag("-t,--show-types", a.show_types, "append each topic's type: /odom [nav_msgs/msg/Odometry]");
  list->add_flag("-c,--count-topics", a.count_topics, "print only the number of topics");
  list->add_flag("-v,--verbose", a.verbose, "published and subscribed topics apart, with their endpoint counts");
  add_wait(*list, a, "wait S seconds for discovery (default 3.5: see below)");

  auto* info = root.add_subcommand("info", "TOPIC's type and its publisher and subscription counts");
  info->add_option("TOPIC", a.topic, topic_help)->required()->transform(ros_name_transform());
  info->add_flag(
      "-v,--verbose", a.verbose,
      "each endpoint: node name and namespace (from ros_discovery_info), GID and QoS as `ros2 topic info -v` "
      "prints them (History (Depth) is UNKNOWN: discovery does not carry it)");
  add_wait(*info, a, "wait up to S seconds for TOPIC to appear (default 4), then 0.5 s for its other endpoints");

  auto* type = root.add_subcommand("type", "the type of TOPIC (one line per type)");
  type->add_option("TOPIC", a.topic, topic_help)->required()->transform(ros_name_transform());
  add_wait(*type, a, "wait up to S seconds for TOPIC to appear (default 4)");

  auto* find = root.add_subcommand("find", "the topics of type TYPE, sorted");
  find->add_option("TYPE", a.type, "full ROS type: geometry_msgs/msg/Twist")->required();
  add_wait(*find, a, "wait S seconds for discovery (default 3.5: see below)");

  auto* echo = root.add_subcommand(
      "echo",
      "prints each message of TOPIC as YAML followed by '---', decoded with the project's message definitions (arrays "
      "longer than 16 items are shortened unless --full). The reader takes its QoS from TOPIC's writers, as ros2 "
      "does: reliable when all are reliable, transient_local when all are (a latched topic such as "
      "/cmd_mux/selected shows its last message at once)");
  echo->add_option("TOPIC", a.topic, topic_help)->required()->transform(ros_name_transform());
  echo->add_flag("--once", a.once, "print the first message and exit");
  echo->add_option("--field", a.field, "print only this member of each message: linear.x, header.stamp")
      ->type_name("A.B");
  cli::add_number(*echo, "--count", a.count, "N", "stop after N messages (default: until SIGINT)")
      ->check(cli::in_range(0L, std::numeric_limits<long>::max()));
  add_qos_flags(*echo, a, "reliable if every writer of TOPIC is", "transient_local if every writer of TOPIC is");
  add_wait(*echo, a, "wait up to S seconds for a writer of TOPIC (default 5)");
  echo->add_flag("--full", a.full, "print every array item");

  // hz and bw take the same flags: TOPIC, --window, --duration-s, --wait-s, --json.
  const auto add_rate_flags = [&](CLI::App& verb, const std::string& window_help) {
    verb.add_option("TOPIC", a.topic, topic_help)->required()->transform(ros_name_transform());
    cli::add_number(verb, "-w,--window", a.window, "N", window_help)->check(cli::in_range(2L, 1000000L));
    cli::add_duration_flag(verb, a.duration_s, "end after S seconds and print a summary (default: until SIGINT)");
    add_wait(verb, a, "wait up to S seconds for a writer of TOPIC (default 5)");
    cli::add_json_flag(verb, a.json, "write the summary to FILE as JSON (with --duration-s)");
  };

  auto* hz = root.add_subcommand(
      "hz",
      "message rate of TOPIC every second as `ros2 topic hz` prints it (over the last --window messages), and the "
      "latency from header.stamp to reception (same host clock) for types whose first field is a std_msgs/msg/Header");
  add_rate_flags(*hz, "messages the statistics cover (default 10000)");

  auto* bw = root.add_subcommand(
      "bw",
      "bandwidth of TOPIC every second as `ros2 topic bw` prints it: bytes/s over the last --window messages, and "
      "their mean, min and max serialized size (B, KB, MB of 1000)");
  add_rate_flags(*bw, "messages the numbers cover (default 100)");

  auto* pub = root.add_subcommand(
      "pub",
      "publishes VALUES (YAML, as `ros2 topic pub` takes it: '{linear: {x: 0.5}}') as a TYPE on TOPIC; missing "
      "fields take their defaults (0, false, '', [])");
  pub->add_option("TOPIC", a.topic, topic_help)->required()->transform(ros_name_transform());
  pub->add_option("TYPE", a.type, "full ROS type: geometry_msgs/msg/Twist")->required();
  pub->add_option("VALUES", a.values, "the message as YAML (default '{}': every field its default)");
  auto* once = pub->add_flag("-1,--once", a.once, "publish one message and exit");
  cli::add_number(*pub, "-r,--rate,--rate-hz", a.rate_hz, "HZ", "messages per second (default 1)")
      ->check(cli::in_range(0.001, 100000.0))
      ->excludes(once);
  cli::add_number(*pub, "-t,--times", a.times, "N", "publish N messages and exit (default: until SIGINT)")
      ->check(cli::in_range(1L, std::numeric_limits<long>::max()))
      ->excludes(once);
  cli::add_number(*pub, "-p,--print", a.print_every, "N", "print every N-th message published (0: none; default 1)")
      ->check(cli::in_range(0L, std::numeric_limits<long>::max()));
  cli::add_number(*pub, "-w,--wait-matching-subscriptions", a.wait_matching, "N",
                  "publish only once N subscriptions matched (default 1 with --once or --times, else 0)")
      ->check(cli::in_range(0L, 100000L));
  add_qos_flags(*pub, a, "reliable", "volatile");
  cli::add_number(*pub, "--qos-depth", a.depth, "N", "keep_last depth of the writer (default 10)")
      ->check(cli::in_range(1L, 100000L));
  add_wait(*pub, a, "wait up to S seconds for the matching subscriptions (default 10); exit 1 when they do not come");

  for (CLI::App* sub : {list, info, type, find, echo, hz, bw, pub})
    sub->callback([&a, sub] { a.verb = sub->get_name(); });
  app.footer(
      "ROS_DOMAIN_ID selects the domain. `exabot_topic VERB --help` lists a verb's flags. Names are resolved as ROS 2 "
      "resolves them for a node in the root namespace: odom = /odom. Discovery: a participant announces itself every "
      "3 s, and a tool that starts between two announcements may see nothing for up to 3 s, hence the defaults of "
      "--wait-s.\n"
      "Exit status: 0 ok, 1 runtime error (e.g. topic never appeared, nothing received), 2 bad usage.");
}

// ---------------------------------------------------------------- graph verbs

int run_list(Args& a, Graph& graph) {
  std::this_thread::sleep_for(duration<double>(a.wait_s));
  std::map<std::string, std::vector<Endpoint>> by_topic;
  for (const Endpoint& e : graph.endpoints()) by_topic[*exabot::bag::ros_topic_from_dds(e.dds_topic)].push_back(e);
  if (a.count_topics) {
    std::printf("%zu\n", by_topic.size());
    return 0;
  }
  if (a.verbose) {
    for (bool writers : {true, false}) {
      std::printf("%s topics:\n", writers ? "Published" : "Subscribed");
      for (const auto& [name, eps] : by_topic) {
        const auto n = std::count_if(eps.begin(), eps.end(), [&](const Endpoint& e) { return e.writer == writers; });
        if (n == 0) continue;
        std::printf(" * %s [%s] %ld %s%s\n", name.c_str(), join(types_of(eps), ", ").c_str(), static_cast<long>(n),
                    writers ? "publisher" : "subscriber", n > 1 ? "s" : "");
      }
      std::printf("\n");
    }
    return 0;
  }
  for (const auto& [name, eps] : by_topic) {
    if (a.show_types)
      std::printf("%s [%s]\n", name.c_str(), join(types_of(eps), ", ").c_str());
    else
      std::printf("%s\n", name.c_str());
  }
  return 0;
}

bool wait_for_topic(Args& a, Graph& graph) {
  const bool seen = graph.wait_until([&](const std::vector<Endpoint>&) { return !graph.endpoints_of(a.topic).empty(); },
                                     duration<double>(a.wait_s));
  if (!seen)
    std::cerr << "exabot_topic: Unknown topic '" << a.topic << "' (none appeared within " << a.wait_s << " s)\n";
  return seen;
}

int run_info(Args& a, Graph& graph) {
  if (!wait_for_topic(a, graph)) return 1;
  std::this_thread::sleep_for(milliseconds(500));  // the topic's other endpoints and ros_discovery_info
  const std::vector<Endpoint> eps = graph.endpoints_of(a.topic);
  std::vector<Endpoint> pubs, subs;
  for (const Endpoint& e : eps) (e.writer ? pubs : subs).push_back(e);
  std::printf("Type: %s\n", join(types_of(eps), "; ").c_str());
  if (!a.verbose) {
    std::printf("Publisher count: %zu\nSubscription count: %zu\n", pubs.size(), subs.size());
    return 0;
  }
  auto print = [&](const std::vector<Endpoint>& list, const char* kind) {
    for (const Endpoint& e : list) {
      const auto node = graph.node_of(e.guid);
      std::string gid;
      for (std::size_t i = 0; i < 24; ++i) {  // rmw gids hold 24 bytes (Humble): the GUID, then zeros
        char b[4];
        std::snprintf(b, sizeof b, "%s%02x", i ? "." : "", i < 16 ? e.guid[i] : 0);
        gid += b;
      }
      std::printf(
          "Node name: %s\nNode namespace: %s\nTopic type: %s\nEndpoint type: %s\nGID: %s\nQoS profile:\n"
          "  Reliability: %s\n  History (Depth): UNKNOWN\n  Durability: %s\n  Lifespan: %s\n  Deadline: %s\n"
          "  Liveliness: %s\n  Liveliness lease duration: %s\n\n",
          node ? node->name.c_str() : "_NODE_NAME_UNKNOWN_", node ? node->ns.c_str() : "_NODE_NAMESPACE_UNKNOWN_",
          ros_type(e.dds_type).c_str(), kind, gid.c_str(), e.reliable ? "RELIABLE" : "BEST_EFFORT",
          e.transient_local ? "TRANSIENT_LOCAL" : "VOLATILE", duration_text(e.lifespan).c_str(),
          duration_text(e.deadline).c_str(), e.manual_by_topic ? "MANUAL_BY_TOPIC" : "AUTOMATIC",
          duration_text(e.lease).c_str());
    }
  };
  std::printf("\nPublisher count: %zu\n\n", pubs.size());
  print(pubs, "PUBLISHER");
  std::printf("Subscription count: %zu\n\n", subs.size());
  print(subs, "SUBSCRIPTION");
  return 0;
}

int run_type(Args& a, Graph& graph) {
  if (!wait_for_topic(a, graph)) return 1;
  for (const std::string& t : types_of(graph.endpoints_of(a.topic))) std::printf("%s\n", t.c_str());
  return 0;
}

int run_find(Args& a, Graph& graph) {
  std::this_thread::sleep_for(duration<double>(a.wait_s));
  std::set<std::string> topics;
  for (const Endpoint& e : graph.endpoints()) {
    if (ros_type(e.dds_type) == a.type) topics.insert(*exabot::bag::ros_topic_from_dds(e.dds_topic));
  }
  for (const std::string& t : topics) std::printf("%s\n", t.c_str());
  return 0;
}

// ---------------------------------------------------------------- subscribing verbs

struct Stats {
  double mean = 0, min = 0, max = 0, stddev = 0;
};
Stats stats_of(const std::deque<double>& v) {
  Stats s;
  if (v.empty()) return s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.stddev += (x - s.mean) * (x - s.mean);
  s.stddev = std::sqrt(s.stddev / static_cast<double>(v.size()));
  return s;
}

// "1.23KB": the unit `ros2 topic bw` chooses from the rate, applied to every number of the line.
std::vector<std::string> bw_texts(double bytes_per_s, const std::vector<double>& values) {
  double scale = 1.0;
  const char* unit = "B";
  if (bytes_per_s >= 1e6) {
    scale = 1e6;
    unit = "MB";
  } else if (bytes_per_s >= 1e3) {
    scale = 1e3;
    unit = "KB";
  }
  std::vector<std::string> out;
  for (double v : values) {
    char b[64];
    std::snprintf(b, sizeof b, "%.2f%s", v / scale, unit);
    out.push_back(b);
  }
  return out;
}

int run_subscriber(Args& a, Graph& graph, fdds::DomainParticipant* participant, exabot::bag::MsgDefinitions& defs) {
  std::vector<Endpoint> writers;
  graph.wait_until(
      [&](const std::vector<Endpoint>&) {
        writers.clear();
        for (const Endpoint& e : graph.endpoints_of(a.topic)) {
          if (e.writer) writers.push_back(e);
        }
        return !writers.empty();
      },
      duration<double>(a.wait_s));
  if (writers.empty()) {
    std::cerr << "exabot_topic: no writer of " << a.topic << " appeared within " << a.wait_s << " s\n";
    return 1;
  }
  const std::string dds_type = writers.front().dds_type;
  const std::string type = ros_type(dds_type);
  const bool known = defs.has(type);
  exabot::cdr_text::PrintOptions po;
  if (a.full) po.max_array_items = SIZE_MAX;
  if (!a.field.empty()) {
    if (!known) throw cli::UsageError("--field: type " + type + " is not one of the project's definitions");
    try {
      po.field = exabot::cdr_text::field_path(defs, type, a.field);
    } catch (const exabot::cdr_text::CdrTextError& e) {
      throw cli::UsageError(std::string("--field: ") + e.what());
    }
  }
  const bool has_header = known && exabot::cdr_text::starts_with_header(defs, type);

  // QoS: as `ros2 topic echo` chooses it from the writers (echo only: hz and bw take any writer with
  // best effort, volatile, as ros2's sensor_data profile).
  bool reliable = false, transient_local = false;
  if (a.verb == "echo") {
    reliable = std::all_of(writers.begin(), writers.end(), [](const Endpoint& e) { return e.reliable; });
    transient_local = std::all_of(writers.begin(), writers.end(), [](const Endpoint& e) { return e.transient_local; });
    if (!a.reliability.empty()) reliable = a.reliability == "reliable";
    if (!a.durability.empty()) transient_local = a.durability == "transient_local";
  }
  fdds::TypeSupport ts(new exabot::bag::RawType(dds_type));
  ts.register_type(participant);
  fdds::Topic* topic =
      participant->create_topic(exabot::bag::dds_topic_from_ros(a.topic), dds_type, fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  rq.durability().kind = transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 5;  // ros2's sensor_data depth
  rq.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;

  RawListener listener;
  std::mutex m;
  long received = 0;
  const std::size_t window = static_cast<std::size_t>(a.window > 0 ? a.window : (a.verb == "hz" ? 10000 : 100));
  std::deque<double> arrivals_s, sizes, latencies_ms;  // the window's
  std::vector<double> all_latencies_ms;
  double first_arrival_s = -1, total_bytes = 0;
  const long limit = a.once ? 1 : a.count;
  if (a.verb == "echo") {
    if (!known) std::cerr << "exabot_topic: type " << type << " is not one of the project's; printing sizes only\n";
    listener.on_sample = [&](const exabot::bag::RawSample& s) {
      std::lock_guard<std::mutex> lock(m);
      if (limit > 0 && received >= limit) return;
      ++received;
      std::ostringstream os;
      if (known) {
        if (!exabot::cdr_text::print_cdr(defs, type, s.bytes, os, po)) os << "# (truncated message)\n";
      } else {
        os << "# " << s.bytes.size() << " bytes\n";
      }
      std::cout << os.str() << "---\n" << std::flush;
      if (limit > 0 && received >= limit) g_stop = true;
    };
  } else {
    listener.on_sample = [&](const exabot::bag::RawSample& s) {
      const double now_s = duration<double>(steady_clock::now().time_since_epoch()).count();
      std::lock_guard<std::mutex> lock(m);
      ++received;
      if (first_arrival_s < 0) first_arrival_s = now_s;
      total_bytes += static_cast<double>(s.bytes.size());
      arrivals_s.push_back(now_s);
      sizes.push_back(static_cast<double>(s.bytes.size()));
      if (has_header && s.bytes.size() >= 12) {
        int32_t sec;
        uint32_t nsec;
        std::memcpy(&sec, s.bytes.data() + 4, 4);
        std::memcpy(&nsec, s.bytes.data() + 8, 4);
        if (sec != 0 || nsec != 0) {
          const double wall = duration<double>(system_clock::now().time_since_epoch()).count();
          const double l = (wall - (sec + nsec * 1e-9)) * 1e3;
          latencies_ms.push_back(l);
          all_latencies_ms.push_back(l);
        }
      }
      // hz keeps window + 1 arrivals (window intervals); bw keeps window messages.
      while (arrivals_s.size() > window + (a.verb == "hz" ? 1 : 0)) arrivals_s.pop_front();
      while (sizes.size() > window) sizes.pop_front();
      while (latencies_ms.size() > window) latencies_ms.pop_front();
    };
  }
  fdds::DataReader* reader = sub->create_datareader(topic, rq, &listener);
  if (a.verb == "bw") std::printf("Subscribed to [%s]\n", a.topic.c_str());
  const auto start = steady_clock::now();
  auto last = start;
  while (!g_stop) {
    std::this_thread::sleep_for(milliseconds(20));
    const auto now = steady_clock::now();
    if (a.verb != "echo" && now - last >= seconds(1)) {
      last = now;
      std::lock_guard<std::mutex> lock(m);
      if (a.verb == "hz" && arrivals_s.size() >= 2) {
        std::deque<double> intervals;
        for (std::size_t i = 1; i < arrivals_s.size(); ++i) intervals.push_back(arrivals_s[i] - arrivals_s[i - 1]);
        const Stats st = stats_of(intervals);
        std::printf("average rate: %.3f\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %zu\n", 1.0 / st.mean, st.min,
                    st.max, st.stddev, intervals.size() + 1);
        if (!latencies_ms.empty()) {
          const Stats lt = stats_of(latencies_ms);
          std::printf("\tlatency (header.stamp to reception): mean %.3f ms min %.3f ms max %.3f ms\n", lt.mean, lt.min,
                      lt.max);
        }
      } else if (a.verb == "bw" && arrivals_s.size() >= 2) {
        const double now_s = duration<double>(now.time_since_epoch()).count();
        const Stats st = stats_of(sizes);
        double sum = 0;
        for (double x : sizes) sum += x;
        const double rate = now_s > arrivals_s.front() ? sum / (now_s - arrivals_s.front()) : 0.0;
        const auto t = bw_texts(rate, {rate, st.mean, st.min, st.max});
        std::printf("%s/s from %zu messages\n\tMessage size mean: %s min: %s max: %s\n", t[0].c_str(), sizes.size(),
                    t[1].c_str(), t[2].c_str(), t[3].c_str());
      }
      std::fflush(stdout);
    }
    if (a.duration_s > 0 && now - start >= duration<double>(a.duration_s)) break;
  }
  sub->delete_datareader(reader);
  if (a.verb == "echo") return 0;  // until SIGINT or the count: both a success

  std::lock_guard<std::mutex> lock(m);
  const double total_s = duration<double>(steady_clock::now() - start).count();
  cli::OrderedJson js = {{"topic", a.topic}, {"type", type}, {"messages", received}, {"duration_s", total_s}};
  if (a.verb == "hz") {
    std::vector<double> lat = all_latencies_ms;
    std::sort(lat.begin(), lat.end());
    auto pct = [&](double p) {
      return lat.empty() ? 0.0
                         : lat[std::min(lat.size() - 1, static_cast<std::size_t>(p * static_cast<double>(lat.size())))];
    };
    js["rate_hz"] = received / total_s;
    js["latency_messages"] = lat.size();
    js["latency_p50_ms"] = pct(0.5);
    js["latency_p99_ms"] = pct(0.99);
    std::printf("summary: %ld messages in %.2f s (%.2f Hz)", received, total_s, received / total_s);
    if (!lat.empty()) std::printf(", latency p50 %.3f ms p99 %.3f ms", pct(0.5), pct(0.99));
    std::printf("\n");
  } else {
    const Stats st = stats_of(sizes);
    js["bytes_per_s"] = total_bytes / total_s;
    js["size_mean_bytes"] = st.mean;
    js["size_min_bytes"] = st.min;
    js["size_max_bytes"] = st.max;
    std::printf("summary: %ld messages in %.2f s, %.0f B/s\n", received, total_s, total_bytes / total_s);
  }
  if (!a.json.empty()) cli::write_json(a.json, js);  // throws FileWriteError: exit 1
  return received == 0 ? 1 : 0;
}

// ---------------------------------------------------------------- pub

int run_pub(Args& a, fdds::DomainParticipant* participant, exabot::bag::MsgDefinitions& defs) {
  if (!defs.has(a.type))
    throw cli::UsageError("TYPE: '" + a.type + "' is not a type of the project's definitions (idl/)");
  exabot::bag::RawSample sample;
  try {
    sample.bytes = exabot::cdr_text::encode_cdr(defs, a.type, a.values);
  } catch (const exabot::cdr_text::CdrTextError& e) {
    throw cli::UsageError(std::string("VALUES: ") + e.what());
  }
  const std::string dds_type = exabot::bag::dds_type_from_ros(a.type);
  fdds::TypeSupport ts(new exabot::bag::RawType(dds_type));
  ts.register_type(participant);
  fdds::Topic* topic =
      participant->create_topic(exabot::bag::dds_topic_from_ros(a.topic), dds_type, fdds::TOPIC_QOS_DEFAULT);
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  const bool reliable = a.reliability != "best_effort";
  wq.reliability().kind = reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  wq.durability().kind =
      a.durability == "transient_local" ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wq.history().depth = static_cast<int32_t>(a.depth);
  wq.endpoint().history_memory_policy = rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  fdds::DataWriter* writer = publisher->create_datawriter(topic, wq);
  if (writer == nullptr) throw std::runtime_error("Fast DDS refused a writer of " + a.type + " on " + a.topic);

  const long times = a.once ? 1 : a.times;
  const long wait_matching = a.wait_matching >= 0 ? a.wait_matching : (times > 0 ? 1 : 0);
  const auto wait_end = steady_clock::now() + duration_cast<steady_clock::duration>(duration<double>(a.wait_s));
  fdds::PublicationMatchedStatus matched;
  while (!g_stop) {
    writer->get_publication_matched_status(matched);
    if (matched.current_count >= wait_matching) break;
    if (steady_clock::now() >= wait_end) {
      std::cerr << "exabot_topic: " << matched.current_count << " of " << wait_matching << " subscriptions of "
                << a.topic << " matched within " << a.wait_s << " s\n";
      return 1;
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
  const std::string repr = exabot::cdr_text::repr_cdr(defs, a.type, sample.bytes);
  std::printf("publisher: beginning loop\n");
  const auto period = duration_cast<steady_clock::duration>(duration<double>(1.0 / a.rate_hz));
  auto next = steady_clock::now();
  for (long i = 1; !g_stop && (times == 0 || i <= times); ++i) {
    if (!writer->write(&sample)) throw std::runtime_error("Fast DDS refused to write message #" + std::to_string(i));
    if (a.print_every > 0 && (i - 1) % a.print_every == 0) std::printf("publishing #%ld: %s\n\n", i, repr.c_str());
    std::fflush(stdout);
    if (times != 0 && i == times) break;
    next += period;
    while (!g_stop && steady_clock::now() < next)
      std::this_thread::sleep_for(std::min<steady_clock::duration>(next - steady_clock::now(), milliseconds(20)));
  }
  // Delivered before the writer goes: reliable readers acknowledge; best effort gets a moment.
  if (reliable)
    writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
  else
    std::this_thread::sleep_for(milliseconds(200));
  publisher->delete_datawriter(writer);
  return 0;
}

int run(Args& a) {
  if (a.verb.empty()) throw cli::UsageError("name a verb: list, info, type, find, echo, hz, bw or pub");
  if (a.wait_s < 0.0) {
    // Fast DDS participants announce themselves every 3 s; measured here, 1 start of this tool in 3
    // to 10 saw nothing for 1 s and waited for that announcement (never longer than 3 s in 30 runs).
    a.wait_s = (a.verb == "list" || a.verb == "find")   ? 3.5
               : (a.verb == "info" || a.verb == "type") ? 4.0
               : a.verb == "pub"                        ? 10.0
                                                        : 5.0;
  }
  if (!a.json.empty() && a.duration_s <= 0) throw cli::UsageError("--json needs --duration-s");
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  exabot::bag::MsgDefinitions defs;
  defs.add_embedded();
  Graph graph;
  fdds::DomainParticipant* participant =
      exabot::bag::create_participant(exabot::bag::domain_from_env(), 16 * 1024 * 1024, "exabot_topic");
  graph.set_self(participant->guid());
  participant->set_listener(&graph, fdds::StatusMask::none());
  if (a.verb == "info") graph.read_node_names(participant, defs);
  int rc = 0;
  try {
    if (a.verb == "list")
      rc = run_list(a, graph);
    else if (a.verb == "info")
      rc = run_info(a, graph);
    else if (a.verb == "type")
      rc = run_type(a, graph);
    else if (a.verb == "find")
      rc = run_find(a, graph);
    else if (a.verb == "pub")
      rc = run_pub(a, participant, defs);
    else
      rc = run_subscriber(a, graph, participant, defs);
  } catch (...) {
    participant->set_listener(nullptr);
    exabot::bag::destroy_participant(participant);
    throw;
  }
  participant->set_listener(nullptr);
  exabot::bag::destroy_participant(participant);
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_topic", "list, info, type, find, echo, hz, bw and pub of DDS topics, like `ros2 topic`.");
  Args a;
  add_flags(app, a);
  return app.run(argc, argv, [&] { return run(a); });
}
