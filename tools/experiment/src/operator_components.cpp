// The scripted and scoring parts of the closed-loop experiments, as components of a composition
// with the simulator, robot_io and the real navigation components (tools/experiment/README.md).
// None of them navigates: the navigation under test is done by landmark_mapper,
// landmark_navigator and path_follower, loaded from their libraries.
//
// exabot::experiment::TeachOperator (thesis 5.3.3)
//   A person who sees the marked route: drives a waypoint route turn-move style from
//   /sim/ground_truth (ScriptedTeachDriver) on /cmd_vel and tells landmark_mapper when a segment
//   starts and ends (exabot_msgs/TeachCommand on /teach/command); at the end SAVE_MAP.
//   Lock-step: each frame is answered on /cmd_vel only after the mapper reported it processed
//   that frame (its ~/status) and, where a command was sent, that it applied the command, so
//   the simulator's frame gate also waits for the mapper.
// exabot::experiment::ReplayScorer (thesis 5.3.4, 5.5)
//   Watches landmark_navigator's ~/status and the true pose: the true position at each loop's
//   end and at the end of the replay. Once the navigator is done it holds the robot still
//   (zero /cmd_vel per frame and per /odom, which keeps the lock-step gates answered) for
//   `hold_s`, then reports.
// exabot::experiment::PathScorer (thesis 4.9.2)
//   Watches path_follower's ~/detection and the true pose: the signed distance of the true
//   position to the world's path centreline over time.
//
// All record the true and odometric trajectories, write a result JSON and CSVs at the end and
// request shutdown (exit code 0 = finished, 2 = simulated time limit, 4 = navigation failed or
// files not written).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "exabot/executor/component.hpp"
#include "exabot/executor/planar_pose.hpp"
#include "exabot/experiment/scenario_core.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/sim/world.hpp"
#include "operator_base.hpp"

namespace exabot::experiment {

class TeachOperator : public OperatorBase {
 public:
  explicit TeachOperator(Context& ctx) : OperatorBase(ctx) {
    map_dir_ = ctx.declare<std::string>(
        "map_dir", "", ParamInfo("", "folder the mapper is told to save the map to (SAVE_MAP)").names(PathRole::kOutput));
    const auto xs = ctx.declare<std::vector<double>>("route_x_m", {}, {"m", "teach route waypoints, world x"});
    const auto ys = ctx.declare<std::vector<double>>("route_y_m", {}, {"m", "teach route waypoints, world y"});
    close_loop_ = ctx.declare<bool>("close_loop", false,
                                    {"", "the route is a loop; end facing the first leg and report the heading drift"});
    TeachDriverConfig t;
    t.forward_speed_mps = ctx.declare<double>("forward_speed_mps", 0.3, {"m/s", "forward speed along a leg", 0.05, 1.3});
    t.settle_s = ctx.declare<double>("settle_s", t.settle_s, {"s", "standing still after each leg", 0, 10});
    // Wheel speeds are whole pulses per PID period (0.0395 m/s): turning in place needs
    // |omega| >= 0.22 rad/s to command one pulse, so a P gain of 1.5/s (thesis default) stalls
    // 0.15 rad short of the azimuth and the turn never ends; 10/s stalls below 0.022 rad,
    // inside the 0.03 rad tolerance.
    t.turn_gain_per_s = ctx.declare<double>("turn_gain_per_s", 10.0, {"1/s", "turn in place: omega = gain * heading error", 0.1, 20});
    t.turn_tolerance_rad = 0.03;
    t.face_first_leg_at_end = close_loop_;
    if (map_dir_.empty()) throw ParameterError(ctx.name(), "map_dir", "must be set");
    if (xs.size() != ys.size()) {
      throw ParameterError(ctx.name(), "route_y_m", std::to_string(ys.size()) + " values for " + std::to_string(xs.size()) + " x values");
    }
    std::vector<Point2> route;
    for (std::size_t i = 0; i < xs.size(); ++i) route.push_back({xs[i], ys[i]});
    try {
      driver_.emplace(route, t);
    } catch (const ExperimentError& e) {
      throw ParameterError(ctx.name(), "route_x_m", e.what());
    }
    const std::string status_topic = ctx.declare<std::string>(
        "mapper_status_topic", "/landmark_mapper/status", {"", "landmark_mapper's ~/status (exabot_msgs/LandmarkTeachStatus)"});
    cmd_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel");
    command_pub_ = ctx.create_publisher<exabot_msgs::msg::TeachCommand>("/teach/command");
    status_sub_ = ctx.create_subscription<exabot_msgs::msg::LandmarkTeachStatus>(
        status_topic, QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::LandmarkTeachStatus> m) { on_status(*m); });
  }

