// exabot_sim_render: renders one camera frame of a simulated world (and its path mask) to PNG.
#include <cmath>
#include <iostream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "exabot/cli/cli.hpp"
#include "exabot/sim/renderer.hpp"

namespace cli = exabot::cli;

int main(int argc, char** argv) {
  cli::App app("exabot_sim_render", "Renders what the simulated ExaBot's camera sees from a pose.");
  std::string world_path, out_path, mask_path, pose_text, size_text;
  exabot::sim::CameraConfig camera;
  double time_s = 0.0;
  std::uint64_t frame = 0, seed = 1;
  auto& r = app.root();
  r.add_option("--world", world_path, "world YAML (params/worlds/*.yaml)")->type_name("FILE")->required();
  r.add_option("--pose", pose_text,
               "robot pose: metres, metres, degrees (counter-clockwise from x); 'start' uses the world's start pose")
      ->type_name("X,Y,YAW")
      ->required();
  r.add_option("--out", out_path, "rendered BGR image")->type_name("PNG")->required();
  r.add_option("--mask", mask_path, "also write the path mask (255 = pixel sees a path region)")->type_name("PNG");
  r.add_option("--size", size_text, "image size in pixels (default 320x240)")->type_name("WxH");
  cli::add_number(r, "--hfov", camera.hfov_deg, "DEG", "horizontal field of view (default 65)");
  cli::add_number(r, "--tilt", camera.tilt_deg, "DEG", "camera pitch down (default 10)");
  cli::add_number(r, "--camera-height-m", camera.height_m, "M", "camera height above ground (default 0.4)");
  cli::add_number(r, "--time-s", time_s, "S", "simulated time for light changes and clouds (default 0)");
  cli::add_number(r, "--frame", frame, "N", "frame index (seeds the camera noise, default 0)");
  cli::add_seed_flag(r, seed, "world seed (default 1)");
  app.footer("Prints the pixel counts (ground, path, objects, sky) on stdout.\n"
             "Exit status: 0 ok, 1 failed (world file, writing), 2 bad usage (flags, camera values).");
  return app.run(argc, argv, [&]() -> int {
    if (!size_text.empty()) {
      const auto wh = cli::parse_number_list<int>("--size", size_text, 'x', 2, "WIDTHxHEIGHT");
      camera.width_px = wh[0];
      camera.height_px = wh[1];
    }
    try {
      camera.validate();
    } catch (const exabot::sim::ConfigError& e) {
      throw cli::UsageError(e.what());
    }
    exabot::sim::World world;
    try {
      world = exabot::sim::load_world(world_path);
    } catch (const exabot::sim::WorldError& e) {
      return app.failure(std::string("--world: ") + e.what());
    }
    exabot::sim::Pose2D pose;
    if (pose_text == "start") {
      pose = {world.start_x_m, world.start_y_m, world.start_yaw_rad};
    } else {
      const auto p = cli::parse_number_list<double>("--pose", pose_text, ',', 3, "X_M,Y_M,YAW_DEG");
      pose = {p[0], p[1], p[2] * M_PI / 180.0};
    }
    std::cerr << "exabot_sim_render: world '" << world.name << "', " << world.regions.size()
              << " regions, " << world.objects.size() << " objects\n";
    exabot::sim::Renderer renderer(std::move(world), camera, seed);
    cv::Mat image, mask;
    exabot::sim::RenderStats stats;
    if (renderer.render(pose, time_s, frame, image, mask_path.empty() ? nullptr : &mask, &stats) !=
        exabot::sim::RenderStatus::kOk) {
      throw cli::UsageError("--pose/--time-s: not finite");
    }
    if (!cv::imwrite(out_path, image)) return app.failure("--out: cannot write '" + out_path + "'");
    if (!mask_path.empty() && !cv::imwrite(mask_path, mask)) {
      return app.failure("--mask: cannot write '" + mask_path + "'");
    }
    std::cout << "ground_px " << stats.ground_px << "\npath_px " << stats.path_px << "\nobject_px " << stats.object_px
              << "\nsky_px " << stats.sky_px << "\n";
    return cli::kExitOk;
  });
}
