// The scripted and scoring parts of the hybrid experiments (thesis Ch. 7, issue 13), as
// components of a composition with the simulator, robot_io, cmd_mux, the mission and the
// primitives (tools/experiment/README.md, params/experiments/hybrid_*.yaml). None navigates.
//
// Both operators
//   - relay the camera: /camera/image_raw -> camera_out (the components under test read
//     camera_out), darkened by `brightness` while the scenario's camera fault is on (a covered
//     lens / lights out, decided per frame from the frame's true pose and the mission status);
//   - answer the simulator's lock-step gate on `lockstep_topic` after every frame and every
//     /odom once robot_io has the command the event caused (LockstepGate, hybrid_core.hpp):
//     cmd_mux republishes on a wall timer, so /cmd_vel itself cannot be the gate.
//
// exabot::experiment::HybridTeachOperator (thesis 7.2)
//   A person who sees the marked route: HybridTeachDriver on /sim/ground_truth; commands on
//   /teach/command to the mission (START_TEACH, START/END_SEGMENT, START/END_PATH_EDGE,
//   NAME_PLACE, SAVE_MAP), drives landmark legs itself on /teleop/cmd_vel (cmd_mux gives
//   teleop priority) and leaves path legs to the path follower. Each frame is answered only
//   after landmark_mapper reported it and the last command took effect (mapper started/ended,
//   mission state / active primitive) and path_follower's detection (and learned model) of the
//   frame came, so the gate also waits for the mapper, the path follower and the mission.
// exabot::experiment::HybridScorer (thesis 7.4)
//   Starts the mission (START_REPLAY, or a goal on /mission/goal) and watches /mission/status:
//   the true position at each loop end and at the end, mission state changes (slowed, lost,
//   failed), distance driven while slowed/lost (ground truth), replans, planned routes, the
//   lateral error to a world path, and the camera fault's onset and the robot's stop after it.
//
// Exit codes as the other operators: 0 finished, 2 simulated time limit, 4 failed.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "exabot/executor/component.hpp"
#include "exabot/executor/planar_pose.hpp"
#include "exabot/experiment/hybrid_core.hpp"
#include "exabot/experiment/scenario_core.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/sim/world.hpp"
#include "operator_base.hpp"

namespace exabot::experiment {

namespace {

PlanarCommand command_of(const geometry_msgs::msg::Twist& t) { return {t.linear().x(), t.angular().z()}; }

// One row of the mission CSV (a status change).
struct MissionRow {
  double time_s = 0.0;
  std::string state, primitive, from, to, message;
  std::uint32_t edge_index = 0, edge_id = 0, loop = 0, replans = 0;
  double confidence = 0.0;
};

std::string csv_field(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return out + "\"";
}

}  // namespace

// Camera relay, lock-step answers and the mission's topics, shared by both hybrid operators.
class HybridOperatorBase : public OperatorBase {
 public:
  explicit HybridOperatorBase(Context& ctx) : OperatorBase(ctx) {
    const std::string lockstep_topic = ctx.declare<std::string>(
        "lockstep_topic", "/experiment/lockstep", {"", "the simulator's gate topic (its cmd_topic): one Twist per answered event"});
    const std::string camera_in = ctx.declare<std::string>("camera_in", "/camera/image_raw", {"", "the simulator's camera"});
    const std::string camera_out = ctx.declare<std::string>(
        "camera_out", "/experiment/camera/image_raw", {"", "the camera as the components under test see it (faults applied)"});
    fault_brightness_ = ctx.declare<double>("fault_brightness", 0.05, {"", "image brightness factor while the camera fault is on", 0, 1});
    gate_.emplace();
    // A gate answer that does not come within a second of wall time is a broken condition (the
    // simulator's gate then times out): say what is missing.
    watch_timer_ = ctx.create_wall_timer(std::chrono::milliseconds(500), [this] {
      if (!gate_->pending()) {
        pending_since_.reset();
        return;
      }
      const auto now = std::chrono::steady_clock::now();
      if (!pending_since_ || pending_key_ != gate_->waiting_for()) {
        pending_since_ = now;
        pending_key_ = gate_->waiting_for();
      } else if (now - *pending_since_ > std::chrono::seconds(1)) {
        ctx_.logger().throttled(LogLevel::Warn, "gate", std::chrono::seconds(5), "lock-step answer held: " + pending_key_);
      }
    });
    gate_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>(lockstep_topic);
    camera_pub_ = ctx.create_publisher<sensor_msgs::msg::Image>(camera_out, QoS::camera());
    teleop_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("/teleop/cmd_vel");
    command_pub_ = ctx.create_publisher<exabot_msgs::msg::TeachCommand>("/teach/command");
    goal_pub_ = ctx.create_publisher<std_msgs::msg::String>("/mission/goal");
    camera_sub_ = ctx.create_subscription<sensor_msgs::msg::Image>(
        camera_in, QoS::camera(), [this](std::shared_ptr<const sensor_msgs::msg::Image> m) { on_image(std::move(m)); });
    // cmd_mux's output; this subscription is made after robot_io's (robot.yaml comes first), so
    // robot_io has each /cmd_vel queued before the gate can open on it.
    mux_sub_ = ctx.create_subscription<geometry_msgs::msg::Twist>("/cmd_vel", QoS::default_profile(),
                                                                  [this](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
                                                                    gate_->mux_output(command_of(*m));
                                                                    pump();
                                                                  });
    path_cmd_sub_ = ctx.create_subscription<geometry_msgs::msg::Twist>(
        "/path_follower/cmd_vel", QoS::default_profile(), [this](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
          gate_->primitive_command(CommandSource::kPathFollower, command_of(*m));
          pump();
        });
    nav_cmd_sub_ = ctx.create_subscription<geometry_msgs::msg::Twist>(
        "/landmark_navigator/cmd_vel", QoS::default_profile(), [this](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
          gate_->primitive_command(CommandSource::kLandmarkNavigator, command_of(*m));
          pump();
        });
    active_sub_ = ctx.create_subscription<std_msgs::msg::String>(
        "/mission/active_primitive", QoS::transient_local(), [this](std::shared_ptr<const std_msgs::msg::String> m) {
          const auto s = parse_source(m->data());
          gate_->active_primitive(s.value_or(CommandSource::kNone));
          pump();
        });
    scale_sub_ = ctx.create_subscription<std_msgs::msg::Float32>(
        "/mission/speed_scale", QoS::transient_local(), [this](std::shared_ptr<const std_msgs::msg::Float32> m) {
          gate_->speed_scale(m->data());
          pump();
        });
    nav_status_sub_ = ctx.create_subscription<exabot_msgs::msg::LandmarkNavStatus>(
        "/landmark_navigator/status", QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::LandmarkNavStatus> m) {
          // The navigator answers every frame and /odom from its first "turning" status (its
          // first update after START_REPLAY) until done/failed/idle; its statuses come in order.
          // Whether it took a START_REPLAY before or after a given /odom is not visible (the
          // mission sends it at a wall-clock moment), so the first answer of a run is not awaited.
          gate_->navigator_running(m->state() == "turning" || m->state() == "following");
          pump();
          on_navigator_status(*m);
        });
    status_sub_ = ctx.create_subscription<exabot_msgs::msg::MissionStatus>(
        "/mission/status", QoS::default_profile(), [this](std::shared_ptr<const exabot_msgs::msg::MissionStatus> m) {
          mission_ = *m;
          have_mission_ = true;
          record_mission(*m);
          on_mission_status(*m);
          pump();
        });
  }

