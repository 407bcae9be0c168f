// The bridge's core without sockets or DDS: the protocol's messages both ways, malformed client
// input named in the error, the per-client queue dropping its oldest, the client-publish rules
// and the parameter table.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "exabot/foxglove_bridge/bridge_config.hpp"
#include "exabot/foxglove_bridge/client_channels.hpp"
#include "exabot/foxglove_bridge/client_queue.hpp"
#include "exabot/foxglove_bridge/protocol.hpp"

using namespace exabot::foxglove_bridge;
using nlohmann::json;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_client_text(text);
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "";
}

QueuedMessage message(ChannelId ch, std::size_t payload_bytes, uint8_t fill = 0) {
  return QueuedMessage{ch, ch * 10, 0, std::make_shared<const std::vector<uint8_t>>(payload_bytes, fill)};
}

}  // namespace

// ---- server -> client

TEST(FoxgloveProtocol, GivenChannels_WhenAdvertised_ThenTheJsonHasEveryField) {
  const auto j = json::parse(advertise_json({Channel{7, "/odom", "cdr", "nav_msgs/msg/Odometry", "std_msgs/Header header", "ros2msg"}}));
  EXPECT_EQ(j["op"], "advertise");
  ASSERT_EQ(j["channels"].size(), 1u);
  const auto& c = j["channels"][0];
  EXPECT_EQ(c["id"], 7);
  EXPECT_EQ(c["topic"], "/odom");
  EXPECT_EQ(c["encoding"], "cdr");
  EXPECT_EQ(c["schemaName"], "nav_msgs/msg/Odometry");
  EXPECT_EQ(c["schema"], "std_msgs/Header header");
  EXPECT_EQ(c["schemaEncoding"], "ros2msg");
  EXPECT_EQ(json::parse(unadvertise_json({7, 9})), json::parse(R"({"op":"unadvertise","channelIds":[7,9]})"));
}

TEST(FoxgloveProtocol, GivenServerInfo_WhenEncoded_ThenCapabilitiesAndEncodingsAreThere) {
  const auto j = json::parse(server_info_json("bridge", {"clientPublish", "parameters"}, {"cdr"}, {{"k", "v"}}, "s1"));
  EXPECT_EQ(j["op"], "serverInfo");
  EXPECT_EQ(j["name"], "bridge");
  EXPECT_EQ(j["capabilities"], json::parse(R"(["clientPublish","parameters"])"));
  EXPECT_EQ(j["supportedEncodings"], json::parse(R"(["cdr"])"));
  EXPECT_EQ(j["metadata"]["k"], "v");
  EXPECT_EQ(j["sessionId"], "s1");
}

TEST(FoxgloveProtocol, GivenAStatusQuotingInvalidUtf8_WhenEncoded_ThenItIsStillJson) {
  const auto j = json::parse(status_json(StatusLevel::error, std::string("bad \xff byte"), "id1"));
  EXPECT_EQ(j["level"], 2);
  EXPECT_EQ(j["id"], "id1");
}

TEST(FoxgloveProtocol, GivenAPayload_WhenFramed_ThenOpIdAndTimestampAreLittleEndianBeforeTheBytes) {
  const std::vector<uint8_t> payload{0, 1, 0, 0, 42};
  const auto f = message_data_frame(0x01020304u, 0x1122334455667788ull, payload.data(), payload.size());
  const std::vector<uint8_t> expected{1, 4, 3, 2, 1, 0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11, 0, 1, 0, 0, 42};
  EXPECT_EQ(f, expected);
  const auto t = time_frame(0x0102030405060708ull);
  EXPECT_EQ(t, (std::vector<uint8_t>{2, 8, 7, 6, 5, 4, 3, 2, 1}));
}

// ---- client -> server

