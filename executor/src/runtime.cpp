#include "runtime.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <cstring>

#include "exabot/executor/messages.hpp"
#include "frame_type_support.hpp"


namespace exabot::detail {

using eprosima::fastrtps::rtps::GUID_t;

std::string dds_topic_name(const std::string& ros_name) {
  return "rt" + ros_name;  // ros_name is absolute: "/x" -> "rt/x"
}

void validate_topic_name(const std::string& name, const std::string& where) {
  auto fail = [&](const std::string& why) {
    throw TopicNameError(where, "invalid topic name '" + name + "': " + why);
  };
  if (name.empty()) fail("empty");
  if (name.size() > 1 && name.back() == '/') fail("ends with '/'");
  if (name.find("//") != std::string::npos) fail("contains '//'");
  for (std::size_t i = 0; i < name.size(); ++i) {
    char c = name[i];
    bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' ||
              (c == '~' && i == 0);
    if (!ok) fail(std::string("character '") + c + "' is not allowed (letters, digits, '_', '/', leading '~')");
    bool token_start = i == 0 || name[i - 1] == '/';
    if (token_start && std::isdigit(static_cast<unsigned char>(c))) fail("a name token starts with a digit");
  }
  if (name[0] == '~' && name.size() > 1 && name[1] != '/') fail("'~' must be followed by '/'");
}

dds::DataWriterQos to_writer_qos(const QoS& q, bool data_sharing) {
  dds::DataWriterQos w = dds::DATAWRITER_QOS_DEFAULT;
  // Data sharing only where the runtime chose it (frames on a shared-memory participant); Fast
  // DDS' AUTO would otherwise also use it for every bounded type.
  if (data_sharing) w.data_sharing().automatic();
  else w.data_sharing().off();
  w.reliability().kind = q.reliability == QoS::Reliability::Reliable ? dds::RELIABLE_RELIABILITY_QOS
                                                                     : dds::BEST_EFFORT_RELIABILITY_QOS;
  w.durability().kind = q.durability == QoS::Durability::TransientLocal ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                        : dds::VOLATILE_DURABILITY_QOS;
  w.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  w.history().depth = q.depth;
  // Unbounded types (images) need dynamically reallocated payloads.
  w.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // Publish from the caller's thread (no extra copy into an async thread).
  w.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  if (q.reliability == QoS::Reliability::Reliable) {
    // Answer NACKs fast: a lost fragment of a camera frame should be resent within a frame period.
    w.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
    w.reliable_writer_qos().times.nackResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
    // A writer never blocks a component for long: a stuck reliable reader costs at most 5 ms.
    w.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 5'000'000);
  }
  return w;
}

dds::DataReaderQos to_reader_qos(const QoS& q, bool data_sharing) {
  dds::DataReaderQos r = dds::DATAREADER_QOS_DEFAULT;
  if (data_sharing) r.data_sharing().automatic();
  else r.data_sharing().off();
  bool reliable = q.reliability == QoS::Reliability::Reliable && !q.best_effort_readers;
  r.reliability().kind = reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  r.durability().kind = q.durability == QoS::Durability::TransientLocal ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                        : dds::VOLATILE_DURABILITY_QOS;
  r.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  r.history().depth = q.depth;
  r.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return r;
}

// ---------------------------------------------------------------- Runtime

namespace {
void parse_host_port(const std::string& s, std::string& host, uint32_t& port) {
  auto colon = s.rfind(':');
  if (colon == std::string::npos) throw CompositionError("discovery_server", "expected IP:PORT, got '" + s + "'");
  host = s.substr(0, colon);
  try {
    port = static_cast<uint32_t>(std::stoul(s.substr(colon + 1)));
  } catch (const std::exception&) {
    throw CompositionError("discovery_server", "bad port in '" + s + "'");
  }
}
}  // namespace