 protected:
  virtual void on_mission_status(const exabot_msgs::msg::MissionStatus&) {}
  virtual void on_navigator_status(const exabot_msgs::msg::LandmarkNavStatus&) {}
  // The camera fault for the frame whose true pose just arrived (brightness factor, 1 = none).
  virtual double frame_fault() { return 1.0; }

  void on_truth_event(std::int64_t stamp_ns) override {
    if (finished_) {  // shutting down: nothing is commanded any more, answer what the mux sends
      gate_->hold_frames(false);
      gate_->teleop(std::nullopt);
    }
    gate_->frame(stamp_ns);
    fault_ = finished_ ? 1.0 : frame_fault();
    if (fault_ < 1.0) ++fault_frames_;
    // The fault's stretches of simulated time (the run report redraws its frames dark there).
    if (recording_ && !finished_ && have_truth_) {
      const bool on = fault_ < 1.0;
      if (on && (fault_windows_.empty() || fault_windows_.back().second >= 0)) fault_windows_.push_back({truth_now_.time_s, -1.0});
      if (!on && !fault_windows_.empty() && fault_windows_.back().second < 0) fault_windows_.back().second = truth_now_.time_s;
    }
    if (finished_) pump();
  }
  void on_odom_event(std::int64_t stamp_ns) override {
    gate_->odom(stamp_ns);
    pump();
  }

  // The operator drives (teleop; the command is also this frame's expected answer) or leaves
  // the robot to the active primitive.
  void teleop(double linear, double angular) {
    gate_->teleop(PlanarCommand{linear, angular});
    teleop_pub_->publish(planar_twist(linear, angular));
  }
  void release_teleop() { gate_->teleop(std::nullopt); }

  void send(std::uint8_t command, const std::string& argument = {}) {
    exabot_msgs::msg::TeachCommand c;
    c.command(command);
    c.argument(argument);
    command_pub_->publish(std::move(c));
  }
  void send_goal(const std::string& place) {
    std_msgs::msg::String g;
    g.data(place);
    goal_pub_->publish(std::move(g));
  }

  // Publishes the gate's answer when the pending event may be answered.
  void pump() {
    while (gate_->take_answer() > 0) gate_pub_->publish(geometry_msgs::msg::Twist{});
  }

  std::string lockstep_json() const {
    std::ostringstream f;
    f << "\"lockstep_events_dropped\": " << gate_->dropped() << ", \"camera_fault_frames\": " << fault_frames_
      << ", \"camera_fault_s\": [";
    for (std::size_t i = 0; i < fault_windows_.size(); ++i) {
      f << (i ? ", " : "") << '[' << fault_windows_[i].first << ", " << fault_windows_[i].second << ']';
    }
    f << "], \"camera_fault_brightness\": " << fault_brightness_;
    return f.str();
  }

  void write_mission_csv(const std::string& path) const {
    if (path.empty()) return;
    std::ostringstream s;
    s << "time_s,state,primitive,edge_index,edge_id,from_place,to_place,loop,replans,confidence,message\n" << std::setprecision(9);
    for (const auto& r : mission_rows_) {
      s << r.time_s << ',' << r.state << ',' << r.primitive << ',' << r.edge_index << ',' << r.edge_id << ','
        << csv_field(r.from) << ',' << csv_field(r.to) << ',' << r.loop << ',' << r.replans << ',' << r.confidence << ','
        << csv_field(r.message) << '\n';
    }
    write_file_atomic(path, s.str());
  }

