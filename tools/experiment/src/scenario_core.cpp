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

std::string svg_plot(const std::string& title, const std::vector<PlotSeries>& series,
                     const std::vector<Point2>& reference, const std::vector<PlotMarker>& markers) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  auto grow = [&](double x, double y) {
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
  };
  for (const auto& s : series)
    for (const auto& p : s.samples) grow(p.x_m, p.y_m);
  for (const auto& p : reference) grow(p.x_m, p.y_m);
  for (const auto& m : markers) grow(m.at.x_m, m.at.y_m);
  if (x0 > x1) x0 = y0 = 0, x1 = y1 = 1;
  const double margin = 0.05 * std::max(x1 - x0, y1 - y0) + 0.2;
  x0 -= margin, y0 -= margin, x1 += margin, y1 += margin;
  const double size_px = 640, pad = 50;
  const double scale = size_px / std::max(x1 - x0, y1 - y0);
  // One legend row per distinct (name, colour, dash); unnamed series have none.
  std::vector<const PlotSeries*> legend;
  for (const auto& ser : series) {
    if (ser.name.empty()) continue;
    const bool seen = std::any_of(legend.begin(), legend.end(), [&](const PlotSeries* l) {
      return l->name == ser.name && l->colour == ser.colour && l->dashed == ser.dashed;
    });
    if (!seen) legend.push_back(&ser);
  }
  const double w = (x1 - x0) * scale + 2 * pad, h = (y1 - y0) * scale + 2 * pad + 20.0 * legend.size();
  auto X = [&](double x) { return pad + (x - x0) * scale; };
  auto Y = [&](double y) { return pad + (y1 - y) * scale; };  // y up
  std::ostringstream s;
  s << std::fixed << std::setprecision(2);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\" font-family=\"sans-serif\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << pad << "\" y=\"25\" font-size=\"16\">" << title << "</text>\n";
  // 1 m grid
  for (double gx = std::ceil(x0); gx <= x1; gx += 1.0) {
    s << "<line x1=\"" << X(gx) << "\" y1=\"" << Y(y0) << "\" x2=\"" << X(gx) << "\" y2=\"" << Y(y1)
      << "\" stroke=\"#e0e0e0\" stroke-width=\"1\"/>\n";
  }
  for (double gy = std::ceil(y0); gy <= y1; gy += 1.0) {
    s << "<line x1=\"" << X(x0) << "\" y1=\"" << Y(gy) << "\" x2=\"" << X(x1) << "\" y2=\"" << Y(gy)
      << "\" stroke=\"#e0e0e0\" stroke-width=\"1\"/>\n";
  }
  s << "<text x=\"" << pad << "\" y=\"" << Y(y0) + 16 << "\" font-size=\"11\">grid 1 m; x east, y north (world)</text>\n";
  if (!reference.empty()) {
    s << "<polyline fill=\"none\" stroke=\"#bbbbbb\" stroke-width=\"6\" points=\"";
    for (const auto& p : reference) s << X(p.x_m) << ',' << Y(p.y_m) << ' ';
    s << "\"/>\n";
  }
  for (const auto& ser : series) {
    s << "<polyline fill=\"none\" stroke=\"" << ser.colour << "\" stroke-width=\"1.5\""
      << (ser.dashed ? " stroke-dasharray=\"6,4\"" : "") << " points=\"";
    std::size_t step = std::max<std::size_t>(1, ser.samples.size() / 4000);
    for (std::size_t i = 0; i < ser.samples.size(); i += step) s << X(ser.samples[i].x_m) << ',' << Y(ser.samples[i].y_m) << ' ';
    s << "\"/>\n";
  }
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const PlotMarker& m = markers[i];
    // Labels of markers at the same place (e.g. every loop's end) are stacked, not overprinted.
    int same = 0;
    for (std::size_t k = 0; k < i; ++k) {
      if (std::abs(X(markers[k].at.x_m) - X(m.at.x_m)) < 2 && std::abs(Y(markers[k].at.y_m) - Y(m.at.y_m)) < 2) ++same;
    }
    s << "<circle cx=\"" << X(m.at.x_m) << "\" cy=\"" << Y(m.at.y_m) << "\" r=\"4\" fill=\"none\" stroke=\"" << m.colour
      << "\" stroke-width=\"1.5\"/>\n";
    s << "<text x=\"" << X(m.at.x_m) + 6 << "\" y=\"" << Y(m.at.y_m) - 6 - 13.0 * same << "\" font-size=\"11\" fill=\""
      << m.colour << "\">" << m.label << "</text>\n";
  }
  int row = 0;
  for (const PlotSeries* l : legend) {
    const PlotSeries& ser = *l;
    const double ly = Y(y0) + 36 + 20.0 * row++;
    s << "<line x1=\"" << pad << "\" y1=\"" << ly - 4 << "\" x2=\"" << pad + 30 << "\" y2=\"" << ly - 4 << "\" stroke=\""
      << ser.colour << "\" stroke-width=\"2\"" << (ser.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n";
    s << "<text x=\"" << pad + 38 << "\" y=\"" << ly << "\" font-size=\"12\">" << ser.name << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace exabot::experiment
