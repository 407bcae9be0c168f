// The middleware-free parts of exabot_experiment: the scripted teach operator, lateral error,
// trajectory files, the SVG plot and their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "exabot/experiment/scenario_core.hpp"

using namespace exabot::experiment;
namespace fs = std::filesystem;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Integrates a unicycle with the driver's commands (first-order, dt per call).
struct Unicycle {
  double x = 0, y = 0, yaw = 0;
  void step(double v, double w, double dt) {
    x += v * std::cos(yaw) * dt;
    y += v * std::sin(yaw) * dt;
    yaw = wrap_rad(yaw + w * dt);
  }
};
}  // namespace

// GIVEN a 5 m square route and an ideal unicycle
// WHEN the scripted operator drives it at 10 Hz
// THEN it issues start/end segment in alternation, one pair per leg, each end within one step
// of the leg's end point, and finishes near the start.
TEST(ScriptedTeachDriver, GivenSquare_WhenDriven_ThenOneSegmentPerLegEndingAtCorners) {
  const std::vector<Point2> route = {{0, 0}, {5, 0}, {5, 5}, {0, 5}, {0, 0}};
  TeachDriverConfig cfg;
  ScriptedTeachDriver driver(route, cfg);
  Unicycle u;
  u.y = 0.1;  // starts a little off the route: the driver steers back
  int starts = 0, ends = 0;
  bool learning = false;
  double t = 0;
  for (int i = 0; i < 20000; ++i, t += 0.1) {
    const TeachStep s = driver.update(t, u.x, u.y, u.yaw);
    if (s.action == TeachAction::kStartSegment) {
      EXPECT_FALSE(learning);
      learning = true;
      ++starts;
    }
    if (s.action == TeachAction::kEndSegment) {
      EXPECT_TRUE(learning);
      learning = false;
      const Point2 corner = route[static_cast<std::size_t>(ends + 1)];
      EXPECT_LT(std::hypot(u.x - corner.x_m, u.y - corner.y_m), cfg.forward_speed_mps * 0.1 + 0.05) << "leg " << ends;
      ++ends;
    }
    if (s.done) break;
    u.step(s.linear_mps, s.angular_radps, 0.1);
  }
  EXPECT_EQ(starts, 4);
  EXPECT_EQ(ends, 4);
  EXPECT_LT(std::hypot(u.x, u.y), 0.1);
}

// GIVEN invalid routes and configurations
// WHEN constructing the driver
// THEN ExperimentError names the field.
TEST(ScriptedTeachDriver, GivenBadInput_WhenConstructed_ThenErrorNamesField) {
  TeachDriverConfig cfg;
  EXPECT_THROW(ScriptedTeachDriver({{0, 0}}, cfg), ExperimentError);
  EXPECT_THROW(ScriptedTeachDriver({{0, 0}, {0.05, 0}}, cfg), ExperimentError);
  for (auto mutate : std::vector<void (*)(TeachDriverConfig&)>{
           [](TeachDriverConfig& c) { c.forward_speed_mps = 0; }, [](TeachDriverConfig& c) { c.turn_speed_radps = -1; },
           [](TeachDriverConfig& c) { c.turn_tolerance_rad = 1; }, [](TeachDriverConfig& c) { c.settle_s = -1; }}) {
    TeachDriverConfig bad;
    mutate(bad);
    try {
      bad.validate();
      ADD_FAILURE() << "accepted";
    } catch (const ExperimentError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("experiment.", 0), 0u) << e.what();
    }
  }
}

// GIVEN a polyline along +x and a closed square
// WHEN measuring points on either side
// THEN the sign is + on the left, the magnitude the distance, and closing adds the last side.
TEST(LateralError, GivenPoints_WhenMeasured_ThenSignedDistance) {
  const std::vector<Point2> line = {{0, 0}, {10, 0}};
  EXPECT_NEAR(signed_lateral_error_m(line, false, {3, 0.4}), 0.4, 1e-12);
  EXPECT_NEAR(signed_lateral_error_m(line, false, {3, -0.7}), -0.7, 1e-12);
  EXPECT_NEAR(signed_lateral_error_m(line, false, {12, 0}), 2.0, 1e-12);  // past the end: distance to the end point
  const std::vector<Point2> square = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  EXPECT_NEAR(std::abs(signed_lateral_error_m(square, true, {-0.5, 2})), 0.5, 1e-12);
  EXPECT_NEAR(std::abs(signed_lateral_error_m(square, false, {-0.5, 2})), std::hypot(0.5, 2.0), 1e-12);
  EXPECT_TRUE(std::isnan(signed_lateral_error_m({{1, 1}}, false, {0, 0})));
}

