// mission: the hybrid sequencer of thesis Ch. 7 over DDS (a thin shell over
// exabot_mission_core's MissionSequencer).
//
// Subscribes /teach/command (TeachCommand), /mission/goal (std_msgs/String), `odom`
// (nav_msgs/Odometry: remap to /odom), /landmark_navigator/status, /path_follower/detection,
// /path_follower/model, /landmark_mapper/status.
// Publishes /mission/active_primitive (std_msgs/String) and /mission/speed_scale
// (std_msgs/Float32), both transient-local; /mission/mapper_command and
// /mission/navigator_command (TeachCommand); /path_follower/seed_model (PathModel,
// transient-local: a late path follower still gets the seed; empty = clear); /mission/route
// (MissionRoute, transient-local); /mission/map (MissionMap, transient-local: the places and
// edges of the map being taught, else of the map loaded or saved; empty when there is none), on
// every change of it; /mission/status (MissionStatus) on every change and at status_rate_hz.
// Serves ~/go_to_place (exabot_msgs/srv/GoToPlace: as the place on /mission/goal, answered
// with whether the mission took it) and ~/save_map (exabot_msgs/srv/SaveMap: as SAVE_MAP while
// teaching, answered once the map is saved or the save failed: it may wait for the
// landmark_mapper, up to mapper_save_timeout_s).
//
// Map I/O happens here and only here (save_hybrid_map, load): maps::load_map of the mapper's
// staging directory, the core's merge, maps::save_map (atomic). Every callback runs on the
// executor strand, so the core is never entered twice at once.
#include <chrono>
#include <cmath>
#include <optional>

#include "exabot/executor/component.hpp"
#include "exabot/executor/planar_pose.hpp"
#include "exabot/executor/service.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/mission/mission.hpp"

namespace exabot::mission {

namespace {
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

// Timeouts (lost, mapper save, input warnings) are checked this often: fine enough for
// lost_timeout_s of a second or more, cheap on the strand.
constexpr double kTickHz = 10.0;

exabot::LogLevel to_log_level(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return exabot::LogLevel::Debug;
    case LogLevel::kInfo: return exabot::LogLevel::Info;
    case LogLevel::kWarn: return exabot::LogLevel::Warn;
    case LogLevel::kError: return exabot::LogLevel::Error;
  }
  return exabot::LogLevel::Info;
}

std::chrono::nanoseconds period_of(double hz) { return std::chrono::nanoseconds(static_cast<int64_t>(1e9 / hz)); }
}  // namespace

