// simulator: a simulated world, camera and ExaBot in one component, owning simulated time.
//
// Embeds the ExaBot firmware emulator (robot_io/sim FirmwareEmulator: thesis PID, DC motor,
// odometry errors) behind a UDP port that answers robot_io exactly like the PC104 (robot_io has
// no simulation mode), renders the camera (components/simulator/core Renderer) from the
// emulator's true pose and publishes, from its own step thread:
//   /clock               rosgraph_msgs/Clock, every PID period (8.1 ms simulated)
//   camera/image_raw     sensor_msgs/Image rgb8, QoS camera, every 1/fps simulated seconds
//   sim/path_mask        sensor_msgs/Image mono8 (255 = path), same stamp, when subscribed
//   sim/ground_truth     geometry_msgs/PoseStamped true pose, before each frame
// (relative names: remap camera/image_raw as the composition needs; sim/ground_truth is
// /sim/ground_truth in the default namespace, for tests and experiments only, DESIGN.md).
//
// Time modes (`mode`):
// - lockstep: after publishing a frame, simulated time stands still until the controller
//   answered (a message on `cmd_topic`) and robot_io forwarded it; after each telemetry packet
//   it waits for robot_io's `odom_topic` message (and, with `lockstep_wait_cmd_after_odom`, for
//   the controller's answer to it), so the controller sees the odometry of the frame it
//   processes. robot_io ticks on the simulated clock every `lockstep_command_period_ms` P ms
//   (use_sim_time, command_rate_hz = 1000 / P); time waits at every tick instant for that
//   tick's datagram and applies it, so commands reach the emulator at the same simulated
//   instants on every run. With use_sim_time, every /clock value is awaited until the
//   context clock shows it, before anything else happens in that step.
//   Each gate is bounded by `lockstep_timeout_ms` of wall time. Experiments thus run as fast as the machine allows, and the controller sees
//   the same sequence of inputs on an idle or a loaded machine (gates that time out are counted
//   and logged: they are where determinism is lost).
// - realtime: free-running at `time_scale` x wall time; commands applied as they arrive.
// Everything else in the composition runs with use_sim_time: true.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <string>
#include <thread>

#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include "exabot/executor/component.hpp"
#include "exabot/executor/message_pool.hpp"
#include "exabot/executor/planar_pose.hpp"
#include "exabot/robot_io/firmware_ports.hpp"
#include "exabot/sim/renderer.hpp"
#include "step_schedule.hpp"

namespace exabot::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
builtin_interfaces::msg::Time stamp_of(std::int64_t ns) { return Time{ns}.to_msg(); }

}  // namespace

