#pragma once
// The hybrid mission sequencer (thesis Ch. 7): teach a topological map stretch by stretch
// (landmark segments by the landmark_mapper, path edges by the path follower and odometry),
// replay its chain, go to a named place over a planned route, and handle a lost primitive.
// Deterministic and middleware-free: every call gets plain inputs and the time in seconds, and
// returns the actions the shell carries out, in order (publish, log, load or save a map).
//
// States (MissionStatus.state): idle -> teaching (START_TEACH) -> stopped (STOP); idle, done,
// failed, stopped or lost -> replaying (START_REPLAY) or going (goal); replaying/going <-> slowed
// (confidence below its threshold); slowed -> lost (below for lost_timeout_s; going to a goal:
// the edge is blocked and the route planned again, failed when no route is left); the last
// edge -> done; STOP -> stopped. A bad command changes nothing but the status message (and
// logs an error naming the command and the reason).

#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "exabot/maps/topological_map.hpp"
#include "exabot/mission/config.hpp"
#include "exabot/mission/hybrid_map.hpp"
#include "exabot/mission/types.hpp"

namespace exabot::mission {

class MissionSequencer {
 public:
  explicit MissionSequencer(MissionConfig config = {});  // throws ConfigError

  // The first call: publishes the initial active primitive ("") and speed scale (1), then
  // carries out config.autostart.
  Actions start(double now_s);

  Actions command(const Command& command, double now_s);   // /teach/command
  Actions goal(const std::string& place, double now_s);    // /mission/goal
  Actions odometry(const Odometry& odometry, double now_s);
  Actions navigator_status(const NavigatorStatus& status, double now_s);
  Actions path_detection(const PathDetection& detection, double now_s);
  Actions path_model(const PathModel& model, double now_s);
  Actions mapper_status(const MapperStatus& status, double now_s);
  Actions tick(double now_s);  // timeouts (lost, mapper save, input warnings); call at a few Hz

  // Answers to LoadMap and SaveHybridMap.
  Actions map_loaded(const std::string& dir, maps::TopologicalMap map, double now_s);
  Actions map_load_failed(const std::string& dir, const std::string& reason, double now_s);
  Actions map_saved(const std::string& dir, maps::TopologicalMap map, double now_s);
  Actions map_save_failed(const std::string& dir, const std::string& reason, double now_s);

  // The hybrid map of the current teach, given the landmark_mapper's map loaded from
  // SaveHybridMap::staging_dir (nullptr when that is empty). Throws MissionError when there is no
  // teach or the mapper's segments do not match the landmark stretches taught.
  maps::TopologicalMap build_hybrid_map(const maps::TopologicalMap* staging) const;

  Status status() const;
  State state() const;
  Primitive active_primitive() const { return primitive_; }
  double speed_scale() const { return speed_scale_; }
  const MissionConfig& config() const { return config_; }
  const std::optional<maps::TopologicalMap>& map() const { return map_; }
  const std::string& map_dir() const { return map_dir_; }
  const std::optional<TeachDraft>& draft() const { return draft_; }
  // The place the robot is at (the end of the last edge completed); nullopt when unknown (no map,
  // or it stopped in the middle of an edge).
  std::optional<maps::NodeId> current_place() const { return current_; }
  double azimuth_offset_rad() const { return azimuth_offset_rad_; }

  // Why the last SAVE_MAP failed ("" when it succeeded or none was asked): the shell fails the
  // executor's run with it at stop (a save that fails is a non-zero exit).
  const std::string& save_failure() const { return save_failure_; }

 private:
  enum class Mode { kIdle, kTeaching, kDriving, kDone, kFailed, kStopped, kLost };
  enum class Stretch { kNone, kSegment, kPath };
  enum class Pending { kNone, kReplay, kGoal };

  // One edge of the route being driven.
  struct RouteEdge {
    maps::EdgeId id = 0;
    maps::NodeId from = 0, to = 0;
    bool landmark = false;
    double length_m = 0.0;
    std::uint32_t loop = 0;  // which repetition of a loop map it belongs to
  };

  Actions take();
  void log(LogLevel level, const std::string& text);
  void save_failed(const std::string& what, const std::string& reason);  // reject + save_failure_
  void reject(const std::string& what, const std::string& reason);  // a bad command: error + message
  void set_primitive(Primitive p);
  void set_speed(double scale);

