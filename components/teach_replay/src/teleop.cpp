#include "exabot/teach_replay/teleop.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace exabot::teach_replay {

std::optional<TeleopInput> teleop_input_from_key(char key) {
  switch (key) {
    case 'w': case 'W': case 'k': return TeleopInput::kForward;
    case 'a': case 'A': case 'h': return TeleopInput::kTurnLeft;
    case 'd': case 'D': case 'l': return TeleopInput::kTurnRight;
    case 's': case 'S': case ' ': return TeleopInput::kStop;
    case '+': return TeleopInput::kFaster;
    case '-': return TeleopInput::kSlower;
    default: return std::nullopt;
  }
}

std::optional<TeleopInput> teleop_input_from_word(const char* word) {
  if (word == nullptr) return std::nullopt;
  static constexpr std::pair<const char*, TeleopInput> kWords[] = {
      {"forward", TeleopInput::kForward}, {"left", TeleopInput::kTurnLeft}, {"right", TeleopInput::kTurnRight},
      {"stop", TeleopInput::kStop},       {"faster", TeleopInput::kFaster}, {"slower", TeleopInput::kSlower}};
  for (const auto& [name, input] : kWords) {
    if (std::strcmp(word, name) == 0) return input;
  }
  return std::nullopt;
}

const config::ParamTable<TeleopConfig>& teleop_table() {
  static const auto table =
      config::ParamTable<TeleopConfig>()
          .add("forward_speed_mps", [](auto& c) -> auto& { return c.forward_speed_mps; },
               ParamInfo("m/s", "initial forward speed (at most max_forward_speed_mps)").above(0.0).at_most(1.3))
          .add("max_forward_speed_mps", [](auto& c) -> auto& { return c.max_forward_speed_mps; },
               ParamInfo("m/s", "limit of 'faster' (ExaBot top speed ~1.3 m/s, thesis Ch. 3)").above(0.0).at_most(1.3))
          .add("speed_step_mps", [](auto& c) -> auto& { return c.speed_step_mps; },
               ParamInfo("m/s", "step of 'faster' and 'slower'").above(0.0).at_most(0.5))
          .add("turn_speed_radps", [](auto& c) -> auto& { return c.turn_speed_radps; },
               ParamInfo("rad/s", "speed of turns in place").above(0.0).at_most(3.0))
          .add("input_timeout_s", [](auto& c) -> auto& { return c.input_timeout_s; },
               {"s", "a turn stops when no input came for this long (key repeat as dead-man); 0 = never", 0.0, 10.0})
          .check([](const TeleopConfig& c) {
            if (c.forward_speed_mps > c.max_forward_speed_mps) {
              throw config::ConfigError("forward_speed_mps", "is above max_forward_speed_mps");
            }
          });
  return table;
}

void TeleopConfig::validate() const { teleop_table().validate(*this); }

TurnMoveTeleop::TurnMoveTeleop(const TeleopConfig& config) : config_(config), speed_mps_(config.forward_speed_mps) {
  config_.validate();
}

TeleopOutput TurnMoveTeleop::output(std::optional<TeachCommand> teach) const {
  TeleopOutput out;
  out.motion = motion_;
  out.teach = teach;
  switch (motion_) {
    case TeleopMotion::kForward: out.linear_mps = speed_mps_; break;
    case TeleopMotion::kTurningLeft: out.angular_radps = config_.turn_speed_radps; break;
    case TeleopMotion::kTurningRight: out.angular_radps = -config_.turn_speed_radps; break;
    case TeleopMotion::kStopped: break;
  }
  return out;
}

TeleopOutput TurnMoveTeleop::handle(TeleopInput input, double now_s) {
  last_input_s_ = now_s;
  const bool was_forward = motion_ == TeleopMotion::kForward;
  std::optional<TeachCommand> teach;
  switch (input) {
    case TeleopInput::kForward:
      if (!was_forward) teach = TeachCommand::kStartSegment;
      motion_ = TeleopMotion::kForward;
      break;
    case TeleopInput::kTurnLeft:
    case TeleopInput::kTurnRight:
      // Turn-move: a turn always stops the forward drive first, which ends the segment.
      if (was_forward) teach = TeachCommand::kEndSegment;
      motion_ = input == TeleopInput::kTurnLeft ? TeleopMotion::kTurningLeft : TeleopMotion::kTurningRight;
      break;
    case TeleopInput::kStop:
      if (was_forward) teach = TeachCommand::kEndSegment;
      motion_ = TeleopMotion::kStopped;
      break;
    case TeleopInput::kFaster:
      speed_mps_ = std::min(speed_mps_ + config_.speed_step_mps, config_.max_forward_speed_mps);
      break;
    case TeleopInput::kSlower:
      // Never down to 0: stopping is an explicit command because it ends the segment.
      speed_mps_ = std::max(speed_mps_ - config_.speed_step_mps, config_.speed_step_mps);
      break;
  }
  return output(teach);
}

TeleopOutput TurnMoveTeleop::tick(double now_s) {
  const bool turning = motion_ == TeleopMotion::kTurningLeft || motion_ == TeleopMotion::kTurningRight;
  if (turning && config_.input_timeout_s > 0.0 && now_s - last_input_s_ > config_.input_timeout_s) {
    motion_ = TeleopMotion::kStopped;
  }
  return output(std::nullopt);
}

}  // namespace exabot::teach_replay
