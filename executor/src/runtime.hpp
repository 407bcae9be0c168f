#pragma once
// Internals of the component runtime: the DDS participant, topics, the intra-process manager,
// the strand dispatcher and the timer thread. Not part of the component API.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <yaml-cpp/yaml.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "exabot/executor/context.hpp"
#include "exabot/executor/executor.hpp"
#include "exabot/executor/runtime_options.hpp"

namespace exabot::detail {

namespace dds = eprosima::fastdds::dds;

// Runs posted work on a pool of threads; work posted to one strand runs one item at a time,
// in order (a mutually exclusive callback group).
class Dispatcher {
 public:
  struct Strand {
    std::deque<std::function<void()>> queue;
    bool scheduled = false;  // in the ready queue or being run
  };

  explicit Dispatcher(int threads) : thread_count_(threads < 1 ? 1 : threads) {}
  ~Dispatcher() { stop(); }
  std::shared_ptr<Strand> make_strand() { return std::make_shared<Strand>(); }
  void post(const std::shared_ptr<Strand>& strand, std::function<void()> work);
  void start();
  // Stops the threads after the items running now; items still queued are dropped.
  void stop();
  bool running() const { return running_; }

 private:
  void run();
  int thread_count_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<Strand>> ready_;
  std::vector<std::thread> threads_;
  bool running_ = false;
  bool stopping_ = false;
};

class TimerImpl {
 public:
  std::chrono::nanoseconds period{};
  bool sim_time = false;        // period measured on the context clock (simulated time)
  int64_t next_ns = 0;          // steady-clock ns (wall timers) or clock ns (sim timers)
  std::function<void()> callback;
  std::shared_ptr<Dispatcher::Strand> strand;
  std::atomic<bool> cancelled{false};
  std::atomic<bool> in_flight{false};  // a tick is queued or running: never pile up ticks
  class TimerManager* manager = nullptr;
};

// One thread that fires every timer of the executor onto its component's strand.
class TimerManager {
 public:
  TimerManager(Dispatcher& dispatcher, const Clock& clock) : dispatcher_(dispatcher), clock_(clock) {}
  ~TimerManager() { stop(); }
  void add(const std::shared_ptr<TimerImpl>& timer);
  void reset(TimerImpl& timer);
  void start();
  void stop();
  void notify_clock();  // simulated time advanced

 private:
  void run();
  int64_t now_for(const TimerImpl& t) const;
  Dispatcher& dispatcher_;
  const Clock& clock_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::shared_ptr<TimerImpl>> timers_;
  std::thread thread_;
  bool running_ = false;
  bool clock_changed_ = false;
};

class Runtime;
class ComponentNode;
class ParameterStore;  // parameter_server.hpp
struct TopicEntry;

class SubscriptionImpl : public dds::DataReaderListener {
 public:
  SubscriptionImpl(Runtime& rt, ComponentNode& node, std::string topic, TypeOps ops, QoS qos,
                   std::function<void(const std::shared_ptr<const void>&)> callback);
  ~SubscriptionImpl() override;
  // Intra-process delivery: queue (KEEP_LAST depth) and schedule on the component's strand.
  void deliver(const std::shared_ptr<const void>& msg);
  void on_data_available(dds::DataReader* reader) override;
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override;
  void close();

  const std::string topic_;
  const TypeOps ops_;
  const QoS qos_;
  dds::DataReader* reader_ = nullptr;
  std::atomic<int> matched_remote_{0};
  std::atomic<uint64_t> dropped_{0};
  std::shared_ptr<TopicEntry> entry_;

