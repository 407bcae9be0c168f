// The bridge's WebSocket server without DDS, with real WebSocket clients on localhost: the
// handshake, channels, subscriptions and byte-identical frames, the status answer to malformed
// input, the operator page over HTTP, and a stalled client that loses its oldest messages while
// another client gets every one.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "exabot/foxglove_bridge/server.hpp"
#include "exabot/testkit/eventually.hpp"
#include "ws_test_client.hpp"

using namespace exabot::foxglove_bridge;
using exabot::foxglove_bridge::testing::WsTestClient;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

// Records what the server asks of the shell.
class RecordingHandler : public ServerHandler {
 public:
  void on_log(StatusLevel, const std::string& m) override {
    std::lock_guard<std::mutex> lk(mutex);
    logs.push_back(m);
  }
  bool logged(const std::string& part) {
    std::lock_guard<std::mutex> lk(mutex);
    for (const auto& l : logs) {
      if (l.find(part) != std::string::npos) return true;
    }
    return false;
  }
  void on_channel_wanted(ChannelId ch, bool wanted) override {
    std::lock_guard<std::mutex> lk(mutex);
    events.emplace_back(ch, wanted);
  }
  std::string on_client_advertise(ClientId, const ClientChannel& c) override {
    return c.topic == "/allowed" ? "" : "topic '" + c.topic + "' is not allowed";
  }
  void on_client_message(ClientId, ClientChannelId ch, const uint8_t* d, std::size_t n) override {
    std::lock_guard<std::mutex> lk(mutex);
    messages.emplace_back(ch, std::vector<uint8_t>(d, d + n));
  }
  void on_client_unadvertise(ClientId, ClientChannelId ch) override {
    std::lock_guard<std::mutex> lk(mutex);
    unadvertised.push_back(ch);
  }
  std::vector<std::pair<ChannelId, bool>> wanted_events() {
    std::lock_guard<std::mutex> lk(mutex);
    return events;
  }
  std::mutex mutex;
  std::vector<std::pair<ChannelId, bool>> events;
  std::vector<std::pair<ClientChannelId, std::vector<uint8_t>>> messages;
  std::vector<ClientChannelId> unadvertised;
  std::vector<std::string> logs;
};

ServerOptions options() {
  ServerOptions o;
  o.port = 0;
  o.capabilities = {"clientPublish", "time"};
  o.files["/index.html"] = {"text/html; charset=utf-8", "<!doctype html><p>page</p>"};
  o.files["/app.js"] = {content_type_for("app.js"), "console.log(1);"};
  return o;
}

std::string url(const Server& s) { return "ws://127.0.0.1:" + std::to_string(s.port()); }

auto op_is(const std::string& op) {
  return [op](const std::string& t) { return json::parse(t).value("op", "") == op; };
}

// The channel id of `topic` from the advertise messages the client got.
std::optional<ChannelId> channel_of(WsTestClient& c, const std::string& topic) {
  auto ad = c.wait_text([&](const std::string& t) {
    const auto j = json::parse(t);
    if (j.value("op", "") != "advertise") return false;
    for (const auto& ch : j["channels"]) {
      if (ch["topic"] == topic) return true;
    }
    return false;
  });
  if (!ad) return std::nullopt;
  const json j = json::parse(*ad);  // kept: a range-for over a temporary's member dangles
  for (const auto& ch : j["channels"]) {
    if (ch["topic"] == topic) return ch["id"].get<ChannelId>();
  }
  return std::nullopt;
}

void subscribe(WsTestClient& c, SubscriptionId id, ChannelId ch) {
  c.send_text(json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", ch}}}}}.dump());
}

uint32_t frame_subscription(const std::vector<uint8_t>& f) {
  return f[1] | (f[2] << 8) | (f[3] << 16) | (static_cast<uint32_t>(f[4]) << 24);
}

uint64_t frame_timestamp(const std::vector<uint8_t>& f) {
  uint64_t t = 0;
  for (int i = 0; i < 8; ++i) t |= static_cast<uint64_t>(f[5 + i]) << (8 * i);
  return t;
}

}  // namespace

