// The scripted parts of the closed-loop experiments, as components of a composition with the
// simulator and robot_io (tools/experiment/README.md):
//
// exabot::experiment::TeachReplayOperator (thesis Ch. 5)
//   role teach:  a scripted operator drives a waypoint route turn-move style, watching
//                /sim/ground_truth (like a person who sees the marked route), and teaches the
//                landmark map with the teach_replay core (Mapper over STAR/BRIEF of the camera
//                frames, distances and headings from /odom only); saves the map.
//   role replay: loads the map, replays it `loops` times with the teach_replay Navigator
//                (distances and headings from /odom only, steering from the camera), records
//                the true pose at the end of each loop.
//   This is the fallback the brief allows while the landmark_mapper / landmark_navigator
//   component shells are not ready: the same cores, called from this component.
// exabot::experiment::PathRecoveryOperator (thesis Ch. 4)
//   drives with the path_follower core (PathDetector) on the camera frames and scores the true
//   lateral distance to the world's path centreline.
//
// Both answer every camera frame with one cmd_vel (the simulator's lock-step gate), record the
// true and odometric trajectories, write a result JSON and CSVs at the end and request
// shutdown (exit code 0 = finished, 2 = time limit).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "exabot/executor/component.hpp"
#include "exabot/experiment/scenario_core.hpp"
#include "exabot/features/features.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/path_follower/path_detector.hpp"
#include "exabot/sim/world.hpp"
#include "exabot/teach_replay/navigator.hpp"
#include "exabot/teach_replay/teacher.hpp"

namespace exabot::experiment {

namespace {

double yaw_of(double qz, double qw) { return 2.0 * std::atan2(qz, qw); }

// Wraps an rgb8/bgr8/mono8 message without copying.
cv::Mat image_view(const sensor_msgs::msg::Image& m, int& code) {
  const auto& enc = m.encoding();
  int type = CV_8UC3;
  code = cv::COLOR_RGB2GRAY;
  if (enc == "bgr8") code = cv::COLOR_BGR2GRAY;
  if (enc == "mono8") {
    type = CV_8UC1;
    code = -1;
  }
  return cv::Mat(static_cast<int>(m.height()), static_cast<int>(m.width()), type,
                 const_cast<std::uint8_t*>(m.data().data()), m.step());
}

std::string json_array(const std::vector<double>& v) {
  std::ostringstream s;
  s << std::setprecision(6) << '[';
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << ']';
  return s.str();
}

// Shared plumbing: trajectories from /odom and /sim/ground_truth, the cmd_vel answer, limits.
class OperatorBase : public Component {
 public:
  explicit OperatorBase(Context& ctx) : ctx_(ctx) {
    result_path_ = ctx.declare<std::string>("result_path", "", {"", "JSON written at the end (atomic)"});
    truth_csv_ = ctx.declare<std::string>("truth_csv", "", {"", "true trajectory CSV written at the end"});
    odom_csv_ = ctx.declare<std::string>("odom_csv", "", {"", "odometric trajectory CSV written at the end"});
    max_sim_time_s_ = ctx.declare<double>("max_sim_time_s", 600.0, {"s", "give up (exit code 2) after this", 1, 1e6});
    cmd_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel", QoS::default_profile());
    odom_sub_ = ctx.create_subscription<nav_msgs::msg::Odometry>(
        "odom", QoS::default_profile(), [this](std::shared_ptr<const nav_msgs::msg::Odometry> m) { on_odom(*m); });
    truth_sub_ = ctx.create_subscription<geometry_msgs::msg::PoseStamped>(
        "sim/ground_truth", QoS::default_profile(),
        [this](std::shared_ptr<const geometry_msgs::msg::PoseStamped> m) { on_truth(*m); });
    image_sub_ = ctx.create_subscription<sensor_msgs::msg::Image>(
        "camera/image_raw", QoS::camera(), [this](std::shared_ptr<const sensor_msgs::msg::Image> m) { on_frame(*m); });
  }

 protected:
  virtual void on_image(const sensor_msgs::msg::Image& m, double time_s) = 0;

  void answer(double linear, double angular) {
    geometry_msgs::msg::Twist t;
    t.linear().x(linear);
    t.angular().z(angular);
    cmd_pub_->publish(std::move(t));
  }