 private:
  void drain();
  void take_all();
  // A received message nobody holds any more (use_count() == 1), or a new one: taking into a
  // recycled message reuses its buffers, so a camera frame costs no allocation, page faults or
  // zero-filling of 900 KB per take. Used only on the component's strand.
  std::shared_ptr<void> recycled_message();
  std::array<std::shared_ptr<void>, 4> recycled_;
  std::size_t next_recycled_ = 0;
  Runtime& rt_;
  ComponentNode& node_;
  std::function<void(const std::shared_ptr<const void>&)> callback_;
  std::mutex mutex_;
  std::deque<std::shared_ptr<const void>> pending_;
  bool drain_posted_ = false;
  std::atomic<bool> take_posted_{false};
  std::atomic<bool> closed_{false};
};

class PublisherImpl : public dds::DataWriterListener {
 public:
  PublisherImpl(Runtime& rt, std::string topic, TypeOps ops, QoS qos);
  ~PublisherImpl() override;
  void publish(std::shared_ptr<const void> msg);
  std::size_t subscription_count() const;
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override;
  void close();

  const std::string topic_;
  const TypeOps ops_;
  const QoS qos_;
  dds::DataWriter* writer_ = nullptr;
  std::atomic<int> matched_remote_{0};

 private:
  Runtime& rt_;
  std::shared_ptr<TopicEntry> entry_;
  Logger logger_{"exabot_executor"};  // a failed DDS write is logged once per publisher
};

// A served service (service.cpp): a reader of rq/<service>Request and a writer of
// rr/<service>Reply, mapped as rmw_fastrtps does (executor/README.md, "Services").
class ServiceImpl : public dds::DataReaderListener, public dds::DataWriterListener,
                    public std::enable_shared_from_this<ServiceImpl> {
 public:
  ServiceImpl(Runtime& rt, ComponentNode& node, std::string name, ServiceOps ops, ServiceCallback callback);
  ~ServiceImpl() override;
  void open();  // creates the DDS entities (after construction: the listeners need shared_from_this)
  void on_data_available(dds::DataReader* reader) override;
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override;
  void close();

  const std::string name_;  // resolved ROS name, e.g. /mission/go_to_place
  const ServiceOps ops_;
  dds::DataReader* request_reader_ = nullptr;
  dds::DataWriter* reply_writer_ = nullptr;

  // Writes the reply to the request `id` (any thread; deferred replies come from elsewhere).
  void send_reply(const eprosima::fastrtps::rtps::SampleIdentity& id,
                  const eprosima::fastrtps::rtps::GUID_t& reply_reader, const void* response);

  struct Request {
    std::shared_ptr<void> message;
    eprosima::fastrtps::rtps::SampleIdentity id;  // what the reply's related_sample_identity says
    eprosima::fastrtps::rtps::GUID_t reply_reader;  // unknown() when the request names none
  };

 private:
  void drain();
  // Waits (bounded) until the reply writer has matched the client's reply reader, so that the
  // first reply to a client discovered a moment ago is not lost (volatile writer).
  void wait_for_reader(const eprosima::fastrtps::rtps::GUID_t& reader);
  Runtime& rt_;
  ComponentNode& node_;
  ServiceCallback callback_;
  std::mutex mutex_;  // matched_readers_
  std::condition_variable matched_cv_;
  std::set<eprosima::fastrtps::rtps::GUID_t> matched_readers_;
  std::mutex listener_mutex_;  // held by on_data_available while it takes; close() waits for it
  std::mutex writer_mutex_;    // a reply being written (deferred replies: any thread) vs close()
  std::mutex queue_mutex_;
  std::deque<Request> queue_;  // taken, not yet answered
  bool drain_posted_ = false;
  std::atomic<bool> closed_{false};
};

// A client of a service (service.cpp): a writer of rq/<service>Request and a reader of
// rr/<service>Reply.
class ClientImpl : public dds::DataReaderListener, public dds::DataWriterListener,
                   public std::enable_shared_from_this<ClientImpl> {
 public:
  ClientImpl(Runtime& rt, ComponentNode& node, std::string name, ServiceOps ops);
  ~ClientImpl() override;
  void open();
  void call(const void* request, std::function<void(const std::shared_ptr<const void>&)> callback);
  bool ready() const { return matched_writers_.load() > 0 && matched_readers_.load() > 0; }
  bool wait_ready(std::chrono::nanoseconds timeout) const;
  std::size_t pending() const;
  void on_data_available(dds::DataReader* reader) override;
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override;
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override;
  void close();

  const std::string name_;
  const ServiceOps ops_;
  dds::DataWriter* request_writer_ = nullptr;
  dds::DataReader* reply_reader_ = nullptr;

 private:
  void drain();
  Runtime& rt_;
  ComponentNode& node_;
  std::mutex listener_mutex_;  // held by on_data_available while it takes; close() waits for it
  std::mutex queue_mutex_;
  // Replies for this client, taken, not yet delivered: (sequence number, response).
  std::deque<std::pair<int64_t, std::shared_ptr<void>>> queue_;
  bool drain_posted_ = false;
  // Guards pending_ and is held across a request's write; never taken by a Fast DDS listener
  // (a listener may run under Fast DDS locks that write() needs).
  mutable std::mutex mutex_;
  mutable std::mutex ready_mutex_;  // the matched counts' wake-ups (listener threads)
  mutable std::condition_variable ready_cv_;
  // Sequence number of the request -> its response callback.
  std::map<int64_t, std::function<void(const std::shared_ptr<const void>&)>> pending_;
  eprosima::fastrtps::rtps::GUID_t writer_guid_;
  eprosima::fastrtps::rtps::GUID_t reader_guid_;
  std::atomic<int> matched_writers_{0};  // servers' request readers matched by our request writer
  std::atomic<int> matched_readers_{0};  // servers' reply writers matched by our reply reader
  std::atomic<bool> closed_{false};
};

// A topic of this process: the DDS topic and the local subscriptions of it.
struct TopicEntry {
  std::string ros_name;
  std::string type_name;
  dds::Topic* topic = nullptr;
  std::mutex mutex;
  std::vector<SubscriptionImpl*> local_subscriptions;
  std::atomic<int> local_publishers{0};
  bool data_sharing = false;  // the type is registered bounded: QoS with data_sharing use it
  // The type's maximum serialized size (fastddsgen's bound for unbounded members) is large
  // (e.g. rcl_interfaces/msg/ParameterEvent: MBs): its payloads are allocated on demand, since a
  // preallocating history would reserve and zero that much per sample when the writer or reader
  // is created (seconds per /parameter_events writer of keep_last 1000).
  bool dynamic_payloads = false;
};
// Above this maximum serialized size a topic's payloads are allocated on demand (TopicEntry).
inline constexpr uint32_t kPreallocatedPayloadLimitBytes = 256u * 1024u;

// One component's share of the runtime.
class ComponentNode {
 public:
  ComponentNode(Runtime& rt, std::string name, std::string ns, YAML::Node params,
                std::map<std::string, std::string> remaps, std::map<std::string, YAML::Node> qos);
  Runtime& runtime() { return rt_; }
  std::string name;
  std::string ns;
  Logger logger;
  YAML::Node given_params;                     // from the composition, its profiles and --set
  std::map<std::string, ParamOrigin> param_origins;  // where each given value came from
  std::set<std::string> consumed_params;
  std::vector<ParamDeclaration> declarations;
  std::map<std::string, std::string> remaps;   // from -> to, as written in the composition
  std::map<std::string, YAML::Node> qos_overrides;
  std::shared_ptr<Dispatcher::Strand> strand;
  std::vector<std::shared_ptr<PublisherImpl>> publishers;
  std::vector<std::shared_ptr<SubscriptionImpl>> subscriptions;
  std::vector<std::shared_ptr<TimerImpl>> timers;
  std::vector<std::shared_ptr<ServiceImpl>> services;
  std::vector<std::shared_ptr<ClientImpl>> clients;
  // Which parameters may change at run time and who takes them (parameter_server.hpp);
  // created by Context::allow_parameter_changes or the node's parameter server.
  std::shared_ptr<ParameterStore> parameter_store;

