// The simulator component loaded as a real library, with robot_io (real library, UDP loopback to
// the embedded firmware emulator) and a test controller (the DDS probe of the test kit,
// exabot/testkit/dds_probe.hpp, answering every frame with one /cmd_vel) in one executor with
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

#include <algorithm>
#include <atomic>

#include <yaml-cpp/yaml.h>

#include "exabot/testkit/free_port.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/test_domain.hpp"
#include "exabot/executor/executor.hpp"

using namespace exabot;
using exabot::testing::DdsProbe;
using namespace std::chrono_literals;

namespace {

struct FrameRecord {
  std::int64_t stamp_ns = 0;
  std::uint32_t width = 0, height = 0, step = 0;
  std::string encoding;
  std::size_t bytes = 0;
  double mean_value = 0;  // mean of all bytes
};

struct TruthRecord {
  std::int64_t stamp_ns = 0;
  double x_m = 0, y_m = 0, yaw_rad = 0;
};

std::vector<FrameRecord> frame_records(exabot::testing::Recorded<sensor_msgs::msg::Image>& rec) {
  std::vector<FrameRecord> out;
  for (const auto& m : rec.copy()) {
    FrameRecord r;
    r.stamp_ns = Time::from_msg(m->header().stamp()).ns;
    r.width = m->width();
    r.height = m->height();
    r.step = m->step();
    r.encoding = m->encoding();
    r.bytes = m->data().size();
    double sum = 0;
    for (std::uint8_t v : m->data()) sum += v;
    r.mean_value = m->data().empty() ? 0 : sum / static_cast<double>(m->data().size());
    out.push_back(r);
  }
  return out;
}

std::vector<TruthRecord> truth_records(exabot::testing::Recorded<geometry_msgs::msg::PoseStamped>& rec) {
  std::vector<TruthRecord> out;
  for (const auto& m : rec.copy()) {
    const auto& p = m->pose();
    out.push_back({Time::from_msg(m->header().stamp()).ns, p.position().x(), p.position().y(),
                   2.0 * std::atan2(p.orientation().z(), p.orientation().w())});
  }
  return out;
}

std::vector<std::int64_t> clock_records(exabot::testing::Recorded<rosgraph_msgs::msg::Clock>& rec) {
  std::vector<std::int64_t> out;
  for (const auto& m : rec.copy()) out.push_back(Time::from_msg(m->clock()).ns);
  return out;
}

// The test controller: answers every frame with one /cmd_vel of `linear_mps` forward, after
// `delay_ms` of wall time (a slow or loaded controller), turning 5 frames left, 5 right (the
// trajectory depends on exactly which command is applied in which frame interval, so lock-step
// determinism shows in it), while `answer` is set.
struct Controller {
  std::atomic<double> linear_mps{0.0}, angular_radps{0.0};
  std::atomic<int> delay_ms{0};
  std::atomic<bool> answer{true};

  void attach(DdsProbe& probe) {
    auto cmd = probe.twist_pub["/cmd_vel"];
    probe.images["/camera/image_raw"].on_message([this, cmd](const sensor_msgs::msg::Image&, std::size_t index) {
      if (!answer.load()) return;
      if (delay_ms.load() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms.load()));
      geometry_msgs::msg::Twist t;
      t.linear().x(linear_mps.load());
      t.angular().z((index / 5) % 2 == 0 ? angular_radps.load() : -angular_radps.load());
      cmd->publish(std::move(t));
    });
  }
};

const std::string kWorlds = std::string(EXABOT_SOURCE_DIR) + "/params/worlds/";

using exabot::testing::free_udp_port;  // exabot/testkit/free_port.hpp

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
    << "  - name: probe\n    plugin: {library: builtin, class: exabot::testing::DdsProbe}\n"
    << "    parameters: {twist_pub: [/cmd_vel], image_sub: [/camera/image_raw" << (s.mask ? ", /sim/path_mask" : "")
    << "], pose_sub: [/sim/ground_truth], clock_sub: [/clock]}\n";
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
  std::vector<FrameRecord> frames;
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
  DdsProbe& probe = exabot::testing::probe_of(ex);
  RunResult r;
  Controller controller;
  controller.delay_ms = delay_ms;
  controller.linear_mps = linear;
  controller.angular_radps = angular;
  controller.attach(probe);
  auto& images = probe.images["/camera/image_raw"];
  const auto t0 = std::chrono::steady_clock::now();
  ex.start();
  EXPECT_TRUE(images.wait_for(frames, limit)) << "only " << images.size() << " frames";
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  controller.answer = false;
  // Copied before shutdown: shutdown destroys the components.
  r.truth = truth_records(probe.poses["/sim/ground_truth"]);
  r.frames = frame_records(images);
  r.clocks = clock_records(probe.clocks["/clock"]);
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
  exabot::testing::claim_domain();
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
  exabot::testing::claim_domain();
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
  exabot::testing::claim_domain();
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
  exabot::testing::claim_domain();
  Executor ex(parse_composition(composition(SimSetup{kWorlds + "park.yaml", "lockstep", 30, "", true, ""}, free_udp_port()),
                                "mask.yaml"));
  ex.load();
  DdsProbe& probe = exabot::testing::probe_of(ex);
  Controller controller;
  controller.attach(probe);
  ex.start();
  // A mask and its frame are separate best-effort samples, so wait until some mask's frame has
  // arrived too (the last mask's frame may still be in flight when the masks are counted).
  auto some_mask_has_its_frame = [&] {
    const auto frames = frame_records(probe.images["/camera/image_raw"]);
    for (const auto& mask : frame_records(probe.images["/sim/path_mask"])) {
      for (const auto& f : frames) {
        if (f.stamp_ns == mask.stamp_ns) return true;
      }
    }
    return false;
  };
  ASSERT_TRUE(eventually([&] { return probe.images["/sim/path_mask"].size() >= 5 && some_mask_has_its_frame(); }, 30s))
      << "five masks, one of them carrying the stamp of a rendered frame";
  const std::vector<FrameRecord> masks = frame_records(probe.images["/sim/path_mask"]);
  const auto last_mask = probe.images["/sim/path_mask"].last();
  const auto path_pixels = static_cast<std::size_t>(std::count(last_mask->data().begin(), last_mask->data().end(), 255));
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
  exabot::testing::claim_domain();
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