Runtime::Runtime(const RuntimeOptions& options)
    : options_(options),
      clock_(options.use_sim_time),
      dispatcher_(options.threads),
      timers_(dispatcher_, clock_) {
  using namespace eprosima::fastdds::rtps;
  dds::DomainParticipantQos pqos = dds::PARTICIPANT_QOS_DEFAULT;
  pqos.name(options.name);
  if (options.announce_ros_graph) {
    // ROS 2 graph tools read the enclave from the participant's USER_DATA.
    const std::string enclave = "enclave=/;";
    pqos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(), enclave.end()));
  }
  const std::string& t = options.transport;
  if (t == "camera" || t == "udp" || t == "shm") {
    pqos.transport().use_builtin_transports = false;
    // "camera" has no shared-memory transport (issue 15): a process stopped with SIGSTOP keeps
    // its SHM ports open but never reads them. Its full port rings hold buffers of the other
    // participants' segments, and the domain-wide SHM discovery port fills for everyone. So
    // after one such process (measured: stopped 25 s, then killed), a new participant on the
    // host found no writer at all (not even another executor's /cmd_vel) for over a minute.
    // Camera frames between processes go by data sharing, which needs no transport; the rest
    // goes over UDPv4 loopback. Measured with exabot_bench_transport inter_process (640x480
    // rgb8, 30 Hz, loaded 2-core VM): p50 0.22-0.31 ms either way.
    if (t == "shm") {
      auto shm = std::make_shared<SharedMemTransportDescriptor>();
      // 16 MiB: room for the fragments of many 640x480 rgb8 frames (900 KiB each; the default
      // 512 KiB segment is smaller than one frame).
      shm->segment_size(16 * 1024 * 1024);
      shm->max_message_size(4 * 1024 * 1024);
      pqos.transport().user_transports.push_back(shm);
    }
    if (t == "camera" || t == "udp") {
      auto udp = std::make_shared<UDPv4TransportDescriptor>();
      udp->sendBufferSize = 4 * 1024 * 1024;
      udp->receiveBufferSize = 4 * 1024 * 1024;
      // ROS_LOCALHOST_ONLY=1, as in ROS 2: traffic stays on the loopback interface.
      if (const char* lo = std::getenv("ROS_LOCALHOST_ONLY"); lo != nullptr && std::string(lo) == "1") {
        udp->interfaceWhiteList.emplace_back("127.0.0.1");
      }
      pqos.transport().user_transports.push_back(udp);
    }
    pqos.transport().send_socket_buffer_size = 4 * 1024 * 1024;
    pqos.transport().listen_socket_buffer_size = 4 * 1024 * 1024;
  } else if (t != "default") {
    throw CompositionError("transport", "unknown transport profile '" + t +
                                            "' (expected camera, default, udp or shm)");
  }
  if (!options.discovery_server.empty()) {
    std::string host;
    uint32_t port = 0;
    parse_host_port(options.discovery_server, host, port);
    auto& dc = pqos.wire_protocol().builtin.discovery_config;
    dc.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    eprosima::fastrtps::rtps::RemoteServerAttributes server;
    // The default GUID prefix of `fastdds discovery -i 0`.
    server.ReadguidPrefix("44.53.00.5f.45.50.52.4f.53.49.4d.41");
    eprosima::fastrtps::rtps::Locator_t loc;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, host);
    loc.port = port;
    server.metatrafficUnicastLocatorList.push_back(loc);
    dc.m_DiscoveryServers.push_back(server);
  }
  participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<dds::DomainId_t>(options.domain_id), pqos);
  if (participant_ == nullptr) {
    throw RuntimeError("executor", "could not create the DDS participant on domain " +
                                       std::to_string(options.domain_id));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
}

