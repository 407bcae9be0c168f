// The plumbing every experiment operator shares (operator_components.cpp, hybrid_operators.cpp):
// the true and odometric trajectories, the result file, the simulated time limit.
#pragma once

#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "exabot/executor/component.hpp"
#include "exabot/experiment/scenario_core.hpp"
#include "exabot/sim/world.hpp"

namespace exabot::experiment {

namespace TC = exabot_msgs::msg::TeachCommand_Constants;

// The centreline of a scoring operator's path: the first path polyline of the world file
// `world_path` (named `region`, unless empty). ComponentError naming the parameter when the world
// does not load or holds no such polyline.
inline void load_path_centreline(const Context& ctx, const std::string& world_path, const std::string& region,
                                 std::vector<Point2>& centreline, bool& closed) {
  try {
    for (const auto& r : sim::load_world(world_path).regions) {
      if (r.label != sim::GroundLabel::kPath || r.shape != sim::RegionShape::kPolyline) continue;
      if (!region.empty() && r.name != region) continue;
      for (const auto& p : r.points_m) centreline.push_back({p.x, p.y});
      closed = r.closed;
      break;
    }
  } catch (const std::exception& e) {
    throw ComponentError("component '" + ctx.name() + "': parameter 'world'", e.what());
  }
  if (centreline.size() < 2) {
    throw ComponentError("component '" + ctx.name() + "': parameter 'path_region'",
                         "no path polyline '" + region + "' in '" + world_path + "'");
  }
}

inline double yaw_of(double qz, double qw) { return 2.0 * std::atan2(qz, qw); }

inline std::string json_array(const std::vector<double>& v) {
  std::ostringstream s;
  s << std::setprecision(6) << '[';
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << ']';
  return s.str();
}

// A JSON string literal (quotes, backslashes and control characters escaped).
inline std::string json_string(const std::string& text) {
  std::ostringstream s;
  s << '"';
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      s << '\\' << c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      s << "\\u" << std::hex << std::setw(4) << std::setfill('0') << static_cast<int>(c) << std::dec;
    } else {
      s << c;
    }
  }
  s << '"';
  return s.str();
}

// Shared plumbing: true and odometric trajectories, the result file, the time limit.
class OperatorBase : public Component {
 public:
  explicit OperatorBase(Context& ctx) : ctx_(ctx) {
    result_path_ = ctx.declare<std::string>("result_path", "", ParamInfo("", "JSON written at the end (atomic)").names(PathRole::kOutput));
    truth_csv_ = ctx.declare<std::string>("truth_csv", "", ParamInfo("", "true trajectory CSV written at the end").names(PathRole::kOutput));
    odom_csv_ = ctx.declare<std::string>("odom_csv", "", ParamInfo("", "odometric trajectory CSV written at the end").names(PathRole::kOutput));
    confidence_csv_ = ctx.declare<std::string>(
        "confidence_csv", "",
        ParamInfo("", "the navigating component's confidence over time (time_s,confidence,source) written at the end")
            .names(PathRole::kOutput));
    max_sim_time_s_ = ctx.declare<double>("max_sim_time_s", 600.0, {"s", "give up (exit code 2) after this", 1, 1e6});
    odom_sub_ = ctx.create_subscription<nav_msgs::msg::Odometry>(
        "odom", QoS::default_profile(), [this](std::shared_ptr<const nav_msgs::msg::Odometry> m) { on_odom(*m); });
    truth_sub_ = ctx.create_subscription<geometry_msgs::msg::PoseStamped>(
        "sim/ground_truth", QoS::default_profile(),
        [this](std::shared_ptr<const geometry_msgs::msg::PoseStamped> m) { on_truth(*m); });
  }

 protected:
  // The true pose of a camera frame (the simulator publishes it just before the frame).
  virtual void on_frame_truth(double time_s) = 0;
  virtual void on_odom_sample() {}
  // Every frame's true pose and every /odom, also after finish() (lock-step answers).
  virtual void on_truth_event(std::int64_t /*stamp_ns*/) {}
  virtual void on_odom_event(std::int64_t /*stamp_ns*/) {}

