// exabot_topic against a running executor: list shows ROS names and types, echo decodes a
// message with the project's definitions, hz measures the rate.
#include <gtest/gtest.h>

#include "../../executor/test_support.hpp"

using exabot::testing::Child;
using namespace std::chrono_literals;

namespace {

TEST(ExabotTopic, GivenImageSourceAt20Hz_ThenListEchoAndHzDescribeIt) {
  const std::string domain = exabot::testing::claim_domain().env();
  std::string data = std::string(EXABOT_SHARED_DIR) + "/data/season_pair/season_00";
  std::string comp = exabot::testing::write_file(
      "src.yaml", "components:\n  - name: image_source\n    plugin: {library: exabot_image_source_component, class: "
                  "exabot::image_source::ImageSource}\n    parameters: {path: " + data +
                      ", rate_hz: 20.0, width: 320, height: 120}\n    remappings: {image_raw: /camera/image_raw}\n");
  Child ex = Child::spawn({EXABOT_EXECUTOR, comp}, {domain});
  std::string json = exabot::testing::temp_dir() + "/hz.json";

  Child list = Child::spawn({EXABOT_TOPIC, "list", "--wait-s", "5"}, {domain});
  ASSERT_EQ(list.wait(20000ms), 0) << list.err();
  EXPECT_NE(list.out().find("/camera/image_raw"), std::string::npos) << list.out();
  EXPECT_NE(list.out().find("sensor_msgs/msg/Image"), std::string::npos) << list.out();

  Child echo = Child::spawn({EXABOT_TOPIC, "echo", "/camera/image_raw", "--count", "1", "--wait-s", "15"}, {domain});
  ASSERT_EQ(echo.wait(20000ms), 0) << echo.err();
  EXPECT_NE(echo.out().find("width: 320"), std::string::npos) << echo.out();
  EXPECT_NE(echo.out().find("encoding: 'rgb8'"), std::string::npos) << echo.out();
  EXPECT_NE(echo.out().find("(115200 items)"), std::string::npos) << echo.out();

  Child hz = Child::spawn({EXABOT_TOPIC, "hz", "/camera/image_raw", "--duration-s", "3", "--wait-s", "15", "--json", json}, {domain});
  ASSERT_EQ(hz.wait(20000ms), 0) << hz.err();
  std::string j = exabot::testing::read_file(json);
  auto pos = j.find("\"rate_hz\": ");
  ASSERT_NE(pos, std::string::npos) << j;
  double rate = std::stod(j.substr(pos + 11));
  EXPECT_GT(rate, 8.0) << j;
  EXPECT_LT(rate, 25.0) << j;
  EXPECT_NE(j.find("latency_p50_ms"), std::string::npos);

  Child missing = Child::spawn({EXABOT_TOPIC, "hz", "/nobody", "--wait-s", "1"}, {domain});
  EXPECT_EQ(missing.wait(10000ms), 1);
  EXPECT_NE(missing.err().find("no writer of /nobody"), std::string::npos);
  ex.signal(SIGINT);
  EXPECT_EQ(ex.wait(10000ms), 0) << ex.err();
}

}  // namespace