  std::optional<LockstepGate> gate_;
  exabot_msgs::msg::MissionStatus mission_;
  bool have_mission_ = false;
  std::vector<MissionRow> mission_rows_;
  double fault_brightness_ = 0.05;

 private:
  // A row per change of what the status describes (not per distance/confidence update).
  void record_mission(const exabot_msgs::msg::MissionStatus& m) {
    MissionRow r{Time::from_msg(m.header().stamp()).seconds(), m.state(), m.active_primitive(), m.from_place(), m.to_place(),
                 m.message(), m.edge_index(), m.edge_id(), m.loop(), m.replans(), m.confidence()};
    // Every status while a primitive drives (the mission's confidence is the active one's).
    if (r.primitive == "path_follower" || r.primitive == "landmark_navigator") record_confidence(r.time_s, r.confidence, r.primitive);
    if (!mission_rows_.empty()) {
      const MissionRow& l = mission_rows_.back();
      if (l.state == r.state && l.primitive == r.primitive && l.edge_index == r.edge_index && l.edge_id == r.edge_id &&
          l.loop == r.loop && l.replans == r.replans && l.message == r.message) {
        return;
      }
    }
    if (recording_) mission_rows_.push_back(r);
  }

  void on_image(std::shared_ptr<const sensor_msgs::msg::Image> m) {
    if (fault_ >= 1.0) {
      camera_pub_->publish(std::move(m));
      return;
    }
    auto dark = std::make_shared<sensor_msgs::msg::Image>(*m);
    darken(dark->data(), fault_);
    camera_pub_->publish(std::shared_ptr<const sensor_msgs::msg::Image>(std::move(dark)));
  }

  double fault_ = 1.0;
  std::uint64_t fault_frames_ = 0;
  // [onset, end) of each stretch with the camera fault on, simulated s; end -1: on to the end.
  std::vector<std::pair<double, double>> fault_windows_;
  Timer::SharedPtr watch_timer_;
  std::optional<std::chrono::steady_clock::time_point> pending_since_;
  std::string pending_key_;
  Publisher<geometry_msgs::msg::Twist>::SharedPtr gate_pub_, teleop_pub_;
  Publisher<sensor_msgs::msg::Image>::SharedPtr camera_pub_;
  Publisher<exabot_msgs::msg::TeachCommand>::SharedPtr command_pub_;
  Publisher<std_msgs::msg::String>::SharedPtr goal_pub_;
  Subscription<sensor_msgs::msg::Image>::SharedPtr camera_sub_;
  Subscription<geometry_msgs::msg::Twist>::SharedPtr mux_sub_, path_cmd_sub_, nav_cmd_sub_;
  Subscription<std_msgs::msg::String>::SharedPtr active_sub_;
  Subscription<std_msgs::msg::Float32>::SharedPtr scale_sub_;
  Subscription<exabot_msgs::msg::LandmarkNavStatus>::SharedPtr nav_status_sub_;
  Subscription<exabot_msgs::msg::MissionStatus>::SharedPtr status_sub_;
};

// ---------------------------------------------------------------------------------------------