  // The folder a relative path in the given value of `key` resolves against ("": none, the
  // value stays as given).
  std::string origin_dir(const std::string& key, const YAML::Node& given) const;
  std::string resolve(const std::string& topic) const;
  QoS effective_qos(const std::string& requested_name, const std::string& resolved, QoS qos) const;

 private:
  Runtime& rt_;
};

class Runtime {
 public:
  explicit Runtime(const RuntimeOptions& options);
  ~Runtime();

  dds::DomainParticipant* participant() { return participant_; }
  std::shared_ptr<TopicEntry> topic(const std::string& ros_name, const TypeOps& ops);
  // The DDS topic `dds_name` (e.g. "rq/mission/go_to_placeRequest") of a service, created once.
  dds::Topic* service_topic(const std::string& dds_name, const TypeOps& ops);
  bool is_local(const dds::InstanceHandle_t& handle) const;
  Dispatcher& dispatcher() { return dispatcher_; }
  TimerManager& timers() { return timers_; }
  Clock& clock() { return clock_; }
  const RuntimeOptions& options() const { return options_; }
  // Transports camera and shm have shared memory: frames may then go by data sharing.
  bool frames_by_data_sharing() const { return options_.transport == "camera" || options_.transport == "shm"; }
  dds::Publisher* dds_publisher() { return publisher_; }
  dds::Subscriber* dds_subscriber() { return subscriber_; }

