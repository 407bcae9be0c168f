// teleop: turn-move teleoperation for teaching by a person (thesis 5.3.3): the robot either
// drives straight or turns in place; starting to drive starts a landmark segment, stopping or
// turning ends it (teach_replay::TurnMoveTeleop holds that logic).
//
// Inputs: the keyboard of the terminal the executor runs in (raw termios on stdin when
// `keyboard` is true and the process owns that terminal's foreground: isatty and
// tcgetpgrp(stdin) == getpgrp()), and `teleop/key` (std_msgs/String words, for scripts). A
// process in the background of its terminal (started with `&`, by a launcher) must not touch it:
// changing its modes stops the process with SIGTTOU and reading it with SIGTTIN, which froze
// teach and replay compositions started with `&`; it takes keys from `teleop/key` alone then.
// Outputs: `teleop/cmd_vel` (geometry_msgs/Twist, at publish_rate_hz while moving, one zero
// command when stopping, so that cmd_mux hands control back after its timeout) and
// `/teach/command` (exabot_msgs/TeachCommand; also the hybrid mission's START_TEACH,
// START/END_PATH_EDGE and NAME_PLACE).
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

#include "exabot/executor/component.hpp"
#include "exabot/executor/planar_pose.hpp"
#include "exabot/teach_replay/teleop.hpp"

