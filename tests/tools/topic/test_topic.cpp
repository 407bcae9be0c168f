// exabot_topic, each verb against a running composition: an exabot_executor child with
// image_source (sensor_msgs/Image at 20 Hz, stamped) and cmd_mux (latched /cmd_mux/selected,
// Twist subscriptions), plus the DDS probe in this process for what pub sends.
#include <gtest/gtest.h>

#include <memory>

#include "../../executor/test_support.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/test_domain.hpp"

using exabot::testing::Child;
using namespace std::chrono_literals;

namespace {

// Runs exabot_topic with `args` in the claimed domain; returns the finished child.
Child topic(const std::vector<std::string>& args, std::chrono::milliseconds timeout = 20000ms) {
  std::vector<std::string> argv{EXABOT_TOPIC};
  argv.insert(argv.end(), args.begin(), args.end());
  Child c = Child::spawn(argv, {exabot::testing::claim_domain().env()});
  c.wait(timeout);
  return c;
}

int exit_of(Child& c) { return c.wait(1000ms); }

// A number after `key` in a JSON text ("key": 1.5), NaN when missing.
double json_number(const std::string& json, const std::string& key) {
  const auto pos = json.find("\"" + key + "\": ");
  if (pos == std::string::npos) return std::nan("");
  return std::stod(json.substr(pos + key.size() + 4));
}

class ExabotTopic : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string data = std::string(EXABOT_SHARED_DIR) + "/data/season_pair/season_00";
    const std::string comp = exabot::testing::write_file(
        "topic_graph.yaml",
        "components:\n"
        "  - name: image_source\n"
        "    plugin: {library: exabot_image_source_component, class: exabot::image_source::ImageSource}\n"
        "    parameters: {path: " +
            data +
            ", rate_hz: 20.0, width: 320, height: 120}\n"
            "    remappings: {image_raw: /camera/image_raw}\n"
            "  - name: cmd_mux\n"
            "    plugin: {library: exabot_cmd_mux_component, class: exabot::cmd_mux::CmdMuxComponent}\n"
            "    parameters: {}\n");
    executor_ = std::make_unique<Child>(Child::spawn({EXABOT_EXECUTOR, comp}, {exabot::testing::claim_domain().env()}));
    // Up once its images flow (an echo that returns has seen one).
    Child first = topic({"echo", "/camera/image_raw", "--once", "--wait-s", "15"});
    ASSERT_EQ(exit_of(first), 0) << first.err() << executor_->err();
  }
  static void TearDownTestSuite() {
    executor_->signal(SIGINT);
    EXPECT_EQ(executor_->wait(10000ms), 0) << executor_->err();
    executor_.reset();
  }
  static std::unique_ptr<Child> executor_;
};
std::unique_ptr<Child> ExabotTopic::executor_;

TEST_F(ExabotTopic, ListShowsTheTopicsWithTheirTypesAndFindAndTypeAgree) {
  Child typed = topic({"list", "-t"});
  ASSERT_EQ(exit_of(typed), 0) << typed.err();
  EXPECT_NE(typed.out().find("/camera/image_raw [sensor_msgs/msg/Image]\n"), std::string::npos)
      << typed.out() << typed.err();
  EXPECT_NE(typed.out().find("/cmd_mux/selected [std_msgs/msg/String]\n"), std::string::npos) << typed.out();
  EXPECT_NE(typed.out().find("/teleop/cmd_vel [geometry_msgs/msg/Twist]\n"), std::string::npos) << typed.out();

  Child plain = topic({"list"});
  ASSERT_EQ(exit_of(plain), 0) << plain.err();
  EXPECT_NE(plain.out().find("/camera/image_raw\n"), std::string::npos) << plain.out();
  EXPECT_EQ(plain.out().find('['), std::string::npos) << plain.out();

  Child find = topic({"find", "geometry_msgs/msg/Twist"});
  ASSERT_EQ(exit_of(find), 0) << find.err();
  EXPECT_NE(find.out().find("/teleop/cmd_vel\n"), std::string::npos) << find.out();
  EXPECT_NE(find.out().find("/cmd_vel\n"), std::string::npos) << find.out();
  EXPECT_EQ(find.out().find("/camera/image_raw"), std::string::npos) << find.out();

  Child type = topic({"type", "camera/image_raw"});  // relative: /camera/image_raw
  ASSERT_EQ(exit_of(type), 0) << type.err();
  EXPECT_EQ(type.out(), "sensor_msgs/msg/Image\n");
}

