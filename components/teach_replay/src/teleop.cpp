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

void TeleopConfig::validate() const {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v > lo && v <= hi; };
  if (!in(max_forward_speed_mps, 0.0, 1.3)) throw ConfigError("max_forward_speed_mps: must be in (0, 1.3]");
  if (!in(forward_speed_mps, 0.0, max_forward_speed_mps)) {
    throw ConfigError("forward_speed_mps: must be in (0, max_forward_speed_mps]");
  }
  if (!in(speed_step_mps, 0.0, 0.5)) throw ConfigError("speed_step_mps: must be in (0, 0.5]");
  if (!in(turn_speed_radps, 0.0, 3.0)) throw ConfigError("turn_speed_radps: must be in (0, 3]");
  if (!std::isfinite(input_timeout_s) || input_timeout_s < 0.0 || input_timeout_s > 10.0) {
    throw ConfigError("input_timeout_s: must be in [0, 10]");
  }
}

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