class HybridTeachOperator : public HybridOperatorBase {
 public:
  explicit HybridTeachOperator(Context& ctx) : HybridOperatorBase(ctx) {
    map_dir_ = ctx.declare<std::string>(
        "map_dir", "", ParamInfo("", "hybrid map directory the mission is told to save (SAVE_MAP)").names(PathRole::kOutput));
    mission_csv_ = ctx.declare<std::string>("mission_csv", "", ParamInfo("", "mission status changes CSV").names(PathRole::kOutput));
    const auto xs = ctx.declare<std::vector<double>>("route_x_m", {}, {"m", "route points, world x: the start, then each leg's end"});
    const auto ys = ctx.declare<std::vector<double>>("route_y_m", {}, {"m", "route points, world y"});
    const auto kinds = ctx.declare<std::vector<std::string>>(
        "leg_kinds", {}, {"", "per leg (route points - 1): landmark (turn-move, teleop) or path (the path follower drives)"});
    const auto places = ctx.declare<std::vector<std::string>>(
        "place_names", {}, {"", "per route point: the place's name (START_TEACH for the first, NAME_PLACE after a leg; \"\" = auto)"});
    HybridTeachConfig t;
    t.landmark.forward_speed_mps = ctx.declare<double>("forward_speed_mps", 0.3, {"m/s", "forward speed along a landmark leg", 0.05, 1.3});
    t.landmark.settle_s = ctx.declare<double>("settle_s", t.landmark.settle_s, {"s", "standing still after each leg", 0, 10});
    // Whole-pulse wheel speeds: a turn gain of 10/s (not 1.5/s) so the turn ends (README).
    t.landmark.turn_gain_per_s = ctx.declare<double>("turn_gain_per_s", 10.0, {"1/s", "turn in place: omega = gain * heading error", 0.1, 20});
    t.landmark.turn_tolerance_rad = 0.03;
    t.path_end_radius_m = ctx.declare<double>("path_end_radius_m", 1.0, {"m", "a path leg ends within this of its end point", 0.05, 10});
    save_timeout_s_ = ctx.declare<double>("save_timeout_s", 30.0, {"s", "simulated time the mission has to write the map", 1, 600});
    const std::string mapper_status = ctx.declare<std::string>(
        "mapper_status_topic", "/landmark_mapper/status", {"", "landmark_mapper's ~/status (LandmarkTeachStatus)"});
    if (map_dir_.empty()) throw ParameterError(ctx.name(), "map_dir", "must be set");
    if (xs.size() != ys.size()) {
      throw ParameterError(ctx.name(), "route_y_m", std::to_string(ys.size()) + " values for " + std::to_string(xs.size()) + " x values");
    }
    if (xs.size() < 2) throw ParameterError(ctx.name(), "route_x_m", "needs the start and at least one leg end");
    if (kinds.size() != xs.size() - 1) {
      throw ParameterError(ctx.name(), "leg_kinds", std::to_string(kinds.size()) + " kinds for " + std::to_string(xs.size() - 1) + " legs");
    }
    if (!places.empty() && places.size() != xs.size()) {
      throw ParameterError(ctx.name(), "place_names", std::to_string(places.size()) + " names for " + std::to_string(xs.size()) + " route points");
    }
    std::vector<HybridLeg> legs;
    try {
      for (std::size_t i = 1; i < xs.size(); ++i) {
        legs.push_back({parse_leg_kind(kinds[i - 1], "leg_kinds[" + std::to_string(i - 1) + "]"), {xs[i], ys[i]},
                        places.empty() ? std::string() : places[i]});
      }
      driver_.emplace(Point2{xs[0], ys[0]}, places.empty() ? std::string() : places[0], std::move(legs), t);
    } catch (const ExperimentError& e) {
      throw ParameterError(ctx.name(), "route_x_m", e.what());
    }
    mapper_sub_ = ctx.create_subscription<exabot_msgs::msg::LandmarkTeachStatus>(
        mapper_status, QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::LandmarkTeachStatus> m) { on_mapper(*m); });
    // path_follower's detection of each frame, and its model when it learned one: the mission
    // keeps the first model after START_PATH_EDGE as the edge's appearance, so the command is
    // sent only once the frame's model reached the mission (it is subscribed before us).
    detection_sub_ = ctx.create_subscription<exabot_msgs::msg::PathDetection>(
        "/path_follower/detection", QoS::default_profile(), [this](std::shared_ptr<const exabot_msgs::msg::PathDetection> m) {
          if (Time::from_msg(m->header().stamp()).ns != frame_stamp_ns_) return;
          path_detected_ = true;
          path_model_due_ = m->found() && m->status() == "ok";  // learned in the ROI (not seeded)
          frame_inputs();
        });
    model_sub_ = ctx.create_subscription<exabot_msgs::msg::PathModel>(
        "/path_follower/model", QoS::default_profile(), [this](std::shared_ptr<const exabot_msgs::msg::PathModel> m) {
          if (Time::from_msg(m->header().stamp()).ns != frame_stamp_ns_) return;
          path_model_seen_ = true;
          frame_inputs();
        });
    gate_->hold_frames(true);
  }

 protected:
  void on_frame_truth(double time_s) override {
    if (awaiting_ == Awaiting::kSaved) {
      check_saved(time_s);
      if (!finished_) ready_zero();
      return;
    }
    if (awaiting_ == Awaiting::kFrame) {
      // The mapper did not report the previous frame before the simulator's gate gave up (it is
      // counted there too): that frame's step is dropped.
      ++late_frames_;
      awaiting_ = Awaiting::kNone;
    } else if (awaiting_ != Awaiting::kNone) {
      // A command's effect (mapper started/ended, mission state) is still awaited: the robot
      // stands still meanwhile, and the route goes on once it came.
      ++late_frames_;
      ready_zero();
      return;
    }
    if (!have_odom_) {  // the mapper skips frames without odometry, and so does the driver
      ready_zero();
      return;
    }
    if (!teach_start_) teach_start_ = truth_now_;
    frame_time_s_ = time_s;
    awaiting_ = Awaiting::kFrame;
    frame_stamp_ns_ = truth_stamp_ns_;
    mapper_reported_ = path_detected_ = path_model_due_ = path_model_seen_ = false;
  }

  void on_mission_status(const exabot_msgs::msg::MissionStatus& m) override {
    if (finished_) return;
    bool confirmed = false;
    switch (awaiting_) {
      case Awaiting::kTeaching: confirmed = m.state() == "teaching"; break;
      case Awaiting::kPathActive: confirmed = m.active_primitive() == "path_follower"; break;
      case Awaiting::kPathEnded: confirmed = m.active_primitive() != "path_follower"; break;
      default: break;
    }
    if (confirmed) {
      if (awaiting_ == Awaiting::kPathActive) release_teleop();
      awaiting_ = Awaiting::kNone;
      gate_->frame_ready();
    }
    if (m.state() == "failed" && !finished_) {
      finish("", 4, "the mission failed while teaching: " + m.message());
    }
  }

  void write_extra_files() override { write_mission_csv(mission_csv_); }

 private:
  enum class Awaiting { kNone, kFrame, kStarted, kEnded, kTeaching, kPathActive, kPathEnded, kSaved };

  void ready_zero() {
    teleop(0, 0);
    gate_->frame_ready();
    pump();
  }

  void on_mapper(const exabot_msgs::msg::LandmarkTeachStatus& s) {
    if (finished_) return;
    const std::string& event = s.event();
    const bool frame_event = event == "idle" || event == "frame" || event == "before_segment" || event == "keyframe_skipped";
    if (event == "frame") ++frames_learned_;
    if (awaiting_ == Awaiting::kFrame && frame_event && Time::from_msg(s.header().stamp()).ns == frame_stamp_ns_) {
      mapper_reported_ = true;
      frame_inputs();
    } else if ((awaiting_ == Awaiting::kStarted && event == "started") || (awaiting_ == Awaiting::kEnded && event == "ended")) {
      awaiting_ = Awaiting::kNone;
      gate_->frame_ready();
      pump();
    }
  }

  // The frame's step, once the mapper reported the frame and path_follower's detection (and
  // learned model) of it came.
  void frame_inputs() {
    if (finished_ || awaiting_ != Awaiting::kFrame || !mapper_reported_ || !path_detected_) return;
    if (path_model_due_ && !path_model_seen_) return;
    step_ = driver_->update(frame_time_s_, truth_now_.x_m, truth_now_.y_m, truth_now_.yaw_rad);
    awaiting_ = Awaiting::kNone;
    carry_out(step_);
  }

  // The step's command to the robot and its teach command; the frame is ready unless the
  // command's effect is awaited.
  void carry_out(const HybridStep& step) {
    if (step.teleop) {
      teleop(step.linear_mps, step.angular_radps);
    } else {
      release_teleop();
    }
    switch (step.action) {
      case HybridAction::kNone: break;
      case HybridAction::kStartTeach:
        send(TC::START_TEACH, step.argument);
        place_reached(step.argument.empty() ? "start" : step.argument);
        awaiting_ = Awaiting::kTeaching;
        break;
      case HybridAction::kStartSegment:
        send(TC::START_SEGMENT);
        awaiting_ = Awaiting::kStarted;
        break;
      case HybridAction::kEndSegment:
        send(TC::END_SEGMENT);
        ++legs_done_;
        EXABOT_INFO(ctx_.logger(), "landmark leg " << step.leg << " ends at t " << last_time_s_ << " s");
        awaiting_ = Awaiting::kEnded;
        break;
      case HybridAction::kStartPathEdge:
        send(TC::START_PATH_EDGE);
        teleop(0, 0);  // until the mission made the path follower active
        awaiting_ = Awaiting::kPathActive;
        break;
      case HybridAction::kEndPathEdge:
        send(TC::END_PATH_EDGE);
        ++legs_done_;
        EXABOT_INFO(ctx_.logger(), "path leg " << step.leg << " ends at t " << last_time_s_ << " s");
        awaiting_ = Awaiting::kPathEnded;
        break;
      case HybridAction::kNamePlace:
        send(TC::NAME_PLACE, step.argument);
        place_reached(step.argument);
        break;
      case HybridAction::kSaveMap:
        // The route is taught: what is reported is this frame's; the frames that pass while the
        // map is saved are not recorded.
        recording_ = false;
        end_true_ = truth_now_;
        end_odom_ = odom_now_;
        end_odometer_m_ = odometer_m_;
        teleop(0, 0);
        send(TC::SAVE_MAP, map_dir_);
        save_asked_s_ = last_time_s_;
        awaiting_ = Awaiting::kSaved;
        break;
    }
    if (awaiting_ == Awaiting::kNone || awaiting_ == Awaiting::kSaved) gate_->frame_ready();
    pump();
  }

  // The true pose where a place was first named (a name given again closes a loop there).
  void place_reached(const std::string& name) {
    if (std::find(place_names_.begin(), place_names_.end(), name) != place_names_.end()) return;
    place_names_.push_back(name);
    std::ostringstream s;
    s << std::setprecision(9) << json_string(name) << ": [" << truth_now_.x_m << ", " << truth_now_.y_m << ", "
      << truth_now_.yaw_rad << "]";
    places_.push_back(s.str());
  }

  void check_saved(double time_s) {
    std::error_code ec;
    if (std::filesystem::exists(std::filesystem::path(map_dir_) / maps::kIndexFileName, ec)) {
      report();
      return;
    }
    if (time_s - save_asked_s_ > save_timeout_s_) finish("", 4, "the mission did not write the map '" + map_dir_ + "'");
  }

  void report() {
    std::size_t landmarks = 0, segments = 0, path_edges = 0, appearance_edges = 0;
    double path_length_m = 0, segment_length_m = 0;
    std::uintmax_t bytes = 0;
    std::size_t nodes = 0;
    try {
      const maps::TopologicalMap map = maps::load_map(map_dir_);
      nodes = map.nodes().size();
      for (const auto& e : map.edges()) {
        if (const auto* seg = std::get_if<maps::LandmarkSegment>(&e.kind)) {
          landmarks += seg->landmarks.size();
          segment_length_m += seg->length_m;
          ++segments;
        } else if (const auto* p = std::get_if<maps::PathFollowingEdge>(&e.kind)) {
          path_length_m += p->length_m;
          if (!p->appearance.empty()) ++appearance_edges;
          ++path_edges;
        }
      }
      bytes = directory_bytes(map_dir_);
    } catch (const std::exception& e) {
      ctx_.logger().error(std::string("the saved hybrid map does not load: ") + e.what());
      finish("", 4, "map not loadable");
      return;
    }
    std::ostringstream f;
    f << std::setprecision(9) << "\"role\": \"hybrid_teach\", \"nodes\": " << nodes << ", \"segments\": " << segments
      << ", \"path_edges\": " << path_edges << ", \"path_edges_with_appearance\": " << appearance_edges
      << ", \"landmarks\": " << landmarks << ", \"segment_length_m\": " << segment_length_m
      << ", \"path_length_m\": " << path_length_m << ", \"map_bytes\": " << bytes << ", \"legs_taught\": " << legs_done_
      << ", \"frames_learned\": " << frames_learned_ << ", \"late_frames\": " << late_frames_
      << ", \"odometer_m\": " << end_odometer_m_ << ", \"start_true\": [" << teach_start_->x_m << ", " << teach_start_->y_m
      << ", " << teach_start_->yaw_rad << "]"
      << ", \"end_true\": [" << end_true_.x_m << ", " << end_true_.y_m << ", " << end_true_.yaw_rad << "]"
      << ", \"end_odom\": [" << end_odom_.x_m << ", " << end_odom_.y_m << ", " << end_odom_.yaw_rad << "]"
      << ", \"places\": {";
    for (std::size_t i = 0; i < places_.size(); ++i) f << (i ? ", " : "") << places_[i];
    f << "}, " << lockstep_json();
    finish(f.str(), 0, "hybrid route taught");
  }

  std::string map_dir_, mission_csv_;
  double save_timeout_s_ = 30, save_asked_s_ = 0;
  std::optional<HybridTeachDriver> driver_;
  HybridStep step_;
  Awaiting awaiting_ = Awaiting::kNone;
  std::int64_t frame_stamp_ns_ = 0;
  bool mapper_reported_ = false, path_detected_ = false, path_model_due_ = false, path_model_seen_ = false;
  double frame_time_s_ = 0;
  int frames_learned_ = 0, late_frames_ = 0, legs_done_ = 0;
  std::optional<TrajectorySample> teach_start_;
  TrajectorySample end_true_, end_odom_;
  double end_odometer_m_ = 0.0;
  std::vector<std::string> places_;  // JSON members "name": [x, y, yaw] (true pose when named)
  std::vector<std::string> place_names_;
  Subscription<exabot_msgs::msg::LandmarkTeachStatus>::SharedPtr mapper_sub_;
  Subscription<exabot_msgs::msg::PathDetection>::SharedPtr detection_sub_;
  Subscription<exabot_msgs::msg::PathModel>::SharedPtr model_sub_;
};