  void start_sim_clock();
  // Publishes ros_discovery_info (ParticipantEntitiesInfo) describing the components.
  void announce_graph(const std::vector<ComponentNode*>& nodes);

  void request_shutdown(const std::string& reason, int exit_code);

  // A component's run has failed (e.g. its output was not saved): logged as an error; the exit

  // status of wait_for_shutdown() / the executor becomes 1 however it ends (Ctrl-C included).

  void report_failure(const std::string& reason);

  bool failed() const { return failed_.load(); }
  // Blocks until request_shutdown or a signal; returns the exit code.
  int wait_for_shutdown();
  bool shutdown_requested() const { return shutdown_.load(); }
  void close_entities(ComponentNode& node);

 private:
  RuntimeOptions options_;
  Clock clock_;
  Dispatcher dispatcher_;
  TimerManager timers_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, std::shared_ptr<TopicEntry>> topics_;
  std::map<std::string, std::pair<dds::Topic*, std::string>> service_topics_;  // dds name -> topic, type
  std::unique_ptr<ComponentNode> clock_node_;
  std::shared_ptr<SubscriptionImpl> clock_sub_;
  dds::Topic* graph_topic_ = nullptr;
  dds::DataWriter* graph_writer_ = nullptr;
  std::mutex shutdown_mutex_;
  std::condition_variable shutdown_cv_;
  std::atomic<bool> shutdown_{false};
  int exit_code_ = 0;
  std::atomic<bool> failed_{false};  // report_failure(): the exit status is 1 however the run ends
};

// data_sharing: allow Fast DDS data sharing (only for a bounded frame type; see TopicEntry).
dds::DataWriterQos to_writer_qos(const QoS& q, bool data_sharing = false);
dds::DataReaderQos to_reader_qos(const QoS& q, bool data_sharing = false);
// "/camera/image_raw" -> "rt/camera/image_raw"
std::string dds_topic_name(const std::string& ros_name);

// The bound of the frame type (sensor_msgs/Image) that goes by data sharing: 8 MiB holds
// 1920x1080 rgba8 (8,294,400 bytes) plus header; larger frames are refused by the writer, not
// truncated. Each data-sharing writer keeps depth + 1 such slots in /dev/shm (24 MiB for the
// camera preset).
inline constexpr uint32_t kFrameMaxSerializedBytes = 8u * 1024u * 1024u;
// The text of a given parameter value that ParamOrigin::text records and compares.
std::string param_origin_text(const YAML::Node& value);
// Throws TopicNameError when `name` is not a valid ROS 2 topic name.
void validate_topic_name(const std::string& name, const std::string& where);

}  // namespace exabot::detail
