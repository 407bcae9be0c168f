// exabot_bench_features: extraction time of STAR+BRIEF vs OpenCV ORB on one 1024x384 image of
// shared/data, ~1000 features, one thread, measured in the same run. Prints JSON.
#include "exabot/features/features.hpp"

#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <iostream>
#include <string>
#include <vector>
#include "exabot/cli/cli.hpp"

namespace {

namespace cli = exabot::cli;

struct Options {
  std::string image = std::string(EXABOT_SHARED_DIR) + "/data/stromovka/images/0101.png";
  int passes = 50;
  std::string json;
};

void add_flags(cli::App& app, Options& o) {
  auto& r = app.root();
  r.add_option("--image", o.image, "grey image to time (default EXABOT_SHARED_DIR/data/stromovka/images/0101.png)")
      ->type_name("FILE");
  cli::add_passes_flag(r, o.passes, "timed runs per round; the median counts (default 50)");
  cli::add_json_flag(r, o.json, "also write the JSON there (atomically)");
  app.footer("Exit status: 0 measured, 1 failed (image unreadable, file error), 2 usage error.");
}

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

int run(const Options& o) {
  const std::string& image = o.image;
  const int repeats = o.passes;
  cv::setNumThreads(1);
  const cv::Mat gray = cv::imread(image, cv::IMREAD_GRAYSCALE);
  if (gray.empty()) throw std::runtime_error("image '" + image + "' cannot be read");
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
  cli::OrderedJson j;
  j["image"] = image;
  j["width"] = gray.cols;
  j["height"] = gray.rows;
  j["threads"] = 1;
  j["star_brief"] = {{"ms_per_image", ours_ms}, {"features", desc.rows}};
  j["opencv_orb"] = {{"ms_per_image", orb_ms}, {"features", odesc.rows}};
  j["ratio_to_orb"] = ours_ms / orb_ms;
  std::cout << cli::to_text(j);
  if (!o.json.empty()) cli::write_json(o.json, j);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_bench_features",
               "Times STAR+BRIEF (ours) and OpenCV ORB(1000) on one image, one thread; median of --passes runs,\n"
               "best of 3 interleaved rounds. Prints JSON.");
  Options o;
  add_flags(app, o);
  return app.run(argc, argv, [&] { return run(o); });
}
