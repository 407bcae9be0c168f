// What ~/debug_image costs landmark_navigator per frame (issue 14), at 320x240 and 640x480.
// BM_NavigatorComponentFramePath: the real component in an exabot::Executor, following a
// taught segment, fed odometry + a frame by a DDS probe beside it, with nobody subscribing the
// overlay and with one reader in another participant (an Executor of its own: a remote DDS
// reader, as a Foxglove bridge elsewhere); one iteration = one frame published and its status
// received (the previous frame's overlay was drawn and written before, one strand).
// BM_NavigatorFramePath / BM_NavigatorOverlay: the core work alone (features + matching) and
// the overlay alone (frame to BGR + draw_overlay into a message-sized buffer). The map: 8
// season_00 frames 0.2 m apart, replayed with the season_01 frame at 0.4 m, resized to the size.
// Prints Google Benchmark's table; --benchmark_format=json for a file.
#include <benchmark/benchmark.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "exabot/executor/executor.hpp"
#include "exabot/features/features.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/eventually.hpp"
#include "exabot/testkit/frame_path_bench.hpp"
#include "exabot/testkit/image_message.hpp"
#include "exabot/testkit/messages.hpp"
#include "exabot/testkit/test_domain.hpp"
#include "exabot/landmark_navigator/overlay.hpp"
#include "exabot/teach_replay/navigator.hpp"
#include "exabot/teach_replay/teacher.hpp"

namespace {

using namespace exabot;

constexpr int kMaxFeatures = 1000;

cv::Mat season_frame(const char* season, int index, cv::Size size) {
  char path[256];
  std::snprintf(path, sizeof path, "%s/data/season_pair/%s/%09d.jpg", EXABOT_SHARED_DIR, season, index);
  cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (img.empty()) throw std::runtime_error(std::string("bench_debug_image: cannot read ") + path);
  cv::resize(img, img, size, 0, 0, cv::INTER_AREA);
  return img;
}

struct Rig {
  std::unique_ptr<features::Detector> detector = features::make_detector("star");
  std::unique_ptr<features::Extractor> extractor = features::make_extractor("brief");
  teach_replay::SegmentReplayer replayer;
  cv::Mat bgr, gray, descriptors;
  std::vector<cv::KeyPoint> keypoints;

  teach_replay::Mapper mapper;

  explicit Rig(cv::Size size) {
    mapper.command(teach_replay::TeachCommand::kStartSegment, 0.0, 0.0);
    for (int i = 0; i < 8; ++i) {
      extract(season_frame("season_00", i, size));
      mapper.process(keypoints, descriptors, 0.2 * i);
    }
    mapper.command(teach_replay::TeachCommand::kEndSegment, 0.2 * 7, 0.0);
    replayer.set_segment(teach_replay::landmark_segments(mapper.map()).front());
    bgr = season_frame("season_01", 2, size);
  }
  void extract(const cv::Mat& frame) {
    cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
    detector->detect(gray, keypoints, kMaxFeatures);
    extractor->compute(gray, keypoints, descriptors);
  }
  teach_replay::ReplayResult frame_path() {
    extract(bgr);
    return replayer.process(keypoints, descriptors, 0.4);
  }
};

cv::Size size_of(const benchmark::State& state) {
  return {static_cast<int>(state.range(0)), static_cast<int>(state.range(0) * 3 / 4)};
}

// Every frame, subscriber or not.
void BM_NavigatorFramePath(benchmark::State& state) {
  Rig rig(size_of(state));
  int matched = 0;
  for (auto _ : state) matched = rig.frame_path().matched_landmarks;
  state.counters["matches"] = matched;
  state.SetLabel(std::to_string(state.range(0)) + "x" + std::to_string(state.range(0) * 3 / 4));
}
BENCHMARK(BM_NavigatorFramePath)->Arg(320)->Arg(640)->ArgName("width")->Unit(benchmark::kMillisecond);

// Only while someone subscribes: the frame in BGR (the shell converts the message again) and
// the overlay drawn into the outgoing message's buffer.
void BM_NavigatorOverlay(benchmark::State& state) {
  Rig rig(size_of(state));
  const teach_replay::ReplayResult r = rig.frame_path();
  const auto numbers = landmark_navigator::overlay_numbers(r, "following", 0, 1, 0.4, 1.4, 0.01, 0.5F, 20.0);
  const cv::Size out_size = landmark_navigator::overlay_size(rig.bgr.size(), 120);
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(out_size.area()) * 3);
  cv::Mat out(out_size, CV_8UC3, buffer.data());
  cv::Mat frame_bgr;
  for (auto _ : state) {
    rig.bgr.copyTo(frame_bgr);  // stands for image_conversion::to_mat(bgr8 message, Bgr)
    landmark_navigator::draw_overlay(frame_bgr, rig.keypoints, rig.replayer, r, numbers, 120, out);
    benchmark::DoNotOptimize(buffer.data());
  }
  state.counters["matches"] = r.matched_landmarks;
  state.SetLabel(std::to_string(state.range(0)) + "x" + std::to_string(state.range(0) * 3 / 4));
}
BENCHMARK(BM_NavigatorOverlay)->Arg(320)->Arg(640)->ArgName("width")->Unit(benchmark::kMicrosecond);