TEST(FoxgloveProtocol, GivenEveryClientOp_WhenParsed_ThenTheFieldsComeThrough) {
  const auto sub = std::get<SubscribeRequest>(parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":9}]})"));
  ASSERT_EQ(sub.subscriptions.size(), 1u);
  EXPECT_EQ(sub.subscriptions[0].id, 3u);
  EXPECT_EQ(sub.subscriptions[0].channel, 9u);
  EXPECT_EQ(std::get<UnsubscribeRequest>(parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[3,4]})")).ids,
            (std::vector<uint32_t>{3, 4}));
  const auto ad = std::get<ClientAdvertiseRequest>(parse_client_text(
      R"({"op":"advertise","channels":[{"id":1,"topic":"/teleop/cmd_vel","encoding":"cdr","schemaName":"geometry_msgs/msg/Twist"}]})"));
  ASSERT_EQ(ad.channels.size(), 1u);
  EXPECT_EQ(ad.channels[0].topic, "/teleop/cmd_vel");
  EXPECT_EQ(ad.channels[0].schema, "");
  EXPECT_EQ(std::get<ClientUnadvertiseRequest>(parse_client_text(R"({"op":"unadvertise","channelIds":[1]})")).ids,
            (std::vector<uint32_t>{1}));
  const auto get = std::get<GetParametersRequest>(parse_client_text(R"({"op":"getParameters","parameterNames":[],"id":"q"})"));
  EXPECT_TRUE(get.names.empty());
  EXPECT_EQ(get.id, "q");
  const auto upd = std::get<ParameterUpdatesRequest>(
      parse_client_text(R"({"op":"unsubscribeParameterUpdates","parameterNames":["/a.b"]})"));
  EXPECT_FALSE(upd.subscribe);
  EXPECT_EQ(upd.names, (std::vector<std::string>{"/a.b"}));
}