class Simulator : public Component {
 public:
  explicit Simulator(Context& ctx) : ctx_(ctx) {
    world_path_ = ctx.declare<std::string>(
        "world", "params/worlds/park.yaml",
        ParamInfo("", "world YAML (params/worlds/); in a composition relative to its folder").names(PathRole::kInputFile));
    camera_ = ctx.declare_table(camera_table());
    fps_ = ctx.declare<double>("fps", 30.0, {"Hz", "frames per simulated second", 0.5, 240});
    render_seed_ = static_cast<std::uint64_t>(ctx.declare<int64_t>("render_seed", 1, {"", "camera noise seed", 0, 9.0e18}));
    frame_id_ = ctx.declare<std::string>("frame_id", "camera", {"", "header.frame_id of the images"});
    world_frame_id_ = ctx.declare<std::string>("world_frame_id", "sim_world", {"", "header.frame_id of the true pose"});

    mode_ = ctx.declare<std::string>(
        "mode", "lockstep", ParamInfo("", "lockstep: wait for the controller; realtime: free-running").one_of({"lockstep", "realtime"}));
    lockstep_timeout_ms_ = ctx.declare<double>("lockstep_timeout_ms", 100.0,
                                               {"ms", "wall time a lock-step gate waits before advancing anyway", 1, 10000});
    wait_odom_ = ctx.declare<bool>("lockstep_wait_odom", true,
                                   {"", "lock-step: after each telemetry packet, wait for robot_io's odometry"});
    wait_cmd_after_odom_ = ctx.declare<bool>(
        "lockstep_wait_cmd_after_odom", false,
        {"", "lock-step: after robot_io's odometry, also wait for a message on cmd_topic (controllers that answer "
             "every /odom, e.g. landmark_navigator)"});
    command_period_ms_ = ctx.declare<double>(
        "lockstep_command_period_ms", 10.0,
        ParamInfo("ms", "lock-step: robot_io's command period on the simulated clock (use_sim_time; "
                        "1000 / command_rate_hz), awaited at every tick")
            .above(0.0)
            .at_most(1000.0));
    time_scale_ = ctx.declare<double>("time_scale", 1.0, {"", "realtime mode: simulated seconds per wall second", 0.01, 100});
    max_sim_time_s_ = ctx.declare<double>("max_sim_time_s", 0.0,
                                          {"s", "request shutdown (exit code 3) at this simulated time; 0 = never", 0, 1e7});
    cmd_topic_ = ctx.declare<std::string>("cmd_topic", "/cmd_vel", {"", "the controller's answer (lock-step gate)"});
    odom_topic_ = ctx.declare<std::string>("odom_topic", "/odom", {"", "robot_io's odometry (lock-step gate)"});
    wait_for_robot_io_s_ = ctx.declare<double>(
        "wait_for_robot_io_s", 5.0, {"s", "wall time to wait for robot_io's first datagram before time starts; 0 = none", 0, 600});
    stats_path_ = ctx.declare<std::string>(
        "stats_path", "", ParamInfo("", "if set, a JSON of frame and gate statistics written at stop").names(PathRole::kOutput));

    bind_address_ = ctx.declare<std::string>("bind_address", "127.0.0.1", {"", "UDP address the simulated PC104 binds"});
    port_ = ctx.declare<int>("port", 7654, {"", "UDP port of the simulated PC104, 0 = ephemeral", 0, 65535});

    start_from_world_ = ctx.declare<bool>("start_from_world", true, {"", "start at the world's suggested start pose"});
    start_x_m_ = ctx.declare<double>("start_x_m", 0.0, {"m", "true start x (start_from_world false)", -1e6, 1e6});
    start_y_m_ = ctx.declare<double>("start_y_m", 0.0, {"m", "true start y (start_from_world false)", -1e6, 1e6});
    start_yaw_deg_ = ctx.declare<double>("start_yaw_deg", 0.0, {"deg", "true start heading, CCW from world x", -720, 720});
    start_right_m_ = ctx.declare<double>("start_offset_right_m", 0.0,
                                         {"m", "start this far to the right of the start pose (experiments)", -100, 100});
    start_yaw_offset_deg_ = ctx.declare<double>("start_offset_yaw_deg", 0.0,
                                                {"deg", "added to the start heading, CCW (experiments)", -180, 180});
    // The embedded emulator's model (odometry errors, telemetry period, the robot facts with
    // robot_io's keys, contact geometry, motor.*); the start pose is placed in start().
    emulator_config_ = ctx.declare_table(robot_io::emulator_model_table());

    clock_pub_ = ctx.create_publisher<rosgraph_msgs::msg::Clock>("/clock", QoS::default_profile());
    image_pub_ = ctx.create_publisher<sensor_msgs::msg::Image>("camera/image_raw", QoS::camera());
    mask_pub_ = ctx.create_publisher<sensor_msgs::msg::Image>("sim/path_mask", QoS::camera());
    truth_pub_ = ctx.create_publisher<geometry_msgs::msg::PoseStamped>("sim/ground_truth", QoS::default_profile());
    // Time starts only once the executor runs callbacks (components are started before the
    // executor threads): the first wall-timer callback launches the step thread, so frame 0
    // already finds every controller able to answer.
    kickoff_timer_ = ctx.create_wall_timer(std::chrono::milliseconds(1), [this] {
      if (kicked_off_ || !running_.load()) return;
      kicked_off_ = true;
      kickoff_timer_->cancel();
      thread_ = std::thread([this] { run(); });
    });
  }

