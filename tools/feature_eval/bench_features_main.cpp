// exabot_bench_features: extraction time of STAR+BRIEF vs OpenCV ORB on one 1024x384 image of
// shared/data, ~1000 features, one thread, measured in the same run. Prints JSON.
#include "exabot/features/features.hpp"

#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <unistd.h>
#include <vector>
#include "exabot/executor/atomic_file.hpp"

namespace {
const char* kUsage = R"(usage: exabot_bench_features [--image FILE] [--repeats N] [--json FILE]
Times STAR+BRIEF (ours) and OpenCV ORB(1000) on one image, one thread; median of N runs.
  --image FILE   default: EXABOT_SHARED_DIR/data/stromovka/images/0101.png
  --repeats N    default 50
  --json FILE    also write the JSON there (atomically)
)";

template <typename F>
double median_ms(int repeats, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  std::string image = std::string(EXABOT_SHARED_DIR) + "/data/stromovka/images/0101.png", json;
  int repeats = 50;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (f == "--help" || f == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (i + 1 >= argc) {
      std::cerr << "exabot_bench_features: " << f << ": unknown argument or missing value (see --help)\n";
      return 2;
    }
    if (f == "--image") image = argv[++i];
    else if (f == "--json") json = argv[++i];
    else if (f == "--repeats") {
      repeats = std::atoi(argv[++i]);
      if (repeats < 1) {
        std::cerr << "exabot_bench_features: --repeats must be >= 1\n";
        return 2;
      }
    } else {
      std::cerr << "exabot_bench_features: unknown argument '" << f << "'\n";
      return 2;
    }
  }
  cv::setNumThreads(1);
  const cv::Mat gray = cv::imread(image, cv::IMREAD_GRAYSCALE);
  if (gray.empty()) {
    std::cerr << "exabot_bench_features: image '" << image << "' cannot be read\n";
    return 1;
  }
  auto det = exabot::features::make_detector("star");
  auto ext = exabot::features::make_extractor("brief");
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  auto ours = [&] {
    det->detect(gray, kps, 1000);
    ext->compute(gray, kps, desc);
  };
  auto orb = cv::ORB::create(1000);
  std::vector<cv::KeyPoint> okps;
  cv::Mat odesc;
  auto theirs = [&] { orb->detectAndCompute(gray, cv::noArray(), okps, odesc); };
  ours();
  theirs();  // warm-up
  double ours_ms = 1e9, orb_ms = 1e9;
  // Interleaved rounds so that load from other processes hits both alike.
  for (int round = 0; round < 3; ++round) {
    ours_ms = std::min(ours_ms, median_ms(repeats, ours));
    orb_ms = std::min(orb_ms, median_ms(repeats, theirs));
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"image\": \"%s\", \"width\": %d, \"height\": %d, \"threads\": 1,\n"
                " \"star_brief\": {\"ms_per_image\": %.3f, \"features\": %d},\n"
                " \"opencv_orb\": {\"ms_per_image\": %.3f, \"features\": %d},\n"
                " \"ratio_to_orb\": %.3f}\n",
                image.c_str(), gray.cols, gray.rows, ours_ms, desc.rows, orb_ms, odesc.rows, ours_ms / orb_ms);
  std::cout << buf;
  if (!json.empty()) {
    try {
      exabot::write_file_atomically(json, std::string_view(buf));
    } catch (const exabot::FileWriteError& e) {
      std::cerr << "exabot_bench_features: --json " << e.what() << "\n";
      return 1;
    }
  }
  return 0;
}