TEST(FoxgloveProtocol, GivenParameterValuesOfEveryType_WhenSetThenEncoded_ThenTheyComeBackAsTheSameType) {
  const auto set = std::get<SetParametersRequest>(parse_client_text(R"({"op":"setParameters","id":"x","parameters":[
      {"name":"/n.b","value":true}, {"name":"/n.i","value":5}, {"name":"/n.d","value":2.5},
      {"name":"/n.d1","value":1,"type":"float64"}, {"name":"/n.s","value":"rgb8"},
      {"name":"/n.bytes","value":"AAEC/w==","type":"byte_array"}, {"name":"/n.ia","value":[1,2]},
      {"name":"/n.da","value":[1,2.5]}, {"name":"/n.sa","value":["a","b"]}, {"name":"/n.ba","value":[true,false]},
      {"name":"/n.unset"}]})"));
  ASSERT_EQ(set.parameters.size(), 11u);
  EXPECT_EQ(std::get<bool>(set.parameters[0].value), true);
  EXPECT_EQ(std::get<int64_t>(set.parameters[1].value), 5);
  EXPECT_EQ(std::get<double>(set.parameters[2].value), 2.5);
  EXPECT_EQ(std::get<double>(set.parameters[3].value), 1.0);
  EXPECT_EQ(std::get<std::string>(set.parameters[4].value), "rgb8");
  EXPECT_EQ(std::get<ByteArray>(set.parameters[5].value).bytes, (std::vector<uint8_t>{0, 1, 2, 255}));
  EXPECT_EQ(std::get<std::vector<int64_t>>(set.parameters[6].value), (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(std::get<std::vector<double>>(set.parameters[7].value), (std::vector<double>{1, 2.5}));
  EXPECT_EQ(std::get<std::vector<std::string>>(set.parameters[8].value), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(std::get<std::vector<bool>>(set.parameters[9].value), (std::vector<bool>{true, false}));
  EXPECT_TRUE(std::holds_alternative<std::monostate>(set.parameters[10].value));

  const auto back = json::parse(parameter_values_json(set.parameters, set.id));
  EXPECT_EQ(back["op"], "parameterValues");
  EXPECT_EQ(back["id"], "x");
  EXPECT_EQ(back["parameters"][3]["type"], "float64");
  EXPECT_EQ(back["parameters"][5]["type"], "byte_array");
  EXPECT_EQ(back["parameters"][5]["value"], "AAEC/w==");
  EXPECT_EQ(back["parameters"][7]["type"], "float64_array");
  EXPECT_FALSE(back["parameters"][10].contains("value"));
  // Read back, each is the same value again.
  const auto again = std::get<SetParametersRequest>(parse_client_text(
      json{{"op", "setParameters"}, {"parameters", back["parameters"]}}.dump()));
  for (std::size_t i = 0; i < set.parameters.size(); ++i) EXPECT_EQ(again.parameters[i].value, set.parameters[i].value) << i;
}

TEST(FoxgloveProtocol, GivenBase64_WhenRoundTripped_ThenEveryLengthComesBack) {
  for (std::size_t n = 0; n < 7; ++n) {
    std::vector<uint8_t> b;
    for (std::size_t i = 0; i < n; ++i) b.push_back(static_cast<uint8_t>(250 + i));
    EXPECT_EQ(base64_decode(base64_encode(b), "v"), b) << n;
  }
  EXPECT_EQ(base64_encode({'M', 'a', 'n'}), "TWFu");
  EXPECT_THROW(base64_decode("abc", "v"), ProtocolError);
  EXPECT_THROW(base64_decode("ab!=", "v"), ProtocolError);
  EXPECT_THROW(base64_decode("a=bc", "v"), ProtocolError);
}

// Each malformed message is refused with the op, the field and the reason; nothing crashes.
TEST(FoxgloveProtocol, GivenMalformedClientMessages_WhenParsed_ThenTheErrorNamesOpFieldAndReason) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"{", "message is not JSON"},
      {"[1,2]", "not a JSON object but an array"},
      {R"({"subscriptions":[]})", "message has no 'op'"},
      {R"({"op":5})", "op: expected a string"},
      {R"({"op":"fetchAsset","uri":"x","requestId":1})", "op 'fetchAsset' is not supported"},
      {R"({"op":"subscribe"})", "subscribe: subscriptions: missing"},
      {R"({"op":"subscribe","subscriptions":{}})", "subscribe: subscriptions: expected an array"},
      {R"({"op":"subscribe","subscriptions":[{"id":1}]})", "subscribe: subscriptions[0].channelId: missing"},
      {R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":2}]})",
       "subscribe: subscriptions[0].id: expected an unsigned 32-bit integer"},
      {R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":4294967296}]})",
       "subscribe: subscriptions[0].channelId: expected an unsigned 32-bit integer"},
      {R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":2}]})",
       "subscribe: subscriptions[0].id: expected an unsigned 32-bit integer, got a fractional number"},
      {R"({"op":"subscribe","subscriptions":[7]})", "subscribe: subscriptions[0]: expected an object"},
      {R"({"op":"unsubscribe","subscriptionIds":["a"]})", "unsubscribe: subscriptionIds[0]: expected an unsigned"},
      {R"({"op":"advertise","channels":[{"id":1,"topic":"/t","encoding":"cdr"}]})",
       "advertise: channels[0].schemaName: missing"},
      {R"({"op":"advertise","channels":[{"id":1,"topic":3,"encoding":"cdr","schemaName":"x"}]})",
       "advertise: channels[0].topic: expected a string"},
      {R"({"op":"getParameters","parameterNames":[1]})", "getParameters: parameterNames[0]: expected a string"},
      {R"({"op":"setParameters","parameters":[{"value":1}]})", "setParameters: parameters[0].name: missing"},
      {R"({"op":"setParameters","parameters":[{"name":"/a.b","value":{"x":1}}]})",
       "setParameters: parameters[0].value: objects are not parameter values"},
      {R"({"op":"setParameters","parameters":[{"name":"/a.b","value":[1,"x"]}]})",
       "setParameters: parameters[0].value: an array parameter holds one kind"},
      {R"({"op":"setParameters","parameters":[{"name":"/a.b","value":"x","type":"float64"}]})",
       "setParameters: parameters[0].value: type float64 needs a number"},
      {R"({"op":"setParameters","parameters":[{"name":"/a.b","value":"%%%%","type":"byte_array"}]})",
       "parameters[0].value: '%' is not a base64 character"},
      {R"({"op":"setParameters","parameters":[{"name":"/a.b","value":1,"type":"int8"}]})",
       "setParameters: parameters[0].value: type 'int8' is not"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find(expected), std::string::npos) << text << " -> '" << e << "'";
  }
}