TEST(FoxgloveServer, GivenAClient_WhenItConnects_ThenItGetsServerInfoAndTheChannels) {
  RecordingHandler h;
  Server s(options(), h);
  s.start();
  ASSERT_GT(s.port(), 0);
  s.add_channel({"/odom", "nav_msgs/msg/Odometry", "schema text"});
  WsTestClient c;
  ASSERT_EQ(c.connect(url(s)), "");
  EXPECT_EQ(c.negotiated_subprotocol(), kSubprotocol);
  const auto info = c.wait_text(op_is("serverInfo"));
  ASSERT_TRUE(info);
  const auto j = json::parse(*info);
  EXPECT_EQ(j["capabilities"], json::parse(R"(["clientPublish","time"])"));
  EXPECT_EQ(j["supportedEncodings"], json::parse(R"(["cdr"])"));
  EXPECT_TRUE(channel_of(c, "/odom"));
  // A channel added later is advertised to the connected client; a removed one unadvertised.
  const ChannelId later = s.add_channel({"/later", "std_msgs/msg/String", ""});
  EXPECT_TRUE(channel_of(c, "/later"));
  s.remove_channel(later);
  EXPECT_TRUE(c.wait_text([&](const std::string& t) {
    const auto u = json::parse(t);
    return u["op"] == "unadvertise" && u["channelIds"] == json::array({later});
  }));
}

TEST(FoxgloveServer, GivenAClientWithoutTheSubprotocol_WhenItConnects_ThenItIsRefused) {
  RecordingHandler h;
  Server s(options(), h);
  s.start();
  WsTestClient c;
  EXPECT_NE(c.connect(url(s), ""), "");
}

TEST(FoxgloveServer, GivenASubscription_WhenPublished_ThenTheFrameCarriesTheBytesUnchanged) {
  RecordingHandler h;
  Server s(options(), h);
  s.start();
  const ChannelId ch = s.add_channel({"/odom", "nav_msgs/msg/Odometry", ""});
  WsTestClient c;
  ASSERT_EQ(c.connect(url(s)), "");
  ASSERT_TRUE(channel_of(c, "/odom"));
  subscribe(c, 42, ch);
  ASSERT_TRUE(exabot::testing::eventually([&] { return s.has_subscribers(ch); }));
  EXPECT_EQ(h.wanted_events(), (std::vector<std::pair<ChannelId, bool>>{{ch, true}}));
  const std::vector<uint8_t> cdr{0, 1, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8};
  s.publish(ch, 123456789, std::make_shared<const std::vector<uint8_t>>(cdr));
  const auto f = c.wait_binary([](const std::vector<uint8_t>& b) { return b[0] == 1; });
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, message_data_frame(42, 123456789, cdr.data(), cdr.size()));
  // The last unsubscribe tells the shell, and nothing more comes.
  c.send_text(R"({"op":"unsubscribe","subscriptionIds":[42]})");
  ASSERT_TRUE(exabot::testing::eventually([&] { return !s.has_subscribers(ch); }));
  EXPECT_EQ(h.wanted_events().back(), std::make_pair(ch, false));
}