  // Writes CSVs and the result, then asks the executor to stop.
  void finish(const std::string& fields, int exit_code, const std::string& reason) {
    if (finished_) return;
    finished_ = true;
    answer(0, 0);
    try {
      if (!truth_csv_.empty()) write_trajectory_csv(truth_csv_, truth_);
      if (!odom_csv_.empty()) write_trajectory_csv(odom_csv_, odom_);
      if (!result_path_.empty()) {
        std::ostringstream s;
        s << std::setprecision(9) << "{\"exit_code\": " << exit_code << ", \"reason\": \"" << reason << "\""
          << ", \"sim_time_s\": " << last_time_s_ << (fields.empty() ? "" : ", ") << fields << "}\n";
        write_file_atomic(result_path_, s.str());
      }
    } catch (const ExperimentError& e) {
      ctx_.logger().error(e.what());
      exit_code = 4;
    }
    ctx_.request_shutdown(reason, exit_code);
  }

  Context& ctx_;
  bool finished_ = false;
  bool have_truth_ = false, have_odom_ = false;
  TrajectorySample truth_now_, odom_now_;
  double odometer_m_ = 0.0;  // path length integrated from /odom positions
  double last_time_s_ = 0.0;
  double max_sim_time_s_ = 600;
  std::vector<TrajectorySample> truth_, odom_;

 private:
  void on_odom(const nav_msgs::msg::Odometry& m) {
    const auto& p = m.pose().pose();
    TrajectorySample s{Time::from_msg(m.header().stamp()).seconds(), p.position().x(), p.position().y(),
                       yaw_of(p.orientation().z(), p.orientation().w())};
    if (have_odom_) odometer_m_ += std::hypot(s.x_m - odom_now_.x_m, s.y_m - odom_now_.y_m);
    odom_now_ = s;
    have_odom_ = true;
    odom_.push_back(s);
  }
  void on_truth(const geometry_msgs::msg::PoseStamped& m) {
    const auto& p = m.pose();
    truth_now_ = TrajectorySample{Time::from_msg(m.header().stamp()).seconds(), p.position().x(), p.position().y(),
                                  yaw_of(p.orientation().z(), p.orientation().w())};
    have_truth_ = true;
    truth_.push_back(truth_now_);
  }
  void on_frame(const sensor_msgs::msg::Image& m) {
    if (finished_) return;
    last_time_s_ = Time::from_msg(m.header().stamp()).seconds();
    if (last_time_s_ > max_sim_time_s_) {
      finish("", 2, "time limit of " + std::to_string(max_sim_time_s_) + " s simulated reached");
      return;
    }
    on_image(m, last_time_s_);
  }

