#pragma once
// What the ROS 2 CLI calls "the graph", seen from one DDS participant: every discovered writer
// and reader (topic, type, QoS, GUID) and the nodes that ros_discovery_info announces
// (rmw_dds_common/msg/ParticipantEntitiesInfo: each node's name, namespace and the GIDs of its
// readers and writers), joined as rmw does for `ros2 node info` and `ros2 service list`.
//
// Name mapping (rmw_fastrtps, ROS 2's default): topic /x is DDS topic "rt/x"; service /s is the
// request topic "rq/sRequest" and the reply topic "rr/sReply"; type pkg/msg/T is
// "pkg::msg::dds_::T_", service type pkg/srv/S is "pkg::srv::dds_::S_Request_" / "S_Response_".
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace exabot::rosgraph {

// ---- names (no DDS) ----

enum class EndpointKind { topic, service_request, service_reply, other };

struct RosName {
  EndpointKind kind = EndpointKind::other;
  std::string name;  // "/cmd_vel", "/landmark_navigator/get_parameters"; the DDS name for `other`
  std::string type;  // "geometry_msgs/msg/Twist", "rcl_interfaces/srv/GetParameters"; DDS type if unknown
};
// Classifies a DDS topic and type as rmw_fastrtps names them.
RosName ros_name_of(const std::string& dds_topic, const std::string& dds_type);

// "pkg/srv/Name" -> {"pkg::srv::dds_::Name_Request_", "pkg::srv::dds_::Name_Response_"};
// nullopt for a text that is not pkg/srv/Name.
std::optional<std::pair<std::string, std::string>> service_dds_types(const std::string& ros_srv_type);
std::string request_topic(const std::string& service);  // "/a/b" -> "rq/a/bRequest"
std::string reply_topic(const std::string& service);    // "/a/b" -> "rr/a/bReply"

// 16 bytes of a GUID (prefix + entity id) as lower-case hex: the key joining a discovered
// endpoint with the GIDs of ros_discovery_info (24 bytes, the GUID then zeros).
std::string guid_key(const eprosima::fastrtps::rtps::GUID_t& guid);
std::string gid_key(const unsigned char* gid_data, std::size_t size);

// ---- the graph (DDS) ----

struct Endpoint {
  std::string guid;      // guid_key
  std::string prefix;    // hex of the 12-byte participant prefix
  std::string dds_topic, dds_type;
  bool writer = false;
  bool reliable = true, transient_local = false;
};

struct Node {
  std::string ns, name;  // "/", "landmark_navigator"
  std::string full_name() const { return ns == "/" ? "/" + name : ns + "/" + name; }
  std::vector<std::string> reader_guids, writer_guids;  // guid_key of each GID
};

// One node's endpoints as `ros2 node info` lists them: name -> type, sorted by name.
struct NodeEndpoints {
  std::map<std::string, std::string> subscribers, publishers, service_servers, service_clients;
};

class Graph : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  // Creates a participant named `participant_name` on `domain` (shared memory + UDPv4, as the
  // bag tools' participants) that listens from its first discovery event on, and reads
  // ros_discovery_info. Endpoints of this participant itself are left out of everything below.
  // Throws std::runtime_error when Fast DDS refuses.
  Graph(uint32_t domain, const std::string& participant_name);
  ~Graph() override;
  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;

  // The participant, for the tool's own endpoints (service clients).
  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }

  std::vector<Endpoint> endpoints();
  // Every node announced by a participant still alive, sorted by full name.
  std::vector<Node> nodes();
  std::optional<Node> find_node(const std::string& full_name);
  NodeEndpoints endpoints_of(const Node& node);
  // How many of the node's announced readers and writers discovery has not brought (yet).
  std::size_t undiscovered(const Node& node);
  // Service name -> type of every service with a request or reply endpoint (servers and clients).
  std::map<std::string, std::string> services();

  // Waits until `ready()` (called under the graph's lock, after each discovery event) or `timeout`.
  bool wait_until(const std::function<bool()>& ready, std::chrono::milliseconds timeout);
  // Discovery has settled for what it knows: every discovered ros_discovery_info writer's
  // announcement has arrived and every reader and writer announced in them is discovered.
  bool settled();
  // What `list` verbs wait for: `at_least`, then until settled() (at most `at_least` more); and
  // when no other participant is known by then, until one is, at most kAnnouncementPeriod more.
  // (Now and then the first exchange with a running participant is lost -- measured here: 4 of 20
  // `list --wait-s 1` runs saw nothing -- and the two meet at its next periodic announcement,
  // every 3 s with Fast DDS' defaults; 0 of 12 runs missed it with 3.5 s.)
  void wait_for_discovery(std::chrono::milliseconds at_least);
  static constexpr std::chrono::milliseconds kAnnouncementPeriod{3500};

  // Waits until a node named `full_name` is announced; false on timeout.
  bool wait_for_node(const std::string& full_name, std::chrono::milliseconds timeout);

  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

 private:
  class InfoListener;
  void take_infos();
  std::vector<Node> nodes_locked();
  bool settled_locked();
  // Records (present) or forgets one discovered endpoint; this participant's own are left out.
  void update_endpoint(const std::string& key, bool present, Endpoint e);

  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::string own_prefix_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, Endpoint> endpoints_;           // by guid
  std::map<std::string, std::vector<Node>> infos_;      // participant prefix -> its nodes
  std::set<std::string> participants_;                  // prefixes of the other participants
  std::unique_ptr<InfoListener> info_listener_;
  eprosima::fastdds::dds::DataReader* info_reader_ = nullptr;
};

}  // namespace exabot::rosgraph
