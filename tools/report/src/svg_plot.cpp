#include "exabot/report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace exabot::report {

std::string escape_xml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi <= lo || count < 1) return {};
  const double raw = (hi - lo) / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double f : {1.0, 2.0, 5.0, 10.0}) {
    step = f * mag;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  // Integer multiples of the step (no accumulated rounding).
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) ticks.push_back(k == 0 ? 0.0 : k * step);
  return ticks;
}

namespace {

// Rows of the legend: one per distinct (name, colour, dash); unnamed series have none.
std::vector<const Series*> legend_rows(const std::vector<Series>& series) {
  std::vector<const Series*> legend;
  for (const auto& ser : series) {
    if (ser.name.empty()) continue;
    const bool seen = std::any_of(legend.begin(), legend.end(), [&](const Series* l) {
      return l->name == ser.name && l->colour == ser.colour && l->dashed == ser.dashed;
    });
    if (!seen) legend.push_back(&ser);
  }
  return legend;
}

// The series' polylines (a non-finite point ends one), at most ~4000 points each.
template <class X, class Y>
void polylines(std::ostringstream& s, const Series& ser, X x_px, Y y_px) {
  const std::size_t step = std::max<std::size_t>(1, ser.points.size() / 4000);
  bool open = false;
  auto close = [&] {
    if (open) s << "\"/>\n";
    open = false;
  };
  for (std::size_t i = 0; i < ser.points.size(); i += step) {
    const XY& p = ser.points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      close();
      continue;
    }
    if (!open) {
      s << "<polyline fill=\"none\" stroke=\"" << escape_xml(ser.colour) << "\" stroke-width=\"1.5\""
        << (ser.dashed ? " stroke-dasharray=\"6,4\"" : "") << " points=\"";
      open = true;
    }
    s << x_px(p.x) << ',' << y_px(p.y) << ' ';
  }
  close();
}

void legend(std::ostringstream& s, const std::vector<const Series*>& rows, double x, double y0) {
  int row = 0;
  for (const Series* l : rows) {
    const double ly = y0 + 20.0 * row++;
    s << "<line x1=\"" << x << "\" y1=\"" << ly - 4 << "\" x2=\"" << x + 30 << "\" y2=\"" << ly - 4 << "\" stroke=\""
      << escape_xml(l->colour) << "\" stroke-width=\"2\"" << (l->dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n";
    s << "<text x=\"" << x + 38 << "\" y=\"" << ly << "\" font-size=\"12\">" << escape_xml(l->name) << "</text>\n";
  }
}

// Labels right of their point; those right of `flip_x_px` end at it instead (not cut at the edge).
void markers(std::ostringstream& s, const std::vector<Marker>& ms, auto x_px, auto y_px, double flip_x_px = 1e300) {
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const Marker& m = ms[i];
    if (!std::isfinite(m.at.x) || !std::isfinite(m.at.y)) continue;
    // Labels of markers at the same place (e.g. every loop's end) are stacked, not overprinted.
    int same = 0;
    for (std::size_t k = 0; k < i; ++k) {
      if (std::abs(x_px(ms[k].at.x) - x_px(m.at.x)) < 2 && std::abs(y_px(ms[k].at.y) - y_px(m.at.y)) < 2) ++same;
    }
    s << "<circle cx=\"" << x_px(m.at.x) << "\" cy=\"" << y_px(m.at.y) << "\" r=\"4\" fill=\"none\" stroke=\""
      << escape_xml(m.colour) << "\" stroke-width=\"1.5\"/>\n";
    const bool flip = x_px(m.at.x) > flip_x_px;
    s << "<text x=\"" << x_px(m.at.x) + (flip ? -6 : 6) << "\" y=\"" << y_px(m.at.y) - 6 - 13.0 * same
      << "\" font-size=\"11\"" << (flip ? " text-anchor=\"end\"" : "") << " fill=\"" << escape_xml(m.colour) << "\">"
      << escape_xml(m.label) << "</text>\n";
  }
}

struct Bounds {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  void grow(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  }
  bool empty() const { return x0 > x1; }
};

Bounds bounds_of(const Plot& plot) {
  Bounds b;
  for (const auto& ser : plot.series)
    for (const auto& p : ser.points) b.grow(p.x, p.y);
  for (const auto& p : plot.reference) b.grow(p.x, p.y);
  for (const auto& m : plot.markers) b.grow(m.at.x, m.at.y);
  return b;
}

// Trajectories: equal axes in metres, 1 m grid, y up.
std::string trajectory_plot(const Plot& plot) {
  Bounds b = bounds_of(plot);
  double x0 = b.x0, y0 = b.y0, x1 = b.x1, y1 = b.y1;
  if (b.empty()) x0 = y0 = 0, x1 = y1 = 1;
  const double margin = 0.05 * std::max(x1 - x0, y1 - y0) + 0.2;
  x0 -= margin, y0 -= margin, x1 += margin, y1 += margin;
  const double size_px = 640, pad = 50;
  const double scale = size_px / std::max(x1 - x0, y1 - y0);
  const std::vector<const Series*> rows = legend_rows(plot.series);
  const double w = (x1 - x0) * scale + 2 * pad, h = (y1 - y0) * scale + 2 * pad + 20.0 * rows.size();
  auto X = [&](double x) { return pad + (x - x0) * scale; };
  auto Y = [&](double y) { return pad + (y1 - y) * scale; };  // y up
  std::ostringstream s;
  s << std::fixed << std::setprecision(2);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" font-family=\"sans-serif\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << pad << "\" y=\"25\" font-size=\"16\">" << escape_xml(plot.title) << "</text>\n";
  for (double gx = std::ceil(x0); gx <= x1; gx += 1.0) {
    s << "<line x1=\"" << X(gx) << "\" y1=\"" << Y(y0) << "\" x2=\"" << X(gx) << "\" y2=\"" << Y(y1)
      << "\" stroke=\"#e0e0e0\" stroke-width=\"1\"/>\n";
  }
  for (double gy = std::ceil(y0); gy <= y1; gy += 1.0) {
    s << "<line x1=\"" << X(x0) << "\" y1=\"" << Y(gy) << "\" x2=\"" << X(x1) << "\" y2=\"" << Y(gy)
      << "\" stroke=\"#e0e0e0\" stroke-width=\"1\"/>\n";
  }
  s << "<text x=\"" << pad << "\" y=\"" << Y(y0) + 16 << "\" font-size=\"11\">grid 1 m; x east, y north (world)</text>\n";
  if (!plot.reference.empty()) {
    s << "<polyline fill=\"none\" stroke=\"#bbbbbb\" stroke-width=\"6\" points=\"";
    for (const auto& p : plot.reference) s << X(p.x) << ',' << Y(p.y) << ' ';
    s << "\"/>\n";
  }
  for (const auto& ser : plot.series) polylines(s, ser, X, Y);
  markers(s, plot.markers, X, Y);
  legend(s, rows, pad, Y(y0) + 36);
  s << "</svg>\n";
  return s.str();
}

