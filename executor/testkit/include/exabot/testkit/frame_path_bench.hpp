#pragma once
// The measuring part of the debug-image benchmarks (components/*/bench/bench_debug_image.cpp):
// a component's whole frame path timed per Google Benchmark iteration, with nobody subscribing
// its debug image or with one reader of it in another participant (an Executor of its own: a
// remote DDS reader, as a Foxglove bridge elsewhere). Header-only; only benchmarks include it.
#include <benchmark/benchmark.h>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>

#include "exabot/executor/executor.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/eventually.hpp"

namespace exabot::testing {

// Counts the results a probe receives (call add() from its on_message); wait(n) returns once n
// arrived, false after 5 s.
struct Arrivals {
  std::mutex mutex;
  std::condition_variable cv;
  std::size_t count = 0;
  void add() {
    { std::lock_guard<std::mutex> lock(mutex); ++count; }
    cv.notify_all();
  }
  bool wait(std::size_t n) {
    std::unique_lock<std::mutex> lock(mutex);
    return cv.wait_for(lock, std::chrono::seconds(5), [&] { return count >= n; });
  }
};

// Times `one_frame()` (publish one frame, return once its result arrived; false on a timeout)
// per iteration, after `warmup_frames`. With `viewer_on` a DdsProbe subscribes `debug_topic`
// first and must get an overlay; the counter overlays_per_frame then says how many overlays it
// got per measured frame (camera QoS keeps the newest: some may be replaced before it takes them).
// `label` names the case (e.g. "320x240"); `what` the result waited for, for the error message.
template <class OneFrame>
void time_frame_path(benchmark::State& state, OneFrame&& one_frame, const std::string& debug_topic, bool viewer_on,
                     int warmup_frames, const std::string& label, const std::string& what) {
  std::unique_ptr<Executor> viewer;
  Recorded<sensor_msgs::msg::Image>* overlays = nullptr;
  if (viewer_on) {
    viewer = std::make_unique<Executor>(
        one_component("viewer", "builtin", "exabot::testing::DdsProbe", "{image_sub: [" + debug_topic + "]}"));
    viewer->start();
    overlays = &probe_of(*viewer, "viewer").images[debug_topic];
    if (!eventually([&] { return one_frame() && overlays->size() > 0; }, std::chrono::milliseconds(15000))) {
      state.SkipWithError("the remote reader never got an overlay");
      viewer->shutdown();
      return;
    }
  }
  for (int i = 0; i < warmup_frames; ++i) one_frame();
  const std::size_t overlays_before = overlays ? overlays->size() : 0;
  for (auto _ : state) {
    if (!one_frame()) {
      state.SkipWithError(("no " + what + " within 5 s").c_str());
      break;
    }
  }
  if (overlays) {
    state.counters["overlays_per_frame"] =
        static_cast<double>(overlays->size() - overlays_before) / static_cast<double>(state.iterations());
  }
  state.SetLabel(label + (viewer_on ? " 1 remote reader" : " no subscriber"));
  if (viewer) viewer->shutdown();
}

}  // namespace exabot::testing