TEST(FoxgloveServer, GivenMalformedOrWrongRequests_WhenSent_ThenEachGetsAStatusErrorAndTheConnectionStays) {
  RecordingHandler h;
  Server s(options(), h);
  s.start();
  const ChannelId ch = s.add_channel({"/odom", "nav_msgs/msg/Odometry", ""});
  WsTestClient c;
  ASSERT_EQ(c.connect(url(s)), "");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"not json", "message is not JSON"},
      {R"({"op":"subscribe","subscriptions":[{"id":"x","channelId":1}]})", "subscribe: subscriptions[0].id"},
      {R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":999}]})", "channelId 999: no such channel"},
      {R"({"op":"advertise","channels":[{"id":1,"topic":"/cmd_vel","encoding":"cdr","schemaName":"x"}]})",
       "advertise: topic '/cmd_vel' is not allowed"},
  };
  for (const auto& [text, expected] : cases) {
    c.send_text(text);
    const auto st = c.wait_text([&](const std::string& t) {
      const auto j = json::parse(t);
      return j["op"] == "status" && j["level"] == 2 && j["message"].get<std::string>().find(expected) != std::string::npos;
    });
    EXPECT_TRUE(st) << text;
  }
  // A binary message on a channel never advertised, and a service call.
  c.send_binary({1, 7, 0, 0, 0, 0, 1, 0, 0});
  EXPECT_TRUE(c.wait_text([](const std::string& t) { return t.find("client channel 7 is not advertised") != std::string::npos; }));
  c.send_binary({2, 0, 0, 0, 0});
  EXPECT_TRUE(c.wait_text([](const std::string& t) { return t.find("binary op 2 is not supported") != std::string::npos; }));
  // Still connected and served.
  subscribe(c, 1, ch);
  ASSERT_TRUE(exabot::testing::eventually([&] { return s.has_subscribers(ch); }));
}

TEST(FoxgloveServer, GivenAnAcceptedClientChannel_WhenAClientPublishes_ThenTheHandlerGetsTheBytes) {
  RecordingHandler h;
  Server s(options(), h);
  s.start();
  WsTestClient c;
  ASSERT_EQ(c.connect(url(s)), "");
  c.send_text(R"({"op":"advertise","channels":[{"id":5,"topic":"/allowed","encoding":"cdr","schemaName":"std_msgs/msg/String"}]})");
  c.send_binary({1, 5, 0, 0, 0, 0, 1, 0, 0, 'h', 'i'});
  ASSERT_TRUE(exabot::testing::eventually([&] {
    std::lock_guard<std::mutex> lk(h.mutex);
    return !h.messages.empty();
  }));
  {
    std::lock_guard<std::mutex> lk(h.mutex);
    EXPECT_EQ(h.messages[0].first, 5u);
    EXPECT_EQ(h.messages[0].second, (std::vector<uint8_t>{0, 1, 0, 0, 'h', 'i'}));
  }
  // Leaving unadvertises what it advertised.
  c.close();
  EXPECT_TRUE(exabot::testing::eventually([&] {
    std::lock_guard<std::mutex> lk(h.mutex);
    return h.unadvertised == std::vector<ClientChannelId>{5};
  }));
}

TEST(FoxgloveServer, GivenEmbeddedFiles_WhenFetchedOverHttp_ThenTheyComeWithTheirContentType) {
  RecordingHandler h;
  Server s(options(), h);
  s.start();
  const auto page = exabot::foxglove_bridge::testing::http_get("127.0.0.1", s.port(), "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(page.body, "<!doctype html><p>page</p>");
  const auto js = exabot::foxglove_bridge::testing::http_get("127.0.0.1", s.port(), "/app.js?v=2");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(exabot::foxglove_bridge::testing::http_get("127.0.0.1", s.port(), "/missing.css").status, 404);
}

TEST(FoxgloveServer, GivenTheLatchedChannel_WhenASecondClientSubscribesLater_ThenItGetsTheLastMessage) {
  RecordingHandler h;
  Server s(options(), h);
  s.start();
  ChannelSpec spec{"/mission/map", "exabot_msgs/msg/MissionMap", ""};
  spec.latched = true;
  const ChannelId ch = s.add_channel(spec);
  WsTestClient first, second;
  ASSERT_EQ(first.connect(url(s)), "");
  ASSERT_TRUE(channel_of(first, "/mission/map"));
  subscribe(first, 1, ch);
  ASSERT_TRUE(exabot::testing::eventually([&] { return s.has_subscribers(ch); }));
  const std::vector<uint8_t> map{0, 1, 0, 0, 9, 9};
  s.publish(ch, 5, std::make_shared<const std::vector<uint8_t>>(map));
  ASSERT_TRUE(first.wait_binary([](const std::vector<uint8_t>& b) { return b[0] == 1; }));
  ASSERT_EQ(second.connect(url(s)), "");
  ASSERT_TRUE(channel_of(second, "/mission/map"));
  subscribe(second, 7, ch);
  const auto f = second.wait_binary([](const std::vector<uint8_t>& b) { return b[0] == 1; });
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, message_data_frame(7, 5, map.data(), map.size()));
}

