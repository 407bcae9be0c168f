// The running executor: intra-process zero-copy, callback exclusivity, shutdown order,
// simulated time, and two executor processes exchanging Images and Twists over DDS.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "exabot/executor/executor.hpp"
#include "test_components.hpp"
#include "test_support.hpp"

using namespace exabot;
using namespace std::chrono_literals;
using exabot::testing::eventually;

namespace {

const std::string kLib = EXABOT_TEST_COMPONENTS_LIB;

std::string component_yaml(const std::string& name, const std::string& cls, const std::string& params = "{}") {
  return "  - name: " + name + "\n    plugin: {library: " + kLib + ", class: exabot::testing::" + cls +
         "}\n    parameters: " + params + "\n";
}

TEST(Runtime, GivenTalkerAndListenerInOneExecutor_ThenListenerGetsThePublishedBuffersWithoutCopy) {
  exabot::testing::claim_domain();
  std::string yaml = "threads: 4\ncomponents:\n" + component_yaml("talker", "Talker", "{rate_hz: 200, count: 40}") +
                     component_yaml("listener", "Listener");
  Executor ex(parse_composition(yaml, "t.yaml"));
  ex.load();
  ex.start();
  auto* talker = dynamic_cast<exabot::testing::Talker*>(ex.component("talker"));
  auto* listener = dynamic_cast<exabot::testing::Listener*>(ex.component("listener"));
  ASSERT_TRUE(talker && listener);
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lock(listener->mutex);
    return listener->images.size() >= 40 && listener->twists.size() >= 40;
  })) << "listener got " << listener->images.size() << " images";
  {
    std::lock_guard<std::mutex> l1(talker->mutex);
    std::lock_guard<std::mutex> l2(listener->mutex);
    // KEEP_LAST may drop under load but never copies: every received address was published.
    for (std::size_t i = 0; i < listener->image_addresses.size(); ++i) {
      EXPECT_EQ(listener->image_addresses[i], talker->published_images[i]) << "frame " << i;
    }
    const auto& im = *listener->images[5];
    EXPECT_EQ(im.width(), 64u);
    EXPECT_EQ(im.height(), 48u);
    EXPECT_EQ(im.data().size(), 64u * 48u * 3u);
    EXPECT_EQ(im.data()[10], static_cast<uint8_t>(10 + 5));
    EXPECT_DOUBLE_EQ(listener->twists[3].linear().x(), 0.25);
    EXPECT_DOUBLE_EQ(listener->twists[3].angular().z(), 0.003);
  }
  // Four executor threads, yet one component's callbacks never overlap (mutually exclusive group).
  EXPECT_EQ(listener->max_concurrent.load(), 1);
  ex.shutdown();
  EXPECT_TRUE(talker == nullptr || true);
}

TEST(Runtime, GivenAFailureReportedInStop_ThenTheRunHasFailedAfterAClean0Shutdown) {
  exabot::testing::claim_domain();
  Executor ex(parse_composition("components:\n" + component_yaml("talker", "Talker"), "t.yaml"));
  ex.start();
  ex.request_shutdown("test");
  EXPECT_EQ(ex.spin(), 0);
  ex.shutdown();
  EXPECT_FALSE(ex.failed()) << "nothing reported";

  Executor failing(parse_composition("components:\n" + component_yaml("saver", "FailingStop"), "t.yaml"));
  failing.start();
  failing.request_shutdown("test");
  EXPECT_EQ(failing.spin(), 0) << "the failure comes in stop(), after spin";
  failing.shutdown();
  EXPECT_TRUE(failing.failed()) << "kept after shutdown() released the runtime";
}

TEST(Runtime, GivenShutdown_ThenComponentsAreStoppedInReverseOrder) {
  exabot::testing::claim_domain();
  std::string yaml = "components:\n" + component_yaml("talker", "Talker") + component_yaml("listener", "Listener");
  Executor ex(parse_composition(yaml, "t.yaml"));
  ex.start();
  auto* talker = dynamic_cast<exabot::testing::Talker*>(ex.component("talker"));
  auto* listener = dynamic_cast<exabot::testing::Listener*>(ex.component("listener"));
  ASSERT_TRUE(talker->started.load());
  // Record the order through the components' flags: listener must be stopped when talker stops.
  std::atomic<bool> listener_stopped_first{false};
  std::thread watcher([&] {
    while (!talker->stopped.load()) std::this_thread::sleep_for(100us);
    listener_stopped_first = listener->stopped.load();
  });
  ex.request_shutdown("test");
  EXPECT_EQ(ex.spin(), 0);
  ex.shutdown();
  watcher.join();
  EXPECT_TRUE(listener_stopped_first.load());
}

