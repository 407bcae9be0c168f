#include "exabot/cmd_mux/cmd_mux.hpp"

#include <algorithm>
#include <cmath>

namespace exabot::cmd_mux {

const config::ParamTable<MuxConfig>& mux_table() {
  static const auto table =
      config::ParamTable<MuxConfig>()
          .add("teleop_timeout_s", [](auto& c) -> auto& { return c.teleop_timeout_s; },
               ParamInfo("s", "teleop wins for this long after its last command").above(0.0).at_most(60.0))
          .add("primitive_timeout_s", [](auto& c) -> auto& { return c.primitive_timeout_s; },
               ParamInfo("s", "a primitive's command older than this is stale (zero)").above(0.0).at_most(60.0))
          .add("primitives", [](auto& c) -> auto& { return c.primitives; },
               ParamInfo("", "primitive names, unique, not \"teleop\"/\"none\"; each is read on <name>/cmd_vel"))
          .check([](const MuxConfig& c) {
            for (std::size_t i = 0; i < c.primitives.size(); ++i) {
              const std::string& p = c.primitives[i];
              if (p.empty() || p == "teleop" || p == "none") {
                throw ConfigError("primitives", "'" + p + "' is not a valid primitive name");
              }
              const auto end = c.primitives.begin() + static_cast<std::ptrdiff_t>(i);
              if (std::find(c.primitives.begin(), end, p) != end) {
                throw ConfigError("primitives", "'" + p + "' is listed twice");
              }
            }
          });
  return table;
}

void MuxConfig::validate() const { mux_table().validate(*this); }

CmdMux::CmdMux(MuxConfig config) : config_(std::move(config)) {
  config_.validate();
  primitives_.resize(config_.primitives.size());
}

void CmdMux::set_timeouts(const MuxConfig& config) {
  config.validate();
  config_.teleop_timeout_s = config.teleop_timeout_s;
  config_.primitive_timeout_s = config.primitive_timeout_s;
}

void CmdMux::teleop(const VelocityCommand& command, double now_s) { teleop_ = Input{command, now_s}; }

bool CmdMux::primitive(const std::string& name, const VelocityCommand& command, double now_s) {
  const auto it = std::find(config_.primitives.begin(), config_.primitives.end(), name);
  if (it == config_.primitives.end()) return false;
  primitives_[static_cast<std::size_t>(it - config_.primitives.begin())] = Input{command, now_s};
  return true;
}

bool CmdMux::set_active(const std::string& name) {
  if (name.empty() || name == "none") {
    active_.clear();
    active_index_ = -1;
    return true;
  }
  const auto it = std::find(config_.primitives.begin(), config_.primitives.end(), name);
  if (it == config_.primitives.end()) {
    active_.clear();
    active_index_ = -1;
    return false;
  }
  active_ = name;
  active_index_ = static_cast<int>(it - config_.primitives.begin());
  return true;
}

Selection CmdMux::select(double now_s) const {
  // A stamp in the future (clock jump) counts as fresh; age is measured forward only.
  auto fresh = [now_s](const Input& in, double timeout_s) {
    return in.stamp_s.has_value() && now_s - *in.stamp_s <= timeout_s;
  };
  Selection s;
  if (fresh(teleop_, config_.teleop_timeout_s)) {
    s.source = Source::kTeleop;
    s.name = "teleop";
    s.command = teleop_.command;
  } else if (active_index_ >= 0 && fresh(primitives_[static_cast<std::size_t>(active_index_)], config_.primitive_timeout_s)) {
    s.source = Source::kPrimitive;
    s.name = active_;
    s.command = primitives_[static_cast<std::size_t>(active_index_)].command;
    s.command.linear_mps *= speed_scale_;
    s.command.angular_radps *= speed_scale_;
  }
  return s;
}

SpeedScale sanitize_speed_scale(double value) {
  if (std::isnan(value)) return {0.0, true};
  if (value < 0.0) return {0.0, true};
  if (value > 1.0) return {1.0, true};
  return {value, false};
}

const char* to_string(Source source) {
  switch (source) {
    case Source::kNone: return "none";
    case Source::kTeleop: return "teleop";
    case Source::kPrimitive: return "primitive";
  }
  return "none";
}

}  // namespace exabot::cmd_mux
