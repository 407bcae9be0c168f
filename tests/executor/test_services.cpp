// Services and clients of the component API over real Fast DDS (a claimed domain):
//   1. a typed server and client in one executor: the round trip, callbacks on the strands;
//   2. a client written with raw Fast DDS from the rmw_fastrtps mapping (not from our server's
//      code) calls our server: the reply's related sample identity is the request's sample
//      identity, its writer GUID replaced by the reply reader's GUID when the request names one;
//      ros_discovery_info lists the server's endpoints under its node;
//   3. our Client against a raw-DDS server written from the mapping, which also sends a decoy
//      reply for another client first, and against one that answers with the request's own
//      identity (a server that does not know reply reader GUIDs);
//   4. two clients of one service get only their own replies;
//   5. a deferred reply (a Responder kept by the server, sent later from another thread);
//   6. the bytes of a reply are the CDR of the ROS 2 type (rmw_fastrtps writes plain CDR).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/WriteParams.h>
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <thread>

#include "exabot/executor/executor.hpp"
#include "exabot/executor/service.hpp"
#include "exabot/testkit/test_domain.hpp"
#include "test_support.hpp"

using namespace exabot;
using namespace std::chrono_literals;
using exabot::testing::eventually;
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::SampleIdentity;
using eprosima::fastrtps::rtps::WriteParams;
using GoToPlace = exabot_msgs::srv::GoToPlace;
using SetBool = std_srvs::srv::SetBool;
using Trigger = std_srvs::srv::Trigger;

namespace exabot::testing {

// Serves ~/go_to_place (answers "going to <place>", refuses "") and ~/set_flag.
class ServiceTestServer : public Component {
 public:
  explicit ServiceTestServer(Context& ctx) {
    go_ = ctx.create_service<GoToPlace>("~/go_to_place", [this](const exabot_msgs::srv::GoToPlace_Request& rq,
                                                                 exabot_msgs::srv::GoToPlace_Response& rs) {
      const int now = ++concurrent;
      if (now > max_concurrent) max_concurrent = now;
      {
        std::lock_guard<std::mutex> lock(mutex);
        threads.push_back(std::this_thread::get_id());
        places.push_back(rq.place());
      }
      rs.accepted(!rq.place().empty());
      rs.message(rq.place().empty() ? "no place given" : "going to " + rq.place());
      --concurrent;
    });
    flag_ = ctx.create_service<SetBool>("~/set_flag", [this](const std_srvs::srv::SetBool_Request& rq,
                                                              std_srvs::srv::SetBool_Response& rs) {
      flag = rq.data();
      rs.success(true);
      rs.message(rq.data() ? "on" : "off");
    });
    // A deferred reply: the Responder is kept and sent later (by the test).
    later_ = ctx.create_service<Trigger>("~/later", [this](const std_srvs::srv::Trigger_Request&,
                                                            Service<Trigger>::Responder responder) {
      std::lock_guard<std::mutex> lock(mutex);
      held.push_back(std::move(responder));
    });
  }
  std::vector<Service<Trigger>::Responder> held;
  Service<Trigger>::SharedPtr later_;
  std::mutex mutex;
  std::vector<std::thread::id> threads;
  std::vector<std::string> places;
  std::atomic<int> concurrent{0}, max_concurrent{0};
  std::atomic<bool> flag{false};
  Service<GoToPlace>::SharedPtr go_;
  Service<SetBool>::SharedPtr flag_;
};

// A client of the service named by its parameter `service`.
class ServiceTestCaller : public Component {
 public:
  explicit ServiceTestCaller(Context& ctx)
      : client(ctx.create_client<GoToPlace>(ctx.declare<std::string>("service", "/server/go_to_place"))),
        trigger(ctx.create_client<Trigger>("/server/later")) {}
  Client<GoToPlace>::SharedPtr client;
  Client<Trigger>::SharedPtr trigger;
};

}  // namespace exabot::testing
EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::ServiceTestServer)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::ServiceTestCaller)

