// exabot_cdr_text without DDS: YAML -> CDR -> YAML/rclpy text over the project's definitions,
// the errors of bad values, field paths, and command-line names.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>

#include "exabot/cdr_text/cdr_text.hpp"
#include "exabot/cdr_text/ros_name.hpp"

using namespace exabot;
using cdr_text::CdrTextError;

namespace {

const bag::MsgDefinitions& defs() {
  static const bag::MsgDefinitions d = [] {
    bag::MsgDefinitions m;
    m.add_embedded();
    return m;
  }();
  return d;
}

std::string printed(const std::string& type, const std::vector<uint8_t>& bytes, cdr_text::PrintOptions o = {}) {
  std::ostringstream os;
  EXPECT_TRUE(cdr_text::print_cdr(defs(), type, bytes, os, o));
  return os.str();
}

double double_at(const std::vector<uint8_t>& b, std::size_t offset) {
  double v;
  std::memcpy(&v, b.data() + offset, 8);
  return v;
}

// The message of the error `encode` throws ("" when it throws none).
std::string encode_error(const std::string& type, const std::string& yaml) {
  try {
    cdr_text::encode_cdr(defs(), type, yaml);
  } catch (const CdrTextError& e) {
    return e.what();
  }
  return "";
}

TEST(CdrText, GivenATwistInYaml_ThenTheBytesAreXcdr1AndMissingFieldsAreZero) {
  const auto b = cdr_text::encode_cdr(defs(), "geometry_msgs/msg/Twist", "{linear: {x: 0.5}, angular: {z: -1.25}}");
  ASSERT_EQ(b.size(), 4u + 6 * 8);
  EXPECT_EQ(b[0], 0x00);
  EXPECT_EQ(b[1], 0x01);  // CDR little endian
  EXPECT_EQ(double_at(b, 4), 0.5);
  EXPECT_EQ(double_at(b, 12), 0.0);
  EXPECT_EQ(double_at(b, 44), -1.25);
  EXPECT_EQ(printed("geometry_msgs/msg/Twist", b),
            "linear:\n  x: 0.5\n  y: 0.0\n  z: 0.0\nangular:\n  x: 0.0\n  y: 0.0\n  z: -1.25\n");
  EXPECT_EQ(cdr_text::repr_cdr(defs(), "geometry_msgs/msg/Twist", b),
            "geometry_msgs.msg.Twist(linear=geometry_msgs.msg.Vector3(x=0.5, y=0.0, z=0.0), "
            "angular=geometry_msgs.msg.Vector3(x=0.0, y=0.0, z=-1.25))");
}

TEST(CdrText, GivenEmptyValues_ThenEveryFieldHasItsDefault) {
  for (const std::string empty : {"", "{}", "~"}) {
    const auto b = cdr_text::encode_cdr(defs(), "std_msgs/msg/String", empty);
    EXPECT_EQ(b, (std::vector<uint8_t>{0, 1, 0, 0, 1, 0, 0, 0, 0})) << empty;  // length 1: the NUL
    EXPECT_EQ(printed("std_msgs/msg/String", b), "data: ''\n");
  }
}

TEST(CdrText, GivenStringsBeforeDoubles_ThenAlignmentRoundTrips) {
  const auto b = cdr_text::encode_cdr(defs(), "geometry_msgs/msg/PoseStamped",
                                      "{header: {stamp: {sec: 7, nanosec: 9}, frame_id: map}, "
                                      "pose: {position: {x: 1.5, y: -2}, orientation: {w: 1}}}");
  const YAML::Node m = cdr_text::decode_cdr(defs(), "geometry_msgs/msg/PoseStamped", b);
  EXPECT_EQ(m["header"]["stamp"]["sec"].as<int>(), 7);
  EXPECT_EQ(m["header"]["stamp"]["nanosec"].as<int>(), 9);
  EXPECT_EQ(m["header"]["frame_id"].as<std::string>(), "map");
  EXPECT_EQ(m["pose"]["position"]["x"].as<double>(), 1.5);
  EXPECT_EQ(m["pose"]["position"]["y"].as<double>(), -2.0);
  EXPECT_EQ(m["pose"]["orientation"]["w"].as<double>(), 1.0);
  // header: 8 stamp + 4 length + "map\0"; then the position's doubles at the next multiple of 8.
  EXPECT_EQ(double_at(b, 4 + 16), 1.5);
  EXPECT_TRUE(cdr_text::starts_with_header(defs(), "geometry_msgs/msg/PoseStamped"));
  EXPECT_FALSE(cdr_text::starts_with_header(defs(), "geometry_msgs/msg/Twist"));
}

TEST(CdrText, GivenSequencesOfRecordsAndFixedArrays_ThenTheyPrintAsRos2Echo) {
  const std::string type = "rmw_dds_common/msg/ParticipantEntitiesInfo";
  const auto b = cdr_text::encode_cdr(
      defs(), type,
      "{gid: {data: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 0, 0, 0, 0, 0, 0, 0, 0]}, "
      "node_entities_info_seq: "
      "[{node_name: teach, writer_gid_seq: [{}, {}]}, {node_namespace: /}]}");
  const YAML::Node m = cdr_text::decode_cdr(defs(), type, b);
  ASSERT_EQ(m["gid"]["data"].size(), 24u);
  EXPECT_EQ(m["gid"]["data"][1].as<int>(), 2);
  // Items the YAML leaves out: zero-filled fixed arrays, empty sequences.
  EXPECT_EQ(m["node_entities_info_seq"][0]["writer_gid_seq"][1]["data"][23].as<int>(), 0);
  ASSERT_EQ(m["node_entities_info_seq"].size(), 2u);
  EXPECT_EQ(m["node_entities_info_seq"][0]["node_name"].as<std::string>(), "teach");
  EXPECT_EQ(m["node_entities_info_seq"][0]["writer_gid_seq"].size(), 2u);
  EXPECT_EQ(m["node_entities_info_seq"][1]["node_namespace"].as<std::string>(), "/");
  const std::string text = printed(type, b);
  EXPECT_NE(text.find("node_entities_info_seq:\n- node_namespace: ''\n  node_name: 'teach'\n  reader_gid_seq: []\n"
                      "  writer_gid_seq:\n  - data: [0, 0,"),
            std::string::npos)
      << text;
  EXPECT_EQ(YAML::Load(text)["node_entities_info_seq"][1]["node_namespace"].as<std::string>(), "/");  // valid YAML

  std::string covariance = "[";
  for (int i = 0; i < 36; ++i) covariance += (i ? ", " : "") + std::to_string(i);
  covariance += "]";
  const auto odom = cdr_text::encode_cdr(defs(), "nav_msgs/msg/Odometry", "{pose: {covariance: " + covariance + "}}");
  cdr_text::PrintOptions o;
  o.field = {"pose", "covariance"};
  EXPECT_EQ(printed("nav_msgs/msg/Odometry", odom, o),
            "[0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, ... (36 items)]\n");
  o.max_array_items = 100;
  EXPECT_NE(printed("nav_msgs/msg/Odometry", odom, o).find("34.0, 35.0]"), std::string::npos);
}

TEST(CdrText, GivenAFieldPath_ThenOnlyThatMemberPrints) {
  const auto b = cdr_text::encode_cdr(defs(), "geometry_msgs/msg/Twist", "{linear: {x: 0.5}}");
  EXPECT_EQ(cdr_text::field_path(defs(), "geometry_msgs/msg/Twist", "linear.x"),
            (std::vector<std::string>{"linear", "x"}));
  cdr_text::PrintOptions o;
  o.field = cdr_text::field_path(defs(), "geometry_msgs/msg/Twist", "linear");
  EXPECT_EQ(printed("geometry_msgs/msg/Twist", b, o), "x: 0.5\ny: 0.0\nz: 0.0\n");
  o.field = cdr_text::field_path(defs(), "geometry_msgs/msg/Twist", "linear.x");
  EXPECT_EQ(printed("geometry_msgs/msg/Twist", b, o), "0.5\n");
  for (const std::string bad : {"linear.q", "linear.x.y", "speed", "linear..x", ""}) {
    EXPECT_THROW(cdr_text::field_path(defs(), "geometry_msgs/msg/Twist", bad), CdrTextError) << bad;
  }
}

TEST(CdrText, GivenBadValues_ThenTheErrorNamesTheFieldAndTheReason) {
  struct Case {
    std::string type, yaml, expected;
  };
  const std::vector<Case> cases = {
      {"geometry_msgs/msg/Twist", "{linear: {q: 1}}", "linear.q: geometry_msgs/msg/Vector3 has no field 'q'"},
      {"geometry_msgs/msg/Twist", "{linear: {x: fast}}", "linear.x: 'fast' is not a number"},
      {"geometry_msgs/msg/Twist", "{linear: 3}", "linear: expected a map of geometry_msgs/msg/Vector3's fields"},
      {"geometry_msgs/msg/Twist", "[1, 2]", "expected a map of geometry_msgs/msg/Twist's fields"},
      {"sensor_msgs/msg/Image", "{is_bigendian: 300}", "is_bigendian: '300' is outside the range of uint8"},
      {"sensor_msgs/msg/Image", "{height: 1.5}", "height: '1.5' is not an integer"},
      {"sensor_msgs/msg/Image", "{height: -1}", "height: '-1' is outside the range of uint32"},
      {"sensor_msgs/msg/Image", "{data: 5}", "data: expected a list"},
      {"nav_msgs/msg/Odometry", "{pose: {covariance: [1, 2]}}", "pose.covariance: a fixed array of 36 items, got 2"},
      {"exabot_msgs/msg/Telemetry", "{left_encoder_valid: maybe}", "left_encoder_valid: 'maybe' is not true or false"},
      {"std_msgs/msg/String", "{data: [1]}", "data: expected text"},
      {"std_msgs/msg/String", "{data: 'a", "is not YAML"},
      {"rmw_dds_common/msg/NodeEntitiesInfo", "{node_name: " + std::string(257, 'n') + "}",
       "node_name: at most 256 characters, got 257"},
  };
  for (const Case& c : cases) {
    const std::string error = encode_error(c.type, c.yaml);
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.yaml << " -> '" << error << "'";
  }
  EXPECT_EQ(encode_error("sensor_msgs/msg/Image", "{is_bigendian: 255, height: 4294967295, step: +3}"), "");
  EXPECT_THROW(cdr_text::encode_cdr(defs(), "geometry_msgs/msg/Nothing", "{}"), std::out_of_range);
}

TEST(CdrText, GivenTruncatedBytes_ThenPrintSaysSoAndDecodeThrows) {
  auto b = cdr_text::encode_cdr(defs(), "geometry_msgs/msg/Twist", "{}");
  b.resize(b.size() - 1);
  std::ostringstream os;
  EXPECT_FALSE(cdr_text::print_cdr(defs(), "geometry_msgs/msg/Twist", b, os));
  EXPECT_THROW(cdr_text::decode_cdr(defs(), "geometry_msgs/msg/Twist", b), CdrTextError);
}

TEST(CdrText, GivenSpecialFloatsAndQuotes_ThenTheyReadBack) {
  const auto b = cdr_text::encode_cdr(defs(), "geometry_msgs/msg/Vector3", "{x: .nan, y: -.inf, z: 1e-3}");
  EXPECT_EQ(printed("geometry_msgs/msg/Vector3", b), "x: nan\ny: -inf\nz: 0.001\n");
  const auto s = cdr_text::encode_cdr(defs(), "std_msgs/msg/String", "{data: \"it's\"}");
  EXPECT_EQ(printed("std_msgs/msg/String", s), "data: 'it''s'\n");  // YAML single quotes: '' is one '
  EXPECT_EQ(YAML::Load(printed("std_msgs/msg/String", s))["data"].as<std::string>(), "it's");
}

TEST(RosName, GivenCommandLineNames_ThenTheyResolveAsRos2InTheRootNamespace) {
  EXPECT_EQ(cdr_text::resolve_cli_name("odom"), "/odom");
  EXPECT_EQ(cdr_text::resolve_cli_name("cmd_mux/selected"), "/cmd_mux/selected");
  EXPECT_EQ(cdr_text::resolve_cli_name("/camera/image_raw"), "/camera/image_raw");
  for (const std::string bad : {"", "~/x", "~", "a//b", "a/", "/", "1a", "a/2b", "a-b", "a b"}) {
    std::string reason;
    EXPECT_FALSE(cdr_text::resolve_cli_name(bad, &reason)) << bad;
    EXPECT_NE(reason.find("'" + bad + "'"), std::string::npos) << reason;
  }
}

}  // namespace