TEST(FoxgloveProtocol, GivenClientBinaryMessages_WhenParsed_ThenOnlyMessageDataWithAChannelIsTaken) {
  const std::vector<uint8_t> ok{1, 5, 0, 0, 0, 0, 1, 0, 0, 9};
  const auto d = parse_client_binary(ok.data(), ok.size());
  EXPECT_EQ(d.channel, 5u);
  ASSERT_EQ(d.size, 5u);
  EXPECT_EQ(d.data[4], 9);
  const std::vector<uint8_t> service_call{2, 0, 0, 0, 0};
  EXPECT_THROW(parse_client_binary(service_call.data(), service_call.size()), ProtocolError);
  const std::vector<uint8_t> short_id{1, 5, 0};
  EXPECT_THROW(parse_client_binary(short_id.data(), short_id.size()), ProtocolError);
  EXPECT_THROW(parse_client_binary(nullptr, 0), ProtocolError);
}

TEST(FoxgloveProtocol, GivenParameterNames_WhenSplit_ThenTheNodeEndsAtTheFirstDot) {
  EXPECT_EQ(split_parameter_name("/image_source.rate_hz"), std::make_pair(std::string("/image_source"), std::string("rate_hz")));
  EXPECT_EQ(split_parameter_name("/ns/nav.features.threshold"),
            std::make_pair(std::string("/ns/nav"), std::string("features.threshold")));
  EXPECT_FALSE(split_parameter_name("rate_hz"));
  EXPECT_FALSE(split_parameter_name("node.rate_hz"));
  EXPECT_FALSE(split_parameter_name("/node."));
}

// ---- the client queue

TEST(ClientQueue, GivenAFullQueue_WhenMoreArrive_ThenTheOldestAreDroppedAndCountedPerChannel) {
  ClientQueue q(3, 1 << 20);
  EXPECT_EQ(q.push(message(1, 10, 1)), 0u);
  EXPECT_EQ(q.push(message(2, 10, 2)), 0u);
  EXPECT_EQ(q.push(message(1, 10, 3)), 0u);
  EXPECT_EQ(q.push(message(2, 10, 4)), 1u);  // the first (channel 1) goes
  EXPECT_EQ(q.push(message(2, 10, 5)), 1u);  // then the second (channel 2)
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.total_drops(), 2u);
  EXPECT_EQ(q.drops().at(1), 1u);
  EXPECT_EQ(q.drops().at(2), 1u);
  // The newest three remain, oldest first.
  EXPECT_EQ((*q.pop()->payload)[0], 3);
  EXPECT_EQ((*q.pop()->payload)[0], 4);
  EXPECT_EQ((*q.pop()->payload)[0], 5);
  EXPECT_FALSE(q.pop());
  EXPECT_EQ(q.bytes(), 0u);
}

TEST(ClientQueue, GivenAByteBound_WhenALargeMessageArrives_ThenOldOnesGoUntilItFits) {
  const std::size_t frame = 100 + kMessageDataHeaderBytes;
  ClientQueue q(100, 3 * frame);
  for (int i = 0; i < 3; ++i) q.push(message(1, 100));
  EXPECT_EQ(q.bytes(), 3 * frame);
  EXPECT_EQ(q.push(message(2, 2 * 100 + kMessageDataHeaderBytes)), 2u);
  EXPECT_EQ(q.size(), 2u);
  EXPECT_LE(q.bytes(), 3 * frame);
  // Larger than the whole bound: dropped itself, the queue stays.
  EXPECT_EQ(q.push(message(3, 4 * frame)), 1u);
  EXPECT_EQ(q.size(), 2u);
  EXPECT_EQ(q.drops().at(3), 1u);
  EXPECT_THROW(ClientQueue(0, 1), std::invalid_argument);
}

TEST(ClientQueue, GivenAnEndedSubscription_WhenRemoved_ThenItsMessagesGoUncounted) {
  ClientQueue q(10, 1 << 20);
  q.push(message(1, 10));
  q.push(message(2, 10));
  q.push(message(1, 10));
  q.remove_subscription(10);  // channel 1's subscription (message() uses id = channel * 10)
  EXPECT_EQ(q.size(), 1u);
  EXPECT_EQ(q.pop()->channel, 2u);
  EXPECT_EQ(q.total_drops(), 0u);
  EXPECT_EQ(q.bytes(), 0u);
}

