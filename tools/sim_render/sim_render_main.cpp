// exabot_sim_render: renders one camera frame of a simulated world (and its path mask) to PNG.
#include <cmath>
#include <iostream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "cli_util.hpp"
#include "exabot/sim/renderer.hpp"

namespace {

void print_help() {
  std::cout
      << "Usage: exabot_sim_render --world FILE --pose X,Y,YAW --out PNG [options]\n"
         "Renders what the simulated ExaBot's camera sees from a pose.\n"
         "  --world FILE      world YAML (params/worlds/*.yaml)\n"
         "  --pose X,Y,YAW    robot pose: metres, metres, degrees (counter-clockwise from x);\n"
         "                    'start' uses the world's start pose\n"
         "  --out PNG         rendered BGR image\n"
         "  --mask PNG        also write the path mask (255 = pixel sees a path region)\n"
         "  --size WxH        image size in pixels (default 320x240)\n"
         "  --hfov DEG        horizontal field of view (default 65)\n"
         "  --tilt DEG        camera pitch down (default 10)\n"
         "  --height M        camera height above ground (default 0.4)\n"
         "  --time S          simulated time for light changes and clouds (default 0)\n"
         "  --frame N         frame index (seeds the camera noise, default 0)\n"
         "  --seed N          world seed (default 1)\n"
         "Prints the pixel counts (ground, path, objects, sky) on stdout.\n";
}

}  // namespace

int main(int argc, char** argv) {
  using exabot::sim::tools::ArgError;
  namespace tools = exabot::sim::tools;
  std::string world_path, out_path, mask_path, pose_text;
  exabot::sim::CameraConfig camera;
  double time_s = 0.0;
  long long frame = 0, seed = 1;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        print_help();
        return 0;
      }
      if (i + 1 >= argc) {
        throw ArgError{arg + ": missing value (or unknown argument; see --help)"};
      }
      const std::string value = argv[++i];
      if (arg == "--world") {
        world_path = value;
      } else if (arg == "--pose") {
        pose_text = value;
      } else if (arg == "--out") {
        out_path = value;
      } else if (arg == "--mask") {
        mask_path = value;
      } else if (arg == "--size") {
        tools::parse_size(arg, value, camera.width_px, camera.height_px);
      } else if (arg == "--hfov") {
        camera.hfov_deg = tools::parse_double(arg, value);
      } else if (arg == "--tilt") {
        camera.tilt_deg = tools::parse_double(arg, value);
      } else if (arg == "--height") {
        camera.height_m = tools::parse_double(arg, value);
      } else if (arg == "--time") {
        time_s = tools::parse_double(arg, value);
      } else if (arg == "--frame") {
        frame = tools::parse_int(arg, value);
      } else if (arg == "--seed") {
        seed = tools::parse_int(arg, value);
      } else {
        throw ArgError{"unknown argument '" + arg + "' (see --help)"};
      }
    }
    if (world_path.empty() || pose_text.empty() || out_path.empty()) {
      throw ArgError{"--world, --pose and --out are required (see --help)"};
    }
  } catch (const ArgError& e) {
    std::cerr << "exabot_sim_render: " << e.message << "\n";
    return 2;
  }
  try {
    exabot::sim::World world = exabot::sim::load_world(world_path);
    exabot::sim::Pose2D pose;
    if (pose_text == "start") {
      pose = {world.start_x_m, world.start_y_m, world.start_yaw_rad};
    } else {
      double yaw_deg = 0.0;
      tools::parse_pose("--pose", pose_text, pose.x_m, pose.y_m, yaw_deg);
      pose.yaw_rad = yaw_deg * M_PI / 180.0;
    }
    std::cerr << "exabot_sim_render: world '" << world.name << "', " << world.regions.size()
              << " regions, " << world.objects.size() << " objects\n";
    exabot::sim::Renderer renderer(std::move(world), camera, static_cast<std::uint64_t>(seed));
    cv::Mat image, mask;
    exabot::sim::RenderStats stats;
    if (renderer.render(pose, time_s, static_cast<std::uint64_t>(frame), image,
                        mask_path.empty() ? nullptr : &mask, &stats) != exabot::sim::RenderStatus::kOk) {
      std::cerr << "exabot_sim_render: --pose/--time: not finite\n";
      return 2;
    }
    if (!cv::imwrite(out_path, image)) {
      std::cerr << "exabot_sim_render: --out: cannot write '" << out_path << "'\n";
      return 1;
    }
    if (!mask_path.empty() && !cv::imwrite(mask_path, mask)) {
      std::cerr << "exabot_sim_render: --mask: cannot write '" << mask_path << "'\n";
      return 1;
    }
    std::cout << "ground_px " << stats.ground_px << "\npath_px " << stats.path_px
              << "\nobject_px " << stats.object_px << "\nsky_px " << stats.sky_px << "\n";
  } catch (const exabot::sim::WorldError& e) {
    std::cerr << "exabot_sim_render: --world: " << e.what() << "\n";
    return 1;
  } catch (const exabot::sim::CameraConfigError& e) {
    std::cerr << "exabot_sim_render: " << e.what() << "\n";
    return 2;
  } catch (const ArgError& e) {
    std::cerr << "exabot_sim_render: " << e.message << "\n";
    return 2;
  }
  return 0;
}
