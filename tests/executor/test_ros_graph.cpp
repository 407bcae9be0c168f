// What ROS 2 tools see of an executor: the enclave in USER_DATA, ros_discovery_info naming the
// components, and camera topics that both RELIABLE (RViz) and BEST_EFFORT readers receive.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <gtest/gtest.h>

#include "exabot/executor/executor.hpp"
#include "exabot/executor/messages.hpp"
#include "test_support.hpp"

using namespace exabot;
using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;

namespace {

class ParticipantWatcher : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex);
    const auto& ud = info.info.m_userData;
    std::string text(ud.begin(), ud.end());
    user_data[info.info.m_participantName.to_string()] = text;
  }
  std::mutex mutex;
  std::map<std::string, std::string> user_data;
};

template <class Msg>
struct Probe {
  fdds::DataReader* reader = nullptr;
  int take_all() {
    int n = 0;
    Msg m;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&m, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        ++n;
        last = m;
      }
    }
    return n;
  }
  Msg last;
};

TEST(RosGraph, GivenAnExecutor_ThenRosToolsCanSeeItsNodesAndBothReaderKindsGetCameraFrames) {
  const auto& domain = exabot::testing::claim_domain();
  std::string yaml = std::string("name: graph_test\ncomponents:\n  - name: talker\n    namespace: /robot\n") +
                     "    plugin: {library: " + EXABOT_TEST_COMPONENTS_LIB + ", class: exabot::testing::Talker}\n" +
                     "    parameters: {rate_hz: 30, width: 320, height: 240}\n" +
                     "    remappings: {image_raw: /camera/image_raw}\n";
  Executor ex(parse_composition(yaml, "graph.yaml"));
  ex.start();

  ParticipantWatcher watcher;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* p = factory->create_participant(domain.id, fdds::PARTICIPANT_QOS_DEFAULT, &watcher);
  ASSERT_NE(p, nullptr);
  fdds::TypeSupport info_type(new rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType());
  fdds::TypeSupport image_type(new sensor_msgs::msg::ImagePubSubType());
  info_type.register_type(p);
  image_type.register_type(p);
  auto* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  auto* info_topic = p->create_topic("ros_discovery_info", info_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::DataReaderQos iq = fdds::DATAREADER_QOS_DEFAULT;
  iq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  iq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  iq.history().depth = 1;
  Probe<rmw_dds_common::msg::ParticipantEntitiesInfo> graph;
  graph.reader = sub->create_datareader(info_topic, iq);
  auto* image_topic = p->create_topic("rt/camera/image_raw", image_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;  // RViz image display
  rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  rq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  fdds::DataReaderQos bq = rq;
  bq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;  // sensor_data
  Probe<sensor_msgs::msg::Image> reliable, best_effort;
  reliable.reader = sub->create_datareader(image_topic, rq);
  best_effort.reader = sub->create_datareader(image_topic, bq);

  int graph_samples = 0, reliable_frames = 0, best_effort_frames = 0;
  ASSERT_TRUE(exabot::testing::eventually([&] {
    graph_samples += graph.take_all();
    reliable_frames += reliable.take_all();
    best_effort_frames += best_effort.take_all();
    return graph_samples > 0 && reliable_frames >= 5 && best_effort_frames >= 5;
  }, 10000ms)) << graph_samples << " graph samples, " << reliable_frames << " reliable, " << best_effort_frames
               << " best-effort frames";
  ASSERT_EQ(graph.last.node_entities_info_seq().size(), 1u);
  const auto& node = graph.last.node_entities_info_seq()[0];
  EXPECT_EQ(node.node_name(), "talker");
  EXPECT_EQ(node.node_namespace(), "/robot");
  // cmd_vel and image_raw; the reply writers of the six parameter services and /parameter_events
  EXPECT_EQ(node.writer_gid_seq().size(), 2u + 6u + 1u);
  EXPECT_EQ(node.reader_gid_seq().size(), 6u) << "the request readers of the six parameter services";
  EXPECT_EQ(reliable.last.width(), 320u);
  EXPECT_EQ(best_effort.last.data().size(), 320u * 240u * 3u);
  {
    std::lock_guard<std::mutex> lock(watcher.mutex);
    ASSERT_EQ(watcher.user_data.count("graph_test"), 1u);
    EXPECT_EQ(watcher.user_data["graph_test"], "enclave=/;");
  }
  p->delete_contained_entities();
  factory->delete_participant(p);
  ex.shutdown();
}

}  // namespace
