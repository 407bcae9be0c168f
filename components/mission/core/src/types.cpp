#include "exabot/mission/types.hpp"

namespace exabot::mission {

std::optional<CommandKind> command_kind(std::uint8_t value) {
  if (value < 1 || value > 10) return std::nullopt;
  return static_cast<CommandKind>(value);
}

const char* to_string(CommandKind kind) {
  switch (kind) {
    case CommandKind::kStartSegment: return "START_SEGMENT";
    case CommandKind::kEndSegment: return "END_SEGMENT";
    case CommandKind::kSaveMap: return "SAVE_MAP";
    case CommandKind::kStartPathEdge: return "START_PATH_EDGE";
    case CommandKind::kEndPathEdge: return "END_PATH_EDGE";
    case CommandKind::kAddPathEdge: return "ADD_PATH_EDGE";
    case CommandKind::kStartReplay: return "START_REPLAY";
    case CommandKind::kStop: return "STOP";
    case CommandKind::kNamePlace: return "NAME_PLACE";
    case CommandKind::kStartTeach: return "START_TEACH";
  }
  return "?";
}

const char* to_string(State state) {
  switch (state) {
    case State::kIdle: return "idle";
    case State::kTeaching: return "teaching";
    case State::kReplaying: return "replaying";
    case State::kGoing: return "going";
    case State::kSlowed: return "slowed";
    case State::kLost: return "lost";
    case State::kDone: return "done";
    case State::kFailed: return "failed";
    case State::kStopped: return "stopped";
  }
  return "idle";
}

const char* to_string(Primitive primitive) {
  switch (primitive) {
    case Primitive::kNone: return "";
    case Primitive::kPathFollower: return "path_follower";
    case Primitive::kLandmarkNavigator: return "landmark_navigator";
  }
  return "";
}

bool status_changed(const Status& before, const Status& after) {
  Status a = before, b = after;
  a.edge_distance_m = b.edge_distance_m = 0.0;
  a.distance_left_m = b.distance_left_m = 0.0;
  a.confidence = b.confidence = 0.0;
  return !(a == b);
}

}  // namespace exabot::mission
