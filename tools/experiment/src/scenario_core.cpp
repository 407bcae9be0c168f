#include "exabot/experiment/scenario_core.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace exabot::experiment {

namespace {
constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const std::string& field, const std::string& reason) {
  if (!ok) throw ExperimentError("experiment." + field + ": " + reason);
}
}  // namespace

double wrap_rad(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a <= 0) a += 2 * kPi;
  return a - kPi;
}

double signed_lateral_error_m(const std::vector<Point2>& polyline, bool closed, Point2 p) {
  const std::size_t n = polyline.size();
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t segments = closed ? n : n - 1;
  double best = std::numeric_limits<double>::infinity();
  double best_signed = 0.0;
  for (std::size_t i = 0; i < segments; ++i) {
    const Point2 a = polyline[i];
    const Point2 b = polyline[(i + 1) % n];
    const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((p.x_m - a.x_m) * dx + (p.y_m - a.y_m) * dy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const double qx = a.x_m + t * dx, qy = a.y_m + t * dy;
    const double d = std::hypot(p.x_m - qx, p.y_m - qy);
    if (d < best) {
      best = d;
      const double cross = dx * (p.y_m - a.y_m) - dy * (p.x_m - a.x_m);
      best_signed = cross >= 0 ? d : -d;
    }
  }
  return best_signed;
}

void TeachDriverConfig::validate() const {
  require(forward_speed_mps > 0 && forward_speed_mps <= 1.3, "forward_speed_mps", "must be in (0, 1.3]");
  require(turn_speed_radps > 0 && turn_speed_radps <= 5, "turn_speed_radps", "must be in (0, 5]");
  require(turn_gain_per_s > 0 && turn_gain_per_s <= 20, "turn_gain_per_s", "must be in (0, 20]");
  require(turn_tolerance_rad > 0 && turn_tolerance_rad <= 0.5, "turn_tolerance_rad", "must be in (0, 0.5]");
  require(lateral_gain_per_m >= 0 && lateral_gain_per_m <= 20, "lateral_gain_per_m", "must be in [0, 20]");
  require(heading_gain >= 0 && heading_gain <= 20, "heading_gain", "must be in [0, 20]");
  require(max_follow_radps > 0 && max_follow_radps <= 5, "max_follow_radps", "must be in (0, 5]");
  require(settle_s >= 0 && settle_s <= 10, "settle_s", "must be in [0, 10]");
}

ScriptedTeachDriver::ScriptedTeachDriver(std::vector<Point2> waypoints, const TeachDriverConfig& config)
    : waypoints_(std::move(waypoints)), config_(config) {
  config_.validate();
  require(waypoints_.size() >= 2, "route", "needs at least 2 waypoints, got " + std::to_string(waypoints_.size()));
  for (std::size_t i = 1; i < waypoints_.size(); ++i) {
    const double d = std::hypot(waypoints_[i].x_m - waypoints_[i - 1].x_m, waypoints_[i].y_m - waypoints_[i - 1].y_m);
    require(d >= 0.1, "route", "waypoints " + std::to_string(i - 1) + " and " + std::to_string(i) + " are " +
                                   std::to_string(d) + " m apart (< 0.1 m)");
  }
}

TeachStep ScriptedTeachDriver::update(double time_s, double x_m, double y_m, double yaw_rad) {
  TeachStep out;
  out.leg = leg_;
  if (state_since_s_ < 0) state_since_s_ = time_s;
  const Point2 a = waypoints_[static_cast<std::size_t>(leg_)];
  const Point2 b = waypoints_[static_cast<std::size_t>(std::min(leg_ + 1, legs()))];
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double leg_len = std::hypot(dx, dy);
  const double leg_yaw = std::atan2(dy, dx);
  switch (state_) {
    case State::kSettle:
      if (time_s - state_since_s_ >= config_.settle_s) {
        if (leg_ < legs()) {
          state_ = State::kTurn;
        } else if (config_.face_first_leg_at_end && !final_turn_done_) {
          state_ = State::kFinalTurn;
        } else {
          state_ = State::kDone;
        }
        state_since_s_ = time_s;
      }
      break;
    case State::kFinalTurn: {
      const Point2 f0 = waypoints_[0], f1 = waypoints_[1];
      const double err = wrap_rad(std::atan2(f1.y_m - f0.y_m, f1.x_m - f0.x_m) - yaw_rad);
      if (std::abs(err) < config_.turn_tolerance_rad) {
        final_turn_done_ = true;
        state_ = State::kSettle;
        state_since_s_ = time_s;
      } else {
        out.angular_radps = std::clamp(config_.turn_gain_per_s * err, -config_.turn_speed_radps, config_.turn_speed_radps);
      }
      break;
    }
    case State::kTurn: {
      const double err = wrap_rad(leg_yaw - yaw_rad);
      if (std::abs(err) < config_.turn_tolerance_rad) {
        state_ = State::kDrive;
        state_since_s_ = time_s;
        out.action = TeachAction::kStartSegment;
      } else {
        out.angular_radps = std::clamp(config_.turn_gain_per_s * err, -config_.turn_speed_radps, config_.turn_speed_radps);
      }
      break;
    }
    case State::kDrive: {
      const double along = ((x_m - a.x_m) * dx + (y_m - a.y_m) * dy) / leg_len;
      if (along >= leg_len) {
        state_ = State::kSettle;
        state_since_s_ = time_s;
        out.action = TeachAction::kEndSegment;
        ++leg_;
        break;
      }
      const double lateral = (dx * (y_m - a.y_m) - dy * (x_m - a.x_m)) / leg_len;  // + left of the leg
      const double head_err = wrap_rad(yaw_rad - leg_yaw);
      out.linear_mps = config_.forward_speed_mps;
      out.angular_radps = std::clamp(-config_.lateral_gain_per_m * lateral - config_.heading_gain * head_err,
                                     -config_.max_follow_radps, config_.max_follow_radps);
      break;
    }
    case State::kDone:
      out.done = true;
      break;
  }
  return out;
}

void write_file_atomic(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw ExperimentError("cannot write '" + path.string() + "': cannot create the temporary file");
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) {
      ::close(fd);
      throw ExperimentError("cannot write '" + path.string() + "': write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw ExperimentError("cannot write '" + path.string() + "': " + ec.message());
}

void write_trajectory_csv(const std::filesystem::path& path, const std::vector<TrajectorySample>& samples) {
  std::ostringstream s;
  s << "time_s,x_m,y_m,yaw_rad\n" << std::setprecision(9);
  for (const auto& p : samples) s << p.time_s << ',' << p.x_m << ',' << p.y_m << ',' << p.yaw_rad << '\n';
  write_file_atomic(path, s.str());
}

std::vector<TrajectorySample> read_trajectory_csv(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) throw ExperimentError("cannot read '" + path.string() + "': no such file");
  std::string line;
  std::getline(f, line);
  if (line != "time_s,x_m,y_m,yaw_rad") throw ExperimentError("'" + path.string() + "': unexpected header '" + line + "'");
  std::vector<TrajectorySample> out;
  int row = 1;
  while (std::getline(f, line)) {
    ++row;
    if (line.empty()) continue;
    TrajectorySample p;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &p.time_s, &p.x_m, &p.y_m, &p.yaw_rad) != 4) {
      throw ExperimentError("'" + path.string() + "': row " + std::to_string(row) + " is not 4 numbers");
    }
    out.push_back(p);
  }
  return out;
}