using exabot::testing::Arrivals;  // exabot/testkit/frame_path_bench.hpp

// range(0): width (height = 3/4), range(1): readers of ~/debug_image in another participant.
void BM_NavigatorComponentFramePath(benchmark::State& state) {
  using namespace std::chrono_literals;
  exabot::testing::claim_domain();
  const cv::Size size = size_of(state);
  const bool viewer_on = state.range(1) > 0;
  Rig rig(size);
  char dir_name[] = "/tmp/exabot_bench_nav_XXXXXX";
  if (mkdtemp(dir_name) == nullptr) throw std::runtime_error("bench_debug_image: mkdtemp failed");
  const std::string dir = std::string(dir_name) + "/map";
  maps::save_map(rig.mapper.map(), dir);
  Executor ex(parse_composition(
      std::string("threads: 2\ncomponents:\n  - name: landmark_navigator\n    plugin: {library: ") +
          EXABOT_NAVIGATOR_LIB + ", class: exabot::landmark_navigator::LandmarkNavigator}\n"
          "    parameters: {map_path: " + dir + ", max_features: " + std::to_string(kMaxFeatures) +
          ", odom_wait_ms: 2000}\n"
          "    remappings: {image_raw: /camera/image_raw, odom: /odom, cmd_vel: /landmark_navigator/cmd_vel}\n"
          "  - name: probe\n    plugin: {library: builtin, class: exabot::testing::DdsProbe}\n"
          "    parameters: {image_pub: [/camera/image_raw], odom_pub: [/odom], "
          "nav_status_sub: [/landmark_navigator/status]}\n",
      "bench.yaml"));
  ex.load();
  auto& probe = exabot::testing::probe_of(ex);
  Arrivals arrivals;
  probe.nav_status["/landmark_navigator/status"].on_message([&](const auto&, std::size_t) { arrivals.add(); });
  ex.start();
  auto& image_pub = probe.image_pub["/camera/image_raw"];
  auto& odom_pub = probe.odom_pub["/odom"];
  int64_t t = 1'000'000'000;
  odom_pub->publish(exabot::testing::odom_message(t, 0.0, 0.0, 0.0));  // at the azimuth: following
  if (!arrivals.wait(1)) {
    state.SkipWithError("no status after the first /odom");
    return;
  }
  std::size_t expected = arrivals.count;
  auto frame = std::make_shared<sensor_msgs::msg::Image>(exabot::testing::image_message(rig.bgr, t));
  auto one_frame = [&] {
    t += 33'000'000;
    odom_pub->publish(exabot::testing::odom_message(t, 0.4, 0.0, 0.0));
    frame->header().stamp(Time{t}.to_msg());
    image_pub->publish(std::shared_ptr<const sensor_msgs::msg::Image>(
        std::make_shared<sensor_msgs::msg::Image>(*frame)));
    return arrivals.wait(++expected);
  };
  exabot::testing::time_frame_path(state, one_frame, "/landmark_navigator/debug_image", viewer_on, 5,
                                   std::to_string(size.width) + "x" + std::to_string(size.height), "status");
  ex.shutdown();
  std::filesystem::remove_all(dir_name);
}
BENCHMARK(BM_NavigatorComponentFramePath)
    ->ArgsProduct({{320, 640}, {0, 1}})
    ->ArgNames({"width", "readers"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
