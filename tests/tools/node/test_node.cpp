// exabot_node against a running composition (a namespaced node with a publisher and parameter
// services) and against a raw participant that announces a node with a subscriber and a service
// client in ros_discovery_info, as any ROS 2 process does.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <gtest/gtest.h>
#include <rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h>

#include <cstring>

#include "../../executor/test_support.hpp"
#include "exabot/bag/dds_support.hpp"
#include "exabot/bag/raw_type.hpp"
#include "service_client.hpp"

using exabot::testing::Child;
using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;

namespace {

Child node_tool(const std::vector<std::string>& args, const std::string& domain) {
  std::vector<std::string> argv{EXABOT_NODE};
  argv.insert(argv.end(), args.begin(), args.end());
  return Child::spawn(argv, {domain});
}

TEST(ExabotNode, GivenARunningComposition_ThenListNamesItsNodeAndInfoItsPublishersAndServiceServers) {
  const std::string domain = exabot::testing::claim_domain().env();
  const std::string comp = exabot::testing::write_file(
      "node_src.yaml",
      "components:\n  - name: image_source\n    namespace: /robot\n    plugin: {library: "
      "exabot_image_source_component, class: exabot::image_source::ImageSource}\n    parameters: {path: " +
          std::string(EXABOT_SHARED_DIR) + "/data/season_pair/season_00, rate_hz: 5.0, width: 320, height: 120}\n" +
          "    remappings: {image_raw: /camera/image_raw}\n");
  Child ex = Child::spawn({EXABOT_EXECUTOR, comp}, {domain});

  Child info = node_tool({"info", "robot/image_source", "--wait-s", "15"}, domain);  // relative: /robot/image_source
  ASSERT_EQ(info.wait(20000ms), 0) << info.err();
  const std::string out = info.out();
  EXPECT_EQ(out.rfind("/robot/image_source\n  Subscribers:\n  Publishers:\n", 0), 0u) << out;
  EXPECT_NE(out.find("    /camera/image_raw: sensor_msgs/msg/Image\n"), std::string::npos) << out;
  EXPECT_NE(out.find("  Service Servers:\n"), std::string::npos) << out;
  EXPECT_NE(out.find("    /robot/image_source/get_parameters: rcl_interfaces/srv/GetParameters\n"), std::string::npos)
      << out;
  EXPECT_NE(out.find("    /robot/image_source/set_parameters: rcl_interfaces/srv/SetParameters\n"), std::string::npos)
      << out;
  // The servers come after "Service Servers:" and before "Service Clients:", which is empty.
  EXPECT_LT(out.find("Service Servers:"), out.find("/robot/image_source/get_parameters")) << out;
  EXPECT_NE(out.find("  Service Clients:\n  Action Servers:\n  Action Clients:\n"), std::string::npos) << out;

  Child list = node_tool({"list"}, domain);
  ASSERT_EQ(list.wait(20000ms), 0) << list.err();
  EXPECT_EQ(list.out(), "/robot/image_source\n");
  ex.signal(SIGINT);
  EXPECT_EQ(ex.wait(10000ms), 0) << ex.err();
}

void fill_gid(rmw_dds_common::msg::Gid& gid, const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::array<uint8_t, 24> data{};
  std::memcpy(data.data(), guid.guidPrefix.value, 12);
  std::memcpy(data.data() + 12, guid.entityId.value, 4);
  gid.data(data);
}

TEST(ExabotNode, GivenARawNodeWithASubscriberAndAServiceClient_ThenInfoListsThemInTheirSections) {
  const auto& domain = exabot::testing::claim_domain();
  fdds::DomainParticipant* p = exabot::bag::create_participant(domain.id, 1024 * 1024, "raw_node");
  {
    fdds::TypeSupport twist(new exabot::bag::RawType("geometry_msgs::msg::dds_::Twist_"));
    twist.register_type(p);
    auto* topic = p->create_topic("rt/cmd_vel", twist.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    auto* reader = sub->create_datareader(topic, fdds::DATAREADER_QOS_DEFAULT);
    exabot::service::RawServiceClient client(p, "/mission/go_to_place", "exabot_msgs/srv/GoToPlace");

    fdds::TypeSupport info_type(new rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType());
    info_type.register_type(p);
    auto* info_topic = p->create_topic("ros_discovery_info", info_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    wq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    wq.history().depth = 1;
    auto* writer = pub->create_datawriter(info_topic, wq);
    rmw_dds_common::msg::ParticipantEntitiesInfo info;
    fill_gid(info.gid(), p->guid());
    rmw_dds_common::msg::NodeEntitiesInfo node;
    node.node_namespace("/");
    node.node_name("operator");
    rmw_dds_common::msg::Gid g;
    fill_gid(g, reader->guid());
    node.reader_gid_seq().push_back(g);
    fill_gid(g, client.reply_reader_guid());
    node.reader_gid_seq().push_back(g);
    fill_gid(g, client.request_writer_guid());
    node.writer_gid_seq().push_back(g);
    info.node_entities_info_seq().push_back(node);
    ASSERT_TRUE(writer->write(&info));

    Child out = node_tool({"info", "/operator", "--wait-s", "10"}, domain.env());
    ASSERT_EQ(out.wait(20000ms), 0) << out.err();
    EXPECT_EQ(out.out(),
              "/operator\n  Subscribers:\n    /cmd_vel: geometry_msgs/msg/Twist\n  Publishers:\n  Service Servers:\n"
              "  Service Clients:\n    /mission/go_to_place: exabot_msgs/srv/GoToPlace\n  Action Servers:\n"
              "  Action Clients:\n");
    Child list = node_tool({"list"}, domain.env());
    ASSERT_EQ(list.wait(20000ms), 0) << list.err();
    EXPECT_EQ(list.out(), "/operator\n");
  }
  exabot::bag::destroy_participant(p);
}

TEST(ExabotNode, GivenMistakes_ThenAMissingNodeFailsAndBadUsageExits2) {
  const std::string domain = exabot::testing::claim_domain().env();
  Child missing = node_tool({"info", "/nobody", "--wait-s", "1"}, domain);
  EXPECT_EQ(missing.wait(20000ms), 1);
  EXPECT_NE(missing.err().find("/nobody"), std::string::npos) << missing.err();
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"info"}, {"info", "~/x"}, {"info", "/a//b"}, {"list", "--wait-s", "soon"}, {"ping"}, {}}) {
    Child c = node_tool(bad, domain);
    EXPECT_EQ(c.wait(20000ms), 2) << (bad.empty() ? "(no verb)" : bad.back()) << ": " << c.err();
  }
  Child help = node_tool({"info", "--help"}, domain);
  ASSERT_EQ(help.wait(20000ms), 0);
  EXPECT_NE(help.out().find("NODE"), std::string::npos) << help.out();
}

}  // namespace