Runtime::~Runtime() {
  timers_.stop();
  dispatcher_.stop();
  if (clock_sub_) clock_sub_->close();
  clock_sub_.reset();
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

std::shared_ptr<TopicEntry> Runtime::topic(const std::string& ros_name, const TypeOps& ops) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  auto it = topics_.find(ros_name);
  if (it != topics_.end()) {
    if (it->second->type_name != ops.type_name) {
      throw ComponentError("topic '" + ros_name + "'", "already used with type " + it->second->type_name +
                                                           ", now requested with " + ops.type_name);
    }
    return it->second;
  }
  eprosima::fastdds::dds::TopicDataType* support = ops.make_type_support();
  static const std::string image_type_name = type_ops<sensor_msgs::msg::Image>().type_name;
  const bool frames = frames_by_data_sharing() && ops.type_name == image_type_name;
  const bool large = !frames && support->m_typeSize > kPreallocatedPayloadLimitBytes;
  if (frames) support = new BoundedFrameTypeSupport(support, kFrameMaxSerializedBytes);
  dds::TypeSupport type(support);
  type.register_type(participant_);  // idempotent for the same type name
  auto entry = std::make_shared<TopicEntry>();
  entry->data_sharing = frames;
  entry->dynamic_payloads = large;
  entry->ros_name = ros_name;
  entry->type_name = ops.type_name;
  entry->topic = participant_->create_topic(dds_topic_name(ros_name), ops.type_name, dds::TOPIC_QOS_DEFAULT);
  if (entry->topic == nullptr) {
    throw ComponentError("topic '" + ros_name + "'", "could not create the DDS topic");
  }
  topics_[ros_name] = entry;
  return entry;
}

bool Runtime::is_local(const dds::InstanceHandle_t& handle) const {
  const auto& prefix = participant_->guid().guidPrefix;
  return std::memcmp(handle.value, prefix.value, prefix.size) == 0;
}

void Runtime::start_sim_clock() {
  if (!options_.use_sim_time || clock_sub_) return;
  clock_node_ = std::make_unique<ComponentNode>(*this, "_clock", "/", YAML::Node(),
                                                std::map<std::string, std::string>{},
                                                std::map<std::string, YAML::Node>{});
  QoS q = QoS::default_profile();
  q.reliability = QoS::Reliability::BestEffort;  // as rclcpp's time source
  q.depth = 1;
  TypeOps ops = type_ops<rosgraph_msgs::msg::Clock>();
  clock_sub_ = std::make_shared<SubscriptionImpl>(
      *this, *clock_node_, "/clock", ops, q, [this](const std::shared_ptr<const void>& m) {
        auto c = std::static_pointer_cast<const rosgraph_msgs::msg::Clock>(m);
        clock_.set_sim_time(Time::from_msg(c->clock()));
        timers_.notify_clock();
      });
}

namespace {
void fill_gid(rmw_dds_common::msg::Gid& gid, const GUID_t& guid) {
  std::array<uint8_t, 24> data{};
  std::memcpy(data.data(), guid.guidPrefix.value, 12);
  std::memcpy(data.data() + 12, guid.entityId.value, 4);
  gid.data(data);
}
}  // namespace

void Runtime::announce_graph(const std::vector<ComponentNode*>& nodes) {
  if (!options_.announce_ros_graph) return;
  if (graph_writer_ == nullptr) {
    TypeOps ops = type_ops<rmw_dds_common::msg::ParticipantEntitiesInfo>();
    dds::TypeSupport type(ops.make_type_support());
    type.register_type(participant_);
    graph_topic_ = participant_->create_topic("ros_discovery_info", ops.type_name, dds::TOPIC_QOS_DEFAULT);
    dds::DataWriterQos wq = to_writer_qos(QoS::transient_local(1));
    wq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;  // 0.5 MB bound
    graph_writer_ = publisher_->create_datawriter(graph_topic_, wq);
  }
  rmw_dds_common::msg::ParticipantEntitiesInfo info;
  fill_gid(info.gid(), participant_->guid());
  for (ComponentNode* n : nodes) {
    rmw_dds_common::msg::NodeEntitiesInfo node;
    node.node_namespace(n->ns);
    node.node_name(n->name);
    for (auto& s : n->subscriptions) {
      if (s->reader_ == nullptr) continue;
      rmw_dds_common::msg::Gid g;
      fill_gid(g, s->reader_->guid());
      node.reader_gid_seq().push_back(g);
    }
    for (auto& p : n->publishers) {
      if (p->writer_ == nullptr) continue;
      rmw_dds_common::msg::Gid g;
      fill_gid(g, p->writer_->guid());
      node.writer_gid_seq().push_back(g);
    }
    // Services and clients as rmw_fastrtps lists them: the request reader and reply writer of a
    // server, the reply reader and request writer of a client (`ros2 node info`).
    auto add = [](auto& seq, const GUID_t& guid) {
      rmw_dds_common::msg::Gid g;
      fill_gid(g, guid);
      seq.push_back(g);
    };
    for (auto& s : n->services) {
      if (s->request_reader_ != nullptr) add(node.reader_gid_seq(), s->request_reader_->guid());
      if (s->reply_writer_ != nullptr) add(node.writer_gid_seq(), s->reply_writer_->guid());
    }
    for (auto& c : n->clients) {
      if (c->reply_reader_ != nullptr) add(node.reader_gid_seq(), c->reply_reader_->guid());
      if (c->request_writer_ != nullptr) add(node.writer_gid_seq(), c->request_writer_->guid());
    }
    info.node_entities_info_seq().push_back(node);
  }
  graph_writer_->write(&info);
}

