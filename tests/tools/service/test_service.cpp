// The raw service client (rmw_fastrtps' request/reply mapping) against a raw server written from
// the mapping, and exabot_service list / type / call against that server and a real executor.
#include <gtest/gtest.h>
#include <rcl_interfaces/srv/GetParametersPubSubTypes.h>
#include <std_srvs/srv/SetBoolPubSubTypes.h>

#include "../../executor/test_support.hpp"
#include "exabot/bag/dds_support.hpp"
#include "raw_service_server.hpp"
#include "ros_graph.hpp"
#include "service_client.hpp"
#include "typed_cdr.hpp"

using exabot::testing::Child;
using namespace std::chrono_literals;
namespace svc = exabot::service;

namespace {

const char* kReq = "std_srvs::srv::dds_::SetBool_Request_";
const char* kRep = "std_srvs::srv::dds_::SetBool_Response_";

// Answers SetBool with success = data and message "was true"/"was false".
std::vector<uint8_t> answer_set_bool(const std::vector<uint8_t>& bytes) {
  const auto req = svc::from_bytes<std_srvs::srv::SetBool_RequestPubSubType, std_srvs::srv::SetBool_Request>(bytes);
  std_srvs::srv::SetBool_Response rep;
  rep.success(req && req->data());
  rep.message(req ? (req->data() ? "was true" : "was false") : "undecodable request");
  return svc::to_bytes<std_srvs::srv::SetBool_ResponsePubSubType>(rep);
}

struct Participant {
  eprosima::fastdds::dds::DomainParticipant* p;
  explicit Participant(const std::string& name)
      : p(exabot::bag::create_participant(exabot::testing::claim_domain().id, 1024 * 1024, name)) {}
  ~Participant() { exabot::bag::destroy_participant(p); }
};

TEST(RawServiceClient, GivenRawServersFromTheMapping_WhenCalled_ThenTheIdentitiesFollowRmwFastrtpsAndOnlyTheirRepliesAreKept) {
  using Identity = exabot::testing::RawServiceServer::Identity;
  for (Identity identity : {Identity::reply_reader, Identity::request_writer}) {
    SCOPED_TRACE(identity == Identity::reply_reader ? "Humble server" : "pre-Galactic server");
    Participant server_side("raw_server"), client_side("raw_client");
    // decoy: before each reply the server writes one for another writer's request, same sequence number.
    exabot::testing::RawServiceServer server(server_side.p, "/robot/enable", kReq, kRep, answer_set_bool, true, identity);
    svc::RawServiceClient client(client_side.p, "/robot/enable", "std_srvs/srv/SetBool");
    ASSERT_TRUE(client.wait_for_service(10s));

    for (bool data : {true, false}) {
      std_srvs::srv::SetBool_Request req;
      req.data(data);
      const auto reply = client.call(svc::to_bytes<std_srvs::srv::SetBool_RequestPubSubType>(req), 10s);
      ASSERT_TRUE(reply.has_value());
      const auto rep = svc::from_bytes<std_srvs::srv::SetBool_ResponsePubSubType, std_srvs::srv::SetBool_Response>(*reply);
      ASSERT_TRUE(rep.has_value());
      EXPECT_EQ(rep->success(), data);
      EXPECT_EQ(rep->message(), data ? "was true" : "was false");
    }
    const auto seen = server.seen();
    ASSERT_EQ(seen.size(), 2u);
    for (const auto& s : seen) {
      // The request names the client's reply reader; its own identity is the request writer's.
      EXPECT_EQ(s.reply_reader, client.reply_reader_guid());
      EXPECT_EQ(s.sample_identity.writer_guid(), client.request_writer_guid());
      // Bytes: encapsulation XCDR1 little endian (00 01 00 00), then the bool.
      ASSERT_EQ(s.bytes.size(), 5u);
      EXPECT_EQ(s.bytes[0], 0x00);
      EXPECT_EQ(s.bytes[1], 0x01);
    }
    EXPECT_EQ(seen[1].sample_identity.sequence_number().to64long(),
              seen[0].sample_identity.sequence_number().to64long() + 1);
    EXPECT_EQ(client.foreign_replies(), 2u);  // both decoys dropped
    EXPECT_EQ(client.replies_naming_reader(), identity == Identity::reply_reader ? 2u : 0u);
  }
}

TEST(RawServiceClient, GivenNoServer_ThenItIsNotReadyAndACallGetsNoReply) {
  Participant client_side("raw_client");
  svc::RawServiceClient client(client_side.p, "/nobody/here", "std_srvs/srv/SetBool");
  EXPECT_FALSE(client.wait_for_service(300ms));
  EXPECT_FALSE(client.call({0, 1, 0, 0, 1}, 300ms).has_value());
  EXPECT_THROW(svc::RawServiceClient(client_side.p, "/x", "std_srvs/msg/SetBool"), svc::ServiceClientError);
}

TEST(ServiceNames, GivenRmwFastrtpsTopics_ThenTheyMapToServiceNamesAndTypes) {
  namespace rg = exabot::rosgraph;
  auto r = rg::ros_name_of("rq/navigator/get_parametersRequest", "rcl_interfaces::srv::dds_::GetParameters_Request_");
  EXPECT_EQ(r.kind, rg::EndpointKind::service_request);
  EXPECT_EQ(r.name, "/navigator/get_parameters");
  EXPECT_EQ(r.type, "rcl_interfaces/srv/GetParameters");
  r = rg::ros_name_of("rr/navigator/get_parametersReply", "rcl_interfaces::srv::dds_::GetParameters_Response_");
  EXPECT_EQ(r.kind, rg::EndpointKind::service_reply);
  EXPECT_EQ(r.name, "/navigator/get_parameters");
  EXPECT_EQ(r.type, "rcl_interfaces/srv/GetParameters");
  r = rg::ros_name_of("rt/cmd_vel", "geometry_msgs::msg::dds_::Twist_");
  EXPECT_EQ(r.kind, rg::EndpointKind::topic);
  EXPECT_EQ(r.name, "/cmd_vel");
  EXPECT_EQ(r.type, "geometry_msgs/msg/Twist");
  EXPECT_EQ(rg::ros_name_of("ros_discovery_info", "x").kind, rg::EndpointKind::other);
  EXPECT_EQ(rg::request_topic("/a/b"), "rq/a/bRequest");
  EXPECT_EQ(rg::reply_topic("/a/b"), "rr/a/bReply");
  const auto t = rg::service_dds_types("std_srvs/srv/Trigger");
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->first, "std_srvs::srv::dds_::Trigger_Request_");
  EXPECT_EQ(t->second, "std_srvs::srv::dds_::Trigger_Response_");
  for (const char* bad : {"std_srvs/msg/Trigger", "Trigger", "std_srvs/srv/", "/srv/Trigger", "a b/srv/T"}) {
    EXPECT_FALSE(rg::service_dds_types(bad).has_value()) << bad;
  }
}

