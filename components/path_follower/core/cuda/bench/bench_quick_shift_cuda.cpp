// exabot_bench_quick_shift_cuda: segment-step time of the CPU Quick shift (segment_quick_shift)
// and the CUDA one (QuickShiftCuda) on the same real frames, and their agreement.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "exabot/path_follower/quick_shift_cuda.hpp"
#include "exabot/path_follower/steps.hpp"
#include "exabot/executor/atomic_file.hpp"

using namespace exabot::path_follower;

namespace {

const char* kHelp =
    "Usage: exabot_bench_quick_shift_cuda [--json FILE] [--width W] [--height H] [--repeat N] [--grid-step S]\n"
    "Times Quick shift (sigma 2, tau 8, thesis 4.5.2) on the CPU (one thread) and on the GPU for the\n"
    "9 trail frames and 4 CamVid frames of " EXABOT_SHARED_DIR "/data, resized to W x H (default\n"
    "320 x 240), N passes each (default 5), and reports the partition agreement (min of the two\n"
    "segment purities; 1 = same segmentation). Prints JSON on stdout; --json also writes it atomically.\n"
    "Exits 2 when no CUDA device is usable (the reason goes to stderr).\n";

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double purity(const cv::Mat& a, const cv::Mat& b) {
  std::map<std::pair<int, int>, int> joint;
  for (std::size_t i = 0; i < a.total(); ++i) ++joint[{a.ptr<int>()[i], b.ptr<int>()[i]}];
  std::map<int, int> best;
  for (const auto& [key, count] : joint) best[key.first] = std::max(best[key.first], count);
  long long matched = 0;
  for (const auto& [label, count] : best) matched += count;
  return double(matched) / double(a.total());
}


int parse_positive(const std::string& flag, const char* value) {
  char* end = nullptr;
  const long v = std::strtol(value, &end, 10);
  if (end == value || *end != '\0' || v < 1 || v > 100000) {
    throw std::invalid_argument(flag + ": expected a positive integer, got '" + value + "'");
  }
  return static_cast<int>(v);
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  int width = 320, height = 240, repeat = 5, grid_step = 1;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        std::fputs(kHelp, stdout);
        return 0;
      }
      if (i + 1 >= argc) throw std::invalid_argument(arg + ": unknown option or missing value (see --help)");
      const char* value = argv[++i];
      if (arg == "--json") json_path = value;
      else if (arg == "--width") width = parse_positive(arg, value);
      else if (arg == "--height") height = parse_positive(arg, value);
      else if (arg == "--repeat") repeat = parse_positive(arg, value);
      else if (arg == "--grid-step") grid_step = parse_positive(arg, value);
      else throw std::invalid_argument(arg + ": unknown option (see --help)");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "exabot_bench_quick_shift_cuda: %s\n", e.what());
    return 1;
  }

  std::string reason;
  if (!cuda_device_available(&reason)) {
    std::fprintf(stderr, "exabot_bench_quick_shift_cuda: no usable CUDA device: %s\n", reason.c_str());
    return 2;
  }
  std::vector<std::string> files;
  for (int i = 0; i < 9; ++i) files.push_back("trails/trail_" + std::to_string(i) + ".jpg");
  for (const char* name : {"0016E5_07959.png", "0016E5_08013.png", "0016E5_08091.png", "0016E5_08141.png"}) {
    files.push_back(std::string("camvid_val/images/") + name);
  }
  SegmentationConfig config;
  config.method = SegmentationMethod::kQuickShift;
  config.graph_grid_step = grid_step;
  try {
    config.validate();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "exabot_bench_quick_shift_cuda: --grid-step: %s\n", e.what());
    return 1;
  }
  cv::setNumThreads(1);
  QuickShiftCuda gpu;
  std::vector<double> cpu_ms, gpu_ms;
  double worst_agreement = 1.0, sum_agreement = 0.0;
  int identical_frames = 0;
  cv::Mat cpu_labels, gpu_labels, frame;
  for (const std::string& file : files) {
    const std::string full = std::string(EXABOT_SHARED_DIR) + "/data/" + file;
    const cv::Mat img = cv::imread(full);
    if (img.empty()) {
      std::fprintf(stderr, "exabot_bench_quick_shift_cuda: cannot read '%s'\n", full.c_str());
      return 1;
    }
    cv::resize(img, frame, {width, height}, 0, 0, cv::INTER_AREA);
    std::string error;
    if (!gpu.segment(frame, config, gpu_labels, nullptr, &error)) {  // warm-up (allocation, JIT)
      std::fprintf(stderr, "exabot_bench_quick_shift_cuda: %s: %s\n", file.c_str(), error.c_str());
      return 1;
    }
    for (int r = 0; r < repeat; ++r) {
      double t0 = now_ms();
      segment_quick_shift(frame, config, cpu_labels);
      cpu_ms.push_back(now_ms() - t0);
      t0 = now_ms();
      gpu.segment(frame, config, gpu_labels, nullptr, &error);
      gpu_ms.push_back(now_ms() - t0);
    }
    const double agreement = std::min(purity(cpu_labels, gpu_labels), purity(gpu_labels, cpu_labels));
    worst_agreement = std::min(worst_agreement, agreement);
    sum_agreement += agreement;
    if (cv::countNonZero(cpu_labels != gpu_labels) == 0) ++identical_frames;
    std::fprintf(stderr, "%s: agreement %.5f\n", file.c_str(), agreement);
  }
  std::ostringstream json;
  json << "{\n  \"width\": " << width << ", \"height\": " << height << ", \"grid_step\": " << grid_step
       << ", \"frames\": " << files.size() << ", \"repeat\": " << repeat << ",\n"
       << "  \"cpu_median_ms\": " << median(cpu_ms) << ", \"gpu_median_ms\": " << median(gpu_ms) << ",\n"
       << "  \"agreement_min\": " << worst_agreement << ", \"agreement_mean\": " << sum_agreement / files.size()
       << ", \"frames_with_identical_labels\": " << identical_frames << "\n}\n";
  std::fputs(json.str().c_str(), stdout);
  if (!json_path.empty()) {
    try {
      exabot::write_file_atomically(json_path, json.str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "exabot_bench_quick_shift_cuda: --json: %s\n", e.what());
      return 1;
    }
  }
  return 0;
}