std::string tick_text(double v) {
  std::ostringstream t;
  t << std::setprecision(4) << v;
  return t.str();
}

// Values over distance or time: free axes, ticks, labels, legend below.
std::string value_plot(const Plot& plot) {
  Bounds b = bounds_of(plot);
  for (const double y : plot.y_lines) b.grow(b.empty() ? 0.0 : b.x0, y);
  if (b.empty()) b = Bounds{0, 0, 1, 1};
  if (plot.y_from_zero) b.y0 = std::min(b.y0, 0.0), b.y1 = std::max(b.y1, 0.0);
  if (b.x1 - b.x0 < 1e-12) b.x0 -= 0.5, b.x1 += 0.5;
  if (b.y1 - b.y0 < 1e-12) b.y0 -= 0.5, b.y1 += 0.5;
  const double span_y = b.y1 - b.y0;
  b.y1 += 0.05 * span_y;
  if (!plot.y_from_zero || b.y0 < 0) b.y0 -= 0.05 * span_y;
  const double left = 70, right = 20, top = 40, plot_w = 700, plot_h = 240;
  const std::vector<const Series*> rows = legend_rows(plot.series);
  const double w = left + plot_w + right, h = top + plot_h + 50 + 20.0 * rows.size();
  auto X = [&](double x) { return left + (x - b.x0) / (b.x1 - b.x0) * plot_w; };
  auto Y = [&](double y) { return top + (b.y1 - y) / (b.y1 - b.y0) * plot_h; };
  std::ostringstream s;
  s << std::fixed << std::setprecision(2);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" font-family=\"sans-serif\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << left << "\" y=\"22\" font-size=\"15\">" << escape_xml(plot.title) << "</text>\n";
  for (const double t : nice_ticks(b.x0, b.x1)) {
    s << "<line x1=\"" << X(t) << "\" y1=\"" << top << "\" x2=\"" << X(t) << "\" y2=\"" << top + plot_h
      << "\" stroke=\"#e8e8e8\" stroke-width=\"1\"/>\n";
    s << "<text x=\"" << X(t) << "\" y=\"" << top + plot_h + 15 << "\" font-size=\"11\" text-anchor=\"middle\">"
      << tick_text(t) << "</text>\n";
  }
  for (const double t : nice_ticks(b.y0, b.y1, 5)) {
    s << "<line x1=\"" << left << "\" y1=\"" << Y(t) << "\" x2=\"" << left + plot_w << "\" y2=\"" << Y(t)
      << "\" stroke=\"#e8e8e8\" stroke-width=\"1\"/>\n";
    s << "<text x=\"" << left - 6 << "\" y=\"" << Y(t) + 4 << "\" font-size=\"11\" text-anchor=\"end\">" << tick_text(t)
      << "</text>\n";
  }
  s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\"" << plot_h
    << "\" fill=\"none\" stroke=\"#888888\" stroke-width=\"1\"/>\n";
  s << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << top + plot_h + 32 << "\" font-size=\"12\" text-anchor=\"middle\">"
    << escape_xml(plot.x_label) << "</text>\n";
  s << "<text x=\"16\" y=\"" << top + plot_h / 2 << "\" font-size=\"12\" text-anchor=\"middle\" transform=\"rotate(-90 16 "
    << top + plot_h / 2 << ")\">" << escape_xml(plot.y_label) << "</text>\n";
  for (const double y : plot.y_lines) {
    s << "<line x1=\"" << left << "\" y1=\"" << Y(y) << "\" x2=\"" << left + plot_w << "\" y2=\"" << Y(y)
      << "\" stroke=\"#d62728\" stroke-width=\"1\" stroke-dasharray=\"2,3\"/>\n";
  }
  if (!plot.reference.empty()) {
    s << "<polyline fill=\"none\" stroke=\"#bbbbbb\" stroke-width=\"4\" points=\"";
    for (const auto& p : plot.reference) s << X(p.x) << ',' << Y(p.y) << ' ';
    s << "\"/>\n";
  }
  for (const auto& ser : plot.series) polylines(s, ser, X, Y);
  markers(s, plot.markers, X, Y, left + 0.8 * plot_w);
  legend(s, rows, left, top + plot_h + 56);
  s << "</svg>\n";
  return s.str();
}

}  // namespace

std::string svg_plot(const Plot& plot) { return plot.equal_axes ? trajectory_plot(plot) : value_plot(plot); }

}  // namespace exabot::report
