// A composition's traffic recorded by exabot_bag, played into a second executor: every message
// arrives byte for byte as recorded.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>

#include "../../executor/test_components.hpp"
#include "../../executor/test_support.hpp"
#include "exabot/bag/mcap/reader.hpp"
#include "exabot/executor/executor.hpp"

using namespace exabot;
using namespace std::chrono_literals;
using exabot::testing::Child;

namespace {

// The CDR bytes (with encapsulation) Fast DDS puts on the wire for msg, padded to 4 bytes.
template <class Msg>
std::vector<uint8_t> serialize(const Msg& msg) {
  typename MessageTraits<Msg>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<Msg*>(&msg))());
  type.serialize(const_cast<Msg*>(&msg), &payload);
  std::vector<uint8_t> b(payload.data, payload.data + payload.length);
  while (b.size() % 4 != 0) b.push_back(0);
  return b;
}

std::vector<std::vector<uint8_t>> recorded(const bag::mcap::Reader& r, const std::string& topic) {
  uint16_t id = 0;
  for (const auto& [cid, ch] : r.channels())
    if (ch.topic == topic) id = cid;
  std::vector<std::vector<uint8_t>> out;
  r.read_messages([&](const bag::mcap::Message& m) {
    if (m.channel_id == id) out.emplace_back(m.data.begin(), m.data.end());
    return true;
  });
  return out;
}

TEST(BagExecutorRoundTrip, GivenRecordedComposition_WhenPlayedIntoAnotherExecutor_ThenBytesMatch) {
  const std::string domain = exabot::testing::claim_domain().text();
  const std::string lib = EXABOT_TEST_COMPONENTS_LIB;
  const std::string file = exabot::testing::temp_dir() + "/composition.mcap";
  std::string talker_yaml = exabot::testing::write_file(
      "talker.yaml", "components:\n  - name: talker\n    plugin: {library: " + lib +
                         ", class: exabot::testing::Talker}\n    parameters: {rate_hz: 20, count: 20, width: 160, height: 120, "
                         "wait_for_subscribers: true}\n");
  {
    // GIVEN a recording of executor A's traffic
    Child recorder = Child::spawn({EXABOT_BAG, "record", "-o", file, "/cmd_vel", "/image_raw", "--domain", domain});
    std::this_thread::sleep_for(1500ms);
    Child a = Child::spawn({EXABOT_EXECUTOR, talker_yaml}, {"ROS_DOMAIN_ID=" + domain});
    // The talker starts once the recorder is matched (beside the walkthrough's simulator under
    // ctest -j2, discovery has taken more than 3 s); then 20 messages at 20 Hz.
    std::this_thread::sleep_for(9000ms);
    a.signal(SIGINT);
    EXPECT_EQ(a.wait(10000ms), 0) << a.err();
    recorder.signal(SIGINT);
    ASSERT_EQ(recorder.wait(10000ms), 0) << recorder.err();
  }
  bag::mcap::Reader reader(file);
  auto twists_rec = recorded(reader, "/cmd_vel");
  auto images_rec = recorded(reader, "/image_raw");
  ASSERT_GE(twists_rec.size(), 15u) << "the recorder missed the start";
  ASSERT_GE(images_rec.size(), 15u);

  // WHEN it is played into executor B
  Executor b(parse_composition("components:\n  - name: listener\n    plugin: {library: " + lib +
                                   ", class: exabot::testing::Listener}\n",
                               "b.yaml"));
  b.start();
  Child player = Child::spawn({EXABOT_BAG, "play", file, "--domain", domain, "--wait-for-readers", "10"});
  EXPECT_EQ(player.wait(30000ms), 0) << player.err();
  auto* listener = dynamic_cast<exabot::testing::Listener*>(b.component("listener"));
  ASSERT_TRUE(exabot::testing::eventually([&] {
    std::lock_guard<std::mutex> lock(listener->mutex);
    return listener->twists.size() >= twists_rec.size() && listener->images.size() >= images_rec.size();
  }, 5000ms));

  // THEN each message is the recorded one, byte for byte, in order
  std::lock_guard<std::mutex> lock(listener->mutex);
  ASSERT_EQ(listener->twists.size(), twists_rec.size());
  ASSERT_EQ(listener->images.size(), images_rec.size());
  for (std::size_t i = 0; i < twists_rec.size(); ++i)
    EXPECT_EQ(serialize(listener->twists[i]), twists_rec[i]) << "twist " << i;
  for (std::size_t i = 0; i < images_rec.size(); ++i)
    EXPECT_EQ(serialize(*listener->images[i]), images_rec[i]) << "image " << i;
  b.shutdown();
}

}  // namespace
