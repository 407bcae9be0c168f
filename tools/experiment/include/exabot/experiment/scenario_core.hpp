// Middleware-free pieces of the closed-loop experiments: the scripted teach operator, route and
// error geometry, trajectory and confidence files and the SVG plot. The DDS shells (operator components) and
// the exabot_experiment program are thin layers over these.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "exabot/report/svg_plot.hpp"

namespace exabot::experiment {

// Thrown for invalid configurations and unreadable/unwritable files; names the field or file.
class ExperimentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Point2 {
  double x_m = 0.0, y_m = 0.0;
};

// One sample of a trajectory (world frame for the truth, odometry frame for /odom).
struct TrajectorySample {
  double time_s = 0.0;                     // simulated time
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
};

// Wraps an angle to (-pi, pi].
double wrap_rad(double a);

// Signed distance from p to the polyline (positive left of the direction of travel), m; for a
// closed polyline the last point joins the first. Returns NaN for fewer than 2 points.
double signed_lateral_error_m(const std::vector<Point2>& polyline, bool closed, Point2 p);

// The scripted teach operator (turn-move teaching, thesis 5.3.3): for each leg of a waypoint
// route it turns in place to the leg's direction, starts a segment, drives along the leg
// steering on the true pose (an operator who sees the marked route), ends the segment at the
// leg's end and lets the robot stop before the next turn. Distances it reports to the map are
// the caller's business (odometry); it only decides motions and commands.
struct TeachDriverConfig {
  double forward_speed_mps = 0.3;   // while driving a leg, (0, 1.3]
  double turn_speed_radps = 0.6;    // largest turn rate in place, (0, 5]
  double turn_gain_per_s = 2.0;     // omega = gain * heading error, (0, 20]
  double turn_tolerance_rad = 0.02; // turn done below this, (0, 0.5]
  double lateral_gain_per_m = 1.5;  // leg following: omega = -k_lat * lateral - k_head * heading error, [0, 20]
  double heading_gain = 1.5;        // [0, 20]
  double max_follow_radps = 0.6;    // |omega| while following, (0, 5]
  double settle_s = 0.6;            // standing still after each leg (and before the first), [0, 10]
  // After the last leg, turn in place to the first leg's direction (a closed loop: the robot
  // ends in its start pose, so the odometric heading there is the heading drift of one loop).
  bool face_first_leg_at_end = false;
  void validate() const;            // throws ExperimentError naming the field
};

enum class TeachAction { kNone, kStartSegment, kEndSegment };

struct TeachStep {
  double linear_mps = 0.0, angular_radps = 0.0;
  TeachAction action = TeachAction::kNone;
  bool done = false;  // the whole route was taught (robot stopped)
  int leg = 0;
};

class ScriptedTeachDriver {
 public:
  // waypoints: the route, >= 2 points, consecutive points >= 0.1 m apart.
  ScriptedTeachDriver(std::vector<Point2> waypoints, const TeachDriverConfig& config);
  // true pose (world) at simulated time_s -> what the operator does now.
  TeachStep update(double time_s, double x_m, double y_m, double yaw_rad);
  int legs() const { return static_cast<int>(waypoints_.size()) - 1; }

 private:
  enum class State { kSettle, kTurn, kDrive, kFinalTurn, kDone };
  std::vector<Point2> waypoints_;
  TeachDriverConfig config_;
  State state_ = State::kSettle;
  int leg_ = 0;
  bool final_turn_done_ = false;
  double state_since_s_ = -1.0;
};

// Writes text to path atomically (temporary file in the same folder, fsync, rename). Throws
// ExperimentError naming the file.
void write_file_atomic(const std::filesystem::path& path, const std::string& text);

void write_trajectory_csv(const std::filesystem::path& path, const std::vector<TrajectorySample>& samples);
std::vector<TrajectorySample> read_trajectory_csv(const std::filesystem::path& path);  // throws ExperimentError

// One confidence sample of the navigating component (landmark_navigator's histogram peak,
// path_follower's detection, the mission's active primitive), 0..1, at simulated time_s.
struct ConfidenceSample {
  double time_s = 0.0;
  double confidence = 0.0;
  std::string source;  // the component (no commas)
};
void write_confidence_csv(const std::filesystem::path& path, const std::vector<ConfidenceSample>& samples);
std::vector<ConfidenceSample> read_confidence_csv(const std::filesystem::path& path);  // throws ExperimentError

struct PlotSeries {
  std::string name;    // legend entry; several series with the same name and colour share one, "" none
  std::string colour;  // SVG colour, e.g. "#1f77b4"
  std::vector<TrajectorySample> samples;
  bool dashed = false;
};
// A labelled point (e.g. a loop end and its error).
struct PlotMarker {
  Point2 at;
  std::string label;
  std::string colour = "#000000";
};
// The trajectories as a plot of the report library (equal axes, metres, grid, legend, markers).
report::Plot trajectory_plot(const std::string& title, const std::vector<PlotSeries>& series,
                             const std::vector<Point2>& reference = {}, const std::vector<PlotMarker>& markers = {});
// That plot as an SVG document (exabot::report::svg_plot, tools/report).
std::string svg_plot(const std::string& title, const std::vector<PlotSeries>& series,
                     const std::vector<Point2>& reference = {}, const std::vector<PlotMarker>& markers = {});

}  // namespace exabot::experiment
