// exabot_bench_path: whole-iteration time of PathDetector per frame on real images at 320x240
// and 640x480, one thread, with the per-step breakdown of thesis Fig. 4.9, plus the
// segmentation step with each segmenter (ours graph-based, OpenCV ximgproc, ours Quick shift).
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common.hpp"
#include "exabot/cli/cli.hpp"
#include "exabot/path_follower/path_detector.hpp"

namespace fs = std::filesystem;
using namespace exabot::path_follower;
namespace cli = exabot::cli;

namespace {

const char* kDescription =
    "Times the whole path-detection iteration (thesis Ch. 4) per frame at 320x240 and 640x480\n"
    "on one thread. Default images: " EXABOT_SHARED_DIR "/data/camvid_val/images and\n"
    EXABOT_SHARED_DIR "/data/trails. Prints JSON on stdout; --json also writes it atomically.";

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Wall time (median_ms, p90_ms, per step) is what the robot sees on an idle machine; the
// thread CPU time (cpu_*) excludes time the thread spent preempted, so it stays meaningful
// on a loaded machine.
struct Timing {
  double median_ms = 0, p90_ms = 0, cpu_median_ms = 0, cpu_p90_ms = 0;
  std::array<double, kStepNames.size()> steps{};
  int frames = 0, found = 0;
};

Timing run(const PathFollowerConfig& config, const std::vector<cv::Mat>& frames, int passes) {
  PathDetector detector(config);
  PathResult result;
  for (int i = 0; i < std::min<int>(3, frames.size()); ++i) detector.process(frames[i], result);  // warm-up
  std::vector<double> total, cpu;
  std::array<std::vector<double>, kStepNames.size()> steps;
  Timing t;
  for (int r = 0; r < passes; ++r) {
    for (const cv::Mat& f : frames) {
      const double cpu_start = thread_cpu_ms();
      detector.process(f, result);
      cpu.push_back(thread_cpu_ms() - cpu_start);
      total.push_back(result.total_ms);
      for (std::size_t s = 0; s < kStepNames.size(); ++s) steps[s].push_back(result.timings_ms[s]);
      if (r == 0) t.found += result.found ? 1 : 0;
    }
  }
  t.frames = static_cast<int>(total.size());
  t.median_ms = percentile(total, 0.5);
  t.p90_ms = percentile(total, 0.9);
  t.cpu_median_ms = percentile(cpu, 0.5);
  t.cpu_p90_ms = percentile(cpu, 0.9);
  for (std::size_t s = 0; s < kStepNames.size(); ++s) t.steps[s] = percentile(steps[s], 0.5);
  return t;
}

struct Options {
  std::string json;
  std::vector<std::string> dirs;
  int passes = 3;
  std::vector<std::string> overrides;  // --set KEY=VALUE, handed to tools::apply_override in order
};

int bench(const Options& o) {
  PathFollowerConfig config;
  for (const std::string& assignment : o.overrides) tools::apply_override(config, assignment);
  try {
    config.validate();
  } catch (const std::exception& e) {
    throw tools::UsageError(e.what());
  }
  std::vector<fs::path> dirs(o.dirs.begin(), o.dirs.end());
  if (dirs.empty()) {
    dirs = {fs::path(EXABOT_SHARED_DIR) / "data/camvid_val/images", fs::path(EXABOT_SHARED_DIR) / "data/trails"};
  }
  cv::setNumThreads(1);

  std::vector<cv::Mat> originals;
  for (const fs::path& d : dirs) {
    for (const fs::path& f : tools::list_images(d)) {
      cv::Mat img = cv::imread(f.string(), cv::IMREAD_COLOR);
      if (img.empty()) throw tools::UsageError("cannot read image '" + f.string() + "'");
      originals.push_back(img);
    }
  }
  std::cerr << "exabot_bench_path: " << originals.size() << " images, " << o.passes << " passes\n";

  const std::vector<cv::Size> sizes{{320, 240}, {640, 480}};
  double load = -1.0;  // 1-minute load average while starting: timings on a busy machine are inflated
  std::ifstream("/proc/loadavg") >> load;
  cli::OrderedJson js;
  js["threads"] = 1;
  js["images"] = originals.size();
  js["load_average_1min_at_start"] = load;
  std::map<std::string, Timing> segmenter_times;
  for (const cv::Size& size : sizes) {
    std::vector<cv::Mat> frames;
    for (const cv::Mat& img : originals) {
      cv::Mat f;
      cv::resize(img, f, size, 0, 0, cv::INTER_AREA);
      frames.push_back(f);
    }
    const std::string key = std::to_string(size.width) + "x" + std::to_string(size.height);
    std::cerr << "exabot_bench_path: " << key << "\n";
    const Timing t = run(config, frames, o.passes);
    cli::OrderedJson steps;
    for (std::size_t s = 0; s < kStepNames.size(); ++s) steps[std::string(kStepNames[s])] = t.steps[s];
    js[key] = {{"median_ms", t.median_ms}, {"p90_ms", t.p90_ms}, {"cpu_median_ms", t.cpu_median_ms},
               {"cpu_p90_ms", t.cpu_p90_ms}, {"frames", t.frames},   {"found", t.found},
               {"steps", steps}};
    // Segmenter comparison: same pipeline, one pass, only the segment step reported.
    const std::vector<std::pair<std::string, SegmentationMethod>> methods{
        {"graph_ours", SegmentationMethod::kGraph},
        {"graph_opencv_ximgproc", SegmentationMethod::kOpenCvGraph},
        {"quickshift_ours", SegmentationMethod::kQuickShift}};
    std::vector<cv::Mat> subset(frames.begin(), frames.begin() + std::min<std::size_t>(frames.size(), 12));
    for (const auto& [name, method] : methods) {
      PathFollowerConfig c = config;
      c.segmentation.method = method;
      std::cerr << "exabot_bench_path: " << key << " segmenter " << name << "\n";
      segmenter_times[key + "/" + name] = run(c, subset, 1);
    }
  }
  cli::OrderedJson segmenters = cli::OrderedJson::object();
  for (const auto& [name, t] : segmenter_times) {
    segmenters[name] = {{"segment_ms", t.steps[4]}, {"iteration_cpu_ms", t.cpu_median_ms}};
  }
  js["segmenters"] = segmenters;
  std::cout << cli::to_text(js);
  if (!o.json.empty()) {
    try {
      cli::write_json(o.json, js);
    } catch (const std::exception& e) {
      std::cerr << "exabot_bench_path: --json: " << e.what() << "\n";
      return cli::kExitFailed;
    }
  }
  return cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_bench_path", kDescription);
  Options o;
  auto& r = app.root();
  cli::add_json_flag(r, o.json);
  cli::add_repeatable(r, "--images", o.dirs, "DIR", "image folder (repeatable; default: the two above)");
  cli::add_passes_flag(r, o.passes, "passes over the image set per resolution (default 3)");
  cli::add_set_flag(r, o.overrides, "detector parameter override (keys as exabot_path_eval --help)");
  app.footer("Exit status: 0 ok, 1 --json could not be written, 2 bad usage (flags, --set, image folders).");
  return app.run(argc, argv, [&] { return bench(o); });
}