 protected:
  void on_frame_truth(double time_s) override {
    if (awaiting_ == Awaiting::kSaved) {
      answer(0, 0);
      return;
    }
    if (awaiting_ != Awaiting::kNone) {
      // The mapper did not report the previous frame before the simulator's gate gave up (it
      // is counted there too): carry out what that frame asked for without waiting.
      ++mapper_late_;
      if (awaiting_ == Awaiting::kFrame) send_command(step_.action);
      complete_frame();
      if (awaiting_ == Awaiting::kSaved) return;
    }
    if (!have_odom_) {  // the mapper skips frames without odometry, and so does the driver
      answer(0, 0);
      return;
    }
    if (!teach_start_) teach_start_ = truth_now_;
    step_ = driver_->update(time_s, truth_now_.x_m, truth_now_.y_m, truth_now_.yaw_rad);
    awaiting_ = Awaiting::kFrame;
    frame_stamp_ns_ = truth_stamp_ns_;
  }

 private:
  enum class Awaiting { kNone, kFrame, kStarted, kEnded, kSaved };

  void answer(double linear, double angular) { cmd_pub_->publish(planar_twist(linear, angular)); }

  // true when a command was sent (its confirmation is then awaited).
  bool send_command(TeachAction action) {
    exabot_msgs::msg::TeachCommand c;
    if (action == TeachAction::kStartSegment) {
      if (!first_azimuth_rad_) first_azimuth_rad_ = odom_now_.yaw_rad;  // the mapper's azimuth: the latest /odom
      c.command(TC::START_SEGMENT);
      awaiting_ = Awaiting::kStarted;
    } else if (action == TeachAction::kEndSegment) {
      c.command(TC::END_SEGMENT);
      awaiting_ = Awaiting::kEnded;
      EXABOT_INFO(ctx_.logger(), "segment " << step_.leg << " ends at t " << last_time_s_ << " s, odometer " << odometer_m_ << " m");
    } else {
      return false;
    }
    command_pub_->publish(std::move(c));
    return true;
  }

  void complete_frame() {
    awaiting_ = Awaiting::kNone;
    if (step_.done) {
      // The route is taught: what is reported is this frame's; the frames that pass while the
      // mapper saves are not recorded.
      recording_ = false;
      end_true_ = truth_now_;
      end_odom_ = odom_now_;
      end_odometer_m_ = odometer_m_;
      answer(0, 0);
      exabot_msgs::msg::TeachCommand c;
      c.command(TC::SAVE_MAP);
      c.argument(map_dir_);
      command_pub_->publish(std::move(c));
      awaiting_ = Awaiting::kSaved;
      return;
    }
    answer(step_.linear_mps, step_.angular_radps);
  }

  void on_status(const exabot_msgs::msg::LandmarkTeachStatus& s) {
    if (finished_) return;
    const std::string& event = s.event();
    const bool frame_event =
        event == "idle" || event == "frame" || event == "before_segment" || event == "keyframe_skipped";
    if (event == "frame") ++frames_learned_;
    if (awaiting_ == Awaiting::kFrame && frame_event && Time::from_msg(s.header().stamp()).ns == frame_stamp_ns_) {
      if (!send_command(step_.action)) complete_frame();
    } else if ((awaiting_ == Awaiting::kStarted && event == "started") || (awaiting_ == Awaiting::kEnded && event == "ended")) {
      complete_frame();
    } else if (awaiting_ == Awaiting::kSaved && (event == "saved" || event == "save_failed")) {
      report(event == "saved");
    }
  }

  void report(bool saved) {
    if (!saved) {
      finish("", 4, "the mapper could not save the map");
      return;
    }
    std::size_t landmarks = 0, segments = 0;
    try {
      const maps::TopologicalMap map = maps::load_map(map_dir_);
      for (const auto& e : map.edges()) {
        if (const auto* seg = std::get_if<maps::LandmarkSegment>(&e.kind)) {
          landmarks += seg->landmarks.size();
          ++segments;
        }
      }
    } catch (const std::exception& e) {
      ctx_.logger().error(std::string("the saved map does not load: ") + e.what());
      finish("", 4, "map not loadable");
      return;
    }
    std::ostringstream f;
    f << std::setprecision(9) << "\"role\": \"teach\", \"segments\": " << segments << ", \"landmarks\": " << landmarks
      << ", \"frames_learned\": " << frames_learned_ << ", \"mapper_late_frames\": " << mapper_late_
      << ", \"odometer_m\": " << end_odometer_m_ << ", \"start_true\": [" << teach_start_->x_m << ", " << teach_start_->y_m
      << ", " << teach_start_->yaw_rad << "]"
      << ", \"end_true\": [" << end_true_.x_m << ", " << end_true_.y_m << ", " << end_true_.yaw_rad << "]"
      << ", \"end_odom\": [" << end_odom_.x_m << ", " << end_odom_.y_m << ", " << end_odom_.yaw_rad << "]";
    if (close_loop_ && first_azimuth_rad_) {
      f << ", \"loop_heading_drift_rad\": " << wrap_rad(end_odom_.yaw_rad - *first_azimuth_rad_);
    }
    finish(f.str(), 0, "route taught");
  }

