#include "ros_graph.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "exabot/bag/dds_support.hpp"
#include "exabot/bag/ros2_profile.hpp"

namespace exabot::rosgraph {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }
bool ends_with(const std::string& s, const std::string& t) {
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

std::string hex(const unsigned char* data, std::size_t n) {
  std::string out;
  char buf[3];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", data[i]);
    out += buf;
  }
  return out;
}

// "pkg::srv::dds_::Name_Request_" -> "pkg/srv/Name" (suffix "_Request_" or "_Response_").
std::optional<std::string> service_type_of(const std::string& dds_type, const std::string& suffix) {
  if (!ends_with(dds_type, suffix)) return std::nullopt;
  const auto t = bag::ros_type_from_dds(dds_type.substr(0, dds_type.size() - suffix.size()) + "_");
  if (!t || t->find("/srv/") == std::string::npos) return std::nullopt;
  return t;
}

// As exabot::bag::create_participant (shared memory + UDPv4), announcing itself more often: a
// short-lived tool that misses the first exchange with a running participant would otherwise
// wait for that one's next periodic announcement (Fast DDS default: every 3 s).
fdds::DomainParticipant* create_tool_participant(uint32_t domain, const std::string& name) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name(name);
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  shm->segment_size(4 * 1024 * 1024);
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(shm);
  qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.initial_announcements.count = 10;
  discovery.initial_announcements.period = eprosima::fastrtps::Duration_t(0, 100'000'000);
  discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(0, 500'000'000);
  auto* p = fdds::DomainParticipantFactory::get_instance()->create_participant(domain, qos);
  if (p == nullptr) throw std::runtime_error("Fast DDS could not create a participant on domain " + std::to_string(domain));
  return p;
}

}  // namespace

RosName ros_name_of(const std::string& dds_topic, const std::string& dds_type) {
  RosName out{EndpointKind::other, dds_topic, dds_type};
  if (starts_with(dds_topic, "rt/")) {
    out.kind = EndpointKind::topic;
    out.name = dds_topic.substr(2);
    if (auto t = bag::ros_type_from_dds(dds_type)) out.type = *t;
  } else if (starts_with(dds_topic, "rq/") && ends_with(dds_topic, "Request")) {
    out.kind = EndpointKind::service_request;
    out.name = dds_topic.substr(2, dds_topic.size() - 2 - 7);
    if (auto t = service_type_of(dds_type, "_Request_")) out.type = *t;
  } else if (starts_with(dds_topic, "rr/") && ends_with(dds_topic, "Reply")) {
    out.kind = EndpointKind::service_reply;
    out.name = dds_topic.substr(2, dds_topic.size() - 2 - 5);
    if (auto t = service_type_of(dds_type, "_Response_")) out.type = *t;
  }
  return out;
}

std::optional<std::pair<std::string, std::string>> service_dds_types(const std::string& ros_srv_type) {
  const auto a = ros_srv_type.find('/');
  const auto b = ros_srv_type.rfind('/');
  if (a == std::string::npos || a == 0 || b == a || b + 1 == ros_srv_type.size() ||
      ros_srv_type.substr(a, b - a + 1) != "/srv/") {
    return std::nullopt;
  }
  const std::string pkg = ros_srv_type.substr(0, a), name = ros_srv_type.substr(b + 1);
  for (const std::string& part : {pkg, name}) {
    for (char c : part) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return std::nullopt;
    }
  }
  return std::make_pair(pkg + "::srv::dds_::" + name + "_Request_", pkg + "::srv::dds_::" + name + "_Response_");
}

std::string request_topic(const std::string& service) { return "rq" + service + "Request"; }
std::string reply_topic(const std::string& service) { return "rr" + service + "Reply"; }

std::string guid_key(const rtps::GUID_t& guid) {
  unsigned char data[16];
  std::copy(guid.guidPrefix.value, guid.guidPrefix.value + 12, data);
  std::copy(guid.entityId.value, guid.entityId.value + 4, data + 12);
  return hex(data, 16);
}

std::string gid_key(const unsigned char* gid_data, std::size_t size) { return hex(gid_data, std::min<std::size_t>(size, 16)); }

// ---------------------------------------------------------------- Graph

class Graph::InfoListener : public fdds::DataReaderListener {
 public:
  explicit InfoListener(Graph& g) : graph_(g) {}
  void on_data_available(fdds::DataReader*) override { graph_.take_infos(); }