TEST_F(ExabotTopic, InfoCountsEndpointsAndVerboseShowsNodeGidAndQos) {
  Child brief = topic({"info", "/teleop/cmd_vel"});
  ASSERT_EQ(exit_of(brief), 0) << brief.err();
  EXPECT_EQ(brief.out(), "Type: geometry_msgs/msg/Twist\nPublisher count: 0\nSubscription count: 1\n");

  Child latched = topic({"info", "cmd_mux/selected", "-v"});
  ASSERT_EQ(exit_of(latched), 0) << latched.err();
  const std::string v = latched.out();
  EXPECT_EQ(v.rfind("Type: std_msgs/msg/String\n\nPublisher count: 1\n\n", 0), 0u) << v;
  EXPECT_NE(
      v.find("Node name: cmd_mux\nNode namespace: /\nTopic type: std_msgs/msg/String\nEndpoint type: PUBLISHER\nGID: "),
      std::string::npos)
      << v;
  EXPECT_NE(v.find("QoS profile:\n  Reliability: RELIABLE\n  History (Depth): UNKNOWN\n  Durability: TRANSIENT_LOCAL\n"
                   "  Lifespan: Infinite\n  Deadline: Infinite\n  Liveliness: AUTOMATIC\n"
                   "  Liveliness lease duration: Infinite\n"),
            std::string::npos)
      << v;
  EXPECT_NE(v.find("Subscription count: 0\n"), std::string::npos) << v;

  Child images = topic({"info", "/camera/image_raw", "--verbose"});
  ASSERT_EQ(exit_of(images), 0) << images.err();
  EXPECT_NE(images.out().find("Node name: image_source\n"), std::string::npos) << images.out();
  EXPECT_NE(images.out().find("  Durability: VOLATILE\n"), std::string::npos) << images.out();
}

TEST_F(ExabotTopic, EchoOncePrintsOneMessageAndFieldSelectsAMember) {
  Child once = topic({"echo", "camera/image_raw", "--once"});
  ASSERT_EQ(exit_of(once), 0) << once.err();
  const std::string m = once.out();
  EXPECT_NE(m.find("header:\n  stamp:\n    sec: "), std::string::npos) << m;
  EXPECT_NE(m.find("\nwidth: 320\n"), std::string::npos) << m;
  EXPECT_NE(m.find("\nencoding: 'rgb8'\n"), std::string::npos) << m;
  EXPECT_NE(m.find("(115200 items)]\n---\n"), std::string::npos) << m;
  EXPECT_EQ(m.find("---"), m.rfind("---")) << "more than one message: " << m;

  Child field = topic({"echo", "/camera/image_raw", "--once", "--field", "header.frame_id"});
  ASSERT_EQ(exit_of(field), 0) << field.err();
  EXPECT_EQ(field.out(), "'camera_optical_frame'\n---\n");

  Child nested = topic({"echo", "/camera/image_raw", "--count", "1", "--field", "header.stamp"});
  ASSERT_EQ(exit_of(nested), 0) << nested.err();
  EXPECT_EQ(nested.out().rfind("sec: ", 0), 0u) << nested.out();
  EXPECT_NE(nested.out().find("\nnanosec: "), std::string::npos) << nested.out();
}

// cmd_mux published /cmd_mux/selected once, at its start, long before this reader exists: only a
// transient-local reader (matched to the writer's durability, as ros2 does) gets it.
TEST_F(ExabotTopic, EchoOfALatchedTopicShowsItsLastMessage) {
  Child latched = topic({"echo", "/cmd_mux/selected", "--once", "--wait-s", "10"});
  ASSERT_EQ(exit_of(latched), 0) << latched.err();
  EXPECT_EQ(latched.out(), "data: 'none'\n---\n");

  Child forced = topic(
      {"echo", "/cmd_mux/selected", "--once", "--qos-durability", "transient_local", "--qos-reliability", "reliable"});
  ASSERT_EQ(exit_of(forced), 0) << forced.err();
  EXPECT_EQ(forced.out(), "data: 'none'\n---\n");
}

TEST_F(ExabotTopic, HzPrintsTheRateAndTheHeaderLatency) {
  const std::string json = exabot::testing::temp_dir() + "/hz.json";
  Child hz = topic({"hz", "/camera/image_raw", "--duration-s", "3", "--json", json});
  ASSERT_EQ(exit_of(hz), 0) << hz.err();
  EXPECT_NE(hz.out().find("average rate: "), std::string::npos) << hz.out();
  EXPECT_NE(hz.out().find("\tlatency (header.stamp to reception): mean "), std::string::npos) << hz.out();
  const std::string j = exabot::testing::read_file(json);
  EXPECT_GT(json_number(j, "rate_hz"), 8.0) << j;
  EXPECT_LT(json_number(j, "rate_hz"), 25.0) << j;
  EXPECT_GT(json_number(j, "latency_messages"), 10.0) << j;  // every stamped image has one
  EXPECT_GT(json_number(j, "latency_p50_ms"), 0.0) << j;
  EXPECT_LT(json_number(j, "latency_p50_ms"), 1000.0) << j;
}

