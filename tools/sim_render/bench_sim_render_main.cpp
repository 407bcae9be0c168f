// exabot_bench_sim_render: frame times of the software renderer on one core, per world and
// image size, along a moving trajectory; prints JSON on stdout and writes it with --json.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "exabot/cli/cli.hpp"
#include "exabot/sim/renderer.hpp"

namespace cli = exabot::cli;

namespace {

struct Result {
  std::string world;
  int width, height;
  double mean_ms, median_ms, p95_ms, max_ms, fps;
  double cpu_mean_ms;  // thread CPU time: what the frame costs without other processes' load
};

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

struct Options {
  std::vector<std::string> worlds, size_texts;
  std::string json_path;
  long long frames = 300;
};

// The benchmark proper; throws cli::UsageError for a bad --size.
int run(const cli::App& app, Options o) {
  std::vector<std::pair<int, int>> sizes;
  for (const std::string& t : o.size_texts) {
    const auto wh = cli::parse_number_list<int>("--size", t, 'x', 2, "WIDTHxHEIGHT");
    sizes.emplace_back(wh[0], wh[1]);
  }
  if (o.worlds.empty()) {
    const std::string dir = std::string(EXABOT_SOURCE_DIR) + "/params/worlds/";
    o.worlds = {dir + "park.yaml", dir + "square.yaml", dir + "indoor_route.yaml"};
  }
  if (sizes.empty()) {
    sizes = {{320, 240}, {640, 480}};
  }
  std::vector<Result> results;
  for (const std::string& path : o.worlds) {
    exabot::sim::World world;
    try {
      world = exabot::sim::load_world(path);
    } catch (const exabot::sim::WorldError& e) {
      return app.failure(std::string("--world: ") + e.what());
    }
    for (const auto& [w, h] : sizes) {
      exabot::sim::CameraConfig camera;
      camera.width_px = w;
      camera.height_px = h;
      try {
        camera.validate();
      } catch (const exabot::sim::ConfigError& e) {
        throw cli::UsageError(std::string("--size: ") + e.what());
      }
      exabot::sim::Renderer renderer(world, camera, 1);
      cv::Mat image, mask;
      std::vector<double> times_ms;
      times_ms.reserve(static_cast<std::size_t>(o.frames));
      double cpu_ms = 0.0;
      std::cerr << "exabot_bench_sim_render: " << world.name << " " << w << "x" << h << "\n";
      for (long long f = 0; f < o.frames + 10; ++f) {
        // A slow circle of 2 m radius around the start: the view sweeps all directions.
        const double t = 0.1 * static_cast<double>(f);
        const double a = 0.05 * t;
        exabot::sim::Pose2D pose{world.start_x_m + 2.0 * std::sin(a),
                                 world.start_y_m + 2.0 * (1.0 - std::cos(a)),
                                 world.start_yaw_rad + a};
        const double c0 = thread_cpu_ms();
        const auto t0 = std::chrono::steady_clock::now();
        renderer.render(pose, t, static_cast<std::uint64_t>(f), image, &mask);
        const auto t1 = std::chrono::steady_clock::now();
        const double c1 = thread_cpu_ms();
        if (f >= 10) {  // the first frames warm the caches
          times_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
          cpu_ms += c1 - c0;
        }
      }
      std::vector<double> sorted = times_ms;
      std::sort(sorted.begin(), sorted.end());
      double sum = 0.0;
      for (double v : times_ms) {
        sum += v;
      }
      Result r{world.name, w, h, sum / static_cast<double>(times_ms.size()),
               sorted[sorted.size() / 2], sorted[std::min(sorted.size() - 1, sorted.size() * 95 / 100)],
               sorted.back(), 0.0, cpu_ms / static_cast<double>(times_ms.size())};
      r.fps = 1000.0 / r.mean_ms;
      results.push_back(r);
    }
  }
  cli::OrderedJson js;
  js["benchmark"] = "sim_render";
  js["threads"] = 1;
  js["frames"] = o.frames;
  js["includes_path_mask"] = true;
  js["results"] = cli::OrderedJson::array();
  for (const Result& res : results) {
    js["results"].push_back({{"world", res.world},
                             {"width_px", res.width},
                             {"height_px", res.height},
                             {"mean_ms", res.mean_ms},
                             {"median_ms", res.median_ms},
                             {"p95_ms", res.p95_ms},
                             {"max_ms", res.max_ms},
                             {"fps", res.fps},
                             {"cpu_mean_ms", res.cpu_mean_ms}});
  }
  std::cout << cli::to_text(js);
  if (!o.json_path.empty()) {
    try {
      cli::write_json(o.json_path, js);
    } catch (const exabot::FileWriteError& e) {
      return app.failure(std::string("--json ") + e.what());
    }
  }
  return cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_bench_sim_render",
               "Times Renderer::render (image + path mask) at 320x240 and 640x480 on one core, along a moving\n"
               "trajectory; prints JSON on stdout.");
  Options o;
  auto& r = app.root();
  cli::add_repeatable(r, "--world", o.worlds, "FILE",
                      "world YAML (repeatable; default: park, square and indoor_route from params/worlds/ of the "
                      "source tree)");
  cli::add_number(r, "--frames", o.frames, "N", "frames per world and size (default 300)")
      ->check(cli::in_range(1LL, 1000000LL));
  cli::add_repeatable(r, "--size", o.size_texts, "WxH", "image size (repeatable; default 320x240 and 640x480)");
  cli::add_json_flag(r, o.json_path, "also write the results there (atomically)");
  app.footer("Exit status: 0 ok, 1 failed (world file, --json), 2 bad usage.");
  return app.run(argc, argv, [&] { return run(app, o); });
}
