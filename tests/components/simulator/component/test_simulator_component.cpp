// The simulator component loaded as a real library, with robot_io (real library, UDP loopback to
// the embedded firmware emulator) and a test controller (SimProbe) in one executor with
// use_sim_time. Checks topics (frames, /clock, ground truth, path mask), lock-step timing and
// determinism under a slow controller, realtime mode, and configuration errors.
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "exabot/executor/executor.hpp"
#include "sim_probe.hpp"

using namespace exabot;
using exabot::sim::testing::SimProbe;
using exabot::sim::testing::TruthRecord;
using namespace std::chrono_literals;

namespace {

const std::string kWorlds = std::string(EXABOT_SOURCE_DIR) + "/params/worlds/";

int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

struct SimSetup {
  std::string world = kWorlds + "square.yaml";
  std::string mode = "lockstep";
  double fps = 30;
  std::string extra_sim;    // more "      key: value\n" lines
  bool mask = false;
  std::string stats_path;
  // robot_io ticks on the simulated clock (use_sim_time) every 10 ms (command_rate_hz 100)
  double command_period_ms = 10.0;
};

std::string composition(const SimSetup& s, int port) {
  std::ostringstream y;
  y << "name: test_simulator\nthreads: 3\ntransport: default\nuse_sim_time: true\nannounce_ros_graph: false\n"
    << "components:\n"
    << "  - name: simulator\n    plugin: {library: exabot_simulator_component, class: exabot::sim::Simulator}\n"
    << "    parameters:\n      world: \"" << s.world << "\"\n      mode: " << s.mode << "\n      fps: " << s.fps
    << "\n      port: " << port << "\n      lockstep_timeout_ms: 500\n"
    << "      lockstep_command_period_ms: " << s.command_period_ms << "\n"
    << (s.stats_path.empty() ? "" : "      stats_path: \"" + s.stats_path + "\"\n") << s.extra_sim
    << "  - name: robot_io\n    plugin: {library: exabot_robot_io_component, class: exabot::robot_io::RobotIo}\n"
    << "    parameters: {robot_address: 127.0.0.1, robot_port: " << port
    << ", command_rate_hz: 100.0, poll_period_ms: 1.0, max_accel_m_s2: 50.0, max_angular_accel_rad_s2: 500.0,"
    << " dead_band_pulses: 1, dead_band_mode: minimum, cmd_timeout_ms: 1000.0, telemetry_timeout_ms: 5000.0}\n"
    << "  - name: probe\n    plugin: {library: " << EXABOT_SIM_PROBE_LIB
    << ", class: exabot::sim::testing::SimProbe}\n    parameters: {subscribe_mask: " << (s.mask ? "true" : "false") << "}\n";
  return y.str();
}

template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return pred();
}

// Runs the composition until the probe saw `frames` frames; returns the truth records.
struct RunResult {
  std::vector<TruthRecord> truth;
  std::vector<sim::testing::FrameRecord> frames;
  std::vector<std::int64_t> clocks;
  double wall_s = 0;
  YAML::Node stats;
};

RunResult run(const SimSetup& setup, std::size_t frames, int delay_ms, double linear, double angular,
              std::chrono::milliseconds limit = 60s) {
  SimSetup s = setup;
  char tmpl[] = "/tmp/exabot_sim_stats_XXXXXX";
  const int fd = ::mkstemp(tmpl);
  ::close(fd);
  s.stats_path = tmpl;
  Executor ex(parse_composition(composition(s, free_udp_port()), "test_simulator.yaml"));
  ex.load();
  auto* probe = dynamic_cast<SimProbe*>(ex.component("probe"));
  EXPECT_NE(probe, nullptr);
  RunResult r;
  if (!probe) return r;
  probe->delay_ms = delay_ms;
  probe->linear_mps = linear;
  probe->angular_radps = angular;
  const auto t0 = std::chrono::steady_clock::now();
  ex.start();
  EXPECT_TRUE(eventually([&] { return probe->frame_count() >= frames; }, limit)) << "only " << probe->frame_count() << " frames";
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  probe->answer = false;
  {
    // Copied before shutdown: shutdown destroys the components.
    std::lock_guard<std::mutex> lock(probe->mutex);
    r.truth = probe->truth;
    r.frames = probe->frames;
    r.clocks = probe->clocks_ns;
  }
  ex.shutdown();  // writes the simulator's stats file
  r.stats = YAML::LoadFile(tmpl);
  std::remove(tmpl);
  return r;
}

}  // namespace