// ---------------------------------------------------------------------------------------------

class HybridScorer : public HybridOperatorBase {
 public:
  explicit HybridScorer(Context& ctx) : HybridOperatorBase(ctx) {
    mission_csv_ = ctx.declare<std::string>("mission_csv", "", ParamInfo("", "mission status changes CSV").names(PathRole::kOutput));
    mode_ = ctx.declare<std::string>("mode", "replay", {"", "replay (START_REPLAY of the mission's map) or goal (/mission/goal)"});
    goal_ = ctx.declare<std::string>("goal", "", {"", "mode goal: the place to go to"});
    target_x_m_ = ctx.declare<double>("target_x_m", 0.0, {"m", "true position of the route's end (loop ends: the loop's start)"});
    target_y_m_ = ctx.declare<double>("target_y_m", 0.0, {"m", "true position of the route's end"});
    hold_s_ = ctx.declare<double>("hold_s", 1.0, {"s", "after the mission ended (done, lost, failed): time before the end is measured", 0, 30});
    stop_speed_mps_ = ctx.declare<double>(
        "stop_speed_mps", 0.01, {"m/s", "after the fault, stopped: the mission gave up and the true speed is below this", 0.0001, 1});
    fault_from_ = ctx.declare<std::string>("fault_from_place", "", {"", "camera fault on the edge from this place (\"\" = no fault)"});
    fault_to_ = ctx.declare<std::string>("fault_to_place", "", {"", "... to this place"});
    fault_after_m_ = ctx.declare<double>("fault_after_m", 0.0, {"m", "the fault begins this far (true path length) into that edge", 0, 1000});
    fault_latched_ = ctx.declare<bool>(
        "fault_latched", true, {"", "true: the fault stays on once begun (lost); false: only while the mission is on that edge (a blocked edge)"});
    world_ = ctx.declare<std::string>("world", "", ParamInfo("", "world YAML of the scored path (\"\" = none)").names(PathRole::kInputFile));
    path_region_ = ctx.declare<std::string>("path_region", "", {"", "path region whose centreline the lateral error is measured to"});
    lateral_edges_ = ctx.declare<int>("lateral_edges", 1, {"", "the lateral error is scored on the route's first this many edges", 1, 1000});
    settle_threshold_m_ = ctx.declare<double>("settle_threshold_m", 0.25, {"m", "on the path once within this of its centreline", 0.01, 10});
    if (mode_ != "replay" && mode_ != "goal") throw ParameterError(ctx.name(), "mode", "'" + mode_ + "' is not replay or goal");
    if (mode_ == "goal" && goal_.empty()) throw ParameterError(ctx.name(), "goal", "must be set in mode goal");
    route_sub_ = ctx.create_subscription<exabot_msgs::msg::MissionRoute>(
        "/mission/route", QoS::transient_local(), [this](std::shared_ptr<const exabot_msgs::msg::MissionRoute> m) {
          std::ostringstream s;
          s << std::setprecision(9) << "{\"goal\": " << json_string(m->goal()) << ", \"length_m\": " << m->length_m()
            << ", \"replans\": " << m->replans() << ", \"places\": [";
          for (std::size_t i = 0; i < m->places().size(); ++i) s << (i ? ", " : "") << json_string(m->places()[i]);
          s << "], \"primitives\": [";
          for (std::size_t i = 0; i < m->primitives().size(); ++i) s << (i ? ", " : "") << json_string(m->primitives()[i]);
          s << "]}";
          routes_.push_back(s.str());
          last_route_m_ = m->length_m();
        });
    detection_sub_ = ctx.create_subscription<exabot_msgs::msg::PathDetection>(
        "/path_follower/detection", QoS::default_profile(), [this](std::shared_ptr<const exabot_msgs::msg::PathDetection> m) {
          if (started_at_s_ >= 0 && m->found() && first_detection_s_ < 0 && mission_.active_primitive() == "path_follower") {
            first_detection_s_ = Time::from_msg(m->header().stamp()).seconds() - started_at_s_;
          }
        });
    gate_->hold_frames(true);  // until the mission acknowledged the start
  }

