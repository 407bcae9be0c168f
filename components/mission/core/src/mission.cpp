#include "exabot/mission/mission.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "exabot/maps/route_planner.hpp"

namespace exabot::mission {

namespace {

std::string fmt(double v, int precision = 2) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(precision);
  os << v;
  return os.str();
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

}  // namespace

MissionSequencer::MissionSequencer(MissionConfig config) : config_(std::move(config)) { config_.validate(); }

// ---------------------------------------------------------------- plumbing

Actions MissionSequencer::take() {
  Actions a;
  a.swap(out_);
  return a;
}

void MissionSequencer::log(LogLevel level, const std::string& text) { out_.push_back(LogLine{level, text}); }

void MissionSequencer::save_failed(const std::string& what, const std::string& reason) {
  save_failure_ = reason;
  reject(what, reason);
}

void MissionSequencer::reject(const std::string& what, const std::string& reason) {
  message_ = what + ": " + reason;
  log(LogLevel::kError, message_);
}

void MissionSequencer::set_primitive(Primitive p) {
  if (p == primitive_) return;
  primitive_ = p;
  out_.push_back(SetPrimitive{p});
}

void MissionSequencer::set_speed(double scale) {
  if (scale == speed_scale_) return;
  speed_scale_ = scale;
  out_.push_back(SetSpeedScale{scale});
}

State MissionSequencer::state() const {
  switch (mode_) {
    case Mode::kIdle: return State::kIdle;
    case Mode::kTeaching: return State::kTeaching;
    case Mode::kDriving: return slowed_ ? State::kSlowed : goal_.empty() ? State::kReplaying : State::kGoing;
    case Mode::kDone: return State::kDone;
    case Mode::kFailed: return State::kFailed;
    case Mode::kStopped: return State::kStopped;
    case Mode::kLost: return State::kLost;
  }
  return State::kIdle;
}

double MissionSequencer::edge_progress_m() const {
  return odom_ ? std::max(0.0, odom_->odometer_m - edge_start_m_) : 0.0;
}

std::string MissionSequencer::edge_text(const RouteEdge& e) const {
  return "edge " + std::to_string(e.id) + " (" + quoted(place_name(*map_, e.from)) + " -> " +
         quoted(place_name(*map_, e.to)) + ")";
}

Status MissionSequencer::status() const {
  Status s;
  s.state = state();
  s.primitive = primitive_;
  s.message = message_;
  s.replans = replans_;
  s.loop = loops_done_;
  s.confidence = confidence_;
  s.goal = goal_;
  if (mode_ == Mode::kTeaching && draft_) {
    s.edge_count = static_cast<std::uint32_t>(draft_->edges().size());
    s.edge_index = s.edge_count;
    s.edge_id = s.edge_count;
    s.from_place = draft_->node(draft_->current()).name;
    if (stretch_ != Stretch::kNone && odom_) s.edge_distance_m = std::max(0.0, odom_->odometer_m - stretch_start_m_);
    return s;
  }
  if (!route_.empty() && map_) {
    s.edge_count = static_cast<std::uint32_t>(route_.size());
    const std::size_t i = std::min(edge_index_, route_.size() - 1);
    const RouteEdge& e = route_[i];
    s.edge_index = static_cast<std::uint32_t>(i);
    s.edge_id = e.id;
    s.from_place = place_name(*map_, e.from);
    s.to_place = place_name(*map_, e.to);
    s.edge_length_m = e.length_m;
    if (edge_index_ < route_.size()) {
      const double progress = mode_ == Mode::kDriving && !waiting_for_odom_ ? edge_progress_m() : 0.0;
      s.edge_distance_m = progress;
      double left = std::max(0.0, e.length_m - progress);
      for (std::size_t k = edge_index_ + 1; k < route_.size(); ++k) left += route_[k].length_m;
      s.distance_left_m = left;
    } else {
      s.edge_distance_m = e.length_m;
    }
  }
  return s;
}

// ---------------------------------------------------------------- entry points

Actions MissionSequencer::start(double now_s) {
  if (started_) return take();
  started_ = true;
  // The latched topics get their first value, so cmd_mux knows that nothing is active yet.
  out_.push_back(SetPrimitive{Primitive::kNone});
  out_.push_back(SetSpeedScale{1.0});
  mode_start_s_ = now_s;
  switch (config_.autostart) {
    case Autostart::kNone: break;
    case Autostart::kTeach: start_teach(config_.start_place, now_s); break;
    case Autostart::kReplay: request_replay("", now_s); break;
  }
  return take();
}

Actions MissionSequencer::command(const Command& c, double now_s) {
  const std::string name = to_string(c.kind);
  switch (c.kind) {
    case CommandKind::kStartTeach:
      if (mode_ == Mode::kTeaching) {
        reject(name, "already teaching (at " + quoted(draft_->node(draft_->current()).name) + "): STOP first");
      } else if (mode_ == Mode::kDriving) {
        reject(name, std::string("the robot is ") + to_string(state()) + ": STOP first");
      } else {
        start_teach(c.argument.empty() ? config_.start_place : c.argument, now_s);
      }
      break;
    case CommandKind::kNamePlace:
      if (mode_ == Mode::kTeaching) {
        teach_command(c, now_s);
      } else if (mode_ == Mode::kDriving) {
        reject(name + " " + quoted(c.argument), std::string("the robot is ") + to_string(state()) + ": STOP first");
      } else if (!map_) {
        reject(name + " " + quoted(c.argument), "not teaching, and no map is loaded to tell where the robot is");
      } else if (const auto id = maps::find_node(*map_, c.argument)) {
        // Outside teaching: the operator tells where the robot stands (e.g. after it stopped
        // inside an edge), so that a goal can be planned from there.
        current_ = *id;
        message_ = "the robot is at " + quoted(c.argument);
        log(LogLevel::kInfo, message_);
      } else {
        reject(name + " " + quoted(c.argument), "not teaching, and the map has no such place");
      }
      break;
    case CommandKind::kStartSegment:
    case CommandKind::kEndSegment:
    case CommandKind::kStartPathEdge:
    case CommandKind::kEndPathEdge:
    case CommandKind::kAddPathEdge:
    case CommandKind::kSaveMap:
      if (mode_ != Mode::kTeaching) {
        reject(name, std::string("not teaching (state ") + to_string(state()) + "): send START_TEACH first");
      } else {
        teach_command(c, now_s);
      }
      break;
    case CommandKind::kStartReplay: request_replay(c.argument, now_s); break;
    case CommandKind::kStop:
      if (mode_ == Mode::kTeaching) {
        if (stretch_ == Stretch::kSegment) out_.push_back(MapperCommand{CommandKind::kStop, ""});
        const bool unsaved = draft_dirty_;
        stretch_ = Stretch::kNone;
        set_primitive(Primitive::kNone);
        draft_.reset();
        pending_save_.reset();
        mode_ = Mode::kStopped;
        message_ = unsaved ? "teaching stopped: what was taught since the last SAVE_MAP is dropped" : "teaching stopped";
        log(unsaved ? LogLevel::kWarn : LogLevel::kInfo, message_);
      } else if (mode_ == Mode::kDriving) {
        const bool inside = !waiting_for_odom_ && edge_index_ < route_.size();
        std::string where;
        if (inside) {
          const RouteEdge& e = route_[edge_index_];
          const double progress = edge_progress_m();
          where = " on " + edge_text(e) + " after " + fmt(progress) + " m";
          stop_leg_primitives();
          current_ = progress <= config_.replan_max_progress_m ? std::optional<maps::NodeId>(e.from) : std::nullopt;
        }
        end_drive(Mode::kStopped, "stopped by STOP" + where, 1.0);
        log(LogLevel::kInfo, message_);
      } else {
        pending_ = Pending::kNone;
        log(LogLevel::kInfo, std::string("STOP: nothing to stop (state ") + to_string(state()) + ")");
      }
      break;
  }
  return take();
}

Actions MissionSequencer::goal(const std::string& place, double now_s) {
  request_goal(place, now_s);
  return take();
}

Actions MissionSequencer::odometry(const Odometry& o, double now_s) {
  odom_ = o;
  odom_s_ = now_s;
  if (mode_ == Mode::kTeaching && !heading0_rad_) heading0_rad_ = o.heading_rad;
  if (mode_ == Mode::kDriving && waiting_for_odom_) {
    waiting_for_odom_ = false;
    message_.clear();
    start_leg(now_s);
  } else if (leg_active() && !route_[edge_index_].landmark) {
    // A path edge ends by odometry (thesis Ch. 7: "switch when odometry says the stretch is done").
    if (o.odometer_m - edge_start_m_ >= route_[edge_index_].length_m) finish_leg(now_s);
  }
  check_health(now_s);
  return take();
}

Actions MissionSequencer::navigator_status(const NavigatorStatus& s, double now_s) {
  if (!leg_active() || !route_[edge_index_].landmark) return take();
  if (s.state == "turning" || s.state == "following") {
    navigator_acknowledged_ = true;
    const std::size_t index = leg_begin_ + s.segment_index;
    if (index > edge_index_ && index < leg_end_) complete_edges_up_to(index, now_s);
    if (s.state == "turning") {
      // Turning in place has no landmark confidence (0 by construction): not a sign of being lost.
      navigator_turning_ = true;
      below_since_s_.reset();
      confidence_s_ = now_s;
      if (slowed_) {
        slowed_ = false;
        set_speed(1.0);
      }
    } else {
      if (navigator_turning_) {
        navigator_turning_ = false;
        confidence_s_ = now_s;
      }
      sample_confidence(s.confidence, now_s);
    }
  } else if (s.state == "done" && navigator_acknowledged_) {
    finish_leg(now_s);
    return take();
  } else if (s.state == "failed") {
    edge_failed("landmark_navigator failed (it could not replay the edges; see its log)", false, now_s);
    return take();
  } else if (s.state == "idle" && navigator_acknowledged_) {
    edge_failed("landmark_navigator went idle (stopped by another command)", false, now_s);
    return take();
  }
  check_health(now_s);
  return take();
}

Actions MissionSequencer::path_detection(const PathDetection& d, double now_s) {
  const double confidence = d.found ? d.confidence : 0.0;  // no path = no confidence
  if (leg_active() && !route_[edge_index_].landmark) {
    sample_confidence(confidence, now_s);
    check_health(now_s);
  } else if (mode_ == Mode::kTeaching && stretch_ == Stretch::kPath) {
    confidence_ = confidence;
  }
  return take();
}

Actions MissionSequencer::path_model(const PathModel& model, double now_s) {
  (void)now_s;
  if (mode_ == Mode::kTeaching && stretch_ == Stretch::kPath && !stretch_model_ && !model.empty()) {
    // The map holds at most maps::kMaxPathGaussians elements: the heaviest are kept.
    PathModel kept;
    for (const maps::PathGaussian& g : model) {
      if (g.weight > 0.0 && std::isfinite(g.weight)) kept.push_back(g);
    }
    std::stable_sort(kept.begin(), kept.end(),
                     [](const maps::PathGaussian& a, const maps::PathGaussian& b) { return a.weight > b.weight; });
    if (kept.size() > maps::kMaxPathGaussians) kept.resize(maps::kMaxPathGaussians);
    if (kept.empty()) return take();
    log(LogLevel::kDebug, "path edge appearance: " + std::to_string(kept.size()) + " of " +
                              std::to_string(model.size()) + " mixture elements");
    stretch_model_ = std::move(kept);
  }
  return take();
}

Actions MissionSequencer::mapper_status(const MapperStatus& s, double now_s) {
  if (!mapper_ || s.frames_processed > mapper_->frames_processed) mapper_frames_s_ = now_s;
  mapper_ = s;
  if (pending_save_ && !pending_save_->staging_dir.empty() && !pending_save_->mapper_done) {
    if (s.event == "saved" && s.saved_path == pending_save_->staging_dir) {
      pending_save_->mapper_done = true;
      out_.push_back(SaveHybridMap{pending_save_->dir, pending_save_->staging_dir});
    } else if (s.event == "save_failed") {
      const std::string staging = pending_save_->staging_dir;
      pending_save_.reset();
      save_failed("SAVE_MAP", "the landmark_mapper could not save its segments to " + quoted(staging) +
                             " (see its log): map not saved");
    }
  }
  return take();
}

Actions MissionSequencer::tick(double now_s) {
  if (pending_save_ && !pending_save_->staging_dir.empty() && !pending_save_->mapper_done &&
      now_s >= pending_save_->deadline_s) {
    const std::string staging = pending_save_->staging_dir;
    pending_save_.reset();
    save_failed("SAVE_MAP", "the landmark_mapper did not report saving to " + quoted(staging) + " within " +
                           fmt(config_.mapper_save_timeout_s, 1) + " s (is it running, with /teach/command remapped "
                           "to /mission/mapper_command?): map not saved");
  }
  if (mode_ == Mode::kTeaching) check_teach_inputs(now_s);
  if (mode_ == Mode::kDriving) {
    check_drive_inputs(now_s);
    check_health(now_s);
  }
  return take();
}

// ---------------------------------------------------------------- maps

Actions MissionSequencer::map_loaded(const std::string& dir, maps::TopologicalMap map, double now_s) {
  map_ = std::move(map);
  map_dir_ = dir;
  offset_valid_ = false;
  current_.reset();
  if (const auto start = maps::find_node(*map_, config_.start_place)) {
    current_ = *start;
  } else if (!map_->nodes().empty()) {
    current_ = map_->nodes().front().id;
  }
  std::size_t landmark = 0;
  for (const maps::Edge& e : map_->edges()) landmark += primitive_of(e) == Primitive::kLandmarkNavigator ? 1 : 0;
  log(LogLevel::kInfo, "map " + quoted(dir) + " loaded: " + std::to_string(map_->nodes().size()) + " places, " +
                           std::to_string(landmark) + " landmark and " + std::to_string(map_->edges().size() - landmark) +
                           " path edges; the robot is taken to be at " +
                           (current_ ? quoted(place_name(*map_, *current_)) : std::string("no place")));
  const Pending pending = pending_;
  pending_ = Pending::kNone;
  if (pending == Pending::kReplay) begin_replay(now_s);
  if (pending == Pending::kGoal) begin_goal(pending_goal_, now_s);
  return take();
}

Actions MissionSequencer::map_load_failed(const std::string& dir, const std::string& reason, double now_s) {
  (void)now_s;
  const Pending pending = pending_;
  pending_ = Pending::kNone;
  const std::string what = pending == Pending::kGoal ? "goal " + quoted(pending_goal_) : std::string("START_REPLAY");
  message_ = what + ": cannot load the map " + quoted(dir) + ": " + reason;
  if (pending != Pending::kNone) mode_ = Mode::kFailed;
  log(LogLevel::kError, message_);
  return take();
}

maps::TopologicalMap MissionSequencer::build_hybrid_map(const maps::TopologicalMap* staging) const {
  if (!draft_) throw MissionError("no map is being taught (START_TEACH first)");
  return mission::build_hybrid_map(*draft_, staging, mapper_first_segment_, teach_heading0());
}

Actions MissionSequencer::map_saved(const std::string& dir, maps::TopologicalMap map, double now_s) {
  (void)now_s;
  pending_save_.reset();
  save_failure_.clear();
  std::size_t landmark = 0;
  for (const maps::Edge& e : map.edges()) landmark += primitive_of(e) == Primitive::kLandmarkNavigator ? 1 : 0;
  map_ = std::move(map);
  map_dir_ = dir;
  draft_dirty_ = false;
  if (draft_) current_ = draft_->current();
  // The map frame is the heading at START_TEACH: in this odometry frame a map azimuth a is
  // heading a + heading0, so a drive from here (a goal) needs no other alignment.
  azimuth_offset_rad_ = teach_heading0();
  offset_valid_ = true;
  message_ = "map saved to " + quoted(dir);
  log(LogLevel::kInfo, "hybrid map saved to " + quoted(dir) + ": " + std::to_string(map_->nodes().size()) +
                           " places, " + std::to_string(landmark) + " landmark and " +
                           std::to_string(map_->edges().size() - landmark) + " path edges");
  return take();
}

Actions MissionSequencer::map_save_failed(const std::string& dir, const std::string& reason, double now_s) {
  (void)now_s;
  pending_save_.reset();
  save_failed("SAVE_MAP", "cannot save the hybrid map to " + quoted(dir) + ": " + reason);
  return take();
}

// ---------------------------------------------------------------- teaching

double MissionSequencer::teach_heading0() const { return heading0_rad_.value_or(0.0); }

void MissionSequencer::start_teach(const std::string& place, double now_s) {
  try {
    draft_.emplace(place);
  } catch (const MissionError& e) {
    reject("START_TEACH", e.what());
    return;
  }
  mode_ = Mode::kTeaching;
  mode_start_s_ = now_s;
  stretch_ = Stretch::kNone;
  draft_dirty_ = false;
  heading0_rad_.reset();
  if (odom_) heading0_rad_ = odom_->heading_rad;
  // The mapper keeps every segment since it started: this teach's first one comes after those.
  mapper_first_segment_ = 0;
  if (mapper_) {
    mapper_first_segment_ = mapper_->segments + (mapper_->learning ? 1 : 0);
    if (mapper_->learning) out_.push_back(MapperCommand{CommandKind::kStop, ""});  // ends its open segment
  }
  mapper_frames_s_ = now_s;
  odom_warning_ = camera_warning_ = false;
  route_.clear();
  goal_.clear();
  replans_ = 0;
  loops_done_ = 0;
  pending_save_.reset();
  message_.clear();
  set_primitive(Primitive::kNone);
  set_speed(1.0);
  log(LogLevel::kInfo, "teaching a hybrid map from " + quoted(place) +
                           (heading0_rad_ ? "" : " (its heading is taken from the first /odom)"));
}

void MissionSequencer::teach_command(const Command& c, double now_s) {
  const std::string name = to_string(c.kind);
  const char* open = stretch_ == Stretch::kSegment ? "a landmark segment is open: END_SEGMENT first"
                                                   : "a path edge is open: END_PATH_EDGE first";
  switch (c.kind) {
    case CommandKind::kStartSegment:
      if (stretch_ != Stretch::kNone) {
        reject(name, open);
        return;
      }
      stretch_ = Stretch::kSegment;
      stretch_start_m_ = odom_ ? odom_->odometer_m : 0.0;
      out_.push_back(MapperCommand{CommandKind::kStartSegment, ""});
      message_.clear();
      log(LogLevel::kInfo, "landmark segment from " + quoted(draft_->node(draft_->current()).name));
      return;
    case CommandKind::kEndSegment:
      if (stretch_ != Stretch::kSegment) {
        reject(name, "no landmark segment is open (START_SEGMENT first)");
        return;
      }
      end_segment(now_s);
      return;
    case CommandKind::kStartPathEdge:
      if (stretch_ != Stretch::kNone) {
        reject(name, open);
        return;
      }
      if (!odom_) {
        reject(name, "no /odom received yet: the path edge's length cannot be measured");
        return;
      }
      stretch_ = Stretch::kPath;
      stretch_start_m_ = odom_->odometer_m;
      stretch_model_.reset();
      message_.clear();
      set_primitive(Primitive::kPathFollower);
      log(LogLevel::kInfo, "path edge from " + quoted(draft_->node(draft_->current()).name) +
                               ": the path follower drives");
      return;
    case CommandKind::kEndPathEdge:
      if (stretch_ != Stretch::kPath) {
        reject(name, "no path edge is open (START_PATH_EDGE first)");
        return;
      }
      end_path_edge(now_s);
      return;
    case CommandKind::kAddPathEdge: {
      const std::string what = name + " " + quoted(c.argument);
      if (stretch_ != Stretch::kNone) {
        reject(what, open);
        return;
      }
      if (!std::isfinite(c.length_m) || c.length_m <= 0.0) {
        reject(what, "length_m must be finite and > 0, got " + std::to_string(c.length_m));
        return;
      }
      const maps::NodeId from = draft_->current();
      const std::optional<maps::NodeId> to = c.argument.empty() ? std::nullopt : draft_->find(c.argument);
      try {
        draft_->add_path_edge(c.length_m, {}, std::nullopt, to);
        if (!to && !c.argument.empty()) draft_->name_current(c.argument);  // a new place of that name
      } catch (const MissionError& e) {
        reject(what, e.what());
        return;
      }
      draft_dirty_ = true;
      message_.clear();
      log(LogLevel::kInfo, "path edge " + std::to_string(draft_->edges().back().id) + ": " +
                               quoted(draft_->node(from).name) + " -> " +
                               quoted(draft_->node(draft_->current()).name) + ", " + fmt(c.length_m) + " m (given)");
      return;
    }
    case CommandKind::kNamePlace: {
      const std::string what = name + " " + quoted(c.argument);
      if (stretch_ != Stretch::kNone) {
        reject(what, std::string(stretch_ == Stretch::kSegment ? "a landmark segment" : "a path edge") +
                         " is open: name the place at its end");
        return;
      }
      const std::string before = draft_->node(draft_->current()).name;
      try {
        const bool closed = draft_->name_current(c.argument);
        draft_dirty_ = true;
        message_.clear();
        if (closed) {
          log(LogLevel::kInfo, "loop closed: edge " + std::to_string(draft_->edges().back().id) + " ends at " +
                                   quoted(c.argument) + " (" + quoted(before) + " dropped)");
        } else {
          log(LogLevel::kInfo, "place " + quoted(before) + " named " + quoted(c.argument));
        }
      } catch (const MissionError& e) {
        reject(what, e.what());
      }
      return;
    }
    case CommandKind::kSaveMap: save_map(c.argument, now_s); return;
    default: return;  // START_TEACH, START_REPLAY, STOP: command()
  }
}

void MissionSequencer::end_segment(double now_s) {
  (void)now_s;
  const double length = odom_ ? odom_->odometer_m - stretch_start_m_ : 0.0;
  const maps::NodeId from = draft_->current();
  const maps::EdgeId id = draft_->add_landmark_edge(length);
  stretch_ = Stretch::kNone;
  draft_dirty_ = true;
  out_.push_back(MapperCommand{CommandKind::kEndSegment, ""});
  log(LogLevel::kInfo, "landmark edge " + std::to_string(id) + ": " + quoted(draft_->node(from).name) + " -> " +
                           quoted(draft_->node(draft_->current()).name) + ", " + fmt(length) + " m by odometry");
}

bool MissionSequencer::end_path_edge(double now_s) {
  (void)now_s;
  stretch_ = Stretch::kNone;
  set_primitive(Primitive::kNone);
  const double length = odom_->odometer_m - stretch_start_m_;
  if (!(length > 0.0)) {
    reject("END_PATH_EDGE", "the robot did not move since START_PATH_EDGE (" + fmt(length) + " m): no edge recorded");
    return false;
  }
  const double end_azimuth = wrap_angle(odom_->heading_rad - teach_heading0());
  if (!stretch_model_) {
    log(LogLevel::kWarn, "no path model arrived on /path_follower/model during the path edge: its replay will "
                         "not seed the path follower");
  }
  const maps::NodeId from = draft_->current();
  const maps::EdgeId id = draft_->add_path_edge(length, stretch_model_.value_or(PathModel{}), end_azimuth);
  stretch_model_.reset();
  draft_dirty_ = true;
  message_.clear();
  log(LogLevel::kInfo, "path edge " + std::to_string(id) + ": " + quoted(draft_->node(from).name) + " -> " +
                           quoted(draft_->node(draft_->current()).name) + ", " + fmt(length) +
                           " m by odometry, end azimuth " + fmt(end_azimuth, 3) + " rad");
  return true;
}

void MissionSequencer::save_map(const std::string& argument, double now_s) {
  if (pending_save_) {
    save_failed("SAVE_MAP", "a save to " + quoted(pending_save_->dir) + " is in progress");
    return;
  }
  if (stretch_ == Stretch::kSegment) end_segment(now_s);
  if (stretch_ == Stretch::kPath) end_path_edge(now_s);
  if (draft_->edges().empty()) {
    save_failed("SAVE_MAP", "nothing taught yet (no edge from " + quoted(draft_->node(draft_->current()).name) + ")");
    return;
  }
  const std::string dir = argument.empty() ? config_.map_path : argument;
  if (dir.empty()) {
    save_failed("SAVE_MAP", "no argument and parameter map_path is empty: map not saved");
    return;
  }
  if (draft_->landmark_count() == 0) {
    pending_save_ = PendingSave{dir, "", std::numeric_limits<double>::infinity(), true};
    out_.push_back(SaveHybridMap{dir, ""});
    return;
  }
  const std::string staging = config_.staging_for(dir);
  if (staging == dir) {
    save_failed("SAVE_MAP", "staging_dir " + quoted(staging) + " is the map directory itself: map not saved");
    return;
  }
  pending_save_ = PendingSave{dir, staging, now_s + config_.mapper_save_timeout_s, false};
  out_.push_back(MapperCommand{CommandKind::kSaveMap, staging});
  message_ = "saving to " + quoted(dir) + ": waiting for the landmark_mapper";
  log(LogLevel::kInfo, message_);
}

void MissionSequencer::check_teach_inputs(double now_s) {
  const double limit = config_.teach_input_timeout_s;
  const double odom_s = std::max(odom_s_.value_or(-1e300), mode_start_s_);
  if (now_s - odom_s > limit) {
    if (now_s - odom_warned_s_ >= limit) {
      odom_warned_s_ = now_s;
      odom_warning_ = true;
      message_ = "no /odom for " + fmt(now_s - odom_s, 1) + " s while teaching: stretches cannot be measured";
      log(LogLevel::kWarn, message_);
    }
  } else if (odom_warning_) {
    odom_warning_ = false;
    if (message_.rfind("no /odom", 0) == 0) message_.clear();
  }
  if (now_s - mapper_frames_s_ > limit) {
    if (now_s - camera_warned_s_ >= limit) {
      camera_warned_s_ = now_s;
      camera_warning_ = true;
      message_ = mapper_ ? "no camera frame processed by the landmark_mapper for " + fmt(now_s - mapper_frames_s_, 1) +
                               " s (frames_processed stays " + std::to_string(mapper_->frames_processed) + ")"
                         : "no camera frame reached the landmark_mapper for " + fmt(now_s - mapper_frames_s_, 1) +
                               " s (it has sent no status: no frames on its image topic, or it is not running)";
      log(LogLevel::kWarn, message_);
    }
  } else if (camera_warning_) {
    camera_warning_ = false;
    if (message_.rfind("no camera", 0) == 0) message_.clear();
  }
}

// ---------------------------------------------------------------- driving

bool MissionSequencer::ensure_map(const std::string& dir, Pending pending, double now_s) {
  (void)now_s;
  if (map_ && (dir.empty() || dir == map_dir_)) return true;
  out_.push_back(LoadMap{dir});
  pending_ = pending;
  message_ = "loading the map " + quoted(dir);
  return false;
}

void MissionSequencer::request_replay(const std::string& argument, double now_s) {
  const std::string what = "START_REPLAY";
  if (mode_ == Mode::kTeaching) {
    reject(what, "teaching: SAVE_MAP and STOP first");
    return;
  }
  if (mode_ == Mode::kDriving) {
    reject(what, std::string("the robot is ") + to_string(state()) + ": STOP first");
    return;
  }
  if (pending_ != Pending::kNone) {
    reject(what, "a map is being loaded");
    return;
  }
  const std::string dir = !argument.empty() ? argument : map_ ? map_dir_ : config_.map_path;
  if (dir.empty()) {
    reject(what, "no map: no argument, none loaded and parameter map_path is empty");
    return;
  }
  if (ensure_map(dir, Pending::kReplay, now_s)) begin_replay(now_s);
}

void MissionSequencer::request_goal(const std::string& place, double now_s) {
  const std::string what = "goal " + quoted(place);
  if (place.empty()) {
    reject("goal", "empty place name");
    return;
  }
  if (mode_ == Mode::kTeaching) {
    reject(what, "teaching: SAVE_MAP and STOP first");
    return;
  }
  if (mode_ == Mode::kDriving) {
    reject(what, std::string("the robot is ") + to_string(state()) + (goal_.empty() ? "" : " to " + quoted(goal_)) +
                     ": STOP first");
    return;
  }
  if (pending_ != Pending::kNone) {
    reject(what, "a map is being loaded");
    return;
  }
  if (!map_ && config_.map_path.empty()) {
    reject(what, "no map loaded and parameter map_path is empty");
    return;
  }
  pending_goal_ = place;
  if (ensure_map(map_ ? map_dir_ : config_.map_path, Pending::kGoal, now_s)) begin_goal(place, now_s);
}

void MissionSequencer::begin_replay(double now_s) {
  std::optional<maps::NodeId> start = maps::find_node(*map_, config_.start_place);
  if (!start && !map_->nodes().empty()) start = map_->nodes().front().id;
  if (!start) {
    reject("START_REPLAY", "the map " + quoted(map_dir_) + " has no place");
    return;
  }
  Chain chain;
  try {
    chain = replay_chain(*map_, *start);
  } catch (const MissionError& e) {
    reject("START_REPLAY", e.what());
    return;
  }
  const int loops = chain.loop ? config_.loops : 1;
  if (!chain.loop && config_.loops > 1) {
    log(LogLevel::kInfo, "the chain from " + quoted(place_name(*map_, *start)) + " is not a loop: driven once");
  }
  std::vector<RouteEdge> edges;
  for (int l = 0; l < loops; ++l) {
    for (maps::EdgeId id : chain.edges) {
      const maps::Edge& e = map_->edge(id);
      edges.push_back(RouteEdge{id, e.from, e.to, primitive_of(e) == Primitive::kLandmarkNavigator,
                                maps::edge_length_m(e), static_cast<std::uint32_t>(l)});
    }
  }
  // The replay starts where teaching started, facing the same way: the offset is taken from the
  // heading when the first leg starts.
  current_ = *start;
  offset_valid_ = false;
  route_is_loop_ = chain.loop;
  replans_ = 0;
  blocked_.clear();
  goal_node_.reset();
  begin_route(std::move(edges), "", now_s);
}

void MissionSequencer::begin_goal(const std::string& place, double now_s) {
  const std::string what = "goal " + quoted(place);
  const std::optional<maps::NodeId> target = maps::find_node(*map_, place);
  if (!target) {
    std::string known;
    for (const maps::Node& n : map_->nodes()) known += (known.empty() ? "" : ", ") + n.name;
    reject(what, "no such place in the map (places: " + known + ")");
    return;
  }
  if (!current_) {
    reject(what, "where the robot is is unknown (it stopped inside an edge): NAME_PLACE the place it is at, or "
                 "START_REPLAY from " + quoted(config_.start_place));
    return;
  }
  if (*target == *current_) {
    reject(what, "the robot is already there");
    return;
  }
  const std::optional<maps::Route> route = maps::plan_route(*map_, *current_, *target);
  if (!route) {
    reject(what, "no route from " + quoted(place_name(*map_, *current_)) + " to " + quoted(place));
    return;
  }
  std::vector<RouteEdge> edges;
  for (maps::EdgeId id : route->edges) {
    const maps::Edge& e = map_->edge(id);
    edges.push_back(RouteEdge{id, e.from, e.to, primitive_of(e) == Primitive::kLandmarkNavigator,
                              maps::edge_length_m(e), 0});
  }
  replans_ = 0;
  blocked_.clear();
  goal_node_ = *target;
  route_is_loop_ = false;
  begin_route(std::move(edges), place, now_s);
}

void MissionSequencer::begin_route(std::vector<RouteEdge> edges, const std::string& goal, double now_s) {
  route_ = std::move(edges);
  goal_ = goal;
  edge_index_ = leg_begin_ = leg_end_ = 0;
  loops_done_ = 0;
  mode_ = Mode::kDriving;
  mode_start_s_ = now_s;
  slowed_ = false;
  below_since_s_.reset();
  message_.clear();
  publish_route();
  double length = 0.0;
  for (const RouteEdge& e : route_) length += e.length_m;
  log(LogLevel::kInfo, (goal_.empty() ? std::string("replaying ") : "going to " + quoted(goal_) + ": ") +
                           std::to_string(route_.size()) + " edges, " + fmt(length) + " m from " +
                           quoted(place_name(*map_, route_.front().from)));
  if (!odom_) {
    waiting_for_odom_ = true;
    message_ = "waiting for /odom";
    return;
  }
  waiting_for_odom_ = false;
  start_leg(now_s);
}

void MissionSequencer::publish_route() {
  PlannedRoute r;
  r.goal = goal_;
  r.replans = replans_;
  if (!route_.empty()) r.places.push_back(place_name(*map_, route_.front().from));
  for (const RouteEdge& e : route_) {
    r.edge_ids.push_back(e.id);
    r.places.push_back(place_name(*map_, e.to));
    r.primitives.push_back(e.landmark ? Primitive::kLandmarkNavigator : Primitive::kPathFollower);
    r.length_m += e.length_m;
  }
  out_.push_back(std::move(r));
}

void MissionSequencer::start_leg(double now_s) {
  if (edge_index_ >= route_.size()) return;
  if (!offset_valid_) {
    // Before the first path edge the map frame is the heading at the start (thesis Ch. 7: the
    // route is started where teaching started, facing the same way).
    azimuth_offset_rad_ = wrap_angle(odom_->heading_rad);
    offset_valid_ = true;
  }
  const RouteEdge& e = route_[edge_index_];
  edge_start_m_ = odom_->odometer_m;
  leg_begin_ = edge_index_;
  confidence_s_ = now_s;
  below_since_s_.reset();
  slowed_ = false;
  set_speed(1.0);
  if (e.landmark) {
    leg_end_ = edge_index_;
    NavigatorCommand cmd;
    cmd.kind = NavigatorCommand::Kind::kStartReplay;
    cmd.map_dir = map_dir_;
    cmd.azimuth_offset_rad = azimuth_offset_rad_;
    // Consecutive landmark edges are one replay (the navigator turns between them by odometry);
    // a loop's repetitions are separate replays, so an edge id never repeats in one command.
    while (leg_end_ < route_.size() && route_[leg_end_].landmark && route_[leg_end_].loop == e.loop) {
      cmd.edge_ids.push_back(route_[leg_end_].id);
      ++leg_end_;
    }
    navigator_acknowledged_ = false;
    navigator_turning_ = true;  // no landmark confidence until it follows
    out_.push_back(std::move(cmd));
    set_primitive(Primitive::kLandmarkNavigator);
  } else {
    leg_end_ = edge_index_ + 1;
    navigator_turning_ = false;
    const auto& path = std::get<maps::PathFollowingEdge>(map_->edge(e.id).kind);
    out_.push_back(SeedModel{path.appearance});
    set_primitive(Primitive::kPathFollower);
  }
  log(LogLevel::kInfo, "edge " + std::to_string(edge_index_ + 1) + "/" + std::to_string(route_.size()) + ": " +
                           edge_text(e) + " by the " + to_string(primitive_) + ", " + fmt(e.length_m) + " m" +
                           (e.landmark ? " (navigator run of " + std::to_string(leg_end_ - leg_begin_) +
                                             " edge(s), azimuth offset " + fmt(azimuth_offset_rad_, 3) + " rad)"
                                       : std::string()));
}

void MissionSequencer::complete_edges_up_to(std::size_t index, double now_s) {
  (void)now_s;
  for (std::size_t i = edge_index_; i < index && i < route_.size(); ++i) {
    current_ = route_[i].to;
    const bool last_of_loop = i + 1 == route_.size() || route_[i + 1].loop != route_[i].loop;
    if (route_is_loop_ && last_of_loop) ++loops_done_;
  }
  edge_index_ = std::min(index, route_.size());
  if (odom_) edge_start_m_ = odom_->odometer_m;
}

void MissionSequencer::finish_leg(double now_s) {
  const RouteEdge last = route_[leg_end_ - 1];
  if (!last.landmark) {
    out_.push_back(SeedModel{});  // the entrance is behind: clear the seed
    const auto& path = std::get<maps::PathFollowingEdge>(map_->edge(last.id).kind);
    if (path.end_azimuth_rad && odom_) {
      // The path anchors the heading: what odometry says now minus what it said at the end of
      // this path while teaching is the drift the next landmark edges must add.
      azimuth_offset_rad_ = wrap_angle(odom_->heading_rad - *path.end_azimuth_rad);
      offset_valid_ = true;
    }
  }
  complete_edges_up_to(leg_end_, now_s);
  if (edge_index_ < route_.size()) {
    start_leg(now_s);
    return;
  }
  const std::string message =
      goal_.empty() ? "replay done" + (route_is_loop_ ? " after " + std::to_string(loops_done_) + " loops" : std::string())
                    : "arrived at " + quoted(goal_);
  end_drive(Mode::kDone, message, 1.0);
  log(LogLevel::kInfo, message);
}

void MissionSequencer::stop_leg_primitives() {
  if (edge_index_ >= route_.size() || waiting_for_odom_) return;
  if (route_[edge_index_].landmark) {
    out_.push_back(NavigatorCommand{NavigatorCommand::Kind::kStop, "", {}, 0.0});
  } else {
    out_.push_back(SeedModel{});
  }
}

void MissionSequencer::end_drive(Mode mode, const std::string& message, double speed_scale) {
  set_primitive(Primitive::kNone);
  set_speed(speed_scale);
  mode_ = mode;
  message_ = message;
  slowed_ = false;
  navigator_turning_ = false;
  waiting_for_odom_ = false;
}

void MissionSequencer::sample_confidence(double confidence, double now_s) {
  confidence_ = confidence;
  confidence_s_ = now_s;
  const double threshold = route_[edge_index_].landmark ? config_.landmark_min_confidence : config_.path_min_confidence;
  if (confidence < threshold) {
    if (!below_since_s_) below_since_s_ = now_s;
  } else {
    below_since_s_.reset();
  }
}

void MissionSequencer::check_health(double now_s) {
  if (!leg_active() || navigator_turning_) return;
  const RouteEdge& e = route_[edge_index_];
  const Primitive p = e.landmark ? Primitive::kLandmarkNavigator : Primitive::kPathFollower;
  const char* key = e.landmark ? "landmark_min_confidence" : "path_min_confidence";
  const double threshold = e.landmark ? config_.landmark_min_confidence : config_.path_min_confidence;
  const double limit = config_.lost_timeout_s;
  std::optional<double> since = below_since_s_;
  bool silent = false;
  if (!since && now_s - confidence_s_ > limit) {
    // No detection at all for lost_timeout_s (a dead camera) counts as below from then on.
    since = confidence_s_ + limit;
    silent = true;
  }
  if (!since) {
    if (slowed_) {
      slowed_ = false;
      set_speed(1.0);
      message_.clear();
      log(LogLevel::kInfo, std::string(to_string(p)) + " confidence " + fmt(confidence_) + " back above " + key +
                               " " + fmt(threshold) + ": full speed");
    }
    return;
  }
  const std::string why =
      silent ? "no " + std::string(to_string(p)) + " confidence for " + fmt(now_s - confidence_s_, 1) + " s"
             : std::string(to_string(p)) + " confidence " + fmt(confidence_) + " below " + key + " " + fmt(threshold);
  if (now_s - *since >= limit) {
    edge_failed("lost: " + why + (silent ? std::string() : " for " + fmt(now_s - *since, 1) + " s"), true, now_s);
    return;
  }
  if (!slowed_) {
    slowed_ = true;
    set_speed(config_.slow_factor);
    message_ = "slowed to " + fmt(config_.slow_factor) + ": " + why;
    log(LogLevel::kWarn, message_);
  }
}

void MissionSequencer::edge_failed(const std::string& reason, bool lost, double now_s) {
  const RouteEdge e = route_[edge_index_];
  const double progress = edge_progress_m();
  stop_leg_primitives();
  const std::string where = edge_text(e) + " after " + fmt(progress) + " m";
  const Mode end_mode = lost ? Mode::kLost : Mode::kFailed;
  const double end_scale = lost ? 0.0 : 1.0;
  if (goal_.empty()) {
    current_ = progress <= config_.replan_max_progress_m ? std::optional<maps::NodeId>(e.from) : std::nullopt;
    end_drive(end_mode, reason + " on " + where, end_scale);
    log(LogLevel::kError, message_);
    return;
  }
  if (progress > config_.replan_max_progress_m) {
    current_.reset();
    end_drive(end_mode, reason + " on " + where + ": more than replan_max_progress_m " +
                            fmt(config_.replan_max_progress_m) + " m from " + quoted(place_name(*map_, e.from)) +
                            ", not planned again",
              end_scale);
    log(LogLevel::kError, message_);
    return;
  }
  blocked_.insert(e.id);
  current_ = e.from;
  const std::optional<maps::Route> route = maps::plan_route(*map_, e.from, *goal_node_, blocked_);
  if (!route) {
    std::string ids;
    for (maps::EdgeId id : blocked_) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
    end_drive(Mode::kFailed, "no route from " + quoted(place_name(*map_, e.from)) + " to " + quoted(goal_) +
                                 ": edges [" + ids + "] blocked (last: " + reason + " on " + where + ")",
              end_scale);
    log(LogLevel::kError, message_);
    return;
  }
  ++replans_;
  std::vector<RouteEdge> edges;
  for (maps::EdgeId id : route->edges) {
    const maps::Edge& m = map_->edge(id);
    edges.push_back(RouteEdge{id, m.from, m.to, primitive_of(m) == Primitive::kLandmarkNavigator,
                              maps::edge_length_m(m), 0});
  }
  log(LogLevel::kWarn, reason + " on " + where + ": edge " + std::to_string(e.id) + " blocked, route " +
                           std::to_string(replans_) + " planned again from " + quoted(place_name(*map_, e.from)));
  const std::string goal = goal_;
  begin_route(std::move(edges), goal, now_s);
  message_ = "replanned after " + reason + " on " + where;
}

void MissionSequencer::check_drive_inputs(double now_s) {
  const double limit = config_.teach_input_timeout_s;
  const double odom_s = std::max(odom_s_.value_or(-1e300), mode_start_s_);
  if (now_s - odom_s > limit && now_s - drive_odom_warned_s_ >= limit) {
    drive_odom_warned_s_ = now_s;
    log(LogLevel::kWarn, "no /odom for " + fmt(now_s - odom_s, 1) + " s while driving: edges cannot end by odometry");
  }
}

}  // namespace exabot::mission
