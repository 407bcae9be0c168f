// ros2 profile: .msg generation from IDL, name mapping, offered_qos_profiles YAML.
#include <gtest/gtest.h>

#include "exabot/bag/msg_definitions.hpp"
#include "exabot/bag/ros2_profile.hpp"

using namespace exabot::bag;

namespace {
const std::string kTestIdl = std::string(EXABOT_SOURCE_DIR) + "/tests/tools/bag/idl";
const std::string kRule(80, '=');
}  // namespace

TEST(MsgDefinitions, GivenTheTestIdlWhenImageIsRequestedThenTextAndDependenciesFollowRos2msg) {
  MsgDefinitions d;
  d.add_directory(kTestIdl);
  ASSERT_TRUE(d.has("sensor_msgs/msg/Image"));
  const std::string expected =
      "std_msgs/msg/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\nuint32 step\n"
      "uint8[] data\n" +
      kRule + "\nMSG: std_msgs/msg/Header\nbuiltin_interfaces/msg/Time stamp\nstring frame_id\n" + kRule +
      "\nMSG: builtin_interfaces/msg/Time\nint32 sec\nuint32 nanosec\n";
  EXPECT_EQ(d.ros2msg("sensor_msgs/msg/Image"), expected);
  EXPECT_EQ(d.ros2msg("std_msgs/msg/String"), "string data\n");
}

TEST(MsgDefinitions, GivenTypedefsConstantsBoundsAndClassicNamesThenMsgTypesAreMapped) {
  MsgDefinitions d;
  d.add_idl(R"(
    module geometry_msgs { module msg {
      typedef double double__36[36];
      module Sample_Constants {
        const uint8 MODE_A = 1;
        const int32 OFFSET = -5;
      };
      @verbatim (language="comment", text="x")
      struct Sample {
        double__36 covariance;
        unsigned long long count;
        long signed_count;
        unsigned short small;
        boolean flag;
        octet raw;
        float ratio;
        string<16> name;
        sequence<double, 8> values;
        sequence<geometry_msgs::msg::Point> points;
        Point single;
        int16 grid[3];
      };
      struct Point { double x, y, z; };
    }; };
  )", "inline.idl");
  EXPECT_EQ(d.own_text("geometry_msgs/msg/Sample"),
            "uint8 MODE_A=1\nint32 OFFSET=-5\nfloat64[36] covariance\nuint64 count\nint32 signed_count\n"
            "uint16 small\nbool flag\nbyte raw\nfloat32 ratio\nstring<=16 name\nfloat64[<=8] values\n"
            "geometry_msgs/msg/Point[] points\ngeometry_msgs/msg/Point single\nint16[3] grid\n");
  // Point appears once although two fields use it.
  const std::string all = d.ros2msg("geometry_msgs/msg/Sample");
  EXPECT_EQ(all.find("MSG: geometry_msgs/msg/Point"), all.rfind("MSG: geometry_msgs/msg/Point"));
  EXPECT_NE(all.find("MSG: geometry_msgs/msg/Point\nfloat64 x\nfloat64 y\nfloat64 z\n"), std::string::npos);
}

