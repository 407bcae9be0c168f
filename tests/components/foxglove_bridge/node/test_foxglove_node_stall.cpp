// The Foxglove bridge against misbehaving clients (issue 14): real images at 30 Hz, 640x480 rgb8,
// and the bridge in one exabot_executor process (foxglove_camera.yaml), nothing else;
// `node foxglove_stall_test.mjs`
//   - advertises /cmd_vel (off the allow-list) and publishes on it anyway: the bridge answers with
//     a status naming the topic, and this test's DDS reader of /cmd_vel gets nothing;
//   - subscribes a raw `ws` client to the camera, stops reading for 5 s and drops the connection
//     mid-stream: this test's DDS reader of the camera gets frames at the same rate during the
//     stall as before it (within a margin; no gap over 1 s), and the bridge reports the client's
//     dropped messages in its log when it is gone.
// Rates are compared with each other, never with a fixed speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>

#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/test_domain.hpp"
#include "node_test_support.hpp"

using namespace std::chrono_literals;
namespace nt = exabot::foxglove_bridge::node_test;
using Clock = std::chrono::steady_clock;

namespace {

struct WindowStats {
  std::size_t frames = 0;
  double rate_hz = 0;
  double max_gap_s = 0;  // longest interval between consecutive frames, the window's edges included
};

WindowStats window(const std::vector<Clock::time_point>& arrivals, Clock::time_point from, Clock::time_point to) {
  WindowStats w;
  Clock::time_point prev = from;
  for (const auto& t : arrivals) {
    if (t < from || t >= to) continue;
    ++w.frames;
    w.max_gap_s = std::max(w.max_gap_s, std::chrono::duration<double>(t - prev).count());
    prev = t;
  }
  w.max_gap_s = std::max(w.max_gap_s, std::chrono::duration<double>(to - prev).count());
  w.rate_hz = static_cast<double>(w.frames) / std::chrono::duration<double>(to - from).count();
  return w;
}

std::vector<Clock::time_point> arrivals_of(exabot::testing::Recorded<sensor_msgs::msg::Image>& rec) {
  std::lock_guard<std::mutex> lock(rec.mutex);
  return rec.arrivals;
}

}  // namespace

TEST(FoxgloveBridgeNodeStall,
     GivenTheCameraAndTheBridge_WhenAClientAdvertisesOffTheAllowListAndAnotherStalls_ThenTheTopicIsRefusedAndTheCameraReaderIsNotDelayed) {
  exabot::testing::claim_domain();
  const auto dir = nt::test_dir("foxglove_node_stall");
  // GIVEN this test's DDS readers of the camera and of /cmd_vel
  exabot::Executor probe_ex(exabot::testing::one_component(
      "probe", "builtin", "exabot::testing::DdsProbe", "{image_sub: [/camera/image_raw], twist_sub: [/cmd_vel]}"));
  probe_ex.start();
  auto& probe = exabot::testing::probe_of(probe_ex);
  auto& images = probe.images["/camera/image_raw"];
  auto& cmd_vel = probe.twists["/cmd_vel"];
  // AND real images at 30 Hz and the bridge in an executor
  auto camera = nt::start_executor(nt::kCompositions / "foxglove_camera.yaml",
                                   {"image_source.path=" EXABOT_SHARED_DIR "/data/season_pair/season_00"},
                                   dir / "executor.log");
  const auto url = nt::wait_for_bridge(camera);
  ASSERT_TRUE(url) << "the bridge never logged its address\n" << camera.output_tail();
  ASSERT_TRUE(images.wait_for(10, 30s)) << "the camera reader got " << images.size() << " frames\n"
                                         << camera.output_tail();
  // The rate before any client: 3 s.
  const auto before_from = Clock::now();
  std::this_thread::sleep_for(3s);
  const auto before_to = Clock::now();

  // WHEN the clients misbehave
  constexpr double kForbiddenX = 0.777;
  auto client = nt::start_node("foxglove_stall_test.mjs",
                               {*url, "--forbidden", "/cmd_vel", "--linear-x", std::to_string(kForbiddenX),
                                "--stall-s", "5", "--timeout-s", "40"},
                               dir);
  const auto said = [&](const std::string& word) { return client.out().find(word + "\n") != std::string::npos; };
  ASSERT_TRUE(exabot::testing::eventually([&] { return said("stalled") || !client.running(); }, 30s))
      << client.out() << client.err();
  const auto stalled_at = Clock::now();
  ASSERT_TRUE(exabot::testing::eventually([&] { return said("disconnected") || !client.running(); }, 20s))
      << client.out() << client.err();
  const auto disconnected_at = Clock::now();
  const int code = client.wait(20s);
  const auto summary = nt::summary_of(client.out());
  EXPECT_EQ(code, 0) << "client summary: " << summary.dump(2) << "\nclient stderr:\n" << client.err();
  ASSERT_TRUE(summary.is_object()) << "no JSON summary from the client:\n" << client.out() << client.err();

  // THEN /cmd_vel was refused with a status naming it, and nothing the client sent reached it
  EXPECT_TRUE(summary["refusal"]["status"].is_object()) << summary.dump(2);
  EXPECT_GT(summary["refusal"].value("sent", 0), 0) << summary.dump(2);
  std::this_thread::sleep_for(500ms);  // anything in flight
  EXPECT_EQ(cmd_vel.size(), 0u) << "the bridge published a refused topic: linear.x "
                                << (cmd_vel.last() ? cmd_vel.last()->linear().x() : 0.0);

  // AND the camera's DDS reader got frames during the stall as fast as before it, with no gap
  // over 1 s (the first 0.5 s of the stall are left out of the rate: the client's kernel buffers
  // still take frames then)
  std::this_thread::sleep_until(disconnected_at + 1500ms);  // the window below ends 1 s after the disconnect
  const auto arrivals = arrivals_of(images);
  const auto before = window(arrivals, before_from, before_to);
  const auto during = window(arrivals, stalled_at + 500ms, disconnected_at);
  const auto whole_stall = window(arrivals, stalled_at, disconnected_at + 1s);
  ASSERT_GT(before.frames, 10u) << "too few frames before the stall to compare";
  EXPECT_GE(during.rate_hz, 0.75 * before.rate_hz)
      << "camera reader: " << before.rate_hz << " Hz before the stall, " << during.rate_hz << " Hz during it";
  EXPECT_LE(whole_stall.max_gap_s, 1.0) << "a gap of " << whole_stall.max_gap_s << " s between frames during the stall";
  EXPECT_GE(summary["stall"].value("frames_before_stall", 0), 3) << summary.dump(2);

  // AND the bridge logged the stalled client's drops once it was gone
  // The bridge's line when a client leaves: "client ADDR left after N s: sent M messages, dropped K
  // (per channel)"; the stalled client is the only one that subscribed to anything.
  static const std::regex drops("left after [^\\n]*dropped [1-9][0-9]*");
  const auto log_after = [&] {
    const std::string log = camera.out();
    return std::regex_search(log, drops);
  };
  EXPECT_TRUE(exabot::testing::eventually(log_after, 5s)) << "no drop report in the bridge's log:\n"
                                                           << camera.output_tail();

  std::printf("camera reader: before %.1f Hz (%zu frames), during the stall %.1f Hz (%zu frames), "
              "longest gap %.3f s\n",
              before.rate_hz, before.frames, during.rate_hz, during.frames, whole_stall.max_gap_s);
  EXPECT_EQ(camera.terminate(10s), 0) << camera.output_tail();
  probe_ex.shutdown();
  if (!HasFailure()) std::filesystem::remove_all(dir);  // kept for a failure's post-mortem
}