  std::string map_dir_;
  bool close_loop_ = false;
  std::optional<ScriptedTeachDriver> driver_;
  TeachStep step_;
  Awaiting awaiting_ = Awaiting::kNone;
  std::int64_t frame_stamp_ns_ = 0;  // the frame whose processing by the mapper is awaited
  int frames_learned_ = 0, mapper_late_ = 0;
  std::optional<TrajectorySample> teach_start_;
  std::optional<double> first_azimuth_rad_;
  TrajectorySample end_true_, end_odom_;  // at the frame the route was done
  double end_odometer_m_ = 0.0;
  Publisher<geometry_msgs::msg::Twist>::SharedPtr cmd_pub_;
  Publisher<exabot_msgs::msg::TeachCommand>::SharedPtr command_pub_;
  Subscription<exabot_msgs::msg::LandmarkTeachStatus>::SharedPtr status_sub_;
};

class ReplayScorer : public OperatorBase {
 public:
  explicit ReplayScorer(Context& ctx) : OperatorBase(ctx) {
    segments_per_loop_ = ctx.declare<int>("segments_per_loop", 1, {"", "segments of one taught loop in the replayed map", 1, 1000});
    loops_ = ctx.declare<int>("loops", 1, {"", "loops in the replayed map", 1, 100});
    target_x_m_ = ctx.declare<double>("target_x_m", 0.0, {"m", "true position where the map ends (teach end)"});
    target_y_m_ = ctx.declare<double>("target_y_m", 0.0, {"m", "true position where the map ends (teach end)"});
    hold_s_ = ctx.declare<double>("hold_s", 1.0, {"s", "standing still after the replay before the end is measured", 0, 10});
    const std::string status_topic = ctx.declare<std::string>(
        "navigator_status_topic", "/landmark_navigator/status", {"", "landmark_navigator's ~/status"});
    cmd_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel");
    status_sub_ = ctx.create_subscription<exabot_msgs::msg::LandmarkNavStatus>(
        status_topic, QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::LandmarkNavStatus> m) { on_status(*m); });
  }

 protected:
  void on_frame_truth(double time_s) override {
    if (done_at_s_ < 0) return;
    if (time_s - done_at_s_ >= hold_s_) {
      report();
      return;
    }
    hold_still();
  }
  void on_odom_sample() override {
    if (done_at_s_ >= 0) hold_still();
  }

 private:
  void hold_still() { cmd_pub_->publish(geometry_msgs::msg::Twist{}); }

  void on_status(const exabot_msgs::msg::LandmarkNavStatus& s) {
    if (finished_ || done_at_s_ >= 0 || !have_truth_) return;
    const double t = Time::from_msg(s.header().stamp()).seconds();
    if (s.state() == "failed") {
      finish("", 4, "the navigator failed to start the replay");
      return;
    }
    if (s.state() == "following") record_confidence(t, s.confidence(), "landmark_navigator");
    if (s.state() == "following" && s.landmarks_expected() > 0) {
      ++frames_following_;
      if (s.confidence() > 0) {
        ++frames_with_mode_;
        abs_mode_sum_px_ += std::abs(s.mode_px());
      }
    }
    const bool done = s.state() == "done";
    const int seg = done ? segments_per_loop_ * loops_ : static_cast<int>(s.segment_index());
    while (seg >= segments_per_loop_ * (static_cast<int>(loop_end_error_m_.size()) + 1)) {
      const TrajectorySample& p = truth_at(t);
      loop_end_error_m_.push_back(std::hypot(p.x_m - target_x_m_, p.y_m - target_y_m_));
      loop_end_s_.push_back(t);
      EXABOT_INFO(ctx_.logger(), "loop " << loop_end_error_m_.size() << " done at t " << t << " s: error "
                                        << loop_end_error_m_.back() << " m");
    }
    if (done) done_at_s_ = t;
  }

  void report() {
    const double end_error = std::hypot(truth_now_.x_m - target_x_m_, truth_now_.y_m - target_y_m_);
    std::ostringstream f;
    f << std::setprecision(9) << "\"role\": \"replay\", \"loops\": " << loops_ << ", \"segments_per_loop\": " << segments_per_loop_
      << ", \"loop_end_error_m\": " << json_array(loop_end_error_m_) << ", \"loop_end_s\": " << json_array(loop_end_s_)
      << ", \"end_error_m\": " << end_error
      << ", \"end_true\": [" << truth_now_.x_m << ", " << truth_now_.y_m << ", " << truth_now_.yaw_rad << "]"
      << ", \"odometer_m\": " << odometer_m_ << ", \"done_at_s\": " << done_at_s_
      << ", \"frames_following\": " << frames_following_ << ", \"frames_with_mode\": " << frames_with_mode_
      << ", \"mean_abs_mode_px\": " << (frames_with_mode_ ? abs_mode_sum_px_ / frames_with_mode_ : 0.0);
    finish(f.str(), 0, "map replayed");
  }

  int segments_per_loop_ = 1, loops_ = 1;
  double target_x_m_ = 0, target_y_m_ = 0, hold_s_ = 1.0;
  double done_at_s_ = -1;
  int frames_following_ = 0, frames_with_mode_ = 0;
  double abs_mode_sum_px_ = 0;
  std::vector<double> loop_end_error_m_, loop_end_s_;  // error and simulated time of each loop's end
  Publisher<geometry_msgs::msg::Twist>::SharedPtr cmd_pub_;
  Subscription<exabot_msgs::msg::LandmarkNavStatus>::SharedPtr status_sub_;
};

