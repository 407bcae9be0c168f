// The bridge as the real component library over real Fast DDS (the harness: the bridge in an
// executor of its own, the DDS probe in another; an image_source in a third), seen by a real
// WebSocket client: channels of the DDS graph with their schemas, byte-identical CDR, client
// publishing on the allow-list only, the camera as JPEG, the operator page, and the nodes'
// parameters.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <nlohmann/json.hpp>
#include <sys/socket.h>
#include <unistd.h>

#include <geometry_msgs/msg/TwistPubSubTypes.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <sensor_msgs/msg/CompressedImagePubSubTypes.h>

#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "exabot/testkit/free_port.hpp"
#include "exabot/testkit/harness.hpp"
#include "typed_cdr.hpp"
#include "ws_test_client.hpp"

using namespace exabot;
using exabot::foxglove_bridge::testing::WsTestClient;
using nlohmann::json;
using namespace std::chrono_literals;
namespace tk = exabot::testing;

namespace {

constexpr const char* kClass = "exabot::foxglove_bridge::FoxgloveBridge";

// A TCP port nobody listens on now (the OS's choice for port 0, released again).
uint16_t free_port() { return static_cast<uint16_t>(exabot::testing::free_tcp_port()); }

std::string frames_folder() {
  char tmpl[] = "/tmp/exabot_foxglove_frames_XXXXXX";
  const char* made = mkdtemp(tmpl);
  const std::string dir = made != nullptr ? made : "/tmp";
  for (int k = 0; k < 4; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "/frame_%03d.png", k);
    cv::imwrite(dir + name, cv::Mat(48, 64, CV_8UC3, cv::Scalar(40 * k, 100, 200)));
  }
  return dir;
}

struct Channel {
  uint32_t id = 0;
  json info;
};

// The first text message `c` got (at any time, earlier ones included) for which `pred` holds.
std::optional<json> find_text(WsTestClient& c, const std::function<bool(const json&)>& pred,
                              std::chrono::milliseconds timeout = std::chrono::milliseconds(15000)) {
  std::optional<json> found;
  tk::eventually([&] {
    for (const auto& t : c.texts()) {
      const json j = json::parse(t);
      if (pred(j)) {
        found = j;
        return true;
      }
    }
    return false;
  }, timeout);
  return found;
}

// The channel of `topic` once advertised to `c`.
std::optional<Channel> wait_channel(WsTestClient& c, const std::string& topic,
                                    std::chrono::milliseconds timeout = std::chrono::milliseconds(15000)) {
  const auto ad = find_text(c, [&](const json& j) {
    if (j.value("op", "") != "advertise") return false;
    for (const auto& ch : j["channels"]) {
      if (ch["topic"] == topic) return true;
    }
    return false;
  }, timeout);
  if (!ad) return std::nullopt;
  for (const auto& ch : (*ad)["channels"]) {
    if (ch["topic"] == topic) return Channel{ch["id"].get<uint32_t>(), ch};
  }
  return std::nullopt;
}

void subscribe(WsTestClient& c, uint32_t sub, uint32_t channel) {
  c.send_text(json{{"op", "subscribe"}, {"subscriptions", {{{"id", sub}, {"channelId", channel}}}}}.dump());
}

std::vector<uint8_t> payload_of(const std::vector<uint8_t>& frame) { return {frame.begin() + 13, frame.end()}; }
// The u64 little-endian timestamp at `offset` (1 in a TIME frame, 5 in a MESSAGE_DATA frame).
uint64_t frame_timestamp(const std::vector<uint8_t>& f, std::size_t offset) {
  uint64_t t = 0;
  for (std::size_t i = 0; i < 8; ++i) t |= static_cast<uint64_t>(f[offset + i]) << (8 * i);
  return t;
}
uint32_t subscription_of(const std::vector<uint8_t>& f) {
  return f[1] | (f[2] << 8) | (f[3] << 16) | (static_cast<uint32_t>(f[4]) << 24);
}