TEST(ExabotService, GivenARawServer_ThenListTypeAndCallWorkAndMistakesExitAsDocumented) {
  const std::string domain = exabot::testing::claim_domain().env();
  Participant server_side("raw_server");
  exabot::testing::RawServiceServer server(server_side.p, "/robot/enable", kReq, kRep, answer_set_bool);

  Child list = Child::spawn({EXABOT_SERVICE, "list", "-t", "--wait-s", "3"}, {domain});
  ASSERT_EQ(list.wait(20000ms), 0) << list.err();
  EXPECT_NE(list.out().find("/robot/enable [std_srvs/srv/SetBool]\n"), std::string::npos) << list.out();
  Child plain = Child::spawn({EXABOT_SERVICE, "list", "--wait-s", "3"}, {domain});
  ASSERT_EQ(plain.wait(20000ms), 0) << plain.err();
  EXPECT_NE(plain.out().find("/robot/enable\n"), std::string::npos) << plain.out();
  EXPECT_EQ(plain.out().find("[std_srvs"), std::string::npos) << plain.out();

  Child type = Child::spawn({EXABOT_SERVICE, "type", "robot/enable"}, {domain});  // relative: /robot/enable
  ASSERT_EQ(type.wait(20000ms), 0) << type.err();
  EXPECT_EQ(type.out(), "std_srvs/srv/SetBool\n");

  Child call = Child::spawn({EXABOT_SERVICE, "call", "/robot/enable", "std_srvs/srv/SetBool", "{data: true}"}, {domain});
  ASSERT_EQ(call.wait(20000ms), 0) << call.err();
  EXPECT_NE(call.out().find("requester: making request: std_srvs.srv.SetBool_Request(data=True)"), std::string::npos)
      << call.out();
  EXPECT_NE(call.out().find("response:\nstd_srvs.srv.SetBool_Response(success=True, message='was true')"),
            std::string::npos)
      << call.out();
  Child defaults = Child::spawn({EXABOT_SERVICE, "call", "/robot/enable", "std_srvs/srv/SetBool"}, {domain});
  ASSERT_EQ(defaults.wait(20000ms), 0) << defaults.err();
  EXPECT_NE(defaults.out().find("message='was false'"), std::string::npos) << defaults.out();

  Child missing = Child::spawn({EXABOT_SERVICE, "call", "/nobody", "std_srvs/srv/SetBool", "--wait-s", "1"}, {domain});
  EXPECT_EQ(missing.wait(20000ms), 1);
  EXPECT_NE(missing.err().find("/nobody"), std::string::npos) << missing.err();
  Child no_type = Child::spawn({EXABOT_SERVICE, "type", "/nobody", "--wait-s", "1"}, {domain});
  EXPECT_EQ(no_type.wait(20000ms), 1);
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"call", "/robot/enable", "std_srvs/srv/NoSuch"},
           {"call", "/robot/enable", "std_srvs/srv/SetBool", "{dat: true}"},
           {"call", "/robot/enable", "std_srvs/srv/SetBool", "{data: maybe"},
           {"call", "~/enable", "std_srvs/srv/SetBool"},
           {"type"},
           {"list", "--wait-s", "x"}}) {
    std::vector<std::string> argv{EXABOT_SERVICE};
    argv.insert(argv.end(), bad.begin(), bad.end());
    Child c = Child::spawn(argv, {domain});
    EXPECT_EQ(c.wait(20000ms), 2) << bad.back() << ": " << c.err();
  }
  Child help = Child::spawn({EXABOT_SERVICE, "call", "--help"}, {domain});
  EXPECT_EQ(help.wait(20000ms), 0);
  EXPECT_NE(help.out().find("VALUES"), std::string::npos) << help.out();
  EXPECT_EQ(server.seen().size(), 2u);  // the two calls, nothing from the refused ones
}

