// exabot_bench_path: whole-iteration time of PathDetector per frame on real images at 320x240
// and 640x480, one thread, with the per-step breakdown of thesis Fig. 4.9, plus the
// segmentation step with each segmenter (ours graph-based, OpenCV ximgproc, ours Quick shift).
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common.hpp"
#include "exabot/path_follower/path_detector.hpp"

namespace fs = std::filesystem;
using namespace exabot::path_follower;

namespace {

const char* kHelp =
    "Usage: exabot_bench_path [--json FILE] [--images DIR]... [--repeat N] [--set key=value]...\n"
    "Times the whole path-detection iteration (thesis Ch. 4) per frame at 320x240 and 640x480\n"
    "on one thread. Default images: " EXABOT_SHARED_DIR "/data/camvid_val/images and\n"
    EXABOT_SHARED_DIR "/data/trails. Prints JSON on stdout; --json also writes it atomically.\n"
    "  --repeat N   passes over the image set per resolution (default 3)\n"
    "  --set k=v    detector parameter override (keys as exabot_path_eval --help)\n";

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

Timing run(const PathFollowerConfig& config, const std::vector<cv::Mat>& frames, int repeat) {
  PathDetector detector(config);
  PathResult result;
  for (int i = 0; i < std::min<int>(3, frames.size()); ++i) detector.process(frames[i], result);  // warm-up
  std::vector<double> total, cpu;
  std::array<std::vector<double>, kStepNames.size()> steps;
  Timing t;
  for (int r = 0; r < repeat; ++r) {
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

}  // namespace

int main(int argc, char** argv) {
  fs::path json;
  std::vector<fs::path> dirs;
  int repeat = 3;
  PathFollowerConfig config;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw tools::UsageError(a + ": missing value");
        return argv[++i];
      };
      if (a == "--help" || a == "-h") {
        std::cout << kHelp;
        return 0;
      } else if (a == "--json") {
        json = value();
      } else if (a == "--images") {
        dirs.emplace_back(value());
      } else if (a == "--repeat") {
        const std::string v = value();
        try {
          repeat = std::stoi(v);
        } catch (const std::exception&) {
          repeat = 0;
        }
        if (repeat < 1) throw tools::UsageError("--repeat: '" + v + "' is not a positive integer");
      } else if (a == "--set") {
        tools::apply_override(config, value());
      } else {
        throw tools::UsageError("unknown argument '" + a + "' (see --help)");
      }
    }
    config.validate();
    if (dirs.empty()) {
      dirs = {fs::path(EXABOT_SHARED_DIR) / "data/camvid_val/images", fs::path(EXABOT_SHARED_DIR) / "data/trails"};
    }
  } catch (const std::exception& e) {
    std::cerr << "exabot_bench_path: " << e.what() << "\n";
    return 2;
  }
  cv::setNumThreads(1);

  std::vector<cv::Mat> originals;
  try {
    for (const fs::path& d : dirs) {
      for (const fs::path& f : tools::list_images(d)) {
        cv::Mat img = cv::imread(f.string(), cv::IMREAD_COLOR);
        if (img.empty()) throw tools::UsageError("cannot read image '" + f.string() + "'");
        originals.push_back(img);
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "exabot_bench_path: " << e.what() << "\n";
    return 2;
  }
  std::cerr << "exabot_bench_path: " << originals.size() << " images, " << repeat << " passes\n";

  const std::vector<cv::Size> sizes{{320, 240}, {640, 480}};
  std::ostringstream js;
  js.precision(4);
  double load = -1.0;  // 1-minute load average while starting: timings on a busy machine are inflated
  std::ifstream("/proc/loadavg") >> load;
  js << std::fixed << "{\n  \"threads\": 1,\n  \"images\": " << originals.size()
     << ",\n  \"load_average_1min_at_start\": " << load;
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
    const Timing t = run(config, frames, repeat);
    js << ",\n  \"" << key << "\": {\"median_ms\": " << t.median_ms << ", \"p90_ms\": " << t.p90_ms
       << ", \"cpu_median_ms\": " << t.cpu_median_ms << ", \"cpu_p90_ms\": " << t.cpu_p90_ms
       << ", \"frames\": " << t.frames << ", \"found\": " << t.found << ", \"steps\": {";
    for (std::size_t s = 0; s < kStepNames.size(); ++s) {
      js << (s ? ", " : "") << "\"" << kStepNames[s] << "\": " << t.steps[s];
    }
    js << "}}";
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
  js << ",\n  \"segmenters\": {";
  bool first = true;
  for (const auto& [name, t] : segmenter_times) {
    js << (first ? "" : ", ") << "\"" << name << "\": {\"segment_ms\": " << t.steps[4]
       << ", \"iteration_cpu_ms\": " << t.cpu_median_ms << "}";
    first = false;
  }
  js << "}\n}\n";
  std::cout << js.str();
  if (!json.empty()) {
    try {
      tools::write_file_atomically(json, js.str());
    } catch (const std::exception& e) {
      std::cerr << "exabot_bench_path: --json: " << e.what() << "\n";
      return 1;
    }
  }
  return 0;
}