// The parameterValues answer with `id` (with id "": an update holding `name`).
std::optional<json> wait_parameters(WsTestClient& c, const std::string& id, const std::string& name = "") {
  return find_text(c, [&](const json& j) {
    if (j.value("op", "") != "parameterValues" || j.value("id", "") != id) return false;
    if (name.empty()) return true;
    for (const auto& p : j["parameters"]) {
      if (p["name"] == name) return true;
    }
    return false;
  });
}

std::optional<json> parameter(const json& values, const std::string& name) {
  for (const auto& p : values["parameters"]) {
    if (p["name"] == name) return p;
  }
  return std::nullopt;
}

class FoxgloveBridgeComponent : public ::testing::Test {
 protected:
  void SetUp() override {
    port_ = free_port();
    h_ = std::make_unique<tk::Harness>(
        tk::ComponentUnderTest{.name = "foxglove_bridge", .library = EXABOT_FOXGLOVE_BRIDGE_LIB, .cls = kClass,
                                    .parameters = "{port: " + std::to_string(port_) + "}"},
        "{twist_pub: [/cmd_vel], odom_pub: [/odom], twist_sub: [/teleop/cmd_vel]}");
    ASSERT_EQ(client_.connect("ws://127.0.0.1:" + std::to_string(port_)), "");
  }
  void TearDown() override {
    client_.close();
    h_.reset();
  }

  uint16_t port_ = 0;
  std::unique_ptr<tk::Harness> h_;
  WsTestClient client_;
};

}  // namespace

