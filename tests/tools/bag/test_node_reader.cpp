// A recorded file decoded by Foxglove's own Node.js readers (see node/decode_mcap.mjs).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "exabot/bag/mcap/writer.hpp"
#include "exabot/bag/msg_definitions.hpp"
#include "exabot/bag/testing/test_messages.hpp"
#include "process.hpp"

namespace fs = std::filesystem;
using namespace exabot::bag;
namespace bagtest = exabot::bag::testing;
using exabot::bag::test::bin;
using exabot::bag::test::Child;

namespace {
std::string find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "";
  size_t start = 0;
  while (start <= p.size()) {
    const size_t end = p.find(':', start);
    const std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!dir.empty() && ::access((dir + "/" + name).c_str(), X_OK) == 0) return dir + "/" + name;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}
}  // namespace

TEST(NodeReader, GivenARecordedFileWhenFoxgloveReadersDecodeItThenEveryMessageMatches) {
  const std::string node = find_program("node");
  if (node.empty() || find_program("npm").empty()) GTEST_SKIP() << "npm/node not installed: Node.js reader test skipped";
  const fs::path node_dir = fs::path(EXABOT_BUILD_DIR) / "node_test";
  ASSERT_TRUE(fs::exists(node_dir / "node_modules" / "@foxglove" / "rosmsg2-serialization"))
      << "the bag_npm_install fixture did not install the Node.js packages into " << node_dir;
  const int w = 96, h = 72, count = 12;
  const auto frames = bagtest::load_frames(bagtest::default_frames_dir(), 10, w, h);
  const fs::path dir = fs::temp_directory_path() / ("exabot_bag_node_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "node.mcap").string();
  const std::string domain = std::to_string(test::test_domain());

  // GIVEN a recording of a Fast DDS writer process (images and strings)
  Child rec({bin("exabot_bag"), "record", "-o", file, "--domain", domain, "--idl-dir",
             std::string(EXABOT_SOURCE_DIR) + "/tests/tools/bag/idl", "--all"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Child pub({bin("exabot_bag_test_pub"), "--domain", domain, "--width", std::to_string(w), "--height",
             std::to_string(h), "--count", std::to_string(count), "--string-topic", "/exabot/test_string"});
  ASSERT_EQ(pub.wait(std::chrono::seconds(30)), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  rec.signal(SIGINT);
  ASSERT_EQ(rec.wait(std::chrono::seconds(20)), 0);

  // WHEN Foxglove's readers decode it with the schema stored in the file
  const std::string out = (dir / "decoded.json").string();
  Child js({node, (node_dir / "decode_mcap.mjs").string(), file, out});
  ASSERT_EQ(js.wait(std::chrono::seconds(60)), 0) << "node decode_mcap.mjs failed";

  // THEN every message decodes to the values that were published
  const YAML::Node doc = YAML::LoadFile(out);
  const YAML::Node msgs = doc["messages"];
  int images = 0;
  int strings = 0;
  for (const auto& m : msgs) {
    if (m["topic"].as<std::string>() == "/camera/image_raw") {
      const uint32_t seq = static_cast<uint32_t>(images++);
      EXPECT_EQ(m["type"].as<std::string>(), "sensor_msgs/msg/Image");
      EXPECT_EQ(m["sec"].as<uint32_t>(), 1000 + seq);
      EXPECT_EQ(m["nanosec"].as<uint32_t>(), seq * 1000);
      EXPECT_EQ(m["frame_id"].as<std::string>(), "camera");
      EXPECT_EQ(m["width"].as<int>(), w);
      EXPECT_EQ(m["height"].as<int>(), h);
      EXPECT_EQ(m["encoding"].as<std::string>(), "rgb8");
      EXPECT_EQ(m["step"].as<int>(), w * 3);
      const cv::Mat& f = frames[seq % frames.size()];
      uint32_t sum = 0;
      for (size_t k = 0; k < f.total() * 3; ++k) sum += f.data[k];
      EXPECT_EQ(m["data_length"].as<int>(), w * h * 3);
      EXPECT_EQ(m["data_sum"].as<uint32_t>(), sum) << "image " << seq;
    } else if (m["topic"].as<std::string>() == "/exabot/test_string") {
      EXPECT_EQ(m["data"].as<std::string>(), bagtest::string_text(static_cast<uint32_t>(strings++)));
    }
  }
  EXPECT_EQ(images, count);
  EXPECT_EQ(strings, count);
}

TEST(NodeReader, GivenEveryProjectIdlTypeThenFoxgloveParsesItsSchema) {
  const std::string node = find_program("node");
  if (node.empty() || find_program("npm").empty()) GTEST_SKIP() << "npm/node not installed: Node.js reader test skipped";
  const fs::path node_dir = fs::path(EXABOT_BUILD_DIR) / "node_test";
  ASSERT_TRUE(fs::exists(node_dir / "node_modules" / "@foxglove" / "rosmsg"));
  // GIVEN the project's IDL (embedded; plus the test copies so the list is never empty)
  MsgDefinitions defs;
  defs.add_directory(std::string(EXABOT_SOURCE_DIR) + "/tests/tools/bag/idl");
  defs.add_embedded();
  const fs::path dir = fs::temp_directory_path() / ("exabot_bag_schemas_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "schemas.mcap").string();
  {
    mcap::Writer w(file, mcap::WriterOptions{});
    for (const auto& name : defs.names()) {
      const std::string text = defs.ros2msg(name);
      w.add_schema(name, "ros2msg", std::vector<uint8_t>(text.begin(), text.end()));
    }
    w.close();
  }
  // WHEN @foxglove/rosmsg parses each schema and rosmsg2-serialization builds its decoder
  const std::string out = (dir / "schemas.json").string();
  Child js({node, (node_dir / "decode_mcap.mjs").string(), file, out, "--schemas-only"});
  ASSERT_EQ(js.wait(std::chrono::seconds(60)), 0) << "a generated .msg text was rejected (see the node error above)";
  // THEN all of them were accepted
  const YAML::Node doc = YAML::LoadFile(out);
  EXPECT_EQ(doc["schemas"].size(), defs.size());
}