  std::string result_path_, truth_csv_, odom_csv_;
  Publisher<geometry_msgs::msg::Twist>::SharedPtr cmd_pub_;
  Subscription<nav_msgs::msg::Odometry>::SharedPtr odom_sub_;
  Subscription<geometry_msgs::msg::PoseStamped>::SharedPtr truth_sub_;
  Subscription<sensor_msgs::msg::Image>::SharedPtr image_sub_;
};

}  // namespace

class TeachReplayOperator : public OperatorBase {
 public:
  explicit TeachReplayOperator(Context& ctx) : OperatorBase(ctx) {
    role_ = ctx.declare<std::string>("role", "teach", ParamInfo("", "teach a route or replay a map").one_of({"teach", "replay"}));
    map_dir_ = ctx.declare<std::string>("map_dir", "", {"", "map folder (teach: written; replay: read)"});
    const auto xs = ctx.declare<std::vector<double>>("route_x_m", {}, {"m", "teach route waypoints, world x"});
    const auto ys = ctx.declare<std::vector<double>>("route_y_m", {}, {"m", "teach route waypoints, world y"});
    loops_ = ctx.declare<int>("loops", 1, {"", "replay: times the whole map is repeated", 1, 100});
    t_close_loop_ = ctx.declare<bool>("close_loop", false,
                                      {"", "teach: the route is a loop; end facing the first leg and report the heading drift"});
    loop_heading_offset_rad_ = ctx.declare<double>(
        "loop_heading_offset_rad", 0.0,
        {"rad", "replay: odometric heading drift of one loop (teach's loop_heading_drift_rad), added per repeated loop", -7, 7});
    target_x_m_ = ctx.declare<double>("target_x_m", 0.0, {"m", "replay: true position where the map ends (teach end)"});
    target_y_m_ = ctx.declare<double>("target_y_m", 0.0, {"m", "replay: true position where the map ends (teach end)"});
    const std::string detector = ctx.declare<std::string>("detector", "star", {"", "feature detector (thesis: star)"});
    const std::string extractor = ctx.declare<std::string>("extractor", "brief", {"", "descriptor (thesis: brief)"});
    max_features_ = ctx.declare<int>("max_features", 1000, {"", "strongest features kept per frame", 10, 100000});
    TeachDriverConfig& t = teach_config_;
    t.forward_speed_mps = ctx.declare<double>("forward_speed_mps", 0.3, {"m/s", "teach and replay forward speed", 0.05, 1.3});
    t.settle_s = ctx.declare<double>("settle_s", t.settle_s, {"s", "teach: standing still after each leg", 0, 10});
    // Wheel speeds are whole pulses per PID period (0.0395 m/s): turning in place needs
    // |omega| >= 0.22 rad/s to command one pulse, so a P gain of 1.5/s (thesis default) stalls
    // 0.15 rad short of the azimuth and the turn never ends; 10/s stalls below 0.022 rad,
    // inside the 0.03 rad tolerance.
    t.turn_gain_per_s = ctx.declare<double>("turn_gain_per_s", 10.0, {"1/s", "turn in place: omega = gain * heading error", 0.1, 20});
    t.turn_tolerance_rad = 0.03;
    t.face_first_leg_at_end = t_close_loop_;
    nav_config_.turn_gain_per_s = t.turn_gain_per_s;
    nav_config_.forward_speed_mps = t.forward_speed_mps;
    nav_config_.steering_gain_radps_per_px = ctx.declare<double>(
        "steering_gain_radps_per_px", nav_config_.steering_gain_radps_per_px, {"rad/s/px", "replay: omega = c * mode", 0, 1});
    nav_config_.max_angular_speed_radps = ctx.declare<double>(
        "max_angular_speed_radps", nav_config_.max_angular_speed_radps, {"rad/s", "replay: steering limit", 0.01, 5});
    try {
      detector_ = features::make_detector(detector);
      extractor_ = features::make_extractor(extractor);
      nav_config_.validate();
      if (role_ == "teach") {
        if (xs.size() != ys.size()) {
          throw ExperimentError("experiment.route_y_m: " + std::to_string(ys.size()) + " values for " +
                                std::to_string(xs.size()) + " x values");
        }
        std::vector<Point2> route;
        for (std::size_t i = 0; i < xs.size(); ++i) route.push_back({xs[i], ys[i]});
        route_ = route;
        driver_.emplace(route, t);
      }
    } catch (const std::exception& e) {
      const std::string what = e.what();
      std::string key = what.substr(0, what.find(':'));
      key = key.substr(key.rfind('.') + 1);
      throw ParameterError(ctx.name(), key, what);
    }
    if (map_dir_.empty()) throw ParameterError(ctx.name(), "map_dir", "must be set");
  }

  void start() override {
    if (role_ != "replay") return;
    try {
      const maps::TopologicalMap map = maps::load_map(map_dir_);
      segments_per_loop_ = teach_replay::landmark_segments(map);
    } catch (const std::exception& e) {
      throw ComponentError("component '" + ctx_.name() + "': parameter 'map_dir'", e.what());
    }
    if (segments_per_loop_.empty()) throw ComponentError("component '" + ctx_.name() + "': map", "has no segments");
    std::vector<maps::LandmarkSegment> all;
    // The map's azimuths are odometric headings of one teach loop. On loop k the odometry has
    // drifted k times the loop's drift (measured at the teach's loop closure), so the azimuths
    // of that loop are shifted by it; otherwise a 1.5 % wheel error (~90 deg per 20 m loop)
    // sends the second loop off at a wrong angle.
    for (int i = 0; i < loops_; ++i) {
      for (maps::LandmarkSegment seg : segments_per_loop_) {
        seg.azimuth_rad = teach_replay::wrap_angle_rad(seg.azimuth_rad + i * loop_heading_offset_rad_);
        all.push_back(std::move(seg));
      }
    }
    navigator_.emplace(nav_config_);
    navigator_->start(std::move(all));
  }

