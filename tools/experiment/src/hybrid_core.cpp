#include "exabot/experiment/hybrid_core.hpp"

#include <algorithm>
#include <cmath>
#include <system_error>

namespace exabot::experiment {

namespace {
void require(bool ok, const std::string& field, const std::string& reason) {
  if (!ok) throw ExperimentError("experiment." + field + ": " + reason);
}
double distance(Point2 a, Point2 b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }
}  // namespace

// ---------------------------------------------------------------------------------------------
// Hybrid teaching

LegKind parse_leg_kind(const std::string& text, const std::string& field) {
  if (text == "landmark") return LegKind::kLandmark;
  if (text == "path") return LegKind::kPath;
  throw ExperimentError("experiment." + field + ": '" + text + "' is not a leg kind (landmark, path)");
}

const char* to_string(LegKind kind) { return kind == LegKind::kPath ? "path" : "landmark"; }

const char* to_string(HybridAction action) {
  switch (action) {
    case HybridAction::kNone: return "none";
    case HybridAction::kStartTeach: return "START_TEACH";
    case HybridAction::kStartSegment: return "START_SEGMENT";
    case HybridAction::kEndSegment: return "END_SEGMENT";
    case HybridAction::kStartPathEdge: return "START_PATH_EDGE";
    case HybridAction::kEndPathEdge: return "END_PATH_EDGE";
    case HybridAction::kNamePlace: return "NAME_PLACE";
    case HybridAction::kSaveMap: return "SAVE_MAP";
  }
  return "none";
}

void HybridTeachConfig::validate() const {
  landmark.validate();
  require(path_end_radius_m > 0 && path_end_radius_m <= 10, "path_end_radius_m", "must be in (0, 10]");
}

HybridTeachDriver::HybridTeachDriver(Point2 start, std::string start_place, std::vector<HybridLeg> legs,
                                     const HybridTeachConfig& config)
    : start_(start), start_place_(std::move(start_place)), legs_(std::move(legs)), config_(config) {
  config_.validate();
  require(!legs_.empty(), "route", "needs at least one leg");
  for (std::size_t i = 0; i < legs_.size(); ++i) {
    const double d = distance(leg_start(static_cast<int>(i)), legs_[i].to);
    require(d >= 0.1, "route", "leg " + std::to_string(i) + " is " + std::to_string(d) + " m long (< 0.1 m)");
  }
}

Point2 HybridTeachDriver::leg_start(int leg) const { return leg == 0 ? start_ : legs_[static_cast<std::size_t>(leg - 1)].to; }

void HybridTeachDriver::begin_group(double time_s) {
  since_s_ = time_s;
  if (leg_ >= static_cast<int>(legs_.size())) {
    state_ = State::kSave;
    return;
  }
  if (legs_[static_cast<std::size_t>(leg_)].kind == LegKind::kPath) {
    state_ = State::kPathStart;
    return;
  }
  // The chain of consecutive landmark legs from leg_, driven by one ScriptedTeachDriver (its
  // own settle, turn, segment, settle per leg).
  std::vector<Point2> waypoints{leg_start(leg_)};
  for (std::size_t i = static_cast<std::size_t>(leg_); i < legs_.size() && legs_[i].kind == LegKind::kLandmark; ++i) {
    waypoints.push_back(legs_[i].to);
  }
  chain_.emplace(std::move(waypoints), config_.landmark);
  chain_first_ = leg_;
  state_ = State::kChain;
}

HybridStep HybridTeachDriver::update(double time_s, double x_m, double y_m, double yaw_rad) {
  HybridStep out;
  if (since_s_ < 0) since_s_ = time_s;
  out.leg = std::min(leg_, static_cast<int>(legs_.size()) - 1);
  // A name is given in its own step, after the leg's end took effect.
  if (!pending_name_.empty()) {
    out.action = HybridAction::kNamePlace;
    out.argument = pending_name_;
    pending_name_.clear();
    return out;
  }
  switch (state_) {
    case State::kStartTeach:
      out.action = HybridAction::kStartTeach;
      out.argument = start_place_;
      state_ = State::kSettle;
      since_s_ = time_s;
      break;
    case State::kSettle:  // standing still settle_s after START_TEACH (a chain settles by itself)
      if (leg_ < static_cast<int>(legs_.size()) && legs_[static_cast<std::size_t>(leg_)].kind == LegKind::kLandmark) {
        begin_group(time_s);
        return update(time_s, x_m, y_m, yaw_rad);
      }
      if (time_s - since_s_ >= config_.landmark.settle_s) begin_group(time_s);
      break;
    case State::kChain: {
      const TeachStep s = chain_->update(time_s, x_m, y_m, yaw_rad);
      const int leg = chain_first_ + s.leg;
      out.leg = std::min(leg, static_cast<int>(legs_.size()) - 1);
      out.linear_mps = s.linear_mps;
      out.angular_radps = s.angular_radps;
      if (s.action == TeachAction::kStartSegment) out.action = HybridAction::kStartSegment;
      if (s.action == TeachAction::kEndSegment) {
        out.action = HybridAction::kEndSegment;
        pending_name_ = legs_[static_cast<std::size_t>(leg)].place;
      }
      if (s.done) {
        leg_ = chain_first_ + chain_->legs();
        chain_.reset();
        begin_group(time_s);
        out.linear_mps = out.angular_radps = 0.0;
      }
      break;
    }
    case State::kPathStart:
      out.action = HybridAction::kStartPathEdge;
      state_ = State::kPathDrive;
      since_s_ = time_s;
      break;
    case State::kPathDrive: {
      const Point2 end = legs_[static_cast<std::size_t>(leg_)].to;
      const double ahead = (x_m - end.x_m) * std::cos(yaw_rad) + (y_m - end.y_m) * std::sin(yaw_rad);
      if (distance({x_m, y_m}, end) <= config_.path_end_radius_m && ahead >= 0.0) {
        out.action = HybridAction::kEndPathEdge;  // teleop zero from here: the robot stops
        pending_name_ = legs_[static_cast<std::size_t>(leg_)].place;
        state_ = State::kPathSettle;
        since_s_ = time_s;
      } else {
        out.teleop = false;  // the path follower drives
      }
      break;
    }
    case State::kPathSettle:
      if (time_s - since_s_ >= config_.landmark.settle_s) {
        ++leg_;
        begin_group(time_s);
        if (state_ == State::kChain) return update(time_s, x_m, y_m, yaw_rad);
      }
      break;
    case State::kSave:
      out.action = HybridAction::kSaveMap;
      state_ = State::kDone;
      out.done = true;
      break;
    case State::kDone:
      out.done = true;
      break;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Lock-step gate

std::optional<CommandSource> parse_source(const std::string& name) {
  if (name.empty() || name == "none") return CommandSource::kNone;
  if (name == "path_follower") return CommandSource::kPathFollower;
  if (name == "landmark_navigator") return CommandSource::kLandmarkNavigator;
  if (name == "teleop") return CommandSource::kTeleop;
  return std::nullopt;
}

const char* to_string(CommandSource source) {
  switch (source) {
    case CommandSource::kNone: return "";
    case CommandSource::kTeleop: return "teleop";
    case CommandSource::kPathFollower: return "path_follower";
    case CommandSource::kLandmarkNavigator: return "landmark_navigator";
  }
  return "";
}

LockstepGate::LockstepGate(double tolerance) : tolerance_(tolerance) {}

void LockstepGate::open(Event e, std::int64_t stamp_ns) {
  if (pending_) ++dropped_;
  pending_ = Pending{e, stamp_ns};
  // robot_io hands each /odom to its subscribers one after the other: landmark_navigator (made
  // before the operator) may answer it before the operator even got it. Such an answer, come
  // while nothing was pending, belongs to this /odom. (Frames reach the primitives only through
  // the operator's camera relay, after their event.)
  if (e == Event::kOdom && nav_credit_) pending_->nav_answered = true;
  nav_credit_ = false;
}

void LockstepGate::frame(std::int64_t stamp_ns) { open(Event::kFrame, stamp_ns); }
void LockstepGate::odom(std::int64_t stamp_ns) { open(Event::kOdom, stamp_ns); }

void LockstepGate::frame_ready() {
  if (pending_ && pending_->event == Event::kFrame) pending_->ready = true;
}

void LockstepGate::teleop(std::optional<PlanarCommand> c) { teleop_ = c; }

void LockstepGate::primitive_command(CommandSource source, PlanarCommand c) {
  if (source == CommandSource::kPathFollower) path_cmd_ = c;
  if (source == CommandSource::kLandmarkNavigator) nav_cmd_ = c;
  if (!pending_) {
    if (source == CommandSource::kLandmarkNavigator) nav_credit_ = true;
    return;
  }
  if (source == CommandSource::kPathFollower) pending_->path_answered = true;
  if (source == CommandSource::kLandmarkNavigator) pending_->nav_answered = true;
}

void LockstepGate::active_primitive(CommandSource source) { active_ = source; }
void LockstepGate::speed_scale(double scale) { scale_ = scale; }
void LockstepGate::navigator_running(bool running) { navigator_running_ = running; }

void LockstepGate::mux_output(PlanarCommand c) {
  mux_ = c;
  have_mux_ = true;
}

CommandSource LockstepGate::expected_source() const { return teleop_ ? CommandSource::kTeleop : active_; }

PlanarCommand LockstepGate::expected_command() const {
  switch (expected_source()) {
    case CommandSource::kTeleop: return *teleop_;
    case CommandSource::kPathFollower: return {path_cmd_.linear_mps * scale_, path_cmd_.angular_radps * scale_};
    case CommandSource::kLandmarkNavigator: return {nav_cmd_.linear_mps * scale_, nav_cmd_.angular_radps * scale_};
    case CommandSource::kNone: break;
  }
  return {};
}

bool LockstepGate::equal(const PlanarCommand& a, const PlanarCommand& b) const {
  return std::abs(a.linear_mps - b.linear_mps) <= tolerance_ && std::abs(a.angular_radps - b.angular_radps) <= tolerance_;
}

int LockstepGate::take_answer() {
  if (!pending_) return 0;
  const Pending& p = *pending_;
  const CommandSource source = expected_source();
  if (p.event == Event::kFrame) {
    if (hold_frames_ && !p.ready) return 0;
    if (source == CommandSource::kPathFollower && !p.path_answered) return 0;
    if (source == CommandSource::kLandmarkNavigator && navigator_running_ && !p.nav_answered) return 0;
  } else {
    if (source == CommandSource::kLandmarkNavigator && navigator_running_ && !p.nav_answered) return 0;
  }
  // Before cmd_mux's first output robot_io holds zero (its start value).
  const PlanarCommand have = have_mux_ ? mux_ : PlanarCommand{};
  if (!equal(have, expected_command())) return 0;
  pending_.reset();
  return 1;
}

std::string LockstepGate::waiting_for() const {
  if (!pending_) return "";
  const PlanarCommand e = expected_command();
  const PlanarCommand have = have_mux_ ? mux_ : PlanarCommand{};
  std::string s = std::string(pending_->event == Event::kFrame ? "frame" : "odom") + " " + std::to_string(pending_->stamp_ns) +
                  ": expected source '" + to_string(expected_source()) + "' (" + std::to_string(e.linear_mps) + ", " +
                  std::to_string(e.angular_radps) + "), cmd_mux (" + std::to_string(have.linear_mps) + ", " +
                  std::to_string(have.angular_radps) + "), scale " + std::to_string(scale_) + ", ready " +
                  (pending_->ready ? "yes" : "no") + ", path answered " + (pending_->path_answered ? "yes" : "no") +
                  ", navigator answered " + (pending_->nav_answered ? "yes" : "no") + " (running " +
                  (navigator_running_ ? "yes" : "no") + ")";
  return s;
}

// ---------------------------------------------------------------------------------------------
// Helpers

void darken(std::vector<std::uint8_t>& data, double factor) {
  const double f = std::clamp(factor, 0.0, 1.0);
  for (auto& b : data) b = static_cast<std::uint8_t>(std::lround(b * f));
}

std::uintmax_t directory_bytes(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw ExperimentError("cannot measure '" + dir.string() + "': not a directory");
  std::uintmax_t total = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) total += entry.file_size();
  }
  return total;
}

double polyline_length_m(const std::vector<Point2>& points) {
  double len = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) len += distance(points[i - 1], points[i]);
  return len;
}

}  // namespace exabot::experiment
