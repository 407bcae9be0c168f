#pragma once
// Velocity command arbitration (DESIGN.md, like ROS's twist_mux): teleoperation always wins
// while its commands are fresh; otherwise the command of the primitive the mission made
// active (/mission/active_primitive), while fresh; otherwise zero. Middleware-free: times are
// seconds on any monotonic clock, commands plain structs.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "exabot/config/param_table.hpp"

namespace exabot::cmd_mux {

using ConfigError = exabot::config::ConfigError;

struct VelocityCommand {
  double linear_mps = 0.0;     // forward, base_link
  double angular_radps = 0.0;  // counter-clockwise
};

// Ranges, units and descriptions: mux_table() (cmd_mux.cpp).
struct MuxConfig {
  double teleop_timeout_s = 0.5;
  double primitive_timeout_s = 0.5;
  std::vector<std::string> primitives{"path_follower", "landmark_navigator"};
  void validate() const;  // mux_table().validate(*this): throws ConfigError naming the field
};

// The parameter table of MuxConfig (key = field name).
const config::ParamTable<MuxConfig>& mux_table();

enum class Source { kNone, kTeleop, kPrimitive };

struct Selection {
  Source source = Source::kNone;
  std::string name;         // "teleop", the primitive's name, or "" (nothing fresh: zero)
  VelocityCommand command;  // zero when source == kNone; a primitive's is multiplied by speed_scale()
};

// The mission's factor on the primitive's command (/mission/speed_scale, "slow down when lost"):
// the value clamped to [0, 1], NaN as 0 (stop: a broken factor must not drive at full speed);
// `adjusted` when the value was not already in [0, 1] (the shell warns).
struct SpeedScale {
  double scale = 1.0;
  bool adjusted = false;
};
SpeedScale sanitize_speed_scale(double value);

class CmdMux {
 public:
  explicit CmdMux(MuxConfig config = {});  // throws ConfigError

  void teleop(const VelocityCommand& command, double now_s);
  // Returns false for a name not in config.primitives (the command is ignored).
  bool primitive(const std::string& name, const VelocityCommand& command, double now_s);
  // "" (or "none") selects no primitive; an unknown name selects none and returns false.
  bool set_active(const std::string& name);
  const std::string& active() const { return active_; }
  // Multiplies the primitive's command (linear and angular) from now on; teleop is never scaled.
  // `scale` goes through sanitize_speed_scale. 1 until set.
  void set_speed_scale(double scale) { speed_scale_ = sanitize_speed_scale(scale).scale; }
  double speed_scale() const { return speed_scale_; }

  Selection select(double now_s) const;
  const MuxConfig& config() const { return config_; }
  // The timeouts of `config` from the next select() on (a runtime parameter change); the
  // primitives stay those given at construction. Throws ConfigError for an invalid `config`
  // (nothing changes then).
  void set_timeouts(const MuxConfig& config);

 private:
  struct Input {
    VelocityCommand command;
    std::optional<double> stamp_s;
  };
  MuxConfig config_;
  Input teleop_;
  std::vector<Input> primitives_;  // parallel to config_.primitives
  std::string active_;
  int active_index_ = -1;
  double speed_scale_ = 1.0;
};

const char* to_string(Source source);

}  // namespace exabot::cmd_mux