// ---- client publishing

TEST(ClientChannels, GivenTheAllowListAndTheGraph_WhenChecked_ThenOnlyAllowedCdrOfTheRightTypePasses) {
  const std::vector<std::string> allowed{"/teleop/cmd_vel", "/mission/goal"};
  const auto known = [](const std::string& t) { return t == "std_msgs/msg/String" || t == "geometry_msgs/msg/Twist"; };
  auto ch = [](std::string topic, std::string enc, std::string schema) {
    return ClientChannel{1, std::move(topic), std::move(enc), std::move(schema), "", ""};
  };
  EXPECT_EQ(check_client_channel(ch("/teleop/cmd_vel", "cdr", "geometry_msgs/msg/Twist"), allowed,
                                 std::string("geometry_msgs/msg/Twist"), known), "");
  EXPECT_EQ(check_client_channel(ch("/teleop/cmd_vel", "cdr", "geometry_msgs/Twist"), allowed,
                                 std::string("geometry_msgs/msg/Twist"), known), "");
  // Not in the graph: a type the definitions know.
  EXPECT_EQ(check_client_channel(ch("/mission/goal", "cdr", "std_msgs/msg/String"), allowed, std::nullopt, known), "");

  const std::string off = check_client_channel(ch("/cmd_vel", "cdr", "geometry_msgs/msg/Twist"), allowed,
                                               std::string("geometry_msgs/msg/Twist"), known);
  EXPECT_NE(off.find("'/cmd_vel'"), std::string::npos) << off;
  EXPECT_NE(off.find("not on the bridge's client_publish_topics (/teleop/cmd_vel, /mission/goal)"), std::string::npos) << off;
  const std::string json_enc = check_client_channel(ch("/teleop/cmd_vel", "json", "geometry_msgs/msg/Twist"), allowed,
                                                    std::nullopt, known);
  EXPECT_NE(json_enc.find("encoding 'json' is not cdr"), std::string::npos) << json_enc;
  const std::string wrong = check_client_channel(ch("/teleop/cmd_vel", "cdr", "std_msgs/msg/String"), allowed,
                                                 std::string("geometry_msgs/msg/Twist"), known);
  EXPECT_NE(wrong.find("is not the topic's type geometry_msgs/msg/Twist"), std::string::npos) << wrong;
  const std::string unknown = check_client_channel(ch("/mission/goal", "cdr", "foo_msgs/msg/Bar"), allowed, std::nullopt, known);
  EXPECT_NE(unknown.find("not a message type the bridge knows"), std::string::npos) << unknown;
}

// ---- parameters of the bridge

TEST(BridgeConfig, GivenTheDefaults_ThenTheyAreValidAndAsTheContractSays) {
  const BridgeConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.port, 8765);
  EXPECT_EQ(c.address, "127.0.0.1");
  EXPECT_EQ(c.client_publish_topics, (std::vector<std::string>{"/teleop/cmd_vel", "/teach/command", "/mission/goal"}));
  EXPECT_EQ(c.client_queue_bytes, 16 << 20);
  EXPECT_EQ(c.client_queue_messages, 64);
}

TEST(BridgeConfig, GivenBadValues_WhenValidated_ThenTheKeyIsNamed) {
  const std::vector<std::pair<std::string, std::string>> bad{
      {"port", "65536"}, {"port", "-1"}, {"jpeg_quality", "0"}, {"jpeg_quality", "101"},
      {"client_queue_bytes", "1000"}, {"client_queue_messages", "0"}, {"address", ""},
      {"client_publish_topics", "[cmd_vel]"}};
  for (const auto& [key, text] : bad) {
    BridgeConfig c;
    try {
      bridge_table().set_text(c, key, text);
      bridge_table().validate(c);
      ADD_FAILURE() << key << "=" << text << " accepted";
    } catch (const exabot::config::ConfigError& e) {
      EXPECT_EQ(e.field(), key) << e.what();
    }
  }
}