  void start() override {
    World world;
    try {
      world = load_world(world_path_);
    } catch (const std::exception& e) {
      throw ComponentError("component '" + ctx_.name() + "': parameter 'world'", e.what());
    }
    double x = start_x_m_, y = start_y_m_, yaw = start_yaw_deg_ * kPi / 180.0;
    if (start_from_world_) {
      x = world.start_x_m;
      y = world.start_y_m;
      yaw = world.start_yaw_rad;
    }
    // "right" of a heading yaw is the direction yaw - 90 degrees.
    x += start_right_m_ * std::sin(yaw);
    y -= start_right_m_ * std::cos(yaw);
    yaw += start_yaw_offset_deg_ * kPi / 180.0;
    emulator_config_.start_x_m = x;
    emulator_config_.start_y_m = y;
    emulator_config_.start_theta_rad = std::atan2(std::sin(yaw), std::cos(yaw));
    renderer_.emplace(std::move(world), camera_, render_seed_);
    emulator_.emplace(emulator_config_);
    // One robot_io tick per PID period at most: a context-clock timer fires once per /clock
    // sample, however many of its periods the sample crossed.
    if (mode_ == "lockstep" && command_period_ms_ * 1e-3 < emulator_->period_s()) {
      throw ComponentError("component '" + ctx_.name() + "': parameter 'lockstep_command_period_ms'",
                           std::to_string(command_period_ms_) + " ms is shorter than the PID period of " +
                               std::to_string(emulator_->period_s() * 1e3) + " ms");
    }
    try {
      udp_.emplace(bind_address_, port_);
    } catch (const std::exception& e) {
      throw ComponentError("component '" + ctx_.name() + "': parameter 'port'", e.what());
    }
    EXABOT_INFO(ctx_.logger(), "simulated ExaBot on udp " << bind_address_ << ":" << udp_->port() << ", world '"
                                                         << world_path_ << "', " << camera_.width_px << "x"
                                                         << camera_.height_px << " at " << fps_ << " fps, " << mode_);
    // The gates' subscriptions are made here, after every component of the composition was
    // constructed: a message goes to the subscriptions in this process in the order they were
    // made, so robot_io (and any controller) has each /cmd_vel and /odom queued on its strand
    // before a gate opens and time moves on (e.g. before robot_io's next tick is posted).
    cmd_sub_ = ctx_.create_subscription<geometry_msgs::msg::Twist>(
        cmd_topic_, QoS::default_profile(), [this](std::shared_ptr<const geometry_msgs::msg::Twist>) { bump(cmd_count_); });
    odom_sub_ = ctx_.create_subscription<nav_msgs::msg::Odometry>(
        odom_topic_, QoS::default_profile(), [this](std::shared_ptr<const nav_msgs::msg::Odometry>) { bump(odom_count_); });
    running_.store(true);
  }