  // Teaching.
  void start_teach(const std::string& place, double now_s);
  void teach_command(const Command& c, double now_s);
  void end_segment(double now_s);
  bool end_path_edge(double now_s);  // false (and logged) when its length is not > 0
  void save_map(const std::string& argument, double now_s);
  void check_teach_inputs(double now_s);
  double teach_heading0() const;

  // Driving.
  void request_replay(const std::string& argument, double now_s);
  void request_goal(const std::string& place, double now_s);
  bool ensure_map(const std::string& dir, Pending pending, double now_s);  // false: a load was requested
  void begin_replay(double now_s);
  void begin_goal(const std::string& place, double now_s);
  void begin_route(std::vector<RouteEdge> edges, const std::string& goal, double now_s);
  void publish_route();
  void start_leg(double now_s);
  void complete_edges_up_to(std::size_t index, double now_s);  // edges [edge_index_, index) are done
  void finish_leg(double now_s);
  void stop_leg_primitives();
  void sample_confidence(double confidence, double now_s);
  void check_health(double now_s);
  void edge_failed(const std::string& reason, bool lost, double now_s);
  void end_drive(Mode mode, const std::string& message, double speed_scale);
  void check_drive_inputs(double now_s);
  bool leg_active() const { return mode_ == Mode::kDriving && edge_index_ < route_.size() && !waiting_for_odom_; }
  double edge_progress_m() const;
  std::string edge_text(const RouteEdge& e) const;

  MissionConfig config_;
  Actions out_;
  Mode mode_ = Mode::kIdle;
  Primitive primitive_ = Primitive::kNone;
  double speed_scale_ = 1.0;
  bool started_ = false;
  std::string message_;

  // Odometry.
  std::optional<Odometry> odom_;
  std::optional<double> odom_s_;  // time of the latest /odom

  // Teaching.
  std::optional<TeachDraft> draft_;
  std::optional<double> heading0_rad_;  // heading at START_TEACH (the map frame); first /odom if none yet
  Stretch stretch_ = Stretch::kNone;
  double stretch_start_m_ = 0.0;
  std::optional<PathModel> stretch_model_;  // the first path model after START_PATH_EDGE
  double mode_start_s_ = 0.0;              // when teaching or the current drive began
  bool draft_dirty_ = false;               // taught since the last save
  std::size_t mapper_first_segment_ = 0;   // mapper segments taught before this START_TEACH
  std::optional<MapperStatus> mapper_;     // latest mapper status
  double mapper_frames_s_ = 0.0;           // when mapper frames_processed last grew (or teaching began)
  double odom_warned_s_ = -1e300, camera_warned_s_ = -1e300;
  bool odom_warning_ = false, camera_warning_ = false;
  struct PendingSave {
    std::string dir, staging_dir;  // staging_dir "": no landmark stretch, the shell saves at once
    double deadline_s = 0.0;       // for the mapper's "saved"
    bool mapper_done = false;      // SaveHybridMap was asked for
  };
  std::optional<PendingSave> pending_save_;

  // The map.
  std::optional<maps::TopologicalMap> map_;
  std::string map_dir_;
  std::optional<maps::NodeId> current_;
  Pending pending_ = Pending::kNone;  // what to begin once a requested map is loaded
  std::string pending_goal_;

  // Driving.
  std::vector<RouteEdge> route_;
  std::string goal_;
  std::optional<maps::NodeId> goal_node_;
  std::set<maps::EdgeId> blocked_;
  std::uint32_t replans_ = 0;
  std::uint32_t loops_done_ = 0;
  bool route_is_loop_ = false;
  std::size_t edge_index_ = 0;        // current edge of route_
  std::size_t leg_end_ = 0;           // the current leg is route_[edge_index_.. leg_end_) (landmark legs)
  std::size_t leg_begin_ = 0;
  bool waiting_for_odom_ = false;     // the drive begins with the first /odom
  bool navigator_acknowledged_ = false;  // "turning"/"following" seen since our START_REPLAY
  bool navigator_turning_ = false;
  double edge_start_m_ = 0.0;         // odometer at the current edge's start
  double azimuth_offset_rad_ = 0.0;
  bool offset_valid_ = false;
  // Confidence of the active primitive.
  double confidence_ = 0.0;
  double confidence_s_ = 0.0;         // time of the latest sample (or of the leg / turn start)
  std::optional<double> below_since_s_;
  bool slowed_ = false;
  double drive_odom_warned_s_ = -1e300;
  std::string save_failure_;
};

}  // namespace exabot::mission