  // Writes CSVs and the result, then asks the executor to stop.
  void finish(const std::string& fields, int exit_code, const std::string& reason) {
    if (finished_) return;
    finished_ = true;
    try {
      if (!truth_csv_.empty()) write_trajectory_csv(truth_csv_, truth_);
      if (!odom_csv_.empty()) write_trajectory_csv(odom_csv_, odom_);
      if (!confidence_csv_.empty()) write_confidence_csv(confidence_csv_, confidence_);
      write_extra_files();
      if (!result_path_.empty()) {
        std::ostringstream s;
        s << std::setprecision(9) << "{\"exit_code\": " << exit_code << ", \"reason\": " << json_string(reason)
          << ", \"sim_time_s\": " << last_time_s_ << (fields.empty() ? "" : ", ") << fields << "}\n";
        write_file_atomic(result_path_, s.str());
      }
    } catch (const ExperimentError& e) {
      ctx_.logger().error(e.what());
      exit_code = 4;
    }
    ctx_.request_shutdown(reason, exit_code);
  }
  // Further files of the operator, written by finish() before the result.
  virtual void write_extra_files() {}

  // One confidence sample (0..1) of the component that navigates (`source`) at simulated
  // time_s, while the trajectories are recorded (the run report's confidence plot).
  void record_confidence(double time_s, double confidence, const std::string& source) {
    if (recording_ && !finished_) confidence_.push_back({time_s, confidence, source});
  }

  // The latest true pose at or before `time_s` (the true pose of that frame).
  const TrajectorySample& truth_at(double time_s) const {
    for (auto it = truth_.rbegin(); it != truth_.rend(); ++it) {
      if (it->time_s <= time_s + 1e-9) return *it;
    }
    return truth_.front();
  }

  Context& ctx_;
  bool finished_ = false;
  // Trajectories are recorded until this is cleared (the end of the run as scripted, so that
  // what follows it while files are written does not depend on the wall clock).
  bool recording_ = true;
  bool have_truth_ = false, have_odom_ = false;
  TrajectorySample truth_now_, odom_now_;
  std::int64_t truth_stamp_ns_ = 0;  // stamp of truth_now_ (= its camera frame's)
  double odometer_m_ = 0.0;  // path length integrated from /odom positions
  double last_time_s_ = 0.0;
  std::vector<TrajectorySample> truth_, odom_;

 private:
  void on_odom(const nav_msgs::msg::Odometry& m) {
    const auto& p = m.pose().pose();
    const std::int64_t stamp_ns = Time::from_msg(m.header().stamp()).ns;
    TrajectorySample s{Time::from_msg(m.header().stamp()).seconds(), p.position().x(), p.position().y(),
                       yaw_of(p.orientation().z(), p.orientation().w())};
    if (have_odom_) odometer_m_ += std::hypot(s.x_m - odom_now_.x_m, s.y_m - odom_now_.y_m);
    odom_now_ = s;
    have_odom_ = true;
    if (recording_) odom_.push_back(s);
    if (!finished_) on_odom_sample();
    on_odom_event(stamp_ns);
  }
  void on_truth(const geometry_msgs::msg::PoseStamped& m) {
    const auto& p = m.pose();
    truth_now_ = TrajectorySample{Time::from_msg(m.header().stamp()).seconds(), p.position().x(), p.position().y(),
                                  yaw_of(p.orientation().z(), p.orientation().w())};
    truth_stamp_ns_ = Time::from_msg(m.header().stamp()).ns;
    have_truth_ = true;
    if (recording_) truth_.push_back(truth_now_);
    on_truth_event(truth_stamp_ns_);
    if (finished_) return;
    last_time_s_ = truth_now_.time_s;
    if (last_time_s_ > max_sim_time_s_) {
      finish("", 2, "time limit of " + std::to_string(max_sim_time_s_) + " s simulated reached");
      return;
    }
    on_frame_truth(last_time_s_);
  }

  std::string result_path_, truth_csv_, odom_csv_, confidence_csv_;
  std::vector<ConfidenceSample> confidence_;
  double max_sim_time_s_ = 600;
  Subscription<nav_msgs::msg::Odometry>::SharedPtr odom_sub_;
  Subscription<geometry_msgs::msg::PoseStamped>::SharedPtr truth_sub_;
};

}  // namespace exabot::experiment