// GIVEN a trajectory
// WHEN written as CSV and read back
// THEN the samples are equal; a broken file names the file and row.
TEST(TrajectoryCsv, GivenSamples_WhenRoundTripped_ThenEqualAndErrorsNamed) {
  const fs::path dir = fs::temp_directory_path() / ("exabot_exp_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<TrajectorySample> s;
  for (int i = 0; i < 50; ++i) s.push_back({i * 0.1, std::sin(i * 0.1), i * 0.02, wrap_rad(i * 0.3)});
  write_trajectory_csv(dir / "t.csv", s);
  const auto back = read_trajectory_csv(dir / "t.csv");
  ASSERT_EQ(back.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(back[i].x_m, s[i].x_m, 1e-8);
    EXPECT_NEAR(back[i].yaw_rad, s[i].yaw_rad, 1e-8);
  }
  EXPECT_FALSE(fs::exists(dir / "t.csv.tmp"));
  {
    std::ofstream f(dir / "bad.csv");
    f << "time_s,x_m,y_m,yaw_rad\n0,1,2,3\n0,nope\n";
  }
  try {
    read_trajectory_csv(dir / "bad.csv");
    ADD_FAILURE() << "accepted";
  } catch (const ExperimentError& e) {
    EXPECT_NE(std::string(e.what()).find("row 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_trajectory_csv(dir / "missing.csv"), ExperimentError);
  EXPECT_THROW(write_file_atomic(dir / "no_such_dir" / "x.json", "{}"), ExperimentError);
  fs::remove_all(dir);
}

// GIVEN confidence samples of two sources
// WHEN written as CSV and read back
// THEN they are equal (the source text too); a broken row or header names the file and row.
TEST(ConfidenceCsv, GivenSamples_WhenRoundTripped_ThenEqualAndErrorsNamed) {
  const fs::path dir = fs::temp_directory_path() / ("exabot_exp_conf_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<ConfidenceSample> s{{0.1, 0.0, "landmark_navigator"}, {0.2, 0.977528095, "landmark_navigator"},
                                        {12.5, 0.31, "path_follower"}, {13.0, 1.0, ""}};
  write_confidence_csv(dir / "c.csv", s);
  const auto back = read_confidence_csv(dir / "c.csv");
  ASSERT_EQ(back.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_DOUBLE_EQ(back[i].time_s, s[i].time_s);
    EXPECT_NEAR(back[i].confidence, s[i].confidence, 1e-9);
    EXPECT_EQ(back[i].source, s[i].source);
  }
  {
    std::ofstream f(dir / "bad.csv");
    f << "time_s,confidence,source\n0,1,a\nzero,1,a\n";
  }
  try {
    read_confidence_csv(dir / "bad.csv");
    ADD_FAILURE() << "accepted";
  } catch (const ExperimentError& e) {
    EXPECT_NE(std::string(e.what()).find("row 3"), std::string::npos) << e.what();
  }
  {
    std::ofstream f(dir / "header.csv");
    f << "time_s,x_m,y_m,yaw_rad\n";
  }
  EXPECT_THROW(read_confidence_csv(dir / "header.csv"), ExperimentError);
  EXPECT_THROW(read_confidence_csv(dir / "missing.csv"), ExperimentError);
  fs::remove_all(dir);
}

// GIVEN two series
// WHEN plotted
// THEN the SVG has one polyline per series (plus the reference) and the legend names.
TEST(SvgPlot, GivenSeries_WhenPlotted_ThenPolylinesAndLegend) {
  std::vector<TrajectorySample> a, b;
  for (int i = 0; i < 100; ++i) {
    a.push_back({i * 0.1, std::cos(i * 2 * kPi / 100), std::sin(i * 2 * kPi / 100), 0});
    b.push_back({i * 0.1, 1.1 * std::cos(i * 2 * kPi / 100), 1.1 * std::sin(i * 2 * kPi / 100), 0});
  }
  const std::string svg = svg_plot("t", {{"taught", "#00ff00", a, false}, {"replayed", "#ff0000", b, true}}, {{0, 0}, {1, 1}});
  std::size_t polylines = 0;
  for (std::size_t p = svg.find("<polyline"); p != std::string::npos; p = svg.find("<polyline", p + 1)) ++polylines;
  EXPECT_EQ(polylines, 3u);
  EXPECT_NE(svg.find(">taught<"), std::string::npos);
  EXPECT_NE(svg.find(">replayed<"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  EXPECT_EQ(svg.rfind("</svg>"), svg.size() - 7);
}