  void start() override {
    if (world_.empty()) return;
    load_path_centreline(ctx_, world_, path_region_, centreline_, closed_);
  }

 protected:
  double frame_fault() override {
    if (fault_from_.empty() || !have_truth_) return 1.0;
    const bool on_edge = have_mission_ && mission_.from_place() == fault_from_ && mission_.to_place() == fault_to_ &&
                         (mission_.state() == "replaying" || mission_.state() == "going" || mission_.state() == "slowed" ||
                          mission_.state() == "lost");
    if (on_edge && !edge_entered_) {
      edge_entered_ = true;
      edge_path_m_ = 0.0;
    }
    if (!on_edge && !fault_latched_) {
      edge_entered_ = false;
      fault_on_ = false;
    }
    if (on_edge && !fault_on_ && edge_path_m_ >= fault_after_m_) {
      fault_on_ = true;
      if (fault_onset_s_ < 0) {
        fault_onset_s_ = truth_now_.time_s;
        fault_onset_ = truth_now_;
        EXABOT_INFO(ctx_.logger(), "camera fault on at t " << fault_onset_s_ << " s (" << fault_from_ << " -> " << fault_to_ << ")");
      }
    }
    return fault_on_ ? fault_brightness_ : 1.0;
  }

  void on_frame_truth(double time_s) override {
    if (have_prev_) {
      const double step_m = std::hypot(truth_now_.x_m - prev_.x_m, truth_now_.y_m - prev_.y_m);
      const double dt = truth_now_.time_s - prev_.time_s;
      if (edge_entered_) edge_path_m_ += step_m;
      if (started_at_s_ >= 0 && ended_at_s_ < 0) driven_m_ += step_m;
      const std::string& st = mission_.state();
      if (st == "slowed") slowed_m_ += step_m;
      if (st == "lost") lost_m_ += step_m;
      if (fault_onset_s_ >= 0) {
        // Stopped: the mission gave up (lost, failed, stopped) and the robot stands; a turn in
        // place between edges is not a stop.
        const bool gave_up = st == "lost" || st == "failed" || st == "stopped";
        if (stopped_at_s_ < 0) {
          dark_m_ += step_m;
          if (gave_up && dt > 0 && step_m / dt < stop_speed_mps_) stopped_at_s_ = time_s;
        } else {
          after_stop_m_ += step_m;
        }
      }
    }
    prev_ = truth_now_;
    have_prev_ = true;
    score_lateral(time_s);
    if (started_at_s_ < 0) {
      if (!have_odom_) {  // the mission begins a drive with the first /odom
        gate_->frame_ready();
        pump();
        return;
      }
      if (!asked_) {
        asked_ = true;
        if (mode_ == "replay") {
          send(TC::START_REPLAY);
        } else {
          send_goal(goal_);
        }
      }
      return;  // held until the mission's answer (on_mission_status)
    }
    if (ended_at_s_ >= 0 && time_s - ended_at_s_ >= hold_s_) report();
  }