// GIVEN the square world in lock-step at 30 fps, robot_io over UDP and a controller answering
// every frame with 0.3 m/s forward
// WHEN 91 frames were seen
// THEN frames are rgb8 320x240 stamped k/30 s (to the PID period), /clock never goes back and
// steps by the PID period, the ground truth precedes each frame with its stamp, and the robot
// drove about 3 s x 0.3 m/s along +x (start pose of the square world), with no gate timeout.
TEST(SimulatorComponent, GivenLockstep_WhenControllerAnswers_ThenFramesClockAndTruthConsistent) {
  setenv("ROS_DOMAIN_ID", "90", 1);
  const RunResult r = run(SimSetup{}, 91, 0, 0.3, 0.0);
  ASSERT_GE(r.frames.size(), 91u);
  for (std::size_t k = 0; k < 91; ++k) {
    const auto& f = r.frames[k];
    EXPECT_EQ(f.encoding, "rgb8");
    EXPECT_EQ(f.width, 320u);
    EXPECT_EQ(f.height, 240u);
    EXPECT_EQ(f.step, 960u);
    EXPECT_EQ(f.bytes, 320u * 240u * 3u);
    const double t = static_cast<double>(f.stamp_ns) * 1e-9;
    EXPECT_GE(t + 1e-9, k / 30.0) << "frame " << k;
    EXPECT_LT(t, k / 30.0 + 0.0081 + 1e-9) << "frame " << k;
    EXPECT_GT(f.mean_value, 20.0) << "frame " << k << " is black";
  }
  ASSERT_GT(r.clocks.size(), 300u);
  for (std::size_t i = 1; i < r.clocks.size(); ++i) {
    ASSERT_EQ(r.clocks[i] - r.clocks[i - 1], 8100000) << "clock sample " << i;
  }
  ASSERT_GE(r.truth.size(), 91u);
  for (std::size_t k = 0; k < 91; ++k) EXPECT_EQ(r.truth[k].stamp_ns, r.frames[k].stamp_ns) << "frame " << k;
  const TruthRecord& end = r.truth[90];
  EXPECT_GT(end.x_m, 0.6) << "3 s at 0.3 m/s minus the PID ramp";
  EXPECT_LT(end.x_m, 0.95);
  EXPECT_NEAR(end.y_m, 0.0, 0.02);
  EXPECT_EQ(r.stats["lockstep_timeouts"]["cmd"].as<int>(), 0);
  EXPECT_GT(r.stats["render_ms_mean"].as<double>(), 0.0);
  std::fprintf(stderr, "lock-step 3 s simulated in %.2f s wall; render mean %.2f ms; udp timeouts %d, odom %d\n",
               r.wall_s, r.stats["render_ms_mean"].as<double>(), r.stats["lockstep_timeouts"]["udp"].as<int>(),
               r.stats["lockstep_timeouts"]["odom"].as<int>());
}

// GIVEN the same lock-step run twice with a controller that alternates its turn every 5 frames
// WHEN the controller answers at once in one run and only after 40 ms of wall time in the other
// (a slow or loaded machine)
// THEN the true trajectories agree frame by frame (lock-step: simulated time waits), and the
// slow run took longer in wall time.
TEST(SimulatorComponent, GivenSlowController_WhenLockstep_ThenSameTrajectoryAsFastController) {
  setenv("ROS_DOMAIN_ID", "91", 1);
  SimSetup s;
  s.fps = 15;
  const RunResult fast = run(s, 46, 0, 0.25, 0.8);
  const RunResult slow = run(s, 46, 40, 0.25, 0.8);
  ASSERT_GE(fast.truth.size(), 46u);
  ASSERT_GE(slow.truth.size(), 46u);
  double worst = 0;
  for (std::size_t k = 0; k < 46; ++k) {
    ASSERT_EQ(fast.truth[k].stamp_ns, slow.truth[k].stamp_ns);
    worst = std::max(worst, std::hypot(fast.truth[k].x_m - slow.truth[k].x_m, fast.truth[k].y_m - slow.truth[k].y_m));
  }
  std::fprintf(stderr, "fast %.2f s wall, slow %.2f s wall, worst position difference %.6f m\n", fast.wall_s, slow.wall_s,
               worst);
  EXPECT_LT(worst, 1e-6) << "lock-step must make the run independent of the controller's speed";
  EXPECT_GT(std::abs(fast.truth[45].yaw_rad - fast.truth[0].yaw_rad) + std::abs(fast.truth[20].yaw_rad), 0.05)
      << "the alternating turns must show in the trajectory, or the test proves nothing";
  EXPECT_GT(slow.wall_s, 45 * 0.040);
}

