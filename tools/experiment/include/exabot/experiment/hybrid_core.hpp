// Middleware-free pieces of the hybrid experiments (thesis Ch. 7, issue 13): the scripted
// hybrid teach operator, the lock-step answer when several commanders reach /cmd_vel through
// cmd_mux, the camera fault and small geometry helpers. The operator components
// (src/operator_components.cpp) are thin shells over these.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "exabot/experiment/scenario_core.hpp"

namespace exabot::experiment {

// ---------------------------------------------------------------------------------------------
// Hybrid teaching (thesis 7.2): the operator chooses per stretch which primitive teaches it.

enum class LegKind { kLandmark, kPath };
// "landmark" / "path"; throws ExperimentError naming `field` for anything else.
LegKind parse_leg_kind(const std::string& text, const std::string& field);
const char* to_string(LegKind kind);

struct HybridLeg {
  LegKind kind = LegKind::kLandmark;
  Point2 to;          // where the leg ends (world frame): a landmark leg's corner, a path stretch's end
  std::string place;  // NAME_PLACE at its end ("" = none: the mission auto-names the place)
};

struct HybridTeachConfig {
  TeachDriverConfig landmark;     // turn-move driving of the landmark legs (ScriptedTeachDriver)
  // A path leg ends (END_PATH_EDGE) at the first frame the true position is within this of the
  // leg's end and not behind it along the robot's heading, (0, 10] m.
  double path_end_radius_m = 1.0;
  void validate() const;  // throws ExperimentError naming the field
};

enum class HybridAction { kNone, kStartTeach, kStartSegment, kEndSegment, kStartPathEdge, kEndPathEdge, kNamePlace, kSaveMap };
const char* to_string(HybridAction action);

struct HybridStep {
  HybridAction action = HybridAction::kNone;
  std::string argument;     // START_TEACH / NAME_PLACE: the place name
  // true: the operator commands the robot (teleop) with linear/angular; false: it leaves the
  // robot to the active primitive (a path leg: the path follower drives).
  bool teleop = true;
  double linear_mps = 0.0, angular_radps = 0.0;
  bool done = false;        // SAVE_MAP was asked for: nothing left to do
  int leg = 0;              // index of the current leg
};

// The scripted hybrid teach operator (a person who sees the marked route): START_TEACH at the
// start place, then leg by leg: consecutive landmark legs are driven turn-move style by a
// ScriptedTeachDriver (turn in place, START_SEGMENT, follow the leg on the true pose,
// END_SEGMENT, stand still); a path leg is START_PATH_EDGE, the path follower drives (no teleop)
// until the true pose reaches the leg's end, END_PATH_EDGE, stand still settle_s; NAME_PLACE
// after a leg whose place is named; SAVE_MAP at the end. One action per step: the caller carries
// it out and waits until it took effect (mapper started/ended, mission state) before the next
// update(); until then it answers the robot with teleop zero.
class HybridTeachDriver {
 public:
  // start: the route's first point (the teach starts there, facing its first leg); >= 1 leg;
  // every leg >= 0.1 m long. Throws ExperimentError naming the leg.
  HybridTeachDriver(Point2 start, std::string start_place, std::vector<HybridLeg> legs, const HybridTeachConfig& config);
  HybridStep update(double time_s, double x_m, double y_m, double yaw_rad);
  const std::vector<HybridLeg>& legs() const { return legs_; }

 private:
  enum class State { kStartTeach, kSettle, kChain, kPathStart, kPathDrive, kPathSettle, kSave, kDone };
  void begin_group(double time_s);  // the group of legs starting at leg_
  Point2 leg_start(int leg) const;

