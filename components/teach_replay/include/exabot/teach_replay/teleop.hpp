#pragma once
// Turn-move teleoperation for teaching (thesis 5.3.3): the operator either drives forward or
// turns in place, never both. Starting to drive forward starts a segment; stopping or turning
// ends it. This is the logic only; the keyboard terminal and the topic shell feed it inputs.

#include <optional>

#include "exabot/config/param_table.hpp"
#include "exabot/teach_replay/config.hpp"
#include "exabot/teach_replay/teacher.hpp"

namespace exabot::teach_replay {

enum class TeleopInput { kForward, kTurnLeft, kTurnRight, kStop, kFaster, kSlower };

// Keys: w / W / 'k' forward, a / 'h' turn left, d / 'l' turn right, s / space stop,
// + faster, - slower. Other keys: nullopt.
std::optional<TeleopInput> teleop_input_from_key(char key);
// Topic words: "forward", "left", "right", "stop", "faster", "slower".
std::optional<TeleopInput> teleop_input_from_word(const char* word);

// Ranges, units and descriptions: teleop_table() (teleop.cpp).
struct TeleopConfig {
  double forward_speed_mps = 0.2;      // initial forward speed, at most max_forward_speed_mps
  double max_forward_speed_mps = 0.6;  // ExaBot top speed ~1.3 m/s (thesis Ch. 3)
  double speed_step_mps = 0.05;        // faster/slower step
  double turn_speed_radps = 0.5;       // turning in place
  double input_timeout_s = 0.0;        // a turn stops when no input came for this long (key
                                       // repeat as dead-man); 0 = never. Forward motion keeps
                                       // going (a segment is one straight drive)
  // teleop_table().validate(*this): throws exabot::config::ConfigError naming the key.
  void validate() const;
};

const config::ParamTable<TeleopConfig>& teleop_table();

enum class TeleopMotion { kStopped, kForward, kTurningLeft, kTurningRight };

struct TeleopOutput {
  TeleopMotion motion = TeleopMotion::kStopped;
  double linear_mps = 0.0;
  double angular_radps = 0.0;
  std::optional<TeachCommand> teach;  // emitted on the transition that caused it
};

class TurnMoveTeleop {
 public:
  explicit TurnMoveTeleop(const TeleopConfig& config = {});  // throws exabot::config::ConfigError
  // now_s: monotonic time in seconds (for the timeout).
  TeleopOutput handle(TeleopInput input, double now_s);
  // Periodic tick: applies the timeout; never emits kStartSegment.
  TeleopOutput tick(double now_s);
  TeleopMotion motion() const { return motion_; }
  double forward_speed_mps() const { return speed_mps_; }

 private:
  TeleopOutput output(std::optional<TeachCommand> teach) const;
  TeleopConfig config_;
  TeleopMotion motion_ = TeleopMotion::kStopped;
  double speed_mps_;
  double last_input_s_ = 0.0;
};

}  // namespace exabot::teach_replay