TEST_F(ExabotTopic, BwPrintsBytesPerSecondAndMessageSizes) {
  const std::string json = exabot::testing::temp_dir() + "/bw.json";
  Child bw = topic({"bw", "camera/image_raw", "--duration-s", "3", "--json", json});
  ASSERT_EQ(exit_of(bw), 0) << bw.err();
  EXPECT_NE(bw.out().find("Subscribed to [/camera/image_raw]\n"), std::string::npos) << bw.out();
  EXPECT_NE(bw.out().find("MB/s from "), std::string::npos) << bw.out();
  EXPECT_NE(bw.out().find("\tMessage size mean: 0.12MB min: 0.12MB max: 0.12MB\n"), std::string::npos) << bw.out();
  const std::string j = exabot::testing::read_file(json);
  // 320 x 120 rgb8: 115200 bytes of pixels plus the header, the encoding and the CDR lengths.
  EXPECT_GT(json_number(j, "size_min_bytes"), 115200.0) << j;
  EXPECT_LT(json_number(j, "size_max_bytes"), 115300.0) << j;
  EXPECT_GT(json_number(j, "bytes_per_s"), 8 * 115200.0) << j;
}

TEST_F(ExabotTopic, PubSendsTheYamlValuesToASubscriber) {
  exabot::Executor probe_ex(
      exabot::testing::one_component("probe", "builtin", "exabot::testing::DdsProbe", "{twist_sub: [/probe/cmd_vel]}"));
  probe_ex.start();
  auto& received = exabot::testing::probe_of(probe_ex).twists["/probe/cmd_vel"];

  Child once =
      topic({"pub", "probe/cmd_vel", "geometry_msgs/msg/Twist", "{linear: {x: 0.25}, angular: {z: -0.5}}", "--once"});
  ASSERT_EQ(exit_of(once), 0) << once.err();
  EXPECT_NE(once.out().find("publishing #1: geometry_msgs.msg.Twist(linear=geometry_msgs.msg.Vector3(x=0.25, y=0.0, "
                            "z=0.0), angular=geometry_msgs.msg.Vector3(x=0.0, y=0.0, z=-0.5))"),
            std::string::npos)
      << once.out();
  ASSERT_TRUE(received.wait_for(1, 5000ms));
  auto t = received.last();
  EXPECT_EQ(t->linear().x(), 0.25);
  EXPECT_EQ(t->linear().y(), 0.0);
  EXPECT_EQ(t->angular().z(), -0.5);

  Child times =
      topic({"pub", "/probe/cmd_vel", "geometry_msgs/msg/Twist", "{linear: {y: 2}}", "--times", "3", "-r", "20"});
  ASSERT_EQ(exit_of(times), 0) << times.err();
  ASSERT_TRUE(received.wait_for(4, 5000ms));
  EXPECT_EQ(received.last()->linear().y(), 2.0);
  EXPECT_EQ(received.last()->linear().x(), 0.0);  // missing fields: their defaults
  probe_ex.shutdown();
}

TEST_F(ExabotTopic, BadUsageExitsTwoAndMissingTopicsExitOne) {
  Child field = topic({"pub", "/probe/x", "geometry_msgs/msg/Twist", "{linear: {q: 1}}", "--once"});
  EXPECT_EQ(exit_of(field), 2);
  EXPECT_NE(field.err().find("linear.q: geometry_msgs/msg/Vector3 has no field 'q'"), std::string::npos) << field.err();

  Child type = topic({"pub", "/probe/x", "geometry_msgs/msg/Twirl", "{}", "--once"});
  EXPECT_EQ(exit_of(type), 2);

  Child priv = topic({"echo", "~/x"});
  EXPECT_EQ(exit_of(priv), 2);
  EXPECT_NE(priv.err().find("private name"), std::string::npos) << priv.err();

  Child member = topic({"echo", "/cmd_vel", "--once", "--field", "linear.q"});
  EXPECT_EQ(exit_of(member), 2);
  EXPECT_NE(member.err().find("has no member 'q'"), std::string::npos) << member.err();

  Child missing = topic({"hz", "/nobody", "--wait-s", "1"});
  EXPECT_EQ(exit_of(missing), 1);
  EXPECT_NE(missing.err().find("no writer of /nobody"), std::string::npos) << missing.err();

  Child unknown = topic({"info", "nobody", "--wait-s", "0.5"});
  EXPECT_EQ(exit_of(unknown), 1);
  EXPECT_NE(unknown.err().find("Unknown topic '/nobody'"), std::string::npos) << unknown.err();
}

TEST_F(ExabotTopic, EveryVerbHasItsHelp) {
  for (const std::string verb : {"list", "info", "type", "find", "echo", "hz", "bw", "pub"}) {
    Child help = topic({verb, "--help"});
    EXPECT_EQ(exit_of(help), 0) << verb;
    EXPECT_NE(help.out().find("Usage: exabot_topic " + verb), std::string::npos) << help.out();
  }
}

}  // namespace
