#pragma once
// The plain inputs and outputs of the hybrid mission sequencer (thesis Ch. 7): what the shell
// turns topics into and what it turns back into topics. No middleware; times are seconds on the
// clock the shell passes (the context clock: simulated time under use_sim_time).

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "exabot/maps/topological_map.hpp"

namespace exabot::mission {

// The TeachCommand kinds (idl/exabot_msgs/msg/TeachCommand.idl, same numbers).
enum class CommandKind : std::uint8_t {
  kStartSegment = 1,
  kEndSegment = 2,
  kSaveMap = 3,
  kStartPathEdge = 4,
  kEndPathEdge = 5,
  kAddPathEdge = 6,
  kStartReplay = 7,
  kStop = 8,
  kNamePlace = 9,
  kStartTeach = 10,
};
// nullopt for a number that is no TeachCommand kind.
std::optional<CommandKind> command_kind(std::uint8_t value);
const char* to_string(CommandKind kind);  // "START_SEGMENT", ...

struct Command {
  CommandKind kind = CommandKind::kStop;
  std::string argument;  // place name, map directory (kind-specific; see the TeachCommand IDL)
  double length_m = 0.0; // ADD_PATH_EDGE: the edge's length, m
};

// /odom as the shell integrates it.
struct Odometry {
  double odometer_m = 0.0;   // planar path length since the shell's first pose, m (never decreases)
  double heading_rad = 0.0;  // yaw in the odometry frame, (-pi, pi]
  double x_m = 0.0;
  double y_m = 0.0;
};

// /landmark_navigator/status (LandmarkNavStatus).
struct NavigatorStatus {
  std::string state;            // "idle", "turning", "following", "done", "failed"
  double confidence = 0.0;      // 0..1; meaningful while "following" (0 while turning)
  std::uint32_t segment_index = 0;  // index in the edge_ids of the START_REPLAY being run
  std::uint32_t segment_count = 0;
  double distance_m = 0.0;
};

// /path_follower/detection (PathDetection).
struct PathDetection {
  bool found = false;           // false counts as confidence 0
  double confidence = 0.0;      // 0..1, fraction of the ROI inside the path region
  std::string status;           // "ok", "no_path", ...
};

// /path_follower/model (PathModel): the kept mixture elements of a frame.
using PathModel = std::vector<maps::PathGaussian>;

// /landmark_mapper/status (LandmarkTeachStatus), the fields the mission uses.
struct MapperStatus {
  std::string event;            // "frame", "idle", "started", "ended", "saved", "save_failed", ...
  bool learning = false;        // a segment is open in the mapper
  std::uint32_t segments = 0;   // finished segments in the mapper's map
  std::uint64_t frames_processed = 0;
  std::string saved_path;       // directory last written
};

enum class State { kIdle, kTeaching, kReplaying, kGoing, kSlowed, kLost, kDone, kFailed, kStopped };
const char* to_string(State state);  // the MissionStatus.state names

enum class Primitive { kNone, kPathFollower, kLandmarkNavigator };
const char* to_string(Primitive primitive);  // "", "path_follower", "landmark_navigator"

enum class LogLevel { kDebug, kInfo, kWarn, kError };

// ---- Actions: what the shell does, in the order given.

struct SetPrimitive {       // /mission/active_primitive (latched)
  Primitive primitive = Primitive::kNone;
};
struct SetSpeedScale {      // /mission/speed_scale (latched), 0..1
  double scale = 1.0;
};
struct MapperCommand {      // /mission/mapper_command
  CommandKind kind = CommandKind::kStop;  // START_SEGMENT, END_SEGMENT, SAVE_MAP, STOP
  std::string argument;                   // SAVE_MAP: the staging directory
};
struct NavigatorCommand {   // /mission/navigator_command
  enum class Kind { kStartReplay, kStop };
  Kind kind = Kind::kStop;
  std::string map_dir;                    // kStartReplay: the hybrid map's directory
  std::vector<maps::EdgeId> edge_ids;     // consecutive landmark edges, in driving order
  double azimuth_offset_rad = 0.0;        // added to each replayed azimuth (odometry drift)
};
struct SeedModel {          // /path_follower/seed_model; an empty model clears the seed
  PathModel model;
};
struct PlannedRoute {       // /mission/route (latched)
  std::string goal;                        // "" for a replay of the map's chain
  std::vector<maps::EdgeId> edge_ids;
  std::vector<std::string> places;         // edge_ids.size() + 1 names
  std::vector<Primitive> primitives;       // per edge
  double length_m = 0.0;
  std::uint32_t replans = 0;
};
struct LogLine {
  LogLevel level = LogLevel::kInfo;
  std::string text;
};
// Build the hybrid map and save it: the shell loads the landmark_mapper's map from
// `staging_dir` (none when empty: no landmark stretch was taught), calls
// MissionSequencer::build_hybrid_map with it, writes the result with maps::save_map to `dir`
// and reports map_saved() or map_save_failed().
struct SaveHybridMap {
  std::string dir;
  std::string staging_dir;
};
// Load the map directory `dir` (maps::load_map) and report map_loaded() or map_load_failed().
struct LoadMap {
  std::string dir;
};

using Action = std::variant<SetPrimitive, SetSpeedScale, MapperCommand, NavigatorCommand, SeedModel, PlannedRoute,
                            LogLine, SaveHybridMap, LoadMap>;
using Actions = std::vector<Action>;

// /mission/status (MissionStatus), see the IDL for each field.
struct Status {
  State state = State::kIdle;
  Primitive primitive = Primitive::kNone;
  std::uint32_t edge_index = 0;
  std::uint32_t edge_count = 0;
  std::uint32_t edge_id = 0;
  std::string from_place;
  std::string to_place;
  double edge_distance_m = 0.0;
  double edge_length_m = 0.0;
  double distance_left_m = 0.0;
  double confidence = 0.0;
  std::uint32_t loop = 0;
  std::uint32_t replans = 0;
  std::string goal;
  std::string message;
  friend bool operator==(const Status&, const Status&) = default;
};

// True when the fields that describe a change differ (everything but the continuously
// changing distances and confidence): the shell publishes on such a change and at its rate.
bool status_changed(const Status& before, const Status& after);

}  // namespace exabot::mission
