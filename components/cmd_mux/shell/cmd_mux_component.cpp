// cmd_mux: publishes `cmd_vel` (remap to /cmd_vel) from `teleop/cmd_vel` while it is fresh,
// otherwise from `<primitive>/cmd_vel` of the primitive named on /mission/active_primitive
// (std_msgs/String), otherwise zero. The primitive's command is multiplied by the mission's
// /mission/speed_scale (std_msgs/Float32, latched; clamped to [0, 1], NaN = 0; 1 until the first
// message); teleop is never scaled. Publishes `~/selected` (std_msgs/String, latched) when the
// selected source changes.
//
// Timing: a command of the selected source is forwarded as soon as it arrives; a wall timer
// at rate_hz republishes the selection (zero once every input is stale), so the robot stops
// when its commander goes silent. Wall time, not simulated time: staleness is about whether
// the commanding process is alive.
#include <chrono>

#include "exabot/cmd_mux/cmd_mux.hpp"
#include "exabot/executor/component.hpp"
#include "exabot/executor/planar_pose.hpp"
#include "exabot/executor/twist_check.hpp"

namespace exabot::cmd_mux {

class CmdMuxComponent : public Component {
 public:
  explicit CmdMuxComponent(Context& ctx) : ctx_(ctx) {
    config_ = ctx.declare_table(mux_table());
    const MuxConfig& config = config_;
    initial_primitive_ = ctx.declare<std::string>("initial_primitive", "",
        {"", "active primitive until /mission/active_primitive says otherwise (empty: none)"});
    rate_hz_ = ctx.declare<double>("rate_hz", 20.0, {"Hz", "republish rate of the selected command", 1.0, 1000.0});
    mux_ = std::make_unique<CmdMux>(config);  // valid: declare_table checked it
    // The timeouts may change while it runs (ros2 param set /cmd_mux teleop_timeout_s 1.0): from
    // the next selection on; the primitives are fixed (their subscriptions exist).
    ctx.allow_table_changes(mux_table(), config_, {"teleop_timeout_s", "primitive_timeout_s"},
                            [this](const MuxConfig& c) { mux_->set_timeouts(c); });
    if (!mux_->set_active(initial_primitive_)) {
      throw ParameterError(ctx.name(), "initial_primitive", "'" + initial_primitive_ + "' is not in primitives");
    }
    cmd_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel");
    selected_pub_ = ctx.create_publisher<std_msgs::msg::String>("~/selected", QoS::transient_local());
    teleop_sub_ = ctx.create_subscription<geometry_msgs::msg::Twist>(
        "teleop/cmd_vel", QoS::default_profile(), [this](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
          if (!twist_check_.accept(*m, teleop_sub_->topic(), ctx_.logger())) return;  // dropped: NaN / inf
          mux_->teleop(to_command(*m), now_s());
          forward_if_selected("teleop");
        });
    for (const std::string& name : config.primitives) {
      primitive_subs_.push_back(ctx.create_subscription<geometry_msgs::msg::Twist>(
          name + "/cmd_vel", QoS::default_profile(), [this, name](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
            if (!twist_check_.accept(*m, name + "/cmd_vel", ctx_.logger())) return;
            mux_->primitive(name, to_command(*m), now_s());
            forward_if_selected(name);
          }));
    }
    active_sub_ = ctx.create_subscription<std_msgs::msg::String>(
        "/mission/active_primitive", QoS::transient_local(), [this](std::shared_ptr<const std_msgs::msg::String> m) {
          if (!mux_->set_active(m->data())) {
            ctx_.logger().warn("unknown primitive '" + m->data() + "' on /mission/active_primitive: none active");
          }
          publish_selection();
        });
    scale_sub_ = ctx.create_subscription<std_msgs::msg::Float32>(
        "/mission/speed_scale", QoS::transient_local(), [this](std::shared_ptr<const std_msgs::msg::Float32> m) {
          const SpeedScale s = sanitize_speed_scale(m->data());
          if (s.adjusted) {
            ctx_.logger().warn("speed scale " + std::to_string(m->data()) + " on /mission/speed_scale is not in [0, 1]: " +
                               std::to_string(s.scale) + " used");
          }
          mux_->set_speed_scale(s.scale);
          publish_selection();
        });
    timer_ = ctx.create_wall_timer(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz_)),
                                   [this] { publish_selection(); });
  }

  void start() override {
    EXABOT_INFO(ctx_.logger(), "publishing " << cmd_pub_->topic() << "; active primitive '" << mux_->active() << "'");
  }

  void stop() override { publish_twist(VelocityCommand{}); }

 private:
  static VelocityCommand to_command(const geometry_msgs::msg::Twist& t) { return {t.linear().x(), t.angular().z()}; }

  double now_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }

  void forward_if_selected(const std::string& name) {
    if (mux_->select(now_s()).name == name) publish_selection();
  }

  void publish_selection() {
    const Selection s = mux_->select(now_s());
    if (s.name != last_selected_ || !announced_) {
      announced_ = true;
      last_selected_ = s.name;
      std_msgs::msg::String msg;
      msg.data(s.name.empty() ? "none" : s.name);
      selected_pub_->publish(std::move(msg));
      EXABOT_INFO(ctx_.logger(), "source: " << (s.name.empty() ? "none (zero)" : s.name));
    }
    publish_twist(s.command);
  }

  void publish_twist(const VelocityCommand& c) { cmd_pub_->publish(planar_twist(c.linear_mps, c.angular_radps)); }

  Context& ctx_;
  MuxConfig config_;
  std::unique_ptr<CmdMux> mux_;
  std::string initial_primitive_;
  double rate_hz_ = 20.0;
  // A command with a NaN or infinite field is dropped as if it never came (its source times out).
  TwistCheck twist_check_;
  Publisher<geometry_msgs::msg::Twist>::SharedPtr cmd_pub_;
  Publisher<std_msgs::msg::String>::SharedPtr selected_pub_;
  Subscription<geometry_msgs::msg::Twist>::SharedPtr teleop_sub_;
  std::vector<Subscription<geometry_msgs::msg::Twist>::SharedPtr> primitive_subs_;
  Subscription<std_msgs::msg::String>::SharedPtr active_sub_;
  Subscription<std_msgs::msg::Float32>::SharedPtr scale_sub_;
  Timer::SharedPtr timer_;
  std::string last_selected_;
  bool announced_ = false;
};

}  // namespace exabot::cmd_mux

EXABOT_REGISTER_COMPONENT(exabot::cmd_mux::CmdMuxComponent)
