// The debug overlay (overlay.hpp): the numbers as text (pure), where they go, and that the
// drawing puts the legend box, the text and the colour key there, on 320x240 and 640x480.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "exabot/path_follower/overlay.hpp"
#include "synthetic_scene.hpp"

namespace exabot::path_follower {
namespace {

PathResult found_result() {
  PathResult r;
  r.status = PathStatus::kOk;
  r.found = true;
  r.confidence = 0.823;
  r.linear = 0.8;
  r.angular = 0.5;
  r.total_ms = 4.12;
  return r;
}

// Pixels of `a` and `b` that differ in any channel, inside `r`.
int changed_pixels(const cv::Mat& a, const cv::Mat& b, cv::Rect r) {
  cv::Mat diff;
  cv::absdiff(a(r), b(r), diff);
  cv::Mat grey;
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  return cv::countNonZero(grey);
}

// Pixels of `img` inside `r` brighter than 200 in every channel (white text).
int white_pixels(const cv::Mat& img, cv::Rect r) {
  cv::Mat mask;
  cv::inRange(img(r), cv::Scalar(200, 200, 200), cv::Scalar(255, 255, 255), mask);
  return cv::countNonZero(mask);
}

TEST(OverlayText, GivenAFoundPathAndTheShellSpeeds_ThenTheLinesCarryEveryNumberWithItsUnit) {
  const PathResult r = found_result();
  const auto lines = overlay_lines(r, overlay_numbers(r, 0.3, 0.8));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "ok  conf 0.82");
  EXPECT_EQ(lines[1], "steer +0.40 rad/s");
  EXPECT_EQ(lines[2], "speed 0.24 m/s");
  EXPECT_EQ(lines[3], "frame 4.1 ms");
}

TEST(OverlayText, GivenNoPath_ThenStatusSaysSoAndTheCommandIsZero) {
  PathResult r = found_result();
  r.status = PathStatus::kNoPath;
  r.found = false;
  r.confidence = 0.0;
  const auto lines = overlay_lines(r, overlay_numbers(r, 0.3, 0.8));
  EXPECT_EQ(lines[0], "no_path  conf 0.00");
  EXPECT_EQ(lines[1], "steer +0.00 rad/s");
  EXPECT_EQ(lines[2], "speed 0.00 m/s");
}

TEST(OverlayText, GivenASeededFrameWithoutShellSpeeds_ThenSeedAndNormalisedUnitsAreShown) {
  PathResult r = found_result();
  r.seeded = true;
  r.angular = -0.25;
  OverlayNumbers n;
  n.robot_units = false;
  n.angular_radps = r.angular;
  n.linear_mps = r.linear;
  const auto lines = overlay_lines(r, n);
  EXPECT_EQ(lines[0], "ok seed  conf 0.82");
  EXPECT_EQ(lines[1], "steer -0.25 norm");
  EXPECT_EQ(lines[2], "speed 0.80 norm");
}

TEST(OverlayLayout, GivenSmallAndLargeFrames_ThenTheBoxFitsACornerAndTheFontGrowsWithTheImage) {
  const PathResult r = found_result();
  const auto lines = overlay_lines(r, overlay_numbers(r, 0.3, 0.8));
  double previous_scale = 0.0;
  for (const cv::Size size : {cv::Size(320, 240), cv::Size(640, 480), cv::Size(1280, 960)}) {
    const OverlayLayout l = overlay_layout(size, lines);
    SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height));
    EXPECT_GT(l.font_scale, previous_scale);
    previous_scale = l.font_scale;
    EXPECT_EQ(l.box.tl(), cv::Point(0, 0));
    EXPECT_LT(l.box.width, size.width / 2) << "a corner, not a banner";
    EXPECT_LT(l.box.height, size.height / 2);
    ASSERT_EQ(l.text_origins.size(), lines.size());
    ASSERT_EQ(l.swatches.size(), kOverlayLegend.size());
    int baseline = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const cv::Size t = cv::getTextSize(lines[i], cv::FONT_HERSHEY_SIMPLEX, l.font_scale, l.thickness, &baseline);
      const cv::Rect text(l.text_origins[i].x, l.text_origins[i].y - t.height, t.width, t.height + baseline);
      EXPECT_EQ(text & l.box, text) << "line " << i << " '" << lines[i] << "' is inside the box";
      if (i > 0) {
        EXPECT_GE(l.text_origins[i].y - l.text_origins[i - 1].y, t.height + 2) << "lines do not overlap";
      }
    }
    for (const cv::Rect& s : l.swatches) EXPECT_EQ(s & l.box, s);
  }
  EXPECT_DOUBLE_EQ(overlay_layout({320, 240}, lines).font_scale, 0.35);
}