// GIVEN realtime mode at 30 fps
// WHEN running for about 1.5 s of wall time
// THEN simulated time follows wall time (within 30 %) whatever the controller does.
TEST(SimulatorComponent, GivenRealtime_WhenRunning_ThenSimTimeFollowsWallTime) {
  setenv("ROS_DOMAIN_ID", "92", 1);
  SimSetup s;
  s.mode = "realtime";
  const RunResult r = run(s, 45, 0, 0.0, 0.0);
  ASSERT_FALSE(r.clocks.empty());
  const double sim_s = static_cast<double>(r.clocks.back()) * 1e-9;
  std::fprintf(stderr, "realtime: %.3f s simulated in %.3f s wall\n", sim_s, r.wall_s);
  EXPECT_NEAR(sim_s / r.wall_s, 1.0, 0.3);
}

// GIVEN the park world from its start pose on the path loop, with a path-mask subscriber
// WHEN frames are rendered
// THEN mono8 masks of the frame size arrive with the frame stamps and show the path ahead.
TEST(SimulatorComponent, GivenMaskSubscriber_WhenRendering_ThenPathMaskPublished) {
  setenv("ROS_DOMAIN_ID", "93", 1);
  Executor ex(parse_composition(composition(SimSetup{kWorlds + "park.yaml", "lockstep", 30, "", true, ""}, free_udp_port()),
                                "mask.yaml"));
  ex.load();
  auto* probe = dynamic_cast<SimProbe*>(ex.component("probe"));
  ASSERT_NE(probe, nullptr);
  ex.start();
  // A mask and its frame are separate best-effort samples, so wait until some mask's frame has
  // arrived too (the last mask's frame may still be in flight when the masks are counted).
  auto some_mask_has_its_frame = [&] {
    for (const auto& mask : probe->masks) {
      for (const auto& f : probe->frames) {
        if (f.stamp_ns == mask.stamp_ns) return true;
      }
    }
    return false;
  };
  ASSERT_TRUE(eventually(
      [&] {
        std::lock_guard<std::mutex> lock(probe->mutex);
        return probe->masks.size() >= 5 && some_mask_has_its_frame();
      },
      30s))
      << "five masks, one of them carrying the stamp of a rendered frame";
  std::vector<sim::testing::FrameRecord> masks;
  std::size_t path_pixels = 0;
  {
    std::lock_guard<std::mutex> lock(probe->mutex);
    masks = probe->masks;
    path_pixels = probe->mask_path_pixels;
  }
  ex.shutdown();
  const auto& m = masks.back();
  EXPECT_EQ(m.encoding, "mono8");
  EXPECT_EQ(m.width, 320u);
  EXPECT_EQ(m.height, 240u);
  EXPECT_GT(path_pixels, 320u * 240u / 20) << "standing on the path loop, looking along it";
  EXPECT_LT(path_pixels, 320u * 240u * 3 / 4);
}

// GIVEN broken configurations
// WHEN loading / starting
// THEN the error names the parameter.
TEST(SimulatorComponent, GivenBadConfiguration_WhenLoading_ThenErrorNamesParameter) {
  setenv("ROS_DOMAIN_ID", "94", 1);
  const int port = free_udp_port();
  auto expect_error = [&](const SimSetup& s, const std::string& key, bool at_start) {
    try {
      Executor ex(parse_composition(composition(s, port), "bad.yaml"));
      ex.load();
      if (at_start) ex.start();
      ex.shutdown();
      ADD_FAILURE() << "no error for " << key;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  SimSetup missing;
  missing.world = "/nonexistent/world.yaml";
  expect_error(missing, "world", true);
  SimSetup bad_fps;
  bad_fps.fps = 0;
  expect_error(bad_fps, "fps", false);
  SimSetup bad_mode;
  bad_mode.mode = "warp";
  expect_error(bad_mode, "mode", false);
  SimSetup bad_wheel;
  bad_wheel.extra_sim = "      right_wheel_scale: 2.0\n";
  expect_error(bad_wheel, "right_wheel_scale", false);
  SimSetup bad_camera;
  bad_camera.extra_sim = "      tilt_deg: 90.0\n";
  expect_error(bad_camera, "tilt_deg", false);
  SimSetup bad_command_period;  // a robot_io tick shorter than the 8.1 ms PID period
  bad_command_period.command_period_ms = 5.0;
  expect_error(bad_command_period, "lockstep_command_period_ms", true);
}