TEST(FoxgloveServer, GivenSimulatedTime_WhenBroadcast_ThenClientsGetATimeFrame) {
  RecordingHandler h;
  Server s(options(), h);
  s.start();
  WsTestClient c;
  ASSERT_EQ(c.connect(url(s)), "");
  ASSERT_TRUE(c.wait_text(op_is("serverInfo")));
  s.broadcast_time(77'000'000'000ull);
  const auto t = c.wait_binary([](const std::vector<uint8_t>& b) { return b[0] == 2; });
  ASSERT_TRUE(t);
  EXPECT_EQ(*t, time_frame(77'000'000'000ull));
}

// A stalled client (its socket is not read) fills its own bounded queue and loses the oldest
// messages, counted per channel; publishing never waits for it and a second client gets every
// message in order.
TEST(FoxgloveServer, GivenAStalledClient_WhenFramesKeepComing_ThenItDropsItsOldestAndTheOtherClientGetsAll) {
  RecordingHandler h;
  ServerOptions o = options();
  o.queue_messages = 8;
  o.queue_bytes = 64 << 20;
  o.send_window_bytes = 256 << 10;
  o.drop_log_period = std::chrono::milliseconds(200);
  Server s(o, h);
  s.start();
  const ChannelId ch = s.add_channel({"/camera/image_raw", "sensor_msgs/msg/Image", ""});
  WsTestClient stalled, fine;
  ASSERT_EQ(stalled.connect(url(s)), "");
  ASSERT_EQ(fine.connect(url(s)), "");
  ASSERT_TRUE(channel_of(stalled, "/camera/image_raw"));
  ASSERT_TRUE(channel_of(fine, "/camera/image_raw"));
  subscribe(stalled, 1, ch);
  subscribe(fine, 2, ch);
  // Both subscriptions are in once a first frame reaches both.
  const std::vector<uint8_t> first{0, 1, 0, 0};
  ASSERT_TRUE(exabot::testing::eventually([&] {
    s.publish(ch, 1'000'000, std::make_shared<const std::vector<uint8_t>>(first));
    return stalled.binary_count() > 0 && fine.binary_count() > 0;
  }));
  stalled.pause();
  // 200 frames of 300 kB: 60 MB, far beyond what the kernel's socket buffers take.
  constexpr int kFrames = 200;
  for (int i = 0; i < kFrames; ++i) {
    auto payload = std::make_shared<std::vector<uint8_t>>(300'000, static_cast<uint8_t>(i));
    (*payload)[0] = 0;
    (*payload)[1] = 1;
    s.publish(ch, static_cast<uint64_t>(i), payload);
    // The fine client reads as they come (paced so that its own queue never fills).
    ASSERT_TRUE(fine.wait_binary([&](const std::vector<uint8_t>& b) { return b[0] == 1 && frame_timestamp(b) == static_cast<uint64_t>(i); }))
        << "frame " << i;
  }
  const auto stats = s.clients();
  ASSERT_EQ(stats.size(), 2u);
  uint64_t stalled_drops = 0, fine_drops = 0;
  for (const auto& c : stats) {
    if (c.dropped > 0) {
      stalled_drops = c.dropped;
      EXPECT_EQ(c.dropped_by_topic.at("/camera/image_raw"), c.dropped);
      EXPECT_LE(c.queued, 8u);
    } else {
      fine_drops += c.dropped;
    }
  }
  RecordProperty("stalled_client_drops", std::to_string(stalled_drops));
  EXPECT_GT(stalled_drops, 50u);
  EXPECT_EQ(fine_drops, 0u);
  // Once it reads again, the stalled client gets the newest frames, oldest first, the last one
  // included.
  stalled.resume();
  const auto last = stalled.wait_binary([&](const std::vector<uint8_t>& b) {
    return b[0] == 1 && frame_subscription(b) == 1 && frame_timestamp(b) == kFrames - 1;
  });
  EXPECT_TRUE(last);
  // Logged while it dropped, and with its count per topic when it leaves.
  EXPECT_TRUE(exabot::testing::eventually([&] { return h.logged(" is too slow: dropped "); }));
  stalled.close();
  EXPECT_TRUE(exabot::testing::eventually([&] {
    return h.logged("dropped " + std::to_string(stalled_drops) + " (/camera/image_raw: " + std::to_string(stalled_drops) + ")");
  })) << "no leave log with " << stalled_drops << " drops";
}

TEST(FoxgloveServer, GivenAClientThatVanishes_WhenItWasSubscribed_ThenItsSubscriptionsEnd) {
  RecordingHandler h;
  Server s(options(), h);
  s.start();
  const ChannelId ch = s.add_channel({"/odom", "nav_msgs/msg/Odometry", ""});
  {
    WsTestClient c;
    ASSERT_EQ(c.connect(url(s)), "");
    ASSERT_TRUE(channel_of(c, "/odom"));
    subscribe(c, 1, ch);
    ASSERT_TRUE(exabot::testing::eventually([&] { return s.has_subscribers(ch); }));
    c.pause();  // gone mid-stream: frames queued for it when it goes
    for (int i = 0; i < 50; ++i) {
      s.publish(ch, 1, std::make_shared<const std::vector<uint8_t>>(100'000, 1));
    }
  }
  ASSERT_TRUE(exabot::testing::eventually([&] { return !s.has_subscribers(ch) && s.clients().empty(); }));
  EXPECT_EQ(h.wanted_events().back(), std::make_pair(ch, false));
}

TEST(FoxgloveServer, GivenAPortInUse_WhenStarted_ThenTheErrorNamesTheUrl) {
  RecordingHandler h;
  Server first(options(), h);
  first.start();
  ServerOptions o = options();
  o.port = first.port();
  Server second(o, h);
  try {
    second.start();
    // SO_REUSEADDR lets a second listener bind on some kernels only when the first is gone.
    ADD_FAILURE() << "a second server listened on port " << o.port;
  } catch (const ServerError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on ws://127.0.0.1:" + std::to_string(o.port)), std::string::npos)
        << e.what();
  }
  ServerOptions bad = options();
  bad.address = "not-an-ip";
  Server third(bad, h);
  EXPECT_THROW(third.start(), ServerError);
}

// A client that no longer answers (its connection died without a close) is found by an
// unanswered ping and closed: its queue freed, its subscriptions ended.
TEST(FoxgloveServer, GivenAClientThatStopsAnswering_WhenItMissesAPong_ThenItIsClosed) {
  RecordingHandler h;
  ServerOptions o = options();
  o.ping_period = std::chrono::milliseconds(100);
  o.pong_timeout = std::chrono::milliseconds(300);
  Server s(o, h);
  s.start();
  const ChannelId ch = s.add_channel({"/odom", "nav_msgs/msg/Odometry", ""});
  WsTestClient alive, dead;
  ASSERT_EQ(alive.connect(url(s)), "");
  ASSERT_EQ(dead.connect(url(s)), "");
  ASSERT_TRUE(channel_of(dead, "/odom"));
  subscribe(dead, 1, ch);
  ASSERT_TRUE(exabot::testing::eventually([&] { return s.has_subscribers(ch); }));
  dead.pause();
  ASSERT_TRUE(exabot::testing::eventually([&] { return s.clients().size() == 1; }, 15s));
  EXPECT_TRUE(h.logged("did not answer a ping in 300 ms"));
  EXPECT_FALSE(s.has_subscribers(ch));
  // The one that answers stays (it has answered several pings by now).
  EXPECT_TRUE(exabot::testing::eventually([&] { return s.clients().size() == 1; }));
}