namespace {

std::string composition(const std::string& components, bool announce_graph = false) {
  return std::string("threads: 4\ntransport: default\nannounce_ros_graph: ") + (announce_graph ? "true" : "false") +
         "\ncomponents:\n" + components;
}
std::string server_yaml() {
  return "  - name: server\n    plugin: {library: builtin, class: exabot::testing::ServiceTestServer}\n";
}
std::string caller_yaml(const std::string& name, const std::string& service = "/server/go_to_place") {
  return "  - name: " + name + "\n    plugin: {library: builtin, class: exabot::testing::ServiceTestCaller}\n" +
         "    parameters: {service: " + service + "}\n";
}

// Responses one client got, in order.
struct Replies {
  std::mutex mutex;
  std::vector<std::shared_ptr<const exabot_msgs::srv::GoToPlace_Response>> got;
  std::vector<std::thread::id> threads;
  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return got.size();
  }
  std::function<void(std::shared_ptr<const exabot_msgs::srv::GoToPlace_Response>)> callback() {
    return [this](std::shared_ptr<const exabot_msgs::srv::GoToPlace_Response> r) {
      std::lock_guard<std::mutex> lock(mutex);
      got.push_back(std::move(r));
      threads.push_back(std::this_thread::get_id());
    };
  }
};

exabot_msgs::srv::GoToPlace_Request place(const std::string& p) {
  exabot_msgs::srv::GoToPlace_Request rq;
  rq.place(p);
  return rq;
}

