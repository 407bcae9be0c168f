// exabot_bench_sim_render: frame times of the software renderer on one core, per world and
// image size, along a moving trajectory; prints JSON on stdout and writes it with --json.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "exabot/sim/renderer.hpp"
#include "exabot/executor/atomic_file.hpp"

namespace {

void print_help() {
  std::cout << "Usage: exabot_bench_sim_render [--json FILE] [--world FILE]... [--frames N]\n"
               "                               [--size WxH]...\n"
               "Times Renderer::render (image + path mask) at 320x240 and 640x480 on one core.\n"
               "  --world FILE   world YAML (repeatable; default: park, square and indoor_route\n"
               "                 from params/worlds/ of the source tree)\n"
               "  --frames N     frames per world and size (default 300)\n"
               "  --size WxH     image size (repeatable; default 320x240 and 640x480)\n"
               "  --json FILE    also write the results there (atomically)\n";
}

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

}  // namespace

int main(int argc, char** argv) {
  namespace tools = exabot::sim::tools;
  std::vector<std::string> worlds;
  std::vector<std::pair<int, int>> sizes;
  std::string json_path;
  long long frames = 300;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        print_help();
        return 0;
      }
      if (i + 1 >= argc) {
        throw tools::ArgError{arg + ": missing value (or unknown argument; see --help)"};
      }
      const std::string value = argv[++i];
      if (arg == "--world") {
        worlds.push_back(value);
      } else if (arg == "--size") {
        int w = 0, h = 0;
        tools::parse_size(arg, value, w, h);
        sizes.emplace_back(w, h);
      } else if (arg == "--json") {
        json_path = value;
      } else if (arg == "--frames") {
        frames = tools::parse_int(arg, value);
        if (frames < 1 || frames > 1000000) {
          throw tools::ArgError{"--frames: must be 1..1000000"};
        }
      } else {
        throw tools::ArgError{"unknown argument '" + arg + "' (see --help)"};
      }
    }
  } catch (const tools::ArgError& e) {
    std::cerr << "exabot_bench_sim_render: " << e.message << "\n";
    return 2;
  }
  if (worlds.empty()) {
    const std::string dir = std::string(EXABOT_SOURCE_DIR) + "/params/worlds/";
    worlds = {dir + "park.yaml", dir + "square.yaml", dir + "indoor_route.yaml"};
  }
  if (sizes.empty()) {
    sizes = {{320, 240}, {640, 480}};
  }
  std::vector<Result> results;
  for (const std::string& path : worlds) {
    exabot::sim::World world;
    try {
      world = exabot::sim::load_world(path);
    } catch (const exabot::sim::WorldError& e) {
      std::cerr << "exabot_bench_sim_render: --world: " << e.what() << "\n";
      return 1;
    }
    for (const auto& [w, h] : sizes) {
      exabot::sim::CameraConfig camera;
      camera.width_px = w;
      camera.height_px = h;
      try {
        camera.validate();
      } catch (const exabot::sim::CameraConfigError& e) {
        std::cerr << "exabot_bench_sim_render: --size: " << e.what() << "\n";
        return 2;
      }
      exabot::sim::Renderer renderer(world, camera, 1);
      cv::Mat image, mask;
      std::vector<double> times_ms;
      times_ms.reserve(static_cast<std::size_t>(frames));
      double cpu_ms = 0.0;
      std::cerr << "exabot_bench_sim_render: " << world.name << " " << w << "x" << h << "\n";
      for (long long f = 0; f < frames + 10; ++f) {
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
  std::ostringstream js;
  js.setf(std::ios::fixed);
  js.precision(3);
  js << "{\n  \"benchmark\": \"sim_render\",\n  \"threads\": 1,\n  \"frames\": " << frames
     << ",\n  \"includes_path_mask\": true,\n  \"results\": [\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const Result& r = results[i];
    js << "    {\"world\": \"" << r.world << "\", \"width_px\": " << r.width
       << ", \"height_px\": " << r.height << ", \"mean_ms\": " << r.mean_ms
       << ", \"median_ms\": " << r.median_ms << ", \"p95_ms\": " << r.p95_ms
       << ", \"max_ms\": " << r.max_ms << ", \"fps\": " << r.fps
       << ", \"cpu_mean_ms\": " << r.cpu_mean_ms << "}"
       << (i + 1 < results.size() ? "," : "") << "\n";
  }
  js << "  ]\n}\n";
  std::cout << js.str();
  if (!json_path.empty()) {
    try {
      exabot::write_file_atomically(json_path, js.str());
    } catch (const exabot::FileWriteError& e) {
      std::cerr << "exabot_bench_sim_render: --json " << e.what() << "\n";
      return 1;
    }
  }
  return 0;
}