  void on_mission_status(const exabot_msgs::msg::MissionStatus& m) override {
    if (finished_) return;
    const std::string& st = m.state();
    const double t = Time::from_msg(m.header().stamp()).seconds();
    if (started_at_s_ < 0 && asked_) {
      if (st == "replaying" || st == "going" || st == "slowed") {
        started_at_s_ = t;
        gate_->hold_frames(false);
        gate_->frame_ready();
      } else if (st == "failed") {
        finish("", 4, "the mission did not start: " + m.message());
        return;
      }
    }
    if (started_at_s_ < 0) return;
    while (m.loop() > loop_end_error_m_.size() && truth_.size() > 0) {
      const TrajectorySample& p = truth_at(t);
      loop_end_error_m_.push_back(std::hypot(p.x_m - target_x_m_, p.y_m - target_y_m_));
      loop_end_s_.push_back(t);
      EXABOT_INFO(ctx_.logger(), "loop " << loop_end_error_m_.size() << " done at t " << t << " s: error " << loop_end_error_m_.back() << " m");
    }
    if (st == "slowed" && slowed_at_s_ < 0 && fault_onset_s_ >= 0) slowed_at_s_ = t;
    if (st == "lost" && lost_at_s_ < 0) lost_at_s_ = t;
    replans_ = m.replans();
    if (ended_at_s_ < 0 && (st == "done" || st == "failed" || st == "stopped" || st == "lost")) {
      ended_at_s_ = t;
      end_state_ = st;
      end_message_ = m.message();
      EXABOT_INFO(ctx_.logger(), "mission " << st << " at t " << t << " s" << (m.message().empty() ? "" : ": " + m.message()));
    }
  }

  void write_extra_files() override { write_mission_csv(mission_csv_); }