  Point2 start_;
  std::string start_place_;
  std::vector<HybridLeg> legs_;
  HybridTeachConfig config_;
  State state_ = State::kStartTeach;
  int leg_ = 0;             // current leg
  int chain_first_ = 0;     // first leg of the current landmark chain
  std::optional<ScriptedTeachDriver> chain_;
  std::string pending_name_;  // NAME_PLACE due at the next step
  double since_s_ = -1.0;
};

// ---------------------------------------------------------------------------------------------
// Lock-step through cmd_mux (tools/experiment/README.md, "Lock-step in the hybrid compositions")

enum class CommandSource { kNone, kTeleop, kPathFollower, kLandmarkNavigator };
// "" / "none" -> kNone, "path_follower", "landmark_navigator", "teleop"; nullopt for other names.
std::optional<CommandSource> parse_source(const std::string& name);
const char* to_string(CommandSource source);

struct PlanarCommand {
  double linear_mps = 0.0, angular_radps = 0.0;
};

// Decides when the simulator's lock-step gate may open (the experiment operator then publishes
// one answer on the simulator's gate topic). The simulator waits after every camera frame and
// every /odom for one answer; with cmd_mux between the commanders and robot_io, the answer must
// come once robot_io has the command that the frame (or /odom) caused: the selected source
// (teleop while the operator commands, else the mission's active primitive) answered the event,
// and cmd_mux's latest /cmd_vel equals that answer (x speed_scale for a primitive; zero when
// nothing is selected). Comparing values, not counting messages, makes cmd_mux's wall-clock
// republishing harmless: an equal value changes nothing for robot_io, and a stale one is waited
// out. path_follower answers every frame; landmark_navigator, while it runs (from its first
// "turning" status until it reports done/failed/idle), every frame and every /odom. The mission
// is not awaited: it answers no event, so its switches (a path edge done by odometry, slowed,
// lost) take effect a few PID periods apart from run to run (tools/experiment/README.md).
// At most one event is pending; a new event drops an unanswered one (its gate timed out). A
// navigator command that arrives while nothing is pending answers the next /odom (robot_io's
// /odom may reach the navigator, and its answer the operator, before the /odom itself does).
class LockstepGate {
 public:
  explicit LockstepGate(double tolerance = 1e-4);

  void frame(std::int64_t stamp_ns);  // a camera frame was published (its true pose arrived)
  void odom(std::int64_t stamp_ns);   // an /odom arrived
  // The operator's own readiness for the pending frame (e.g. the mapper reported it and a teach
  // command took effect); frames need it when the shell asked for it with hold_frames(true).
  void hold_frames(bool hold) { hold_frames_ = hold; }
  void frame_ready();
  // The operator commands the robot itself (teleop) with `c`, or leaves it (nullopt).
  void teleop(std::optional<PlanarCommand> c);
  void primitive_command(CommandSource source, PlanarCommand c);
  void active_primitive(CommandSource source);
  void speed_scale(double scale);
  void navigator_running(bool running);
  void mux_output(PlanarCommand c);

  // 1 when the pending event may be answered now (it is then cleared), else 0.
  int take_answer();

  CommandSource expected_source() const;
  PlanarCommand expected_command() const;
  std::uint64_t dropped() const { return dropped_; }  // events replaced before they were answered
  bool pending() const { return pending_.has_value(); }
  // What the pending event still waits for (diagnostics), "" when none is pending.
  std::string waiting_for() const;

 private:
  enum class Event { kFrame, kOdom };
  struct Pending {
    Event event;
    std::int64_t stamp_ns;
    bool ready = false;             // frame: the operator's own readiness
    bool path_answered = false;     // path_follower published since the event
    bool nav_answered = false;      // landmark_navigator published since the event
  };
  void open(Event e, std::int64_t stamp_ns);
  bool equal(const PlanarCommand& a, const PlanarCommand& b) const;

  double tolerance_;
  bool hold_frames_ = false;
  std::optional<Pending> pending_;
  std::optional<PlanarCommand> teleop_;
  PlanarCommand path_cmd_, nav_cmd_, mux_;
  bool have_mux_ = false;
  CommandSource active_ = CommandSource::kNone;
  double scale_ = 1.0;
  bool navigator_running_ = false;
  bool nav_credit_ = false;  // a landmark_navigator command came while no event was pending
  std::uint64_t dropped_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Camera fault and helpers

// The camera fault of a frame: brightness factor (1 = none) applied to every byte of an 8-bit
// image in place (rounded, saturated). factor in [0, 1].
void darken(std::vector<std::uint8_t>& data, double factor);

// Bytes of the regular files below `dir` (recursively); throws ExperimentError when it is not a
// directory.
std::uintmax_t directory_bytes(const std::filesystem::path& dir);

// Length of a polyline (open), m.
double polyline_length_m(const std::vector<Point2>& points);

}  // namespace exabot::experiment