TEST_F(FoxgloveBridgeComponent, GivenDdsTopics_WhenAClientSubscribes_ThenItGetsTheSchemaAndTheCdrBytesUnchanged) {
  const auto info = client_.wait_text([](const std::string& t) { return json::parse(t).value("op", "") == "serverInfo"; });
  ASSERT_TRUE(info);
  const auto caps = json::parse(*info)["capabilities"];
  for (const char* c : {"clientPublish", "parameters", "parametersSubscribe"}) {
    EXPECT_NE(std::find(caps.begin(), caps.end(), c), caps.end()) << c;
  }
  EXPECT_EQ(std::find(caps.begin(), caps.end(), "time"), caps.end()) << "no use_sim_time: no time capability";

  // The probe's writers, discovered: channels with the ros2msg schema.
  const auto odom = wait_channel(client_, "/odom");
  ASSERT_TRUE(odom);
  EXPECT_EQ(odom->info["schemaName"], "nav_msgs/msg/Odometry");
  EXPECT_EQ(odom->info["encoding"], "cdr");
  EXPECT_EQ(odom->info["schemaEncoding"], "ros2msg");
  EXPECT_NE(odom->info["schema"].get<std::string>().find("MSG: geometry_msgs/msg/PoseWithCovariance"), std::string::npos)
      << odom->info["schema"];
  const auto cmd = wait_channel(client_, "/cmd_vel");
  ASSERT_TRUE(cmd);
  EXPECT_EQ(cmd->info["schemaName"], "geometry_msgs/msg/Twist");

  // WHEN subscribed THEN the DDS sample's CDR comes through byte for byte (a Twist: six doubles,
  // no padding whose bytes could differ between serializations).
  subscribe(client_, 11, cmd->id);
  const auto twist = tk::twist_message(0.25, -0.75);
  const auto expected = service::to_bytes<geometry_msgs::msg::TwistPubSubType>(twist);
  std::optional<std::vector<uint8_t>> frame;
  ASSERT_TRUE(tk::eventually([&] {  // the bridge's reader is created and matched first
    h_->publish("/cmd_vel", twist);
    frame = client_.wait_binary([](const std::vector<uint8_t>& b) { return b[0] == 1; }, 100ms);
    return frame.has_value();
  }, 15s));
  EXPECT_EQ(subscription_of(*frame), 11u);
  EXPECT_EQ(payload_of(*frame), expected);

  // Odometry decodes to what was published.
  subscribe(client_, 12, odom->id);
  std::optional<nav_msgs::msg::Odometry> got;
  ASSERT_TRUE(tk::eventually([&] {
    h_->publish("/odom", tk::odom_message(5'000'000'000, 1.5, -2.0, 0.3));
    const auto f = client_.wait_binary([](const std::vector<uint8_t>& b) { return b[0] == 1 && subscription_of(b) == 12; }, 100ms);
    if (f) got = service::from_bytes<nav_msgs::msg::OdometryPubSubType, nav_msgs::msg::Odometry>(payload_of(*f));
    return got.has_value();
  }, 15s));
  EXPECT_DOUBLE_EQ(got->pose().pose().position().x(), 1.5);
  EXPECT_DOUBLE_EQ(got->pose().pose().position().y(), -2.0);
}

TEST_F(FoxgloveBridgeComponent, GivenTheAllowList_WhenAClientPublishes_ThenOnlyTheTeleopTopicReachesDds) {
  ASSERT_TRUE(wait_channel(client_, "/teleop/cmd_vel"));  // the probe's reader
  // Off the allow-list: refused with a status error naming the topic and the reason.
  client_.send_text(R"({"op":"advertise","channels":[{"id":1,"topic":"/cmd_vel","encoding":"cdr","schemaName":"geometry_msgs/msg/Twist"}]})");
  const auto refused = client_.wait_text([](const std::string& t) {
    const auto j = json::parse(t);
    return j["op"] == "status" && j["level"] == 2;
  });
  ASSERT_TRUE(refused);
  const std::string why = json::parse(*refused)["message"];
  EXPECT_NE(why.find("'/cmd_vel'"), std::string::npos) << why;
  EXPECT_NE(why.find("client_publish_topics"), std::string::npos) << why;
  // The wrong type on an allowed topic: refused too.
  client_.send_text(R"({"op":"advertise","channels":[{"id":2,"topic":"/teleop/cmd_vel","encoding":"cdr","schemaName":"std_msgs/msg/String"}]})");
  EXPECT_TRUE(client_.wait_text([](const std::string& t) {
    return t.find("is not the topic's type geometry_msgs/msg/Twist") != std::string::npos;
  }));

  // On the allow-list: a Twist reaches the probe's DDS reader.
  client_.send_text(R"({"op":"advertise","channels":[{"id":3,"topic":"/teleop/cmd_vel","encoding":"cdr","schemaName":"geometry_msgs/msg/Twist"}]})");
  std::vector<uint8_t> msg{1, 3, 0, 0, 0};
  const auto cdr = service::to_bytes<geometry_msgs::msg::TwistPubSubType>(tk::twist_message(0.4, 0.2));
  msg.insert(msg.end(), cdr.begin(), cdr.end());
  auto& rec = h_->recorded<geometry_msgs::msg::Twist>("/teleop/cmd_vel");
  ASSERT_TRUE(tk::eventually([&] {  // the bridge's writer is matched first
    client_.send_binary(msg);
    return rec.size() > 0;
  }, 15s, 100ms));
  EXPECT_DOUBLE_EQ(rec.last()->linear().x(), 0.4);
  EXPECT_DOUBLE_EQ(rec.last()->angular().z(), 0.2);
  // Nothing was written on /cmd_vel by the refused channel.
  client_.send_binary({1, 1, 0, 0, 0, 0, 1, 0, 0});
  EXPECT_TRUE(client_.wait_text([](const std::string& t) { return t.find("client channel 1 is not advertised") != std::string::npos; }));
}

TEST_F(FoxgloveBridgeComponent, GivenTheOperatorPage_WhenFetchedOverHttp_ThenItIsServedAsHtml) {
  const auto page = foxglove_bridge::testing::http_get("127.0.0.1", port_, "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_NE(page.body.find("<"), std::string::npos);
  EXPECT_EQ(foxglove_bridge::testing::http_get("127.0.0.1", port_, "/no_such_file.js").status, 404);
}

TEST_F(FoxgloveBridgeComponent, GivenAnImageSource_ThenItsCameraComesAsJpegAndItsParametersCanBeReadAndSet) {
  Executor camera(tk::one_component("image_source", EXABOT_IMAGE_SOURCE_LIB, "exabot::image_source::ImageSource",
                                         "{path: " + frames_folder() + ", rate_hz: 10}", "{image_raw: /camera/image_raw}"));
  camera.start();
  // The camera as JPEG, encoded only for this subscription.
  const auto raw = wait_channel(client_, "/camera/image_raw");
  ASSERT_TRUE(raw);
  EXPECT_EQ(raw->info["schemaName"], "sensor_msgs/msg/Image");
  const auto jpeg = wait_channel(client_, "/camera/image_raw/compressed");
  ASSERT_TRUE(jpeg);
  EXPECT_EQ(jpeg->info["schemaName"], "sensor_msgs/msg/CompressedImage");
  subscribe(client_, 21, jpeg->id);
  const auto f = client_.wait_binary([](const std::vector<uint8_t>& b) { return b[0] == 1 && subscription_of(b) == 21; }, 15s);
  ASSERT_TRUE(f);
  const auto ci = service::from_bytes<sensor_msgs::msg::CompressedImagePubSubType, sensor_msgs::msg::CompressedImage>(payload_of(*f));
  ASSERT_TRUE(ci);
  EXPECT_EQ(ci->format(), "jpeg");
  const cv::Mat decoded = cv::imdecode(ci->data(), cv::IMREAD_COLOR);
  EXPECT_EQ(decoded.cols, 64);
  EXPECT_EQ(decoded.rows, 48);

  // Every node's parameters as "/node.param".
  int asked = 0;
  ASSERT_TRUE(tk::eventually([&] {  // until discovery has brought both nodes
    const std::string id = "all" + std::to_string(++asked);
    client_.send_text(json{{"op", "getParameters"}, {"parameterNames", json::array()}, {"id", id}}.dump());
    const auto all = wait_parameters(client_, id);
    return all && parameter(*all, "/image_source.rate_hz") && parameter(*all, "/foxglove_bridge.jpeg_quality");
  }, 20s, 200ms));
  client_.send_text(R"({"op":"getParameters","parameterNames":["/image_source.rate_hz"],"id":"one"})");
  const auto one = wait_parameters(client_, "one");
  ASSERT_TRUE(one);
  ASSERT_TRUE(parameter(*one, "/image_source.rate_hz"));
  EXPECT_EQ((*parameter(*one, "/image_source.rate_hz"))["value"], 10.0);
  EXPECT_EQ((*parameter(*one, "/image_source.rate_hz"))["type"], "float64");

  // WHEN set (an integer for a double parameter, as a panel may send it) THEN the node takes it,
  // the answer and the update say so, and the node reports the new value.
  client_.send_text(R"({"op":"subscribeParameterUpdates","parameterNames":["/image_source.rate_hz"]})");
  client_.send_text(R"({"op":"setParameters","parameters":[{"name":"/image_source.rate_hz","value":20}],"id":"set"})");
  const auto set = wait_parameters(client_, "set");
  ASSERT_TRUE(set);
  ASSERT_TRUE(parameter(*set, "/image_source.rate_hz"));
  EXPECT_EQ((*parameter(*set, "/image_source.rate_hz"))["value"], 20.0);
  const auto update = wait_parameters(client_, "", "/image_source.rate_hz");
  ASSERT_TRUE(update);
  EXPECT_EQ((*parameter(*update, "/image_source.rate_hz"))["value"], 20.0);
  client_.send_text(R"({"op":"getParameters","parameterNames":["/image_source.rate_hz"],"id":"again"})");
  const auto again = wait_parameters(client_, "again");
  ASSERT_TRUE(again);
  EXPECT_EQ((*parameter(*again, "/image_source.rate_hz"))["value"], 20.0);

  // Out of range: refused with the node's reason; the value stays.
  client_.send_text(R"({"op":"setParameters","parameters":[{"name":"/image_source.rate_hz","value":1000.0}],"id":"bad"})");
  EXPECT_TRUE(client_.wait_text([](const std::string& t) {
    return t.find("setParameters: /image_source.rate_hz: parameter 'rate_hz': value 1000 is out of range") != std::string::npos;
  }));
  const auto bad = wait_parameters(client_, "bad");
  ASSERT_TRUE(bad);
  EXPECT_EQ((*parameter(*bad, "/image_source.rate_hz"))["value"], 20.0);

  // WHEN the camera's executor goes THEN its topic and the JPEG companion are unadvertised.
  camera.shutdown();
  for (uint32_t id : {raw->id, jpeg->id}) {
    EXPECT_TRUE(find_text(client_, [&](const json& j) {
      if (j.value("op", "") != "unadvertise") return false;
      const auto& ids = j["channelIds"];
      return std::find(ids.begin(), ids.end(), id) != ids.end();
    })) << "channel " << id;
  }
}

TEST(FoxgloveBridgeParameters, GivenBadValues_WhenLoaded_ThenTheKeyIsNamed) {
  const tk::ComponentUnderTest cut{.name = "foxglove_bridge", .library = EXABOT_FOXGLOVE_BRIDGE_LIB, .cls = kClass};
  EXPECT_TRUE(tk::refuses_parameter(cut, "{port: 70000}"));
  EXPECT_TRUE(tk::refuses_parameter(cut, "{jpeg_quality: 0}"));
  EXPECT_TRUE(tk::refuses_parameter(cut, "{client_queue_messages: 0}"));
  EXPECT_TRUE(tk::refuses_parameter(cut, "{client_publish_topics: [cmd_vel]}"));
}

// GIVEN use_sim_time THEN capability `time`, TIME frames with the simulated clock, and message
// timestamps in simulated time.
TEST(FoxgloveBridgeSimTime, GivenSimulatedTime_ThenTimeFramesAndMessageTimestampsFollowTheClock) {
  tk::HarnessOptions options;
  options.use_sim_time = true;
  const uint16_t port = free_port();
  tk::Harness h({.name = "foxglove_bridge", .library = EXABOT_FOXGLOVE_BRIDGE_LIB, .cls = kClass,
                 .parameters = "{port: " + std::to_string(port) + "}"},
                "{twist_pub: [/cmd_vel]}", options);
  WsTestClient c;
  ASSERT_EQ(c.connect("ws://127.0.0.1:" + std::to_string(port)), "");
  const auto info = find_text(c, [](const json& j) { return j.value("op", "") == "serverInfo"; });
  ASSERT_TRUE(info);
  const auto caps = (*info)["capabilities"];
  EXPECT_NE(std::find(caps.begin(), caps.end(), "time"), caps.end());

  const int64_t t1 = options.start_time_ns + 7'000'000'000;
  ASSERT_TRUE(h.set_time(t1));
  const auto time = c.wait_binary([&](const std::vector<uint8_t>& b) {
    return b.size() == 9 && b[0] == 2 && frame_timestamp(b, 1) == static_cast<uint64_t>(t1);
  });
  EXPECT_TRUE(time) << "no TIME frame with " << t1;

  const auto cmd = wait_channel(c, "/cmd_vel");
  ASSERT_TRUE(cmd);
  subscribe(c, 5, cmd->id);
  std::optional<std::vector<uint8_t>> frame;
  ASSERT_TRUE(tk::eventually([&] {
    h.publish("/cmd_vel", tk::twist_message(0.1, 0.0));
    frame = c.wait_binary([](const std::vector<uint8_t>& b) { return b[0] == 1; }, 100ms);
    return frame.has_value();
  }, 15s));
  EXPECT_EQ(frame_timestamp(*frame, 5), static_cast<uint64_t>(t1));
}
