// sim_exabot: the simulated ExaBot firmware (robot_io/sim FirmwareEmulator) as a component.
// Answers on UDP like the PC104 (telemetry to the sender of the latest command) or on a
// pseudo-terminal like the sensor PIC on RS232 (framed), so robot_io drives it exactly like
// the real robot. Publishes the true pose on `sim/ground_truth` (geometry_msgs/PoseStamped;
// /sim/ground_truth with the default namespace: tests and experiments only, DESIGN.md).
//
// Time: the emulator advances in whole PID periods (8.1 ms) following the context clock, so
// with use_sim_time it runs at the pace of /clock. A timer on the context clock catches the
// emulator up to now() (at most max_catch_up_s per callback, so that a stalled clock or a long
// pause does not replay seconds of physics at once).
#include <pty.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "exabot/executor/component.hpp"
#include "exabot/robot_io/firmware_ports.hpp"
#include "exabot/executor/message_pool.hpp"
#include "exabot/executor/planar_pose.hpp"

namespace exabot::robot_io {

class SimExaBot : public Component {
 public:
  explicit SimExaBot(Context& ctx) : ctx_(ctx) {
    transport_ = ctx.declare<std::string>(
        "transport", "udp", ParamInfo("", "udp: like the PC104; pty: like the sensor PIC on RS232").one_of({"udp", "pty"}));
    bind_address_ = ctx.declare<std::string>("bind_address", "0.0.0.0", {"", "UDP bind address (udp)"});
    port_ = ctx.declare<int>("port", 7654, {"", "UDP port to listen on, 0 = ephemeral (udp)", 0, 65535});
    pty_link_ = ctx.declare<std::string>(
        "pty_link", "",
        ParamInfo("", "if set, a symlink at this path to the pty slave, for robot_io.device (pty)").names(PathRole::kOutput));
    world_path_ = ctx.declare<std::string>("world", "", ParamInfo("", "obstacle map YAML (empty: open space)").names(PathRole::kInputFile));

    // The emulator's table: start pose, odometry errors, telemetry period, the robot facts
    // (same keys as robot_io's: they must match), contact geometry, motor.* (emulator_table()).
    config_ = ctx.declare_table(emulator_table());
    step_period_ms_ = ctx.declare<double>("step_period_ms", 4.0,
                                          {"ms", "timer period (context clock) that catches the emulator up", 1, 50});
    max_catch_up_s_ = ctx.declare<double>("max_catch_up_s", 0.25,
                                          {"s", "most simulated time stepped in one callback", 0.01, 10});
    const double truth_hz = ctx.declare<double>("ground_truth_rate_hz", 30.0, {"Hz", "rate of /sim/ground_truth", 1, 200});
    frame_id_ = ctx.declare<std::string>("frame_id", "sim_world", {"", "header.frame_id of the true pose"});

    truth_pub_ = ctx.create_publisher<geometry_msgs::msg::PoseStamped>("sim/ground_truth", QoS::default_profile());
    step_timer_ = ctx.create_timer(std::chrono::microseconds(static_cast<int64_t>(step_period_ms_ * 1000)), [this] { step(); });
    truth_timer_ = ctx.create_timer(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / truth_hz)), [this] { publish_truth(); });
  }

  void start() override {
    try {
      if (!world_path_.empty()) config_.world = load_world_yaml(world_path_);
    } catch (const WorldError& e) {
      throw ComponentError("component '" + ctx_.name() + "': parameter 'world'", e.what());
    }
    emulator_.emplace(config_);
    if (transport_ == "udp") {
      try {
        udp_.emplace(bind_address_, port_);
      } catch (const TransportError& e) {
        throw ComponentError("component '" + ctx_.name() + "': parameter 'port'", e.what());
      }
      EXABOT_INFO(ctx_.logger(), "simulated ExaBot on udp " << bind_address_ << ":" << udp_->port());
    } else {
      open_pty();
      EXABOT_INFO(ctx_.logger(), "simulated ExaBot on pty " << pty_name_ << (pty_link_.empty() ? "" : " (link ")
                                                           << pty_link_ << (pty_link_.empty() ? "" : ")"));
    }
  }

  void stop() override {
    udp_.reset();
    stream_.reset();
    if (slave_fd_ >= 0) ::close(slave_fd_);
    slave_fd_ = -1;
    if (!pty_link_.empty() && !pty_name_.empty()) {
      std::error_code ec;
      std::filesystem::remove(pty_link_, ec);
    }
  }

  ~SimExaBot() override { stop(); }

  // The UDP port actually bound (for port 0), valid after start().
  int bound_port() const { return udp_ ? udp_->port() : 0; }

 private:
  void open_pty() {
    int master = -1;
    char name[256] = {};
    if (::openpty(&master, &slave_fd_, name, nullptr, nullptr) != 0) {
      throw ComponentError("component '" + ctx_.name() + "': parameter 'transport'",
                           std::string("openpty failed: ") + std::strerror(errno));
    }
    pty_name_ = name;
    stream_.emplace(SerialPort::adopt(master));
    if (!pty_link_.empty()) {
      std::error_code ec;
      std::filesystem::remove(pty_link_, ec);
      std::filesystem::create_symlink(pty_name_, pty_link_, ec);
      if (ec) {
        throw ComponentError("component '" + ctx_.name() + "': parameter 'pty_link'",
                             "cannot create symlink '" + pty_link_ + "': " + ec.message());
      }
    }
  }

  template <class Port>
  void advance(Port& port, int periods) {
    port.poll(*emulator_);
    for (int i = 0; i < periods; ++i) {
      if (emulator_->step()) port.send(emulator_->telemetry());
    }
  }

  void step() {
    if (!emulator_) return;
    const double now_s = ctx_.now().seconds();
    if (!have_origin_ || now_s < last_now_s_) {  // first call, or the clock went back (bag restart)
      have_origin_ = true;
      origin_s_ = now_s - emulator_->sim_time_s();
    }
    last_now_s_ = now_s;
    const double behind_s = (now_s - origin_s_) - emulator_->sim_time_s();
    const double period_s = emulator_->period_s();
    int periods = static_cast<int>(std::floor(behind_s / period_s));
    const int cap = static_cast<int>(std::ceil(max_catch_up_s_ / period_s));
    if (periods > cap) {
      ctx_.logger().throttled(LogLevel::Warn, "catch_up", std::chrono::seconds(5),
                              "clock ran " + std::to_string(behind_s) + " s ahead; skipping the rest");
      origin_s_ += (periods - cap) * period_s;
      periods = cap;
    }
    if (periods <= 0) return;
    if (udp_) advance(*udp_, periods);
    if (stream_) advance(*stream_, periods);
  }

  void publish_truth() {
    if (!emulator_) return;
    const TruePose& p = emulator_->true_pose();
    auto m = truth_pool_.take();
    m->header().stamp(ctx_.now().to_msg());
    m->header().frame_id(frame_id_);
    set_planar_pose(m->pose(), p.x_m, p.y_m, p.theta_rad);
    truth_pub_->publish(std::shared_ptr<const geometry_msgs::msg::PoseStamped>(m));
  }

  Context& ctx_;
  std::string transport_, bind_address_, pty_link_, world_path_, frame_id_;
  int port_ = 7654;
  double step_period_ms_ = 4, max_catch_up_s_ = 0.25;
  EmulatorConfig config_;
  std::optional<FirmwareEmulator> emulator_;
  std::optional<UdpFirmwarePort> udp_;
  std::optional<StreamFirmwarePort> stream_;
  int slave_fd_ = -1;
  std::string pty_name_;
  bool have_origin_ = false;
  double origin_s_ = 0, last_now_s_ = 0;
  Publisher<geometry_msgs::msg::PoseStamped>::SharedPtr truth_pub_;
  Timer::SharedPtr step_timer_, truth_timer_;
  MessagePool<geometry_msgs::msg::PoseStamped> truth_pool_;
};

}  // namespace exabot::robot_io

EXABOT_REGISTER_COMPONENT(exabot::robot_io::SimExaBot)