TEST(MsgDefinitions, GivenBadInputThenErrorsNameTheProblem) {
  MsgDefinitions d;
  try {
    d.add_idl("module a {\n  union U switch (long) { case 1: long x; };\n};", "bad.idl");
    FAIL() << "expected IdlParseError";
  } catch (const IdlParseError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.idl:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(d.add_idl("module a { struct S { long x; }", "cut.idl"), IdlParseError);
  EXPECT_THROW(d.add_idl("/* never closed", "c.idl"), IdlParseError);
  EXPECT_THROW(d.add_directory("/nonexistent/idl"), std::runtime_error);
  // A type whose dependency no file defines.
  d.add_idl("module p { module msg { struct S { q::msg::Missing m; }; }; };", "dep.idl");
  EXPECT_THROW(d.ros2msg("p/msg/S"), std::out_of_range);
  EXPECT_THROW(d.ros2msg("p/msg/Nope"), std::out_of_range);
}

TEST(MsgDefinitions, GivenTheEmbeddedProjectIdlThenEveryFileParses) {
  // The project's idl/ (compiled in); empty until it exists, then every type must resolve.
  MsgDefinitions d;
  EXPECT_NO_THROW(d.add_embedded());
  for (const auto& n : d.names()) EXPECT_NO_THROW(d.ros2msg(n)) << n;
  // When the project defines sensor_msgs/Image, its layout (and so its .msg text) must be the Humble
  // one the test copy encodes.
  if (d.has("sensor_msgs/msg/Image")) {
    MsgDefinitions reference;
    reference.add_directory(kTestIdl);
    EXPECT_EQ(d.ros2msg("sensor_msgs/msg/Image"), reference.ros2msg("sensor_msgs/msg/Image"));
  }
}

TEST(RosNames, GivenDdsNamesThenRosNamesAndBack) {
  EXPECT_EQ(ros_topic_from_dds("rt/camera/image_raw").value(), "/camera/image_raw");
  EXPECT_FALSE(ros_topic_from_dds("ros_discovery_info").has_value());
  EXPECT_EQ(dds_topic_from_ros("/camera/image_raw"), "rt/camera/image_raw");
  EXPECT_EQ(dds_topic_from_ros("cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(ros_type_from_dds("sensor_msgs::msg::dds_::Image_").value(), "sensor_msgs/msg/Image");
  EXPECT_FALSE(ros_type_from_dds("HelloWorld").has_value());
  EXPECT_EQ(dds_type_from_ros("rosgraph_msgs/msg/Clock"), "rosgraph_msgs::msg::dds_::Clock_");
  EXPECT_THROW(dds_type_from_ros("Image"), std::invalid_argument);
  EXPECT_THROW(dds_topic_from_ros(""), std::invalid_argument);
}

TEST(QosYaml, GivenProfilesWhenWrittenAndParsedThenTheyRoundTrip) {
  QosProfile a;
  QosProfile b;
  b.reliability = QosReliability::best_effort;
  b.durability = QosDurability::transient_local;
  b.deadline = {0, 33000000};
  b.liveliness = QosLiveliness::manual_by_topic;
  const std::string y = qos_profiles_to_yaml({a, b});
  // rosbag2 Humble layout: integer enums, DDS-infinite durations.
  EXPECT_NE(y.find("reliability: 1"), std::string::npos) << y;
  EXPECT_NE(y.find("sec: 2147483647"), std::string::npos) << y;
  const auto back = qos_profiles_from_yaml(y);
  ASSERT_EQ(back.size(), 2U);
  EXPECT_EQ(back[0], a);
  EXPECT_EQ(back[1], b);
}

TEST(QosYaml, GivenJazzyStyleNamesThenParsed) {
  const auto p = qos_profiles_from_yaml(
      "- history: keep_last\n  depth: 5\n  reliability: best_effort\n  durability: volatile\n"
      "  deadline: {sec: 1, nsec: 0}\n");
  ASSERT_EQ(p.size(), 1U);
  EXPECT_EQ(p[0].history, QosHistory::keep_last);
  EXPECT_EQ(p[0].depth, 5U);
  EXPECT_EQ(p[0].reliability, QosReliability::best_effort);
  EXPECT_EQ(p[0].deadline.sec, 1);
}

TEST(QosYaml, GivenMalformedYamlThenQosParseError) {
  EXPECT_THROW(qos_profiles_from_yaml("reliability: 1"), QosParseError);
  EXPECT_THROW(qos_profiles_from_yaml("- reliability: sometimes"), QosParseError);
  EXPECT_THROW(qos_profiles_from_yaml("- deadline: 5"), QosParseError);
  EXPECT_THROW(qos_profiles_from_yaml("- [unclosed"), QosParseError);
}