void write_confidence_csv(const std::filesystem::path& path, const std::vector<ConfidenceSample>& samples) {
  std::ostringstream s;
  s << "time_s,confidence,source\n" << std::setprecision(9);
  for (const auto& c : samples) s << c.time_s << ',' << c.confidence << ',' << c.source << '\n';
  write_file_atomic(path, s.str());
}

std::vector<ConfidenceSample> read_confidence_csv(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) throw ExperimentError("cannot read '" + path.string() + "': no such file");
  std::string line;
  std::getline(f, line);
  if (line != "time_s,confidence,source") throw ExperimentError("'" + path.string() + "': unexpected header '" + line + "'");
  std::vector<ConfidenceSample> out;
  int row = 1;
  while (std::getline(f, line)) {
    ++row;
    if (line.empty()) continue;
    ConfidenceSample c;
    int used = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%n", &c.time_s, &c.confidence, &used) != 2 || used == 0) {
      throw ExperimentError("'" + path.string() + "': row " + std::to_string(row) + " is not time_s,confidence,source");
    }
    c.source = line.substr(static_cast<std::size_t>(used));
    out.push_back(std::move(c));
  }
  return out;
}

report::Plot trajectory_plot(const std::string& title, const std::vector<PlotSeries>& series,
                             const std::vector<Point2>& reference, const std::vector<PlotMarker>& markers) {
  report::Plot plot;
  plot.title = title;
  plot.equal_axes = true;
  for (const auto& ser : series) {
    report::Series r{ser.name, ser.colour, {}, ser.dashed};
    r.points.reserve(ser.samples.size());
    for (const auto& p : ser.samples) r.points.push_back({p.x_m, p.y_m});
    plot.series.push_back(std::move(r));
  }
  for (const auto& p : reference) plot.reference.push_back({p.x_m, p.y_m});
  for (const auto& m : markers) plot.markers.push_back({{m.at.x_m, m.at.y_m}, m.label, m.colour});
  return plot;
}

std::string svg_plot(const std::string& title, const std::vector<PlotSeries>& series,
                     const std::vector<Point2>& reference, const std::vector<PlotMarker>& markers) {
  return report::svg_plot(trajectory_plot(title, series, reference, markers));
}

}  // namespace exabot::experiment