TEST(ExabotService, GivenARunningComposition_ThenItsParameterServicesAnswerACall) {
  const std::string domain = exabot::testing::claim_domain().env();
  const std::string data = std::string(EXABOT_SHARED_DIR) + "/data/season_pair/season_00";
  const std::string comp = exabot::testing::write_file(
      "service_src.yaml",
      "components:\n  - name: image_source\n    plugin: {library: exabot_image_source_component, class: "
      "exabot::image_source::ImageSource}\n    parameters: {path: " + data +
          ", rate_hz: 7.5, width: 320, height: 120}\n");
  Child ex = Child::spawn({EXABOT_EXECUTOR, comp}, {domain});
  Child list = Child::spawn({EXABOT_SERVICE, "type", "/image_source/get_parameters", "--wait-s", "15"}, {domain});
  ASSERT_EQ(list.wait(20000ms), 0) << list.err();
  EXPECT_EQ(list.out(), "rcl_interfaces/srv/GetParameters\n");
  Child call = Child::spawn({EXABOT_SERVICE, "call", "/image_source/get_parameters", "rcl_interfaces/srv/GetParameters",
                             "{names: [rate_hz]}", "--wait-s", "10"},
                            {domain});
  ASSERT_EQ(call.wait(30000ms), 0) << call.err() << call.out();
  EXPECT_NE(call.out().find("double_value=7.5"), std::string::npos) << call.out();

  // The executor's server, seen by this client of the mapping: the reply names our reply reader
  // (Humble's rmw_fastrtps) and its bytes are a GetParameters_Response.
  Participant client_side("raw_client");
  svc::RawServiceClient client(client_side.p, "/image_source/get_parameters", "rcl_interfaces/srv/GetParameters");
  ASSERT_TRUE(client.wait_for_service(10s));
  rcl_interfaces::srv::GetParameters_Request req;
  req.names({"rate_hz", "width"});
  const auto reply = client.call(svc::to_bytes<rcl_interfaces::srv::GetParameters_RequestPubSubType>(req), 10s);
  ASSERT_TRUE(reply.has_value());
  const auto rep = svc::from_bytes<rcl_interfaces::srv::GetParameters_ResponsePubSubType,
                                   rcl_interfaces::srv::GetParameters_Response>(*reply);
  ASSERT_TRUE(rep.has_value());
  ASSERT_EQ(rep->values().size(), 2u);
  EXPECT_EQ(rep->values()[0].type(), 3);  // DOUBLE
  EXPECT_EQ(rep->values()[0].double_value(), 7.5);
  EXPECT_EQ(rep->values()[1].type(), 2);  // INTEGER
  EXPECT_EQ(rep->values()[1].integer_value(), 320);
  EXPECT_EQ(client.replies_naming_reader(), 1u);
  ex.signal(SIGINT);
  EXPECT_EQ(ex.wait(10000ms), 0) << ex.err();
}

}  // namespace