 protected:
  void on_image(const sensor_msgs::msg::Image& m, double time_s) override {
    if (!have_truth_ || !have_odom_) {
      answer(0, 0);
      return;
    }
    if (role_ == "teach") {
      teach(m, time_s);
    } else {
      replay(m, time_s);
    }
  }

 private:
  void extract(const sensor_msgs::msg::Image& m) {
    int code = 0;
    const cv::Mat view = image_view(m, code);
    if (code >= 0) {
      cv::cvtColor(view, gray_, code);
    } else {
      view.copyTo(gray_);
    }
    detector_->detect(gray_, keypoints_, max_features_);
    extractor_->compute(gray_, keypoints_, descriptors_);
  }

  void teach(const sensor_msgs::msg::Image& m, double time_s) {
    if (!teach_start_) teach_start_ = truth_now_;
    const TeachStep step = driver_->update(time_s, truth_now_.x_m, truth_now_.y_m, truth_now_.yaw_rad);
    if (step.action == TeachAction::kStartSegment) {
      if (!first_azimuth_rad_) first_azimuth_rad_ = odom_now_.yaw_rad;
      mapper_.command(teach_replay::TeachCommand::kStartSegment, odometer_m_, odom_now_.yaw_rad);
    }
    if (mapper_.learning()) {
      extract(m);
      mapper_.process(keypoints_, descriptors_, odometer_m_);
      ++frames_learned_;
    }
    if (step.action == TeachAction::kEndSegment) {
      mapper_.command(teach_replay::TeachCommand::kEndSegment, odometer_m_, odom_now_.yaw_rad);
      EXABOT_INFO(ctx_.logger(), "taught segment " << step.leg << " at t " << time_s << " s, odometer " << odometer_m_ << " m");
    }
    if (step.done) {
      std::ostringstream f;
      f << std::setprecision(9);
      try {
        maps::save_map(mapper_.map(), map_dir_);
      } catch (const std::exception& e) {
        ctx_.logger().error(std::string("cannot save the map: ") + e.what());
        finish("", 4, "map not saved");
        return;
      }
      std::size_t landmarks = 0;
      for (const auto& seg : teach_replay::landmark_segments(mapper_.map())) landmarks += seg.landmarks.size();
      f << "\"role\": \"teach\", \"segments\": " << driver_->legs() << ", \"landmarks\": " << landmarks
        << ", \"frames_learned\": " << frames_learned_ << ", \"odometer_m\": " << odometer_m_
        << ", \"start_true\": [" << teach_start_->x_m << ", " << teach_start_->y_m << ", " << teach_start_->yaw_rad << "]"
        << ", \"end_true\": [" << truth_now_.x_m << ", " << truth_now_.y_m << ", " << truth_now_.yaw_rad << "]"
        << ", \"end_odom\": [" << odom_now_.x_m << ", " << odom_now_.y_m << ", " << odom_now_.yaw_rad << "]";
      if (t_close_loop_ && first_azimuth_rad_) {
        f << ", \"loop_heading_drift_rad\": " << wrap_rad(odom_now_.yaw_rad - *first_azimuth_rad_);
      }
      finish(f.str(), 0, "route taught");
      return;
    }
    answer(step.linear_mps, step.angular_radps);
  }

  void replay(const sensor_msgs::msg::Image& m, double time_s) {
    using teach_replay::NavigationPhase;
    if (navigator_->phase() == NavigationPhase::kFinished) {
      // Let the robot stop, then measure where it stands.
      if (finished_at_s_ < 0) finished_at_s_ = time_s;
      if (time_s - finished_at_s_ >= 1.0) report();
      answer(0, 0);
      return;
    }
    teach_replay::NavigationOutput out;
    if (navigator_->phase() == NavigationPhase::kFollowing) {
      extract(m);
      out = navigator_->update(keypoints_, descriptors_, odometer_m_, odom_now_.yaw_rad);
      if (out.replay && out.replay->mode.valid) mode_px_.push_back(out.replay->mode.mode_px);
    } else {
      out = navigator_->update(odometer_m_, odom_now_.yaw_rad);
    }
    const int per_loop = static_cast<int>(segments_per_loop_.size());
    const int seg = out.phase == NavigationPhase::kFinished ? per_loop * loops_ : out.segment;
    while (seg >= per_loop * (static_cast<int>(loop_end_error_m_.size()) + 1)) {
      loop_end_error_m_.push_back(std::hypot(truth_now_.x_m - target_x_m_, truth_now_.y_m - target_y_m_));
      EXABOT_INFO(ctx_.logger(), "loop " << loop_end_error_m_.size() << " done at t " << time_s << " s: error "
                                        << loop_end_error_m_.back() << " m");
    }
    answer(out.linear_mps, out.angular_radps);
  }