class PathScorer : public OperatorBase {
 public:
  explicit PathScorer(Context& ctx) : OperatorBase(ctx) {
    world_path_ = ctx.declare<std::string>("world", "params/worlds/park.yaml",
                                           ParamInfo("", "world YAML (for the path centreline)").names(PathRole::kInputFile));
    region_ = ctx.declare<std::string>("path_region", "", {"", "name of the path region scored (empty: the first path)"});
    duration_s_ = ctx.declare<double>("duration_s", 30.0, {"s", "simulated run length", 1, 1e5});
    settle_threshold_m_ = ctx.declare<double>(
        "settle_threshold_m", 0.25,
        {"m", "recovered when |lateral error| first drops below this; settled once it stays below", 0.01, 10});
    sample_period_s_ = ctx.declare<double>("sample_period_s", 0.5, {"s", "lateral_error_m series sampling", 0.01, 100});
    const std::string detection_topic = ctx.declare<std::string>(
        "detection_topic", "/path_follower/detection", {"", "path_follower's ~/detection"});
    detection_sub_ = ctx.create_subscription<exabot_msgs::msg::PathDetection>(
        detection_topic, QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::PathDetection> m) { on_detection(*m); });
  }

  void start() override {
    load_path_centreline(ctx_, world_path_, region_, centreline_, closed_);
  }

 protected:
  void on_frame_truth(double time_s) override {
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
    if (t < duration_s_) return;
    double max_after = 0;
    for (std::size_t i = 0; i < times_.size(); ++i)
      if (times_[i] > last_outside_s_) max_after = std::max(max_after, std::abs(lateral_[i]));
    std::ostringstream f;
    f << std::setprecision(6) << "\"lateral_error_m\": " << json_array(lateral_) << ", \"time_s\": " << json_array(times_)
      << ", \"settled_after_s\": " << (last_outside_s_ < duration_s_ - 1.0 ? last_outside_s_ : -1.0)
      << ", \"settle_threshold_m\": " << settle_threshold_m_ << ", \"max_abs_error_after_settling_m\": " << max_after
      << ", \"recovered_after_s\": " << recovered_at_s_
      << ", \"max_abs_error_after_recovery_m\": " << (recovered_at_s_ >= 0 ? max_after_recovery_m_ : -1.0)
      << ", \"frames\": " << frames_ << ", \"frames_path_found\": " << found_
      << ", \"detector_ms_mean\": " << (frames_ ? detector_ms_ / frames_ : 0.0);
    finish(f.str(), 0, "path run done");
  }

 private:
  void on_detection(const exabot_msgs::msg::PathDetection& d) {
    record_confidence(Time::from_msg(d.header().stamp()).seconds(), d.confidence(), "path_follower");
    ++frames_;
    if (d.found()) ++found_;
    for (float ms : d.step_ms()) detector_ms_ += ms;
  }

  std::string world_path_, region_;
  double duration_s_ = 30, settle_threshold_m_ = 0.25;
  double sample_period_s_ = 0.5, next_sample_s_ = 0, start_s_ = -1, last_outside_s_ = 0, detector_ms_ = 0;
  double recovered_at_s_ = -1, max_after_recovery_m_ = 0;
  int frames_ = 0, found_ = 0;
  std::vector<Point2> centreline_;
  bool closed_ = false;
  std::vector<double> times_, lateral_;
  Subscription<exabot_msgs::msg::PathDetection>::SharedPtr detection_sub_;
};

}  // namespace exabot::experiment

EXABOT_REGISTER_TESTING_COMPONENT(exabot::experiment::TeachOperator)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::experiment::ReplayScorer)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::experiment::PathScorer)