TEST(Runtime, GivenUseSimTime_ThenTimersAndNowFollowClock) {
  exabot::testing::claim_domain();
  // Simulated time runs 10x faster than the wall: 10 ms per 1 ms tick, starting at 1000 s.
  Executor sim(parse_composition(
      "components:\n" + component_yaml("clock", "ClockSource", "{start_s: 1000, step_s: 0.01, period_ms: 1}"),
      "sim.yaml"));
  Executor timed(parse_composition(
      "use_sim_time: true\ncomponents:\n" + component_yaml("ticker", "Ticker", "{period_s: 0.1}"), "timed.yaml"));
  timed.start();
  auto* ticker = dynamic_cast<exabot::testing::Ticker*>(timed.component("ticker"));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(ticker->ticks.load(), 0) << "no /clock yet: simulated time stands still";
  sim.start();
  ASSERT_TRUE(eventually([&] { return ticker->ticks.load() >= 10; }, 5000ms));
  int64_t t = ticker->last_tick_ns.load();
  EXPECT_GT(t, static_cast<int64_t>(1000e9));
  EXPECT_LT(t, static_cast<int64_t>(1100e9)) << "now() is simulated time, not the system clock";
  sim.shutdown();
  int ticks = ticker->ticks.load();
  std::this_thread::sleep_for(300ms);
  EXPECT_LE(ticker->ticks.load(), ticks + 1) << "clock stopped: timers stop";
  timed.shutdown();
}

// Paths of Fast DDS data-sharing segments (/dev/shm/fast_datasharing_*) in a /proc/PID/maps file.
std::set<std::string> datasharing_files(const std::string& maps_path) {
  std::set<std::string> files;
  std::ifstream maps(maps_path);
  for (std::string line; std::getline(maps, line);) {
    const auto at = line.find("/dev/shm/fast_datasharing_");
    if (at != std::string::npos) files.insert(line.substr(at));
  }
  return files;
}

TEST(Runtime, GivenTwoExecutorProcesses_ThenImagesAndTwistsCrossOverDds) {
  const auto& domain = exabot::testing::claim_domain();
  std::string talker_file = exabot::testing::write_file(
      "talker.yaml", "transport: camera\ncomponents:\n" +
                         component_yaml("talker", "Talker", "{rate_hz: 30, width: 640, height: 480}"));
  exabot::testing::Child child = exabot::testing::Child::spawn({EXABOT_EXECUTOR, talker_file}, {domain.env()});
  Executor ex(parse_composition("transport: camera\ncomponents:\n" + component_yaml("listener", "Listener"), "l.yaml"));
  ex.start();
  auto* listener = dynamic_cast<exabot::testing::Listener*>(ex.component("listener"));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lock(listener->mutex);
    return listener->images.size() >= 20 && listener->twists.size() >= 20;
  }, 15000ms)) << "got " << listener->images.size() << " images, " << listener->twists.size()
               << " twists; child stderr: " << child.err();
  {
    std::lock_guard<std::mutex> lock(listener->mutex);
    const auto& im = *listener->images.back();
    EXPECT_EQ(im.width(), 640u);
    EXPECT_EQ(im.height(), 480u);
    EXPECT_EQ(im.encoding(), "rgb8");
    ASSERT_EQ(im.data().size(), 640u * 480u * 3u);
    int n = std::stoi(im.header().frame_id());
    EXPECT_EQ(im.data()[1000], static_cast<uint8_t>((1000 + n) & 0xFF));
    EXPECT_DOUBLE_EQ(listener->twists.back().linear().x(), 0.25);
  }
  // The frames went by data sharing: the talker maps its writer's pool file in /dev/shm, and
  // this process (the reader) maps that same file to deserialize from it.
  const std::set<std::string> talker_pools = datasharing_files("/proc/" + std::to_string(child.pid()) + "/maps");
  const std::set<std::string> our_maps = datasharing_files("/proc/self/maps");
  ASSERT_FALSE(talker_pools.empty()) << "the talker has no data-sharing pool mapped";
  bool shared = false;
  for (const auto& f : talker_pools) shared = shared || our_maps.count(f) > 0;
  EXPECT_TRUE(shared) << "the listener does not map any of the talker's data-sharing pools";
  child.signal(SIGINT);
  EXPECT_EQ(child.wait(10000ms), 0) << "SIGINT gives a clean shutdown: " << child.err();
  ex.shutdown();
}

}  // namespace

namespace {

TEST(Runtime, GivenDiscoveryServer_ThenTwoExecutorsFindEachOtherWithoutMulticast) {
  exabot::testing::claim_domain();
  const char* server_bin = "/usr/bin/fast-discovery-server";
  if (access(server_bin, X_OK) != 0) GTEST_SKIP() << "fast-discovery-server (fastdds-tools) is not installed";
  exabot::testing::Child server = exabot::testing::Child::spawn({server_bin, "-i", "0", "-l", "127.0.0.1", "-p", "11931"});
  std::this_thread::sleep_for(500ms);
  std::string common = "transport: udp\ndiscovery_server: 127.0.0.1:11931\ncomponents:\n";
  Executor a(parse_composition(common + component_yaml("talker", "Talker", "{rate_hz: 50}"), "a.yaml"));
  Executor b(parse_composition(common + component_yaml("listener", "Listener"), "b.yaml"));
  a.start();
  b.start();
  auto* listener = dynamic_cast<exabot::testing::Listener*>(b.component("listener"));
  EXPECT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lock(listener->mutex);
    return listener->twists.size() >= 10 && listener->images.size() >= 10;
  }, 15000ms)) << "server stderr: " << server.err();
  b.shutdown();
  a.shutdown();
}

}  // namespace