void Runtime::request_shutdown(const std::string& reason, int exit_code) {
  {
    std::lock_guard<std::mutex> lock(shutdown_mutex_);
    if (shutdown_) return;
    exit_code_ = exit_code;
    shutdown_ = true;
  }
  if (!reason.empty()) Logger("executor").info("shutdown requested: " + reason);
  shutdown_cv_.notify_all();
}

int Runtime::wait_for_shutdown() {
  std::unique_lock<std::mutex> lock(shutdown_mutex_);
  shutdown_cv_.wait(lock, [this] { return shutdown_.load(); });
  return failed_ && exit_code_ == 0 ? 1 : exit_code_;
}

void Runtime::report_failure(const std::string& reason) {
  failed_ = true;
  Logger("executor").error("run failed: " + reason);
}

void Runtime::close_entities(ComponentNode& node) {
  for (auto& s : node.subscriptions) s->close();
  for (auto& p : node.publishers) p->close();
  for (auto& t : node.timers) t->cancelled = true;
  for (auto& s : node.services) s->close();
  for (auto& c : node.clients) c->close();
}

// ---------------------------------------------------------------- Publisher

PublisherImpl::PublisherImpl(Runtime& rt, std::string topic, TypeOps ops, QoS qos)
    : topic_(std::move(topic)), ops_(std::move(ops)), qos_(qos), rt_(rt) {
  entry_ = rt_.topic(topic_, ops_);
  ++entry_->local_publishers;
  dds::DataWriterQos wq = to_writer_qos(qos_, entry_->data_sharing && qos_.data_sharing);
  if (entry_->dynamic_payloads) wq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  writer_ = rt_.dds_publisher()->create_datawriter(entry_->topic, wq, this, dds::StatusMask::publication_matched());
  if (writer_ == nullptr) throw ComponentError("publisher '" + topic_ + "'", "could not create the DDS writer");
}

PublisherImpl::~PublisherImpl() { close(); }

void PublisherImpl::close() {
  if (writer_ != nullptr) {
    --entry_->local_publishers;
    writer_->set_listener(nullptr);
    rt_.dds_publisher()->delete_datawriter(writer_);
    writer_ = nullptr;
  }
}

void PublisherImpl::on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) {
  // Readers of this very executor get messages intra-process; count only the others.
  if (!rt_.is_local(s.last_subscription_handle)) matched_remote_ += s.current_count_change;
}

void PublisherImpl::publish(std::shared_ptr<const void> msg) {
  {
    std::lock_guard<std::mutex> lock(entry_->mutex);
    for (SubscriptionImpl* s : entry_->local_subscriptions) s->deliver(msg);
  }
  // Serialize only for readers in other processes; a TRANSIENT_LOCAL writer always keeps its
  // history in DDS so that late joiners elsewhere get it.
  if (writer_ != nullptr && (matched_remote_.load() > 0 || qos_.durability == QoS::Durability::TransientLocal)) {
    if (!writer_->write(const_cast<void*>(msg.get()))) {
      logger_.once(LogLevel::Warn, "write",
                   "publisher '" + topic_ + "': DDS write failed; readers in other processes miss this message" +
                       (entry_->data_sharing ? " (a frame over the " + std::to_string(kFrameMaxSerializedBytes >> 20) +
                                                   " MiB data-sharing bound is refused)"
                                             : std::string()));
    }
  }
}