// A DDS participant of the test, with no exabot code: what a ROS 2 process with rmw_fastrtps
// puts on the wire for one service, written from the mapping.
class RawParticipant {
 public:
  RawParticipant() {
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fdds::DomainId_t>(exabot::testing::claim_domain().id), fdds::PARTICIPANT_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~RawParticipant() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  fdds::Topic* topic(const std::string& name, fdds::TopicDataType* type) {
    fdds::TypeSupport ts(type);
    ts.register_type(participant_);
    return participant_->create_topic(name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  }
  // ROS 2's services QoS: reliable, volatile, keep_last 10.
  fdds::DataWriter* writer(fdds::Topic* t) {
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 10;
    return publisher_->create_datawriter(t, q);
  }
  fdds::DataReader* reader(fdds::Topic* t, bool transient_local = false) {
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind = transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 10;
    return subscriber_->create_datareader(t, q);
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

bool matched(fdds::DataWriter* w) {
  fdds::PublicationMatchedStatus s;
  w->get_publication_matched_status(s);
  return s.current_count > 0;
}
bool matched(fdds::DataReader* r) {
  fdds::SubscriptionMatchedStatus s;
  r->get_subscription_matched_status(s);
  return s.current_count > 0;
}

// Takes one valid sample into `data` (polling until `timeout`).
bool take_one(fdds::DataReader* r, void* data, fdds::SampleInfo& info, std::chrono::milliseconds timeout = 10s) {
  return eventually(
      [&] {
        while (r->take_next_sample(data, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
          if (info.valid_data) return true;
        }
        return false;
      },
      timeout);
}

TEST(Services, GivenATypedServerAndClientInOneExecutor_ThenTheClientGetsTheReplyOnItsStrand) {
  exabot::testing::claim_domain();
  Executor ex(parse_composition(composition(server_yaml() + caller_yaml("caller")), "t.yaml"));
  ex.load();
  ex.start();
  auto* server = dynamic_cast<exabot::testing::ServiceTestServer*>(ex.component("server"));
  auto* caller = dynamic_cast<exabot::testing::ServiceTestCaller*>(ex.component("caller"));
  ASSERT_TRUE(server && caller);
  EXPECT_EQ(server->go_->service_name(), "/server/go_to_place");  // "~/" under the component's name
  ASSERT_TRUE(caller->client->wait_for_service(10s));
  Replies replies;
  for (const char* p : {"kitchen", "", "dock"}) caller->client->call_async(place(p), replies.callback());
  ASSERT_TRUE(eventually([&] { return replies.size() == 3; })) << "replies: " << replies.size();
  std::lock_guard<std::mutex> lock(replies.mutex);
  // One server strand: requests answered in order, one at a time.
  EXPECT_EQ(replies.got[0]->message(), "going to kitchen");
  EXPECT_TRUE(replies.got[0]->accepted());
  EXPECT_FALSE(replies.got[1]->accepted());
  EXPECT_EQ(replies.got[1]->message(), "no place given");
  EXPECT_EQ(replies.got[2]->message(), "going to dock");
  EXPECT_EQ(server->max_concurrent.load(), 1);
  EXPECT_EQ(caller->client->pending_requests(), 0u);
  // Callbacks ran on executor threads, not on the caller's thread.
  for (auto id : replies.threads) EXPECT_NE(id, std::this_thread::get_id());
  for (auto id : server->threads) EXPECT_NE(id, std::this_thread::get_id());
  ex.shutdown();
}

// The 24-byte gid of ros_discovery_info (rmw_dds_common/msg/Gid) holds the GUID.
GUID_t guid_of(const rmw_dds_common::msg::Gid& gid) {
  GUID_t g;
  std::memcpy(g.guidPrefix.value, gid.data().data(), 12);
  std::memcpy(g.entityId.value, gid.data().data() + 12, 4);
  return g;
}
bool lists(const std::vector<rmw_dds_common::msg::Gid>& seq, const GUID_t& guid) {
  for (const auto& g : seq) {
    if (guid_of(g) == guid) return true;
  }
  return false;
}

TEST(Services, GivenARawDdsClientFromTheMapping_ThenTheReplyCarriesTheRequestIdentity) {
  exabot::testing::claim_domain();
  Executor ex(parse_composition(composition(server_yaml(), true), "t.yaml"));
  ex.load();
  ex.start();
  RawParticipant raw;
  // rmw_fastrtps' names: rq/<service>Request and rr/<service>Reply, ROS 2 type names.
  fdds::Topic* rq = raw.topic("rq/server/set_flagRequest", new std_srvs::srv::SetBool_RequestPubSubType());
  fdds::Topic* rr = raw.topic("rr/server/set_flagReply", new std_srvs::srv::SetBool_ResponsePubSubType());
  ASSERT_NE(rq, nullptr);
  ASSERT_NE(rr, nullptr);
  EXPECT_EQ(rq->get_type_name(), "std_srvs::srv::dds_::SetBool_Request_");
  EXPECT_EQ(rr->get_type_name(), "std_srvs::srv::dds_::SetBool_Response_");
  fdds::DataReader* reply_reader = raw.reader(rr);
  fdds::DataWriter* request_writer = raw.writer(rq);
  ASSERT_TRUE(eventually([&] { return matched(reply_reader) && matched(request_writer); }));

  // A request as rmw_fastrtps' client sends it: related_sample_identity.writer_guid = the GUID
  // of its reply reader.
  std_srvs::srv::SetBool_Request on;
  on.data(true);
  WriteParams params;
  params.related_sample_identity().writer_guid() = reply_reader->guid();
  ASSERT_TRUE(request_writer->write(&on, params));
  const SampleIdentity sent = params.sample_identity();
  EXPECT_EQ(sent.writer_guid(), request_writer->guid());

  std_srvs::srv::SetBool_Response reply;
  fdds::SampleInfo info;
  ASSERT_TRUE(take_one(reply_reader, &reply, info)) << "no reply";
  EXPECT_TRUE(reply.success());
  EXPECT_EQ(reply.message(), "on");
  // The reply's related sample identity: the request's sequence number, and the reply reader's
  // GUID in place of the request writer's.
  EXPECT_EQ(info.related_sample_identity.sequence_number(), sent.sequence_number());
  EXPECT_EQ(info.related_sample_identity.writer_guid(), reply_reader->guid());
  EXPECT_TRUE(dynamic_cast<exabot::testing::ServiceTestServer*>(ex.component("server"))->flag.load());

  // A request with no related identity (a client that does not name its reader): the reply's
  // related sample identity is exactly the request's sample identity.
  std_srvs::srv::SetBool_Request off;
  off.data(false);
  WriteParams plain;
  ASSERT_TRUE(request_writer->write(&off, plain));
  const SampleIdentity sent2 = plain.sample_identity();
  ASSERT_TRUE(take_one(reply_reader, &reply, info)) << "no reply to the second request";
  EXPECT_EQ(reply.message(), "off");
  EXPECT_EQ(info.related_sample_identity, sent2);
  EXPECT_EQ(info.related_sample_identity.writer_guid(), request_writer->guid());

  // ros_discovery_info lists the server's request reader and reply writer under its node (what
  // `ros2 node info` shows as a service server).
  fdds::PublicationMatchedStatus to_server;
  request_writer->get_publication_matched_status(to_server);
  fdds::SubscriptionMatchedStatus from_server;
  reply_reader->get_subscription_matched_status(from_server);
  const GUID_t server_reader = eprosima::fastrtps::rtps::iHandle2GUID(to_server.last_subscription_handle);
  const GUID_t server_writer = eprosima::fastrtps::rtps::iHandle2GUID(from_server.last_publication_handle);
  fdds::Topic* graph_topic =
      raw.topic("ros_discovery_info", new rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType());
  fdds::DataReader* graph = raw.reader(graph_topic, true);
  rmw_dds_common::msg::ParticipantEntitiesInfo entities;
  ASSERT_TRUE(take_one(graph, &entities, info)) << "no ros_discovery_info";
  ASSERT_EQ(entities.node_entities_info_seq().size(), 1u);
  const auto& node = entities.node_entities_info_seq()[0];
  EXPECT_EQ(node.node_name(), "server");
  EXPECT_TRUE(lists(node.reader_gid_seq(), server_reader)) << "the request reader of /server/set_flag";
  EXPECT_TRUE(lists(node.writer_gid_seq(), server_writer)) << "the reply writer of /server/set_flag";
  ex.shutdown();
}

TEST(Services, GivenARawDdsServerFromTheMapping_ThenOurClientGetsItsReplyAndNotAnotherClients) {
  exabot::testing::claim_domain();
  RawParticipant raw;
  fdds::Topic* rq = raw.topic("rq/raw/go_to_placeRequest", new exabot_msgs::srv::GoToPlace_RequestPubSubType());
  fdds::Topic* rr = raw.topic("rr/raw/go_to_placeReply", new exabot_msgs::srv::GoToPlace_ResponsePubSubType());
  fdds::DataReader* request_reader = raw.reader(rq);
  fdds::DataWriter* reply_writer = raw.writer(rr);

  Executor ex(parse_composition(composition(caller_yaml("caller", "/raw/go_to_place")), "t.yaml"));
  ex.load();
  ex.start();
  auto* caller = dynamic_cast<exabot::testing::ServiceTestCaller*>(ex.component("caller"));
  ASSERT_TRUE(caller);
  ASSERT_TRUE(caller->client->wait_for_service(10s));
  ASSERT_TRUE(eventually([&] { return matched(reply_writer); }));

  Replies replies;
  caller->client->call_async(place("lab"), replies.callback());
  exabot_msgs::srv::GoToPlace_Request request;
  fdds::SampleInfo info;
  ASSERT_TRUE(take_one(request_reader, &request, info)) << "no request";
  EXPECT_EQ(request.place(), "lab");
  // The server side of the mapping: the request's id, with the client's reply reader GUID (the
  // request's related_sample_identity.writer_guid) in place of the request writer's.
  const GUID_t reply_reader = info.related_sample_identity.writer_guid();
  ASSERT_NE(reply_reader, GUID_t::unknown()) << "the request names no reply reader";
  EXPECT_NE(reply_reader, info.sample_identity.writer_guid());
  SampleIdentity id = info.sample_identity;
  id.writer_guid() = reply_reader;

  // First a reply for another client (another GUID, same sequence number), then ours.
  exabot_msgs::srv::GoToPlace_Response decoy;
  decoy.message("decoy");
  WriteParams decoy_params;
  SampleIdentity other = id;
  other.writer_guid().guidPrefix.value[0] ^= 0x5a;
  decoy_params.related_sample_identity(other);
  ASSERT_TRUE(reply_writer->write(&decoy, decoy_params));
  exabot_msgs::srv::GoToPlace_Response real;
  real.accepted(true);
  real.message("real");
  WriteParams real_params;
  real_params.related_sample_identity(id);
  ASSERT_TRUE(reply_writer->write(&real, real_params));
  ASSERT_TRUE(eventually([&] { return replies.size() >= 1; })) << "no reply delivered";

  // A server that answers with the request's own identity (request writer GUID) reaches us too.
  caller->client->call_async(place("hall"), replies.callback());
  ASSERT_TRUE(take_one(request_reader, &request, info)) << "no second request";
  EXPECT_EQ(request.place(), "hall");
  exabot_msgs::srv::GoToPlace_Response second;
  second.message("by request writer");
  WriteParams second_params;
  second_params.related_sample_identity(info.sample_identity);
  ASSERT_TRUE(reply_writer->write(&second, second_params));
  ASSERT_TRUE(eventually([&] { return replies.size() >= 2; })) << "reply by request writer GUID not delivered";
  std::this_thread::sleep_for(200ms);  // a wrongly accepted decoy would have arrived by now too
  std::lock_guard<std::mutex> lock(replies.mutex);
  ASSERT_EQ(replies.got.size(), 2u);
  EXPECT_EQ(replies.got[0]->message(), "real");
  EXPECT_TRUE(replies.got[0]->accepted());
  EXPECT_EQ(replies.got[1]->message(), "by request writer");
  EXPECT_EQ(caller->client->pending_requests(), 0u);
  ex.shutdown();
}

TEST(Services, GivenTwoClientsOfOneService_ThenEachGetsOnlyItsOwnReplies) {
  exabot::testing::claim_domain();
  Executor ex(parse_composition(composition(server_yaml() + caller_yaml("a") + caller_yaml("b")), "t.yaml"));
  ex.load();
  ex.start();
  auto* a = dynamic_cast<exabot::testing::ServiceTestCaller*>(ex.component("a"));
  auto* b = dynamic_cast<exabot::testing::ServiceTestCaller*>(ex.component("b"));
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(a->client->wait_for_service(10s));
  ASSERT_TRUE(b->client->wait_for_service(10s));
  Replies ra, rb;
  constexpr int kCalls = 20;
  auto calls = [](exabot::testing::ServiceTestCaller* c, const std::string& prefix, Replies& r) {
    for (int i = 0; i < kCalls; ++i) {
      std::string name = prefix;
      name.append(std::to_string(i));
      c->client->call_async(place(name), r.callback());
    }
  };
  std::thread ta([&] { calls(a, "a", ra); });
  std::thread tb([&] { calls(b, "b", rb); });
  ta.join();
  tb.join();
  ASSERT_TRUE(eventually([&] { return ra.size() == kCalls && rb.size() == kCalls; }))
      << "a got " << ra.size() << ", b got " << rb.size();
  std::this_thread::sleep_for(200ms);  // a reply delivered twice would have come by now
  for (auto* r : {&ra, &rb}) {
    std::lock_guard<std::mutex> lock(r->mutex);
    const std::string own = r == &ra ? "going to a" : "going to b";
    ASSERT_EQ(r->got.size(), static_cast<std::size_t>(kCalls));
    for (int i = 0; i < kCalls; ++i) EXPECT_EQ(r->got[i]->message(), own + std::to_string(i)) << "reply " << i;
  }
  ex.shutdown();
}

TEST(Services, GivenADeferredReply_ThenTheClientGetsItWhenTheResponderSends) {
  exabot::testing::claim_domain();
  Executor ex(parse_composition(composition(server_yaml() + caller_yaml("caller")), "t.yaml"));
  ex.load();
  ex.start();
  auto* server = dynamic_cast<exabot::testing::ServiceTestServer*>(ex.component("server"));
  auto* caller = dynamic_cast<exabot::testing::ServiceTestCaller*>(ex.component("caller"));
  ASSERT_TRUE(server && caller);
  ASSERT_TRUE(caller->trigger->wait_for_service(10s));
  std::mutex mutex;
  std::vector<std::string> got;
  caller->trigger->call_async(std_srvs::srv::Trigger_Request(),
                              [&](std::shared_ptr<const std_srvs::srv::Trigger_Response> r) {
                                std::lock_guard<std::mutex> lock(mutex);
                                got.push_back(r->message());
                              });
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lock(server->mutex);
    return server->held.size() == 1;
  }));
  std::this_thread::sleep_for(200ms);  // a reply sent when the callback returned would be here by now
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_TRUE(got.empty()) << "replied before the Responder sent";
  }
  EXPECT_EQ(caller->trigger->pending_requests(), 1u);
  std_srvs::srv::Trigger_Response done;
  done.success(true);
  done.message("done later");
  {
    std::lock_guard<std::mutex> lock(server->mutex);
    EXPECT_TRUE(static_cast<bool>(server->held[0]));
    server->held[0].send(done);  // from the test's thread: any thread may send
    EXPECT_FALSE(static_cast<bool>(server->held[0]));
    server->held[0].send(done);  // a second send does nothing
  }
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return !got.empty();
  }));
  std::this_thread::sleep_for(100ms);
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], "done later");
  ex.shutdown();
}