  void report() {
    const double end_error = std::hypot(truth_now_.x_m - target_x_m_, truth_now_.y_m - target_y_m_);
    double mean_abs_mode = 0;
    for (double v : mode_px_) mean_abs_mode += std::abs(v);
    if (!mode_px_.empty()) mean_abs_mode /= static_cast<double>(mode_px_.size());
    std::ostringstream f;
    f << std::setprecision(9) << "\"role\": \"replay\", \"loops\": " << loops_
      << ", \"segments_per_loop\": " << segments_per_loop_.size()
      << ", \"loop_end_error_m\": " << json_array(loop_end_error_m_) << ", \"end_error_m\": " << end_error
      << ", \"end_true\": [" << truth_now_.x_m << ", " << truth_now_.y_m << ", " << truth_now_.yaw_rad << "]"
      << ", \"odometer_m\": " << odometer_m_ << ", \"frames_with_mode\": " << mode_px_.size()
      << ", \"mean_abs_mode_px\": " << mean_abs_mode;
    finish(f.str(), 0, "map replayed");
  }

  std::string role_, map_dir_;
  int loops_ = 1, max_features_ = 1000;
  double target_x_m_ = 0, target_y_m_ = 0;
  TeachDriverConfig teach_config_;
  teach_replay::NavigatorConfig nav_config_;
  std::vector<Point2> route_;
  std::optional<ScriptedTeachDriver> driver_;
  teach_replay::Mapper mapper_;
  std::optional<teach_replay::Navigator> navigator_;
  std::vector<maps::LandmarkSegment> segments_per_loop_;
  std::unique_ptr<features::Detector> detector_;
  std::unique_ptr<features::Extractor> extractor_;
  cv::Mat gray_, descriptors_;
  std::vector<cv::KeyPoint> keypoints_;
  std::optional<TrajectorySample> teach_start_;
  std::optional<double> first_azimuth_rad_;
  bool t_close_loop_ = false;
  double loop_heading_offset_rad_ = 0.0;
  int frames_learned_ = 0;
  double finished_at_s_ = -1;
  std::vector<double> loop_end_error_m_, mode_px_;
};

class PathRecoveryOperator : public OperatorBase {
 public:
  explicit PathRecoveryOperator(Context& ctx) : OperatorBase(ctx) {
    world_path_ = ctx.declare<std::string>("world", "params/worlds/park.yaml", {"", "world YAML (for the path centreline)"});
    region_ = ctx.declare<std::string>("path_region", "", {"", "name of the path region scored (empty: the first path)"});
    duration_s_ = ctx.declare<double>("duration_s", 30.0, {"s", "simulated run length", 1, 1e5});
    max_linear_mps_ = ctx.declare<double>("max_linear_mps", 0.3, {"m/s", "linear command at detector output 1", 0.01, 1.3});
    max_angular_radps_ = ctx.declare<double>("max_angular_radps", 0.8, {"rad/s", "angular command at detector output 1", 0.01, 5});
    settle_threshold_m_ = ctx.declare<double>(
        "settle_threshold_m", 0.25,
        {"m", "recovered when |lateral error| first drops below this; settled once it stays below", 0.01, 10});
    sample_period_s_ = ctx.declare<double>("sample_period_s", 0.5, {"s", "lateral_error_m series sampling", 0.01, 100});
    try {
      detector_.emplace(path_follower::PathFollowerConfig{});
    } catch (const std::exception& e) {
      throw ParameterError(ctx.name(), "path_follower", e.what());
    }
  }

