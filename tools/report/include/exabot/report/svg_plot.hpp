// SVG plots of the tools' results: trajectories on equal metre axes (exabot_experiment's
// plot.svg) and value-over-distance/time plots (the run reports' error and confidence plots).
// Middleware-free; every text is escaped, so names and labels may hold any characters.
#pragma once

#include <string>
#include <vector>

namespace exabot::report {

struct XY {
  double x = 0.0, y = 0.0;
};

// One line. Several series with the same (name, colour, dashed) share one legend row; "" none.
struct Series {
  std::string name;
  std::string colour = "#1f77b4";  // SVG colour
  std::vector<XY> points;          // non-finite points break the line (a gap), they are not drawn
  bool dashed = false;
};

// A labelled point (e.g. a loop end and its error).
struct Marker {
  XY at;
  std::string label;
  std::string colour = "#000000";
};

struct Plot {
  std::string title;
  // Trajectory plot: x east, y north in metres on equal axes with a 1 m grid (the labels are
  // fixed). Otherwise a value plot: free axes with ticks and these labels.
  bool equal_axes = false;
  std::string x_label, y_label;
  std::vector<Series> series;
  std::vector<XY> reference;  // drawn wide and grey under the series (taught route, path centreline)
  std::vector<Marker> markers;
  std::vector<double> y_lines;  // value plots: dotted horizontal lines (a bound, a threshold)
  bool y_from_zero = true;      // value plots: the y axis includes 0
};

// The plot as an SVG document (with xmlns: a file of its own or inline in HTML).
std::string svg_plot(const Plot& plot);

// Text for SVG/HTML content and attribute values: & < > " ' escaped.
std::string escape_xml(const std::string& text);

// Tick values for [lo, hi]: 1, 2 or 5 x 10^k apart, about `count` of them.
std::vector<double> nice_ticks(double lo, double hi, int count = 6);

}  // namespace exabot::report