 private:
  Graph& graph_;
};

Graph::Graph(uint32_t domain, const std::string& participant_name) {
  // Created disabled, enabled once this listener is set: no discovery event is missed.
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantFactoryQos fq;
  factory->get_qos(fq);
  const bool autoenable = fq.entity_factory().autoenable_created_entities;
  fq.entity_factory().autoenable_created_entities = false;
  factory->set_qos(fq);
  try {
    participant_ = create_tool_participant(domain, participant_name);
  } catch (...) {
    fq.entity_factory().autoenable_created_entities = autoenable;
    factory->set_qos(fq);
    throw;
  }
  fq.entity_factory().autoenable_created_entities = autoenable;
  factory->set_qos(fq);
  own_prefix_ = hex(participant_->guid().guidPrefix.value, 12);
  participant_->set_listener(this, fdds::StatusMask::none());
  if (participant_->enable() != ReturnCode_t::RETCODE_OK) {
    participant_->set_listener(nullptr);
    bag::destroy_participant(participant_);
    throw std::runtime_error("Fast DDS could not enable the participant on domain " + std::to_string(domain));
  }

  fdds::TypeSupport type(new rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType());
  type.register_type(participant_);
  fdds::Topic* topic = participant_->create_topic("ros_discovery_info", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* sub = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;  // each writer's last announcement
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 100;  // a keyless topic: one history for the announcements of all participants
  q.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  info_listener_ = std::make_unique<InfoListener>(*this);
  if (topic == nullptr || sub == nullptr ||
      (info_reader_ = sub->create_datareader(topic, q, info_listener_.get())) == nullptr) {
    participant_->set_listener(nullptr);
    bag::destroy_participant(participant_);
    throw std::runtime_error("Fast DDS could not create the ros_discovery_info reader");
  }
}

Graph::~Graph() {
  if (info_reader_ != nullptr) info_reader_->set_listener(nullptr);
  participant_->set_listener(nullptr);
  bag::destroy_participant(participant_);
}

void Graph::take_infos() {
  rmw_dds_common::msg::ParticipantEntitiesInfo info;
  fdds::SampleInfo si;
  bool changed = false;
  while (info_reader_->take_next_sample(&info, &si) == ReturnCode_t::RETCODE_OK) {
    if (!si.valid_data) continue;
    const std::string prefix = hex(info.gid().data().data(), 12);
    std::vector<Node> nodes;
    for (const auto& n : info.node_entities_info_seq()) {
      Node node;
      node.ns = n.node_namespace().to_string();
      if (node.ns.empty()) node.ns = "/";
      node.name = n.node_name().to_string();
      for (const auto& g : n.reader_gid_seq()) node.reader_guids.push_back(gid_key(g.data().data(), g.data().size()));
      for (const auto& g : n.writer_gid_seq()) node.writer_guids.push_back(gid_key(g.data().data(), g.data().size()));
      nodes.push_back(std::move(node));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    infos_[prefix] = std::move(nodes);
    changed = true;
  }
  if (changed) cv_.notify_all();
}

namespace {
// The endpoint a discovery report describes (writer or reader data: the same fields).
template <class Data>
Endpoint endpoint_of(const Data& d, const std::string& key, bool writer) {
  Endpoint e;
  e.guid = key;
  e.prefix = key.substr(0, 24);
  e.dds_topic = d.topicName().to_string();
  e.dds_type = d.typeName().to_string();
  e.writer = writer;
  e.reliable = d.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = d.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
  return e;
}
}  // namespace

void Graph::update_endpoint(const std::string& key, bool present, Endpoint e) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!present) endpoints_.erase(key);
    else if (e.prefix != own_prefix_) endpoints_[key] = std::move(e);
  }
  cv_.notify_all();
}

void Graph::on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) {
  const std::string key = guid_key(info.info.guid());
  update_endpoint(key,
                  info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER ||
                      info.status == rtps::WriterDiscoveryInfo::CHANGED_QOS_WRITER,
                  endpoint_of(info.info, key, true));
}

void Graph::on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) {
  const std::string key = guid_key(info.info.guid());
  update_endpoint(key,
                  info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER ||
                      info.status == rtps::ReaderDiscoveryInfo::CHANGED_QOS_READER,
                  endpoint_of(info.info, key, false));
}