  void start() override {
    try {
      const sim::World world = sim::load_world(world_path_);
      for (const auto& r : world.regions) {
        if (r.label != sim::GroundLabel::kPath || r.shape != sim::RegionShape::kPolyline) continue;
        if (!region_.empty() && r.name != region_) continue;
        for (const auto& p : r.points_m) centreline_.push_back({p.x, p.y});
        closed_ = r.closed;
        break;
      }
    } catch (const std::exception& e) {
      throw ComponentError("component '" + ctx_.name() + "': parameter 'world'", e.what());
    }
    if (centreline_.size() < 2) {
      throw ComponentError("component '" + ctx_.name() + "': parameter 'path_region'",
                           "no path polyline '" + region_ + "' in '" + world_path_ + "'");
    }
  }

 protected:
  void on_image(const sensor_msgs::msg::Image& m, double time_s) override {
    if (!have_truth_) {
      answer(0, 0);
      return;
    }
    if (start_s_ < 0) start_s_ = time_s;
    const double t = time_s - start_s_;
    const double lateral = signed_lateral_error_m(centreline_, closed_, {truth_now_.x_m, truth_now_.y_m});
    if (t >= next_sample_s_) {
      times_.push_back(t);
      lateral_.push_back(lateral);
      next_sample_s_ += sample_period_s_;
    }
    if (std::abs(lateral) >= settle_threshold_m_) last_outside_s_ = t;
    if (recovered_at_s_ < 0 && std::abs(lateral) < settle_threshold_m_) recovered_at_s_ = t;
    if (recovered_at_s_ >= 0) max_after_recovery_m_ = std::max(max_after_recovery_m_, std::abs(lateral));
    if (t >= duration_s_) {
      double max_after = 0;
      for (std::size_t i = 0; i < times_.size(); ++i)
        if (times_[i] > last_outside_s_) max_after = std::max(max_after, std::abs(lateral_[i]));
      std::ostringstream f;
      f << std::setprecision(6) << "\"lateral_error_m\": " << json_array(lateral_) << ", \"time_s\": " << json_array(times_)
        << ", \"settled_after_s\": " << (last_outside_s_ < duration_s_ - 1.0 ? last_outside_s_ : -1.0)
        << ", \"settle_threshold_m\": " << settle_threshold_m_ << ", \"max_abs_error_after_settling_m\": " << max_after
        << ", \"recovered_after_s\": " << recovered_at_s_
        << ", \"max_abs_error_after_recovery_m\": " << (recovered_at_s_ >= 0 ? max_after_recovery_m_ : -1.0)
        << ", \"frames\": " << frames_ << ", \"frames_path_found\": " << found_ << ", \"detector_ms_mean\": "
        << (frames_ ? detector_ms_ / frames_ : 0.0);
      finish(f.str(), 0, "path run done");
      return;
    }
    int code = 0;
    const cv::Mat view = image_view(m, code);
    cv::cvtColor(view, bgr_, m.encoding() == "bgr8" ? cv::COLOR_BGR2RGB : cv::COLOR_RGB2BGR);
    const auto t0 = std::chrono::steady_clock::now();
    detector_->process(bgr_, result_);
    detector_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++frames_;
    if (result_.found) ++found_;
    answer(result_.linear * max_linear_mps_, result_.angular * max_angular_radps_);
  }

 private:
  std::string world_path_, region_;
  double duration_s_ = 30, max_linear_mps_ = 0.3, max_angular_radps_ = 0.8, settle_threshold_m_ = 0.15;
  double sample_period_s_ = 0.5, next_sample_s_ = 0, start_s_ = -1, last_outside_s_ = 0, detector_ms_ = 0;
  double recovered_at_s_ = -1, max_after_recovery_m_ = 0;
  int frames_ = 0, found_ = 0;
  std::vector<Point2> centreline_;
  bool closed_ = false;
  std::optional<path_follower::PathDetector> detector_;
  path_follower::PathResult result_;
  cv::Mat bgr_;
  std::vector<double> times_, lateral_;
};

}  // namespace exabot::experiment

EXABOT_REGISTER_COMPONENT(exabot::experiment::TeachReplayOperator)
EXABOT_REGISTER_COMPONENT(exabot::experiment::PathRecoveryOperator)