  void stop() override {
    running_.store(false);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      cv_.notify_all();
    }
    if (!thread_.joinable()) {
      udp_.reset();
      return;
    }
    thread_.join();
    const double mean_ms = frames_ > 0 ? render_ms_sum_ / static_cast<double>(frames_) : 0.0;
    EXABOT_INFO(ctx_.logger(), frames_ << " frames over " << sim_time_s_ << " s simulated in " << wall_s_
                                      << " s wall, render mean " << mean_ms << " ms, lock-step timeouts cmd "
                                      << timeouts_cmd_ << " udp " << timeouts_udp_ << " odom " << timeouts_odom_
                                      << " odom_cmd " << timeouts_odom_cmd_ << " clock " << timeouts_clock_);
    if (!stats_path_.empty()) write_stats(mean_ms);
    udp_.reset();
  }

  ~Simulator() override { stop(); }

 private:
  void bump(std::uint64_t& counter) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counter;
    cv_.notify_all();
  }

  std::uint64_t read(const std::uint64_t& counter) {
    std::lock_guard<std::mutex> lock(mutex_);
    return counter;
  }

  // Waits (wall time) until `counter` exceeds `seen`; false on timeout or stop.
  bool wait_for(const std::uint64_t& counter, std::uint64_t seen) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::microseconds(static_cast<int64_t>(lockstep_timeout_ms_ * 1000)),
                        [&] { return counter > seen || !running_.load(); }) &&
           running_.load();
  }

  void run() {
    const bool lockstep = mode_ == "lockstep";
    StepSchedule schedule(emulator_->period_s(), fps_);
    if (wait_for_robot_io_s_ > 0) {
      // robot_io announces itself with its start-up packets (sensor power); until then the
      // simulated PC104 would not know where to send telemetry.
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_for_robot_io_s_);
      bool heard = false;
      while (running_.load() && !heard && std::chrono::steady_clock::now() < give_up) {
        if (udp_->wait_readable(20)) heard = udp_->poll(*emulator_) > 0;
      }
      if (!heard && running_.load()) {
        ctx_.logger().warn("no datagram from robot_io within " + std::to_string(wait_for_robot_io_s_) + " s; starting anyway");
      }
    }
    const auto wall_start = std::chrono::steady_clock::now();
    std::int64_t step = 0;
    publish_clock(schedule.time_ns(0));
    while (running_.load()) {
      const std::int64_t now_ns = schedule.time_ns(step);
      if (max_sim_time_s_ > 0 && schedule.time_s(step) >= max_sim_time_s_ && !limit_reported_) {
        limit_reported_ = true;
        ctx_.request_shutdown("simulated time limit " + std::to_string(max_sim_time_s_) + " s reached", 3);
      }
      if (schedule.frame_due(step)) {
        const std::uint64_t cmds_before = read(cmd_count_);
        publish_frame(now_ns, schedule.frames_done());
        schedule.frame_done();
        if (lockstep) {
          if (!wait_for(cmd_count_, cmds_before)) {
            if (running_.load()) ++timeouts_cmd_;
          }
        }
      }
      if (!lockstep) udp_->poll(*emulator_);
      const bool telemetry_due = emulator_->step();
      ++step;
      publish_clock(schedule.time_ns(step));
      if (lockstep) {
        await_clock(schedule.time_ns(step));
        // robot_io's context-clock timer fires once when /clock reaches a multiple of its
        // period (its periods count from simulated time 0); its datagram is applied before
        // this step's telemetry, so robot_io's tick never races its telemetry handling.
        const auto period_ns = static_cast<std::int64_t>(std::llround(command_period_ms_ * 1e6));
        if (schedule.time_ns(step) / period_ns > schedule.time_ns(step - 1) / period_ns && !await_datagram() &&
            running_.load()) {
          ++timeouts_udp_;
        }
      }
      if (telemetry_due) {
        const std::uint64_t odom_before = read(odom_count_);
        const std::uint64_t cmds_before = read(cmd_count_);
        const bool sent = udp_->send(emulator_->telemetry());
        if (lockstep && wait_odom_ && sent) {
          if (!wait_for(odom_count_, odom_before)) {
            if (running_.load()) ++timeouts_odom_;
          } else if (wait_cmd_after_odom_ && !wait_for(cmd_count_, cmds_before) && running_.load()) {
            ++timeouts_odom_cmd_;
          }
        }
      }
      if (!lockstep) {
        const auto due = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                          std::chrono::duration<double>(schedule.time_s(step) / time_scale_));
        std::this_thread::sleep_until(due);
      }
      sim_time_s_ = schedule.time_s(step);
    }
    wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  }

  // With use_sim_time, waits (wall time, bounded) until the context clock shows `ns`, so that
  // every component stamps and times what follows with this step's time.
  void await_clock(std::int64_t ns) {
    if (!ctx_.clock().use_sim_time()) return;
    const auto give_up = std::chrono::steady_clock::now() +
                         std::chrono::microseconds(static_cast<int64_t>(lockstep_timeout_ms_ * 1000));
    while (ctx_.now().ns < ns && running_.load()) {
      if (std::chrono::steady_clock::now() >= give_up) {
        ++timeouts_clock_;
        return;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
  }


  // Waits (wall time) for the next UDP datagram and applies it; false on timeout.
  bool await_datagram() {
    if (!udp_->wait_readable(static_cast<int>(std::ceil(lockstep_timeout_ms_)))) return false;
    udp_->poll(*emulator_);
    return true;
  }

  void publish_clock(std::int64_t ns) {
    auto m = clock_pool_.take();
    m->clock(stamp_of(ns));
    clock_pub_->publish(std::shared_ptr<const rosgraph_msgs::msg::Clock>(m));
  }

  void publish_frame(std::int64_t ns, std::int64_t frame_index) {
    const robot_io::TruePose& p = emulator_->true_pose();
    const auto stamp = stamp_of(ns);
    {
      auto m = truth_pool_.take();
      m->header().stamp(stamp);
      m->header().frame_id(world_frame_id_);
      set_planar_pose(m->pose(), p.x_m, p.y_m, p.theta_rad);
      truth_pub_->publish(std::shared_ptr<const geometry_msgs::msg::PoseStamped>(m));
    }
    const bool want_mask = mask_pub_->subscription_count() > 0;
    const auto t0 = std::chrono::steady_clock::now();
    const RenderStatus status = renderer_->render(Pose2D{p.x_m, p.y_m, p.theta_rad}, static_cast<double>(ns) * 1e-9,
                                                  static_cast<std::uint64_t>(frame_index), bgr_,
                                                  want_mask ? &mask_ : nullptr);
    render_ms_sum_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++frames_;
    if (status != RenderStatus::kOk) {
      ctx_.logger().throttled(LogLevel::Warn, "render", std::chrono::seconds(5), "render failed (non-finite pose)");
      return;
    }
    auto img = image_pool_.take();
    fill(*img, bgr_, "rgb8", stamp);
    image_pub_->publish(std::shared_ptr<const sensor_msgs::msg::Image>(img));
    if (want_mask) {
      auto mask = mask_pool_.take();
      fill(*mask, mask_, "mono8", stamp);
      mask_pub_->publish(std::shared_ptr<const sensor_msgs::msg::Image>(mask));
    }
  }

  void fill(sensor_msgs::msg::Image& m, const cv::Mat& src, const char* encoding,
            const builtin_interfaces::msg::Time& stamp) {
    const int channels = src.channels();
    m.header().stamp(stamp);
    m.header().frame_id(frame_id_);
    m.height(static_cast<uint32_t>(src.rows));
    m.width(static_cast<uint32_t>(src.cols));
    m.encoding(encoding);
    m.is_bigendian(0);
    m.step(static_cast<uint32_t>(src.cols * channels));
    m.data().resize(static_cast<std::size_t>(src.rows) * src.cols * channels);
    cv::Mat out(src.rows, src.cols, src.type(), m.data().data());
    if (channels == 3) {
      cv::cvtColor(src, out, cv::COLOR_BGR2RGB);
    } else {
      src.copyTo(out);
    }
  }

  void write_stats(double mean_ms) const {
    const std::string tmp = stats_path_ + ".tmp";
    {
      std::ofstream f(tmp);
      if (!f) {
        ctx_.logger().warn("cannot write stats to '" + stats_path_ + "'");
        return;
      }
      f << "{\"frames\": " << frames_ << ", \"sim_time_s\": " << sim_time_s_ << ", \"wall_s\": " << wall_s_
        << ", \"render_ms_mean\": " << mean_ms << ", \"render_fps_one_core\": " << (mean_ms > 0 ? 1000.0 / mean_ms : 0.0)
        << ", \"realtime_factor\": " << (wall_s_ > 0 ? sim_time_s_ / wall_s_ : 0.0)
        << ", \"lockstep_timeouts\": {\"cmd\": " << timeouts_cmd_ << ", \"udp\": " << timeouts_udp_
        << ", \"odom\": " << timeouts_odom_ << ", \"odom_cmd\": " << timeouts_odom_cmd_
        << ", \"clock\": " << timeouts_clock_ << "}}\n";
    }
    std::error_code ec;
    std::filesystem::rename(tmp, stats_path_, ec);
    if (ec) ctx_.logger().warn("cannot rename '" + tmp + "': " + ec.message());
  }

  Context& ctx_;
  std::string world_path_, frame_id_, world_frame_id_, mode_, cmd_topic_, odom_topic_, stats_path_, bind_address_;
  CameraConfig camera_;
  double wait_for_robot_io_s_ = 5;
  bool kicked_off_ = false;
  Timer::SharedPtr kickoff_timer_;
  double fps_ = 30, lockstep_timeout_ms_ = 100, time_scale_ = 1, max_sim_time_s_ = 0;
  bool wait_odom_ = true, wait_cmd_after_odom_ = false;
  double command_period_ms_ = 10.0;
  std::uint64_t render_seed_ = 1;
  int port_ = 7654;
  bool start_from_world_ = true;
  double start_x_m_ = 0, start_y_m_ = 0, start_yaw_deg_ = 0, start_right_m_ = 0, start_yaw_offset_deg_ = 0;
  robot_io::EmulatorConfig emulator_config_;

  std::optional<Renderer> renderer_;
  std::optional<robot_io::FirmwareEmulator> emulator_;
  std::optional<robot_io::UdpFirmwarePort> udp_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t cmd_count_ = 0, odom_count_ = 0;

  // Step-thread state (read in stop() after join).
  cv::Mat bgr_, mask_;
  std::int64_t frames_ = 0;
  double render_ms_sum_ = 0, sim_time_s_ = 0, wall_s_ = 0;
  std::int64_t timeouts_cmd_ = 0, timeouts_udp_ = 0, timeouts_odom_ = 0, timeouts_odom_cmd_ = 0, timeouts_clock_ = 0;
  bool limit_reported_ = false;

  Publisher<rosgraph_msgs::msg::Clock>::SharedPtr clock_pub_;
  Publisher<sensor_msgs::msg::Image>::SharedPtr image_pub_, mask_pub_;
  Publisher<geometry_msgs::msg::PoseStamped>::SharedPtr truth_pub_;
  Subscription<geometry_msgs::msg::Twist>::SharedPtr cmd_sub_;
  Subscription<nav_msgs::msg::Odometry>::SharedPtr odom_sub_;
  MessagePool<rosgraph_msgs::msg::Clock, 8> clock_pool_;
  MessagePool<sensor_msgs::msg::Image> image_pool_, mask_pool_;
  MessagePool<geometry_msgs::msg::PoseStamped> truth_pool_;
};

}  // namespace exabot::sim

EXABOT_REGISTER_COMPONENT(exabot::sim::Simulator)