namespace exabot::teleop {

namespace {
namespace TC = exabot_msgs::msg::TeachCommand_Constants;

// Words and keys beyond the motion inputs of TurnMoveTeleop: explicit teach commands.
std::optional<uint8_t> command_from_word(const std::string& w) {
  if (w == "start_segment") return TC::START_SEGMENT;
  if (w == "end_segment") return TC::END_SEGMENT;
  if (w == "save" || w == "save_map") return TC::SAVE_MAP;
  if (w == "start_replay") return TC::START_REPLAY;
  if (w == "stop_all") return TC::STOP;
  // Hybrid teaching (components/mission): path edges, place names, the start of a teach.
  if (w == "start_path") return TC::START_PATH_EDGE;
  if (w == "end_path") return TC::END_PATH_EDGE;
  if (w == "name_place") return TC::NAME_PLACE;
  if (w == "start_teach") return TC::START_TEACH;
  return std::nullopt;
}
std::optional<uint8_t> command_from_key(char key) {
  switch (key) {
    case 'b': return TC::START_SEGMENT;
    case 'e': return TC::END_SEGMENT;
    case 'm': return TC::SAVE_MAP;
    case 'p': return TC::START_PATH_EDGE;
    case 'o': return TC::END_PATH_EDGE;
    case 'n': return TC::NAME_PLACE;
    case 't': return TC::START_TEACH;
    default: return std::nullopt;
  }
}
}  // namespace

class Teleop : public Component {
 public:
  explicit Teleop(Context& ctx) : ctx_(ctx) {
    keyboard_ = ctx.declare<bool>("keyboard", true,
        {"", "read keys from the terminal (stdin) when this process owns its foreground"});
    const teach_replay::TeleopConfig c = ctx.declare_table(teach_replay::teleop_table());
    teach_commands_ = ctx.declare<bool>("teach_commands", true,
        {"", "publish START/END_SEGMENT on /teach/command when driving starts/stops (turn-move teaching)"});
    map_path_ = ctx.declare<std::string>(
        "map_path", "", ParamInfo("", "argument of SAVE_MAP (empty: the mapper's own map_path)").names(PathRole::kOutput));
    rate_hz_ = ctx.declare<double>("publish_rate_hz", 10.0, {"Hz", "repeat rate of the command while moving", 1.0, 200.0});
    logic_ = std::make_unique<teach_replay::TurnMoveTeleop>(c);  // valid: declare_table checked it
    cmd_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("teleop/cmd_vel");
    teach_pub_ = ctx.create_publisher<exabot_msgs::msg::TeachCommand>("/teach/command");
    key_sub_ = ctx.create_subscription<std_msgs::msg::String>(
        "teleop/key", QoS::default_profile(), [this](std::shared_ptr<const std_msgs::msg::String> m) { on_word(m->data()); });
    timer_ = ctx.create_wall_timer(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz_)), [this] { tick(); });
  }

  void start() override {
    if (!keyboard_) return;
    if (::isatty(STDIN_FILENO) == 0) {
      ctx_.logger().info("stdin is not a terminal: keyboard off, keys from " + key_sub_->topic() + " only");
      return;
    }
    if (!owns_foreground()) {
      ctx_.logger().info("not in the foreground of its terminal (started with & or by a launcher): keyboard off, "
                         "terminal left alone, keys from " + key_sub_->topic() + " only");
      return;
    }
    if (::tcgetattr(STDIN_FILENO, &saved_termios_) == 0) {
      termios raw = saved_termios_;
      raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));  // ISIG kept: Ctrl-C still stops the executor
      raw.c_cc[VMIN] = 1;
      raw.c_cc[VTIME] = 0;
      if (::tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0) termios_changed_ = true;
    }
    running_ = true;
    reader_ = std::thread([this] { read_keys(); });
    ctx_.logger().info("keys: w forward, a/d turn, s or space stop, +/- speed, b/e start/end segment, m save map; "
                       "hybrid: t start teach, p/o start/end path edge, n name the place");
  }

  void stop() override {
    running_ = false;
    if (reader_.joinable()) reader_.join();
    if (termios_changed_) {
      // Put back even when the executor was moved to the background meanwhile (Ctrl-Z, bg): with
      // SIGTTOU blocked in this thread the terminal takes the call instead of stopping us.
      sigset_t ttou, previous;
      sigemptyset(&ttou);
      sigaddset(&ttou, SIGTTOU);
      ::pthread_sigmask(SIG_BLOCK, &ttou, &previous);
      ::tcsetattr(STDIN_FILENO, TCSANOW, &saved_termios_);
      ::pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    }
    termios_changed_ = false;
    publish_twist(0.0, 0.0);
  }

 private:
  double now_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }

  // This process's group is the foreground of the terminal on stdin (false when stdin is not
  // its controlling terminal).
  static bool owns_foreground() { return ::tcgetpgrp(STDIN_FILENO) == ::getpgrp(); }

  // Keyboard thread: reads bytes and hands them to the executor strand. Moved to the background
  // (Ctrl-Z, bg) it stops reading until it is in the foreground again; SIGTTIN blocked in this
  // thread turns a read that races with that into an error (EIO) instead of a stopped process.
  void read_keys() {
    sigset_t ttin;
    sigemptyset(&ttin);
    sigaddset(&ttin, SIGTTIN);
    ::pthread_sigmask(SIG_BLOCK, &ttin, nullptr);
    while (running_) {
      if (!owns_foreground()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        continue;
      }
      pollfd p{STDIN_FILENO, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0 || (p.revents & POLLIN) == 0) continue;
      char key = 0;
      if (::read(STDIN_FILENO, &key, 1) != 1) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));  // EOF or EIO: keep the topic working
        continue;
      }
      ctx_.post([this, key] { on_key(key); });
    }
  }

  void on_key(char key) {
    if (auto input = teach_replay::teleop_input_from_key(key)) {
      apply(logic_->handle(*input, now_s()));
    } else if (auto cmd = command_from_key(key)) {
      publish_teach(*cmd);
    }
  }

  void on_word(const std::string& word) {
    if (auto input = teach_replay::teleop_input_from_word(word.c_str())) {
      apply(logic_->handle(*input, now_s()));
    } else if (auto cmd = command_from_word(word)) {
      publish_teach(*cmd);
    } else {
      ctx_.logger().warn("unknown word '" + word + "' on " + key_sub_->topic());
    }
  }

  void tick() {
    const auto out = logic_->tick(now_s());
    if (out.motion != teach_replay::TeleopMotion::kStopped || last_motion_ != out.motion) apply(out);
  }

  void apply(const teach_replay::TeleopOutput& out) {
    if (out.teach && teach_commands_) {
      publish_teach(*out.teach == teach_replay::TeachCommand::kStartSegment ? TC::START_SEGMENT : TC::END_SEGMENT);
    }
    // While stopped, a command is sent once (on the transition or on an explicit "stop").
    publish_twist(out.linear_mps, out.angular_radps);
    last_motion_ = out.motion;
  }

  void publish_teach(uint8_t command) {
    exabot_msgs::msg::TeachCommand c;
    c.header().stamp(ctx_.now().to_msg());
    c.command(command);
    if (command == TC::SAVE_MAP) c.argument(map_path_);
    // A name no auto-named place has ("place_<n>" are the mission's): naming twice renames, and
    // it never closes a loop by accident (components/mission/README.md, NAME_PLACE).
    if (command == TC::NAME_PLACE) c.argument("mark_" + std::to_string(++places_named_));
    // START_TEACH without argument: the mission's start_place ("start" by default).
    teach_pub_->publish(std::move(c));
  }

  void publish_twist(double linear_mps, double angular_radps) { cmd_pub_->publish(planar_twist(linear_mps, angular_radps)); }

  Context& ctx_;
  bool keyboard_ = true, teach_commands_ = true;
  std::string map_path_;
  double rate_hz_ = 10.0;
  std::unique_ptr<teach_replay::TurnMoveTeleop> logic_;
  Publisher<geometry_msgs::msg::Twist>::SharedPtr cmd_pub_;
  Publisher<exabot_msgs::msg::TeachCommand>::SharedPtr teach_pub_;
  Subscription<std_msgs::msg::String>::SharedPtr key_sub_;
  Timer::SharedPtr timer_;
  teach_replay::TeleopMotion last_motion_ = teach_replay::TeleopMotion::kStopped;
  std::atomic<bool> running_{false};
  std::thread reader_;
  termios saved_termios_{};
  bool termios_changed_ = false;
  int places_named_ = 0;
};

}  // namespace exabot::teleop

EXABOT_REGISTER_COMPONENT(exabot::teleop::Teleop)