// Serialized bytes as a TopicDataType writes them (encapsulation header + CDR).
template <class PubSub, class Msg>
std::vector<uint8_t> serialized(const Msg& m) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<Msg*>(&m))());
  EXPECT_TRUE(type.serialize(const_cast<Msg*>(&m), &payload));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

TEST(Services, GivenASetBoolReply_ThenItsBytesAreTheRos2Cdr) {
  std_srvs::srv::SetBool_Response r;
  r.success(true);
  r.message("on");
  // CDR little endian: encapsulation 00 01 00 00; bool 01; pad to 4; uint32 length 3; "on\0".
  const std::vector<uint8_t> expected = {0x00, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,
                                         0x03, 0x00, 0x00, 0x00, 'o',  'n',  0x00};
  std::vector<uint8_t> got = serialized<std_srvs::srv::SetBool_ResponsePubSubType>(r);
  // The serializer may pad the payload to a multiple of 4 bytes.
  ASSERT_GE(got.size(), expected.size());
  EXPECT_EQ(std::vector<uint8_t>(got.begin(), got.begin() + static_cast<long>(expected.size())), expected);
  std_srvs::srv::Trigger_Request empty;
  // An empty request holds rosidl's one filler byte.
  EXPECT_EQ(serialized<std_srvs::srv::Trigger_RequestPubSubType>(empty).size() >= 5u, true);
}

}  // namespace