std::size_t PublisherImpl::subscription_count() const {
  std::lock_guard<std::mutex> lock(entry_->mutex);
  return entry_->local_subscriptions.size() + static_cast<std::size_t>(std::max(0, matched_remote_.load()));
}

// ---------------------------------------------------------------- Subscription

SubscriptionImpl::SubscriptionImpl(Runtime& rt, ComponentNode& node, std::string topic, TypeOps ops, QoS qos,
                                   std::function<void(const std::shared_ptr<const void>&)> callback)
    : topic_(std::move(topic)), ops_(std::move(ops)), qos_(qos), rt_(rt), node_(node), callback_(std::move(callback)) {
  entry_ = rt_.topic(topic_, ops_);
  dds::DataReaderQos rq = to_reader_qos(qos_, entry_->data_sharing && qos_.data_sharing);
  if (entry_->dynamic_payloads) rq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  reader_ = rt_.dds_subscriber()->create_datareader(
      entry_->topic, rq, this, dds::StatusMask::data_available() << dds::StatusMask::subscription_matched());
  if (reader_ == nullptr) throw ComponentError("subscription '" + topic_ + "'", "could not create the DDS reader");
  std::lock_guard<std::mutex> lock(entry_->mutex);
  entry_->local_subscriptions.push_back(this);
}

SubscriptionImpl::~SubscriptionImpl() { close(); }

void SubscriptionImpl::close() {
  if (closed_.exchange(true)) return;
  {
    std::lock_guard<std::mutex> lock(entry_->mutex);
    auto& v = entry_->local_subscriptions;
    v.erase(std::remove(v.begin(), v.end(), this), v.end());
  }
  if (reader_ != nullptr) {
    reader_->set_listener(nullptr);
    rt_.dds_subscriber()->delete_datareader(reader_);
    reader_ = nullptr;
  }
}

void SubscriptionImpl::deliver(const std::shared_ptr<const void>& msg) {
  if (closed_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back(msg);
  // KEEP_LAST: a slow subscriber sees the newest `depth` messages, as over DDS.
  while (static_cast<int32_t>(pending_.size()) > std::max<int32_t>(1, qos_.depth)) {
    pending_.pop_front();
    ++dropped_;
  }
  if (!drain_posted_) {
    drain_posted_ = true;
    rt_.dispatcher().post(node_.strand, [this] { drain(); });
  }
}

void SubscriptionImpl::drain() {
  while (!closed_) {
    std::shared_ptr<const void> msg;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_.empty()) {
        drain_posted_ = false;
        return;
      }
      msg = std::move(pending_.front());
      pending_.pop_front();
    }
    callback_(msg);
  }
}

void SubscriptionImpl::on_data_available(dds::DataReader*) {
  // Listener thread: only schedule; the take and the user callback run on the executor.
  if (closed_ || take_posted_.exchange(true)) return;
  if (node_.name == "_clock") {  // the runtime's own clock reader: cheap, handle here
    take_posted_ = false;
    take_all();
    return;
  }
  rt_.dispatcher().post(node_.strand, [this] {
    take_posted_ = false;
    take_all();
  });
}

void SubscriptionImpl::take_all() {
  if (closed_ || reader_ == nullptr) return;
  dds::SampleInfo info;
  while (true) {
    std::shared_ptr<void> msg = recycled_message();
    if (reader_->take_next_sample(msg.get(), &info) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) break;
    if (!info.valid_data) continue;
    if (rt_.is_local(info.publication_handle)) continue;  // already delivered intra-process
    callback_(std::static_pointer_cast<const void>(msg));
  }
}

std::shared_ptr<void> SubscriptionImpl::recycled_message() {
  for (std::size_t i = 0; i < recycled_.size(); ++i) {
    auto& m = recycled_[(next_recycled_ + i) % recycled_.size()];
    if (!m) m = ops_.make_message();
    if (m.use_count() == 1) {
      next_recycled_ = (next_recycled_ + i + 1) % recycled_.size();
      return m;
    }
  }
  return ops_.make_message();  // every recycled one is still held by a slow callback
}

void SubscriptionImpl::on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) {
  if (!rt_.is_local(s.last_publication_handle)) matched_remote_ += s.current_count_change;
}

}  // namespace exabot::detail