 private:
  void score_lateral(double time_s) {
    if (centreline_.empty() || started_at_s_ < 0 || lateral_done_) return;
    if (have_mission_ && (mission_.edge_index() >= static_cast<std::uint32_t>(lateral_edges_) || ended_at_s_ >= 0)) {
      lateral_done_ = true;
      return;
    }
    const double t = time_s - started_at_s_;
    const double lateral = signed_lateral_error_m(centreline_, closed_, {truth_now_.x_m, truth_now_.y_m});
    if (t >= next_sample_s_) {
      lateral_t_.push_back(t);
      lateral_.push_back(lateral);
      next_sample_s_ += 0.5;
    }
    if (on_path_at_s_ < 0 && std::abs(lateral) < settle_threshold_m_) on_path_at_s_ = t;
    if (on_path_at_s_ >= 0) max_after_on_path_m_ = std::max(max_after_on_path_m_, std::abs(lateral));
    max_lateral_m_ = std::max(max_lateral_m_, std::abs(lateral));
  }

  void report() {
    const double end_error = std::hypot(truth_now_.x_m - target_x_m_, truth_now_.y_m - target_y_m_);
    std::ostringstream f;
    f << std::setprecision(9) << "\"role\": \"hybrid_scorer\", \"mode\": " << json_string(mode_) << ", \"goal\": " << json_string(goal_)
      << ", \"end_state\": " << json_string(end_state_) << ", \"end_message\": " << json_string(end_message_)
      << ", \"arrived\": " << (end_state_ == "done" ? "true" : "false") << ", \"loop_end_error_m\": " << json_array(loop_end_error_m_)
      << ", \"loop_end_s\": " << json_array(loop_end_s_) << ", \"end_error_m\": " << end_error << ", \"end_true\": ["
      << truth_now_.x_m << ", " << truth_now_.y_m << ", " << truth_now_.yaw_rad << "]"
      << ", \"started_at_s\": " << started_at_s_ << ", \"ended_at_s\": " << ended_at_s_ << ", \"driven_m\": " << driven_m_
      << ", \"odometer_m\": " << odometer_m_ << ", \"replans\": " << replans_ << ", \"route_m\": " << last_route_m_
      << ", \"distance_slowed_m\": " << slowed_m_ << ", \"distance_lost_m\": " << lost_m_ << ", \"routes\": [";
    for (std::size_t i = 0; i < routes_.size(); ++i) f << (i ? ", " : "") << routes_[i];
    f << "]";
    if (fault_onset_s_ >= 0) {
      f << ", \"fault_onset_s\": " << fault_onset_s_ << ", \"fault_onset_true\": [" << fault_onset_.x_m << ", " << fault_onset_.y_m
        << "], \"slowed_after_s\": " << (slowed_at_s_ >= 0 ? slowed_at_s_ - fault_onset_s_ : -1.0)
        << ", \"lost_after_s\": " << (lost_at_s_ >= 0 ? lost_at_s_ - fault_onset_s_ : -1.0)
        << ", \"stopped_after_s\": " << (stopped_at_s_ >= 0 ? stopped_at_s_ - fault_onset_s_ : -1.0)
        << ", \"distance_driven_blind_m\": " << dark_m_ << ", \"distance_after_stop_m\": " << after_stop_m_;
    }
    if (!centreline_.empty()) {
      f << ", \"lateral_error_m\": " << json_array(lateral_) << ", \"lateral_time_s\": " << json_array(lateral_t_)
        << ", \"first_detection_s\": " << first_detection_s_ << ", \"on_path_after_s\": " << on_path_at_s_
        << ", \"max_offset_after_on_path_m\": " << (on_path_at_s_ >= 0 ? max_after_on_path_m_ : -1.0)
        << ", \"max_offset_m\": " << max_lateral_m_ << ", \"settle_threshold_m\": " << settle_threshold_m_;
    }
    f << ", " << lockstep_json();
    finish(f.str(), 0, "mission " + end_state_);
  }

  std::string mission_csv_, mode_, goal_, end_state_, end_message_;
  double target_x_m_ = 0, target_y_m_ = 0, hold_s_ = 1, stop_speed_mps_ = 0.01;
  std::string fault_from_, fault_to_;
  double fault_after_m_ = 0;
  bool fault_latched_ = true, fault_on_ = false, edge_entered_ = false;
  double edge_path_m_ = 0;
  std::string world_, path_region_;
  int lateral_edges_ = 1;
  double settle_threshold_m_ = 0.25;
  std::vector<Point2> centreline_;
  bool closed_ = false, lateral_done_ = false;
  std::vector<double> lateral_, lateral_t_;
  double next_sample_s_ = 0, on_path_at_s_ = -1, max_after_on_path_m_ = 0, max_lateral_m_ = 0, first_detection_s_ = -1;
  bool asked_ = false;
  double started_at_s_ = -1, ended_at_s_ = -1;
  std::vector<double> loop_end_error_m_, loop_end_s_;
  std::uint32_t replans_ = 0;
  double last_route_m_ = 0;
  std::vector<std::string> routes_;
  bool have_prev_ = false;
  TrajectorySample prev_, fault_onset_;
  double driven_m_ = 0, slowed_m_ = 0, lost_m_ = 0, dark_m_ = 0, after_stop_m_ = 0;
  double fault_onset_s_ = -1, slowed_at_s_ = -1, lost_at_s_ = -1, stopped_at_s_ = -1;
  Subscription<exabot_msgs::msg::MissionRoute>::SharedPtr route_sub_;
  Subscription<exabot_msgs::msg::PathDetection>::SharedPtr detection_sub_;
};

}  // namespace exabot::experiment

EXABOT_REGISTER_TESTING_COMPONENT(exabot::experiment::HybridTeachOperator)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::experiment::HybridScorer)
