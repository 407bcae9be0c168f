// What ~/debug_image costs path_follower per frame (issue 14): the real component in an
// exabot::Executor, fed frames by a DDS probe beside it, with nobody subscribing the overlay
// and with one reader in another participant (an Executor of its own: a remote DDS reader, as
// a Foxglove bridge elsewhere), at 320x240 and 640x480. One iteration = one frame published
// and its detection received; the next frame is processed only after the previous frame's
// overlay was drawn and written (one strand), so the time per iteration is the whole frame path.
// Also: the detector alone, the overlay alone (draw_overlay into a message buffer) and the
// gate alone (Publisher::subscription_count()). Prints Google Benchmark's table; --benchmark_format=json.
#include <benchmark/benchmark.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "exabot/executor/executor.hpp"
#include "exabot/path_follower/overlay.hpp"
#include "exabot/path_follower/path_detector.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/eventually.hpp"
#include "exabot/testkit/frame_path_bench.hpp"
#include "exabot/testkit/image_message.hpp"
#include "exabot/testkit/test_domain.hpp"

namespace {

using namespace exabot;
using namespace std::chrono_literals;

cv::Mat trail_frame(cv::Size size) {
  cv::Mat img = cv::imread(std::string(EXABOT_SHARED_DIR) + "/data/trails/trail_2.jpg");
  if (img.empty()) throw std::runtime_error("bench_debug_image: " EXABOT_SHARED_DIR "/data/trails/trail_2.jpg missing");
  cv::resize(img, img, size, 0, 0, cv::INTER_AREA);
  return img;
}

using exabot::testing::Arrivals;  // exabot/testkit/frame_path_bench.hpp

// range(0): width (height = 3/4), range(1): readers of ~/debug_image in another participant.
void BM_PathFollowerFramePath(benchmark::State& state) {
  exabot::testing::claim_domain();
  const cv::Size size(static_cast<int>(state.range(0)), static_cast<int>(state.range(0) * 3 / 4));
  const bool viewer_on = state.range(1) > 0;
  Executor ex(parse_composition(
      std::string("threads: 2\ncomponents:\n  - name: path_follower\n    plugin: {library: ") +
          EXABOT_PATH_FOLLOWER_LIB + ", class: exabot::path_follower::PathFollower}\n    parameters: {}\n"
          "    remappings: {image_raw: /camera/image_raw, cmd_vel: /cmd_vel}\n"
          "  - name: probe\n    plugin: {library: builtin, class: exabot::testing::DdsProbe}\n"
          "    parameters: {image_pub: [/camera/image_raw], path_detection_sub: [/path_follower/detection]}\n",
      "bench.yaml"));
  ex.load();
  auto& probe = exabot::testing::probe_of(ex);
  Arrivals arrivals;
  probe.path_detections["/path_follower/detection"].on_message([&](const auto&, std::size_t) { arrivals.add(); });
  ex.start();
  const auto frame = std::make_shared<const sensor_msgs::msg::Image>(exabot::testing::image_message(trail_frame(size), 1));
  auto& pub = probe.image_pub["/camera/image_raw"];
  std::size_t sent = 0;
  auto one_frame = [&] {
    pub->publish(frame);
    return arrivals.wait(++sent);
  };
  exabot::testing::time_frame_path(state, one_frame, "/path_follower/debug_image", viewer_on, 10,
                                   std::to_string(size.width) + "x" + std::to_string(size.height), "detection");
  ex.shutdown();
}
BENCHMARK(BM_PathFollowerFramePath)
    ->ArgsProduct({{320, 640}, {0, 1}})
    ->ArgNames({"width", "readers"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

// The detector alone on the same frame (PathDetector::process reusing its result): what the
// frame path costs before any DDS, for reading the two cases above.
void BM_PathFollowerDetectorOnly(benchmark::State& state) {
  const cv::Size size(static_cast<int>(state.range(0)), static_cast<int>(state.range(0) * 3 / 4));
  const cv::Mat bgr = trail_frame(size);
  path_follower::PathDetector detector{path_follower::PathFollowerConfig{}};
  path_follower::PathResult r;
  for (auto _ : state) {
    detector.process(bgr, r);
    benchmark::DoNotOptimize(r.angular);
  }
  state.SetLabel(std::to_string(size.width) + "x" + std::to_string(size.height));
}
BENCHMARK(BM_PathFollowerDetectorOnly)->Arg(320)->Arg(640)->ArgName("width")->Unit(benchmark::kMillisecond);

// The overlay alone, as the shell draws it: into a message-sized buffer (no allocation).
void BM_PathFollowerOverlayDraw(benchmark::State& state) {
  const cv::Size size(static_cast<int>(state.range(0)), static_cast<int>(state.range(0) * 3 / 4));
  const cv::Mat bgr = trail_frame(size);
  path_follower::PathDetector detector{path_follower::PathFollowerConfig{}};
  const path_follower::PathResult r = detector.process(bgr);
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(size.area()) * 3);
  cv::Mat out(size, CV_8UC3, buffer.data());
  const auto numbers = path_follower::overlay_numbers(r, 0.3, 0.8);
  for (auto _ : state) {
    path_follower::draw_overlay(bgr, r, numbers, out);
    benchmark::DoNotOptimize(buffer.data());
  }
  state.SetLabel(std::to_string(size.width) + "x" + std::to_string(size.height));
}
BENCHMARK(BM_PathFollowerOverlayDraw)->Arg(320)->Arg(640)->ArgName("width")->Unit(benchmark::kMicrosecond);

// The gate: what a frame pays for the overlay while nobody subscribes.
void BM_DebugImageGate(benchmark::State& state) {
  exabot::testing::claim_domain();
  Executor ex(exabot::testing::one_component("probe", "builtin", "exabot::testing::DdsProbe",
                                             "{image_pub: [/bench/debug_image]}"));
  ex.start();
  auto& pub = exabot::testing::probe_of(ex).image_pub["/bench/debug_image"];
  for (auto _ : state) benchmark::DoNotOptimize(pub->subscription_count());
  ex.shutdown();
}
BENCHMARK(BM_DebugImageGate)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