// GIVEN a scene and its detection WHEN the overlay is drawn at 320x240 and 640x480
// THEN the legend box is darker than the frame, each number line has white text at its place,
//      the colour key swatches have their colours, the steering target and the ROI are drawn,
//      and the frame far from all drawings is untouched.
TEST(OverlayDrawing, GivenADetectedPath_ThenLegendNumbersKeyAndTargetAreDrawnWhereTheLayoutSays) {
  for (const cv::Size size : {cv::Size(320, 240), cv::Size(640, 480)}) {
    SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height));
    const auto scene = test::make_scene(size, 40);
    PathDetector detector{PathFollowerConfig{}};
    const PathResult r = detector.process(scene.bgr);
    ASSERT_TRUE(r.found) << r.message;
    const OverlayNumbers n = overlay_numbers(r, 0.3, 0.8);
    cv::Mat out;
    ASSERT_TRUE(draw_overlay(scene.bgr, r, n, out));
    ASSERT_EQ(out.size(), size);
    ASSERT_EQ(out.type(), CV_8UC3);
    const auto lines = overlay_lines(r, n);
    const OverlayLayout l = overlay_layout(size, lines);
    // The box: every pixel changed, and darker on average (translucent dark box).
    EXPECT_GT(changed_pixels(scene.bgr, out, l.box), l.box.area() * 9 / 10);
    EXPECT_LT(cv::mean(out(l.box))[0], cv::mean(scene.bgr(l.box))[0]);
    EXPECT_EQ(white_pixels(scene.bgr, l.box), 0) << "the sky has no white: text is the only white";
    int baseline = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const cv::Size t = cv::getTextSize(lines[i], cv::FONT_HERSHEY_SIMPLEX, l.font_scale, l.thickness, &baseline);
      const cv::Rect text(l.text_origins[i].x, l.text_origins[i].y - t.height, t.width, t.height);
      EXPECT_GT(white_pixels(out, text), t.width / 2) << "line " << i << " '" << lines[i] << "'";
    }
    const cv::Vec3b colours[] = {{255, 128, 0}, {0, 255, 0}, {0, 255, 255}, {255, 0, 255}};
    for (std::size_t i = 0; i < kOverlayLegend.size(); ++i) {
      const cv::Rect& s = l.swatches[i];
      EXPECT_EQ(out.at<cv::Vec3b>(s.y + s.height / 2, s.x + s.width / 2), colours[i]) << kOverlayLegend[i];
    }
    // The ROI border in green, the steering target (mean middle point) in magenta.
    EXPECT_EQ(out.at<cv::Vec3b>(r.roi.y + r.roi.height - 1, r.roi.x + r.roi.width / 2), cv::Vec3b(0, 255, 0));
    cv::Point2f mean(0.0F, 0.0F);
    for (const auto& p : r.middle_points) mean += p;
    const cv::Point target(mean * (1.0F / static_cast<float>(r.middle_points.size())));
    EXPECT_EQ(out.at<cv::Vec3b>(target), cv::Vec3b(255, 0, 255));
    // The path region is tinted: its pixels changed; the grass at the top right did not.
    const cv::Rect grass(size.width - size.width / 8, scene.horizon_row + size.height / 20, size.width / 10, size.height / 20);
    EXPECT_EQ(changed_pixels(scene.bgr, out, grass), 0);
    cv::Mat tinted;
    cv::absdiff(out, scene.bgr, tinted);
    EXPECT_GT(cv::mean(tinted, r.path_mask)[0], 20.0) << "blue channel of the path raised by the tint";
  }
}

TEST(OverlayDrawing, GivenAnOutputOverAMessageBuffer_ThenItIsDrawnInPlaceWithoutReallocation) {
  const auto scene = test::make_scene({320, 240});
  PathDetector detector{PathFollowerConfig{}};
  const PathResult r = detector.process(scene.bgr);
  std::vector<std::uint8_t> buffer(320 * 240 * 3, 0);
  cv::Mat out(240, 320, CV_8UC3, buffer.data());
  ASSERT_TRUE(draw_overlay(scene.bgr, r, overlay_numbers(r, 0.3, 0.8), out));
  EXPECT_EQ(out.data, buffer.data());
  EXPECT_GT(cv::countNonZero(cv::Mat(240, 320 * 3, CV_8UC1, buffer.data())), 320 * 240) << "drawn into the buffer";
}

TEST(OverlayDrawing, GivenAGreyFrame_ThenDrawnInColour_AndEmptyOrFloatFramesAreRefused) {
  const auto scene = test::make_scene({320, 240});
  cv::Mat grey;
  cv::cvtColor(scene.bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Mat out;
  EXPECT_TRUE(draw_overlay(grey, PathResult{}, OverlayNumbers{}, out));
  EXPECT_EQ(out.type(), CV_8UC3);
  cv::Mat untouched;
  EXPECT_FALSE(draw_overlay(cv::Mat(), PathResult{}, OverlayNumbers{}, untouched));
  EXPECT_FALSE(draw_overlay(cv::Mat(10, 10, CV_32FC1), PathResult{}, OverlayNumbers{}, untouched));
  EXPECT_TRUE(untouched.empty());
}

}  // namespace
}  // namespace exabot::path_follower