void Graph::on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) {
  const std::string prefix = hex(info.info.m_guid.guidPrefix.value, 12);
  if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (prefix != own_prefix_) participants_.insert(prefix);
    }
    cv_.notify_all();
    return;
  }
  if (info.status != rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT &&
      info.status != rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    participants_.erase(prefix);
    infos_.erase(prefix);
    for (auto it = endpoints_.begin(); it != endpoints_.end();) {
      it = it->second.prefix == prefix ? endpoints_.erase(it) : std::next(it);
    }
  }
  cv_.notify_all();
}

std::vector<Endpoint> Graph::endpoints() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Endpoint> out;
  for (const auto& [k, e] : endpoints_) out.push_back(e);
  return out;
}

std::vector<Node> Graph::nodes_locked() {
  std::vector<Node> out;
  for (const auto& [prefix, nodes] : infos_) out.insert(out.end(), nodes.begin(), nodes.end());
  std::sort(out.begin(), out.end(), [](const Node& a, const Node& b) { return a.full_name() < b.full_name(); });
  return out;
}

std::vector<Node> Graph::nodes() {
  std::lock_guard<std::mutex> lock(mutex_);
  return nodes_locked();
}

std::optional<Node> Graph::find_node(const std::string& full_name) {
  for (auto& n : nodes()) {
    if (n.full_name() == full_name) return n;
  }
  return std::nullopt;
}

NodeEndpoints Graph::endpoints_of(const Node& node) {
  std::lock_guard<std::mutex> lock(mutex_);
  NodeEndpoints out;
  const auto add = [&](const std::vector<std::string>& guids, bool writer) {
    for (const auto& g : guids) {
      const auto it = endpoints_.find(g);
      if (it == endpoints_.end()) continue;  // announced, not (yet) discovered
      const RosName r = ros_name_of(it->second.dds_topic, it->second.dds_type);
      switch (r.kind) {
        case EndpointKind::topic: (writer ? out.publishers : out.subscribers)[r.name] = r.type; break;
        // A server reads requests and writes replies; a client writes requests and reads replies.
        case EndpointKind::service_request: (writer ? out.service_clients : out.service_servers)[r.name] = r.type; break;
        case EndpointKind::service_reply: (writer ? out.service_servers : out.service_clients)[r.name] = r.type; break;
        case EndpointKind::other: break;
      }
    }
  };
  add(node.reader_guids, false);
  add(node.writer_guids, true);
  return out;
}

std::size_t Graph::undiscovered(const Node& node) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t missing = 0;
  for (const auto* guids : {&node.reader_guids, &node.writer_guids}) {
    for (const auto& g : *guids) missing += endpoints_.count(g) == 0 ? 1 : 0;
  }
  return missing;
}

std::map<std::string, std::string> Graph::services() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, std::string> out;
  for (const auto& [k, e] : endpoints_) {
    const RosName r = ros_name_of(e.dds_topic, e.dds_type);
    if (r.kind == EndpointKind::service_request || r.kind == EndpointKind::service_reply) out[r.name] = r.type;
  }
  return out;
}

bool Graph::settled_locked() {
  for (const auto& [guid, e] : endpoints_) {
    if (e.writer && e.dds_topic == "ros_discovery_info" && infos_.count(e.prefix) == 0) return false;
  }
  for (const auto& [prefix, nodes] : infos_) {
    for (const auto& n : nodes) {
      for (const auto* guids : {&n.reader_guids, &n.writer_guids}) {
        for (const auto& g : *guids) {
          if (endpoints_.count(g) == 0) return false;
        }
      }
    }
  }
  return true;
}

bool Graph::settled() {
  std::lock_guard<std::mutex> lock(mutex_);
  return settled_locked();
}

void Graph::wait_for_discovery(std::chrono::milliseconds at_least) {
  std::this_thread::sleep_for(at_least);
  if (wait_until([this] { return !participants_.empty(); }, kAnnouncementPeriod)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // its endpoints and announcement follow
  }
  wait_until([this] { return settled_locked(); }, std::max(at_least, kAnnouncementPeriod));
}

bool Graph::wait_until(const std::function<bool()>& ready, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, timeout, ready);
}

bool Graph::wait_for_node(const std::string& full_name, std::chrono::milliseconds timeout) {
  return wait_until(
      [&] {
        for (const auto& n : nodes_locked()) {
          if (n.full_name() == full_name) return true;
        }
        return false;
      },
      timeout);
}

}  // namespace exabot::rosgraph