class Mission : public Component {
 public:
  explicit Mission(Context& ctx) : ctx_(ctx) {
    const MissionConfig config = ctx.declare_table(mission_table());
    status_rate_hz_ = ctx.declare<double>("status_rate_hz", 2.0,
        {"Hz", "rate of /mission/status besides every change", 0.1, 100.0});
    shutdown_after_save_ = ctx.declare<bool>("shutdown_after_save", false,
        {"", "end the executor after SAVE_MAP: exit code 0 when the map was saved, 1 when not (scripted teaching)"});
    core_ = std::make_unique<MissionSequencer>(config);  // valid: declare_table checked it

    primitive_pub_ = ctx.create_publisher<std_msgs::msg::String>("/mission/active_primitive", QoS::transient_local());
    speed_pub_ = ctx.create_publisher<std_msgs::msg::Float32>("/mission/speed_scale", QoS::transient_local());
    route_pub_ = ctx.create_publisher<exabot_msgs::msg::MissionRoute>("/mission/route", QoS::transient_local());
    map_pub_ = ctx.create_publisher<exabot_msgs::msg::MissionMap>("/mission/map", QoS::transient_local());
    status_pub_ = ctx.create_publisher<exabot_msgs::msg::MissionStatus>("/mission/status");
    mapper_pub_ = ctx.create_publisher<exabot_msgs::msg::TeachCommand>("/mission/mapper_command");
    navigator_pub_ = ctx.create_publisher<exabot_msgs::msg::TeachCommand>("/mission/navigator_command");
    seed_pub_ = ctx.create_publisher<exabot_msgs::msg::PathModel>("/path_follower/seed_model", QoS::transient_local());

    command_sub_ = ctx.create_subscription<exabot_msgs::msg::TeachCommand>(
        "/teach/command", QoS::default_profile(), [this](std::shared_ptr<const exabot_msgs::msg::TeachCommand> m) {
          const auto kind = command_kind(m->command());
          if (!kind) {
            ctx_.logger().warn("unknown TeachCommand " + std::to_string(m->command()) + " on /teach/command: ignored");
            return;
          }
          apply(core_->command(Command{*kind, m->argument(), m->length_m()}, now_s()));
        });
    goal_sub_ = ctx.create_subscription<std_msgs::msg::String>(
        "/mission/goal", QoS::default_profile(),
        [this](std::shared_ptr<const std_msgs::msg::String> m) { apply(core_->goal(m->data(), now_s())); });
    odom_sub_ = ctx.create_subscription<nav_msgs::msg::Odometry>(
        "odom", QoS::default_profile(), [this](std::shared_ptr<const nav_msgs::msg::Odometry> m) { on_odom(*m); });
    nav_sub_ = ctx.create_subscription<exabot_msgs::msg::LandmarkNavStatus>(
        "/landmark_navigator/status", QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::LandmarkNavStatus> m) {
          apply(core_->navigator_status(
              NavigatorStatus{m->state(), m->confidence(), m->segment_index(), m->segment_count(), m->distance_m()},
              now_s()));
        });
    detection_sub_ = ctx.create_subscription<exabot_msgs::msg::PathDetection>(
        "/path_follower/detection", QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::PathDetection> m) {
          apply(core_->path_detection(PathDetection{m->found(), m->confidence(), m->status()}, now_s()));
        });
    model_sub_ = ctx.create_subscription<exabot_msgs::msg::PathModel>(
        "/path_follower/model", QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::PathModel> m) { on_model(*m); });
    mapper_sub_ = ctx.create_subscription<exabot_msgs::msg::LandmarkTeachStatus>(
        "/landmark_mapper/status", QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::LandmarkTeachStatus> m) {
          apply(core_->mapper_status(
              MapperStatus{m->event(), m->learning(), m->segments(), m->frames_processed(), m->saved_path()}, now_s()));
        });
    go_service_ = ctx.create_service<exabot_msgs::srv::GoToPlace>(
        "~/go_to_place", [this](const exabot_msgs::srv::GoToPlace_Request& rq, exabot_msgs::srv::GoToPlace_Response& rs) {
          on_go_to_place(rq, rs);
        });
    save_service_ = ctx.create_service<exabot_msgs::srv::SaveMap>(
        "~/save_map", [this](const exabot_msgs::srv::SaveMap_Request& rq, Service<exabot_msgs::srv::SaveMap>::Responder r) {
          on_save_map(rq, std::move(r));
        });
    tick_timer_ = ctx.create_timer(period_of(kTickHz), [this] { apply(core_->tick(now_s())); });
    status_timer_ = ctx.create_timer(period_of(status_rate_hz_), [this] { publish_status(); });
  }

  void start() override {
    apply(core_->start(now_s()));
    if (core_->config().autostart == Autostart::kReplay && core_->state() == State::kFailed) {
      throw ComponentError("component '" + ctx_.name() + "': parameter 'autostart'", core_->status().message);
    }
    EXABOT_INFO(ctx_.logger(), "mission " << to_string(core_->state()) << "; map_path '" << core_->config().map_path
                                          << "'");
  }

  void stop() override {
    // Nothing may keep driving once the sequencer is gone.
    publish_primitive(Primitive::kNone);
    if (!core_->save_failure().empty()) ctx_.report_failure("the last SAVE_MAP failed: " + core_->save_failure());
  }

 private:
  double now_s() const { return ctx_.now().seconds(); }

  void on_odom(const nav_msgs::msg::Odometry& m) {
    const double x = m.pose().pose().position().x(), y = m.pose().pose().position().y();
    if (have_pose_) odometer_m_ += std::hypot(x - last_x_, y - last_y_);
    have_pose_ = true;
    last_x_ = x;
    last_y_ = y;
    apply(core_->odometry(Odometry{odometer_m_, yaw_of(m.pose().pose().orientation()), x, y}, now_s()));
  }

  void on_model(const exabot_msgs::msg::PathModel& m) {
    const std::size_t n = m.weight().size();
    if (m.mean_hsv().size() != 3 * n || m.cov_hsv().size() != 9 * n) {
      ctx_.logger().throttled(exabot::LogLevel::Warn, "model_sizes", std::chrono::seconds(5),
                              "PathModel with " + std::to_string(n) + " weights, " + std::to_string(m.mean_hsv().size()) +
                                  " means and " + std::to_string(m.cov_hsv().size()) + " covariances: ignored");
      return;
    }
    PathModel model(n);
    for (std::size_t i = 0; i < n; ++i) {
      model[i].weight = m.weight()[i];
      for (std::size_t k = 0; k < 3; ++k) model[i].mean_hsv[k] = m.mean_hsv()[3 * i + k];
      for (std::size_t k = 0; k < 9; ++k) model[i].cov_hsv[k] = m.cov_hsv()[9 * i + k];
    }
    apply(core_->path_model(model, now_s()));
  }

  static bool driving(State s) { return s == State::kGoing || s == State::kSlowed || s == State::kReplaying; }

  // As a place on /mission/goal; accepted when the mission set off for it.
  void on_go_to_place(const exabot_msgs::srv::GoToPlace_Request& rq, exabot_msgs::srv::GoToPlace_Response& rs) {
    const bool was_driving = driving(core_->state());
    apply(core_->goal(rq.place(), now_s()));
    const Status s = core_->status();
    const bool going = !was_driving && driving(s.state) && s.goal == rq.place();
    rs.accepted(going);
    rs.message(!s.message.empty() ? s.message
                                  : going ? "going to '" + rq.place() + "'" : std::string("not going (state ") + to_string(s.state) + ")");
  }

  // As SAVE_MAP with the request's path; answered when the save has ended (at once when the core
  // refuses it or saves without the landmark_mapper, else when the mapper's part has come).
  void on_save_map(const exabot_msgs::srv::SaveMap_Request& rq, Service<exabot_msgs::srv::SaveMap>::Responder r) {
    save_result_.reset();
    mapper_save_asked_ = false;
    apply(core_->command(Command{CommandKind::kSaveMap, rq.path(), 0.0}, now_s()));
    if (save_result_ || !mapper_save_asked_) {
      reply_save(r);
      return;
    }
    save_reply_ = std::move(r);  // answered by apply() once the save has ended
    save_wait_message_ = core_->status().message;
  }

  // The answer to ~/save_map from the save's result (save_hybrid_map) or the core's refusal.
  void reply_save(Service<exabot_msgs::srv::SaveMap>::Responder& r) {
    exabot_msgs::srv::SaveMap_Response rs;
    const Status s = core_->status();
    rs.success(save_result_ && save_result_->saved);
    rs.path(save_result_ && save_result_->saved ? save_result_->dir : "");
    rs.message(rs.success() ? "map saved to '" + save_result_->dir + "'" : s.message.empty() ? "map not saved" : s.message);
    r.send(rs);
    save_result_.reset();
  }

  // A ~/save_map waiting for the mapper: answered when the save has ended, failed (the core's
  // message becomes "SAVE_MAP: ..."), or teaching ended.
  void check_save_reply() {
    if (!save_reply_) return;
    const Status s = core_->status();
    const bool failed = s.message != save_wait_message_ && s.message.rfind("SAVE_MAP: ", 0) == 0;
    if (save_result_ || failed || s.state != State::kTeaching) reply_save(save_reply_);
  }

  // Carries out the core's actions in order, then publishes the status if it changed.
  void apply(Actions actions) {
    for (Action& a : actions) {
      std::visit(Overloaded{
                     [this](const SetPrimitive& p) { publish_primitive(p.primitive); },
                     [this](const SetSpeedScale& s) {
                       std_msgs::msg::Float32 msg;
                       msg.data(static_cast<float>(s.scale));
                       speed_pub_->publish(std::move(msg));
                     },
                     [this](const MapperCommand& c) {
                       if (c.kind == CommandKind::kSaveMap) mapper_save_asked_ = true;
                       publish_command(*mapper_pub_, c.kind, c.argument, {}, 0.0);
                     },
                     [this](const NavigatorCommand& c) {
                       if (c.kind == NavigatorCommand::Kind::kStop) {
                         publish_command(*navigator_pub_, CommandKind::kStop, "", {}, 0.0);
                       } else {
                         publish_command(*navigator_pub_, CommandKind::kStartReplay, c.map_dir, c.edge_ids,
                                         c.azimuth_offset_rad);
                       }
                     },
                     [this](const SeedModel& s) { publish_seed(s.model); },
                     [this](const PlannedRoute& r) { publish_route(r); },
                     [this](const LogLine& l) { ctx_.logger().log(to_log_level(l.level), l.text); },
                     [this](const SaveHybridMap& s) { save_hybrid_map(s); },
                     [this](const LoadMap& l) { load(l.dir); },
                 },
                 a);
    }
    const Status s = core_->status();
    if (!published_ || status_changed(last_status_, s)) publish_status(s);
    publish_map_if_changed();
    check_save_reply();
  }

  // The map as views show it (MissionMap without its header): the draft while teaching (its
  // places and edges as taught so far), else the map loaded or saved, else empty.
  struct MapView {
    std::string path;
    std::vector<uint32_t> node_ids;
    std::vector<std::string> node_names;
    std::vector<uint32_t> edge_ids, edge_from, edge_to;
    std::vector<std::string> edge_primitives;
    std::vector<float> edge_lengths_m;
    friend bool operator==(const MapView&, const MapView&) = default;
  };

  MapView map_view() const {
    MapView v;
    v.path = core_->map_dir();
    if (const auto& draft = core_->draft()) {
      for (const maps::Node& n : draft->nodes()) {
        v.node_ids.push_back(n.id);
        v.node_names.push_back(n.name);
      }
      for (const DraftEdge& e : draft->edges()) {
        v.edge_ids.push_back(e.id);
        v.edge_from.push_back(e.from);
        v.edge_to.push_back(e.to);
        v.edge_primitives.push_back(to_string(e.landmark ? Primitive::kLandmarkNavigator : Primitive::kPathFollower));
        v.edge_lengths_m.push_back(static_cast<float>(e.length_m));
      }
    } else if (const auto& map = core_->map()) {
      for (const maps::Node& n : map->nodes()) {
        v.node_ids.push_back(n.id);
        v.node_names.push_back(n.name);
      }
      for (const maps::Edge& e : map->edges()) {
        v.edge_ids.push_back(e.id);
        v.edge_from.push_back(e.from);
        v.edge_to.push_back(e.to);
        v.edge_primitives.push_back(to_string(primitive_of(e)));
        const double length_m = std::visit([](const auto& k) { return k.length_m; }, e.kind);
        v.edge_lengths_m.push_back(static_cast<float>(length_m));
      }
    }
    return v;
  }

  // /mission/map when the map has changed (and once at start: empty when there is no map). A
  // draft has a handful of places, so building the view on every apply() is cheap.
  void publish_map_if_changed() {
    MapView v = map_view();
    if (map_published_ && v == last_map_) return;
    exabot_msgs::msg::MissionMap m;
    m.header().stamp(ctx_.now().to_msg());
    m.map_path(v.path);
    m.node_ids(v.node_ids);
    m.node_names(v.node_names);
    m.edge_ids(v.edge_ids);
    m.edge_from(v.edge_from);
    m.edge_to(v.edge_to);
    m.edge_primitives(v.edge_primitives);
    m.edge_lengths_m(v.edge_lengths_m);
    map_pub_->publish(std::move(m));
    last_map_ = std::move(v);
    map_published_ = true;
  }

  // The one place of file I/O for saving: the mapper's staging map in, the hybrid map out.
  void save_hybrid_map(const SaveHybridMap& s) {
    std::optional<maps::TopologicalMap> map;
    std::string error;
    try {
      std::optional<maps::TopologicalMap> staging;
      if (!s.staging_dir.empty()) staging = maps::load_map(s.staging_dir);
      map = core_->build_hybrid_map(staging ? &*staging : nullptr);
      maps::save_map(*map, s.dir);
    } catch (const std::exception& e) {  // MapStorageError (files), MissionError / MapError (content)
      error = e.what();
    }
    const bool saved = error.empty();
    save_result_ = SaveResult{saved, s.dir};
    apply(saved ? core_->map_saved(s.dir, std::move(*map), now_s()) : core_->map_save_failed(s.dir, error, now_s()));
    if (shutdown_after_save_) {
      ctx_.request_shutdown(saved ? "map saved to " + s.dir : "the map was not saved", saved ? 0 : 1);
    }
  }

  void load(const std::string& dir) {
    std::optional<maps::TopologicalMap> map;
    try {
      map = maps::load_map(dir);
    } catch (const std::exception& e) {
      apply(core_->map_load_failed(dir, e.what(), now_s()));
      return;
    }
    apply(core_->map_loaded(dir, std::move(*map), now_s()));
  }

  void publish_primitive(Primitive p) {
    std_msgs::msg::String msg;
    msg.data(to_string(p));
    primitive_pub_->publish(std::move(msg));
  }

  void publish_command(Publisher<exabot_msgs::msg::TeachCommand>& pub, CommandKind kind, const std::string& argument,
                       const std::vector<maps::EdgeId>& edge_ids, double azimuth_offset_rad) {
    exabot_msgs::msg::TeachCommand c;
    c.header().stamp(ctx_.now().to_msg());
    c.command(static_cast<uint8_t>(kind));
    c.argument(argument);
    c.edge_ids().assign(edge_ids.begin(), edge_ids.end());
    c.azimuth_offset_rad(static_cast<float>(azimuth_offset_rad));
    pub.publish(std::move(c));
  }

  void publish_seed(const PathModel& model) {
    exabot_msgs::msg::PathModel m;
    m.header().stamp(ctx_.now().to_msg());
    for (const maps::PathGaussian& g : model) {
      m.weight().push_back(static_cast<float>(g.weight));
      for (double v : g.mean_hsv) m.mean_hsv().push_back(static_cast<float>(v));
      for (double v : g.cov_hsv) m.cov_hsv().push_back(static_cast<float>(v));
    }
    seed_pub_->publish(std::move(m));
  }

  void publish_route(const PlannedRoute& r) {
    exabot_msgs::msg::MissionRoute m;
    m.header().stamp(ctx_.now().to_msg());
    m.goal(r.goal);
    m.edge_ids().assign(r.edge_ids.begin(), r.edge_ids.end());
    m.places(r.places);
    for (Primitive p : r.primitives) m.primitives().push_back(to_string(p));
    m.length_m(static_cast<float>(r.length_m));
    m.replans(r.replans);
    route_pub_->publish(std::move(m));
  }

  void publish_status() { publish_status(core_->status()); }

  void publish_status(const Status& s) {
    exabot_msgs::msg::MissionStatus m;
    m.header().stamp(ctx_.now().to_msg());
    m.state(to_string(s.state));
    m.active_primitive(to_string(s.primitive));
    m.edge_index(s.edge_index);
    m.edge_count(s.edge_count);
    m.edge_id(s.edge_id);
    m.from_place(s.from_place);
    m.to_place(s.to_place);
    m.edge_distance_m(static_cast<float>(s.edge_distance_m));
    m.edge_length_m(static_cast<float>(s.edge_length_m));
    m.distance_left_m(static_cast<float>(s.distance_left_m));
    m.confidence(static_cast<float>(s.confidence));
    m.loop(s.loop);
    m.replans(s.replans);
    m.goal(s.goal);
    m.message(s.message);
    status_pub_->publish(std::move(m));
    last_status_ = s;
    published_ = true;
  }

  Context& ctx_;
  std::unique_ptr<MissionSequencer> core_;
  double status_rate_hz_ = 2.0;
  bool shutdown_after_save_ = false;
  Publisher<std_msgs::msg::String>::SharedPtr primitive_pub_;
  Publisher<std_msgs::msg::Float32>::SharedPtr speed_pub_;
  Publisher<exabot_msgs::msg::MissionRoute>::SharedPtr route_pub_;
  Publisher<exabot_msgs::msg::MissionMap>::SharedPtr map_pub_;
  Publisher<exabot_msgs::msg::MissionStatus>::SharedPtr status_pub_;
  Publisher<exabot_msgs::msg::TeachCommand>::SharedPtr mapper_pub_, navigator_pub_;
  Publisher<exabot_msgs::msg::PathModel>::SharedPtr seed_pub_;
  Subscription<exabot_msgs::msg::TeachCommand>::SharedPtr command_sub_;
  Subscription<std_msgs::msg::String>::SharedPtr goal_sub_;
  Subscription<nav_msgs::msg::Odometry>::SharedPtr odom_sub_;
  Subscription<exabot_msgs::msg::LandmarkNavStatus>::SharedPtr nav_sub_;
  Subscription<exabot_msgs::msg::PathDetection>::SharedPtr detection_sub_;
  Subscription<exabot_msgs::msg::PathModel>::SharedPtr model_sub_;
  Subscription<exabot_msgs::msg::LandmarkTeachStatus>::SharedPtr mapper_sub_;
  Timer::SharedPtr tick_timer_, status_timer_;
  Service<exabot_msgs::srv::GoToPlace>::SharedPtr go_service_;
  Service<exabot_msgs::srv::SaveMap>::SharedPtr save_service_;
  struct SaveResult {
    bool saved = false;
    std::string dir;
  };
  std::optional<SaveResult> save_result_;  // of the last save_hybrid_map, until ~/save_map is answered
  bool mapper_save_asked_ = false;         // the SAVE_MAP being served waits for the landmark_mapper
  Service<exabot_msgs::srv::SaveMap>::Responder save_reply_;  // a ~/save_map waiting for the mapper
  std::string save_wait_message_;          // the core's message when it began to wait
  bool have_pose_ = false;
  double last_x_ = 0.0, last_y_ = 0.0, odometer_m_ = 0.0;
  Status last_status_;
  bool published_ = false;
  MapView last_map_;
  bool map_published_ = false;
};

}  // namespace exabot::mission

EXABOT_REGISTER_COMPONENT(exabot::mission::Mission)
