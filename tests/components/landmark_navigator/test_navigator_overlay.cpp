// The navigator's debug overlay (overlay.hpp, thesis Fig. 5.2 with legend and numbers): the
// numbers as text (pure), where they go, and that the drawing puts the legend box, the text,
// the colour key and the mode marker there, on 320x240 and 640x480 frames.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "exabot/landmark_navigator/overlay.hpp"

namespace exabot::landmark_navigator {
namespace {

teach_replay::ReplayResult result_with_mode(float mode_px) {
  teach_replay::ReplayResult r;
  r.status = teach_replay::ReplayStatus::kOk;
  r.mode.valid = true;
  r.mode.mode_px = mode_px;
  r.active_landmarks = 95;
  r.processed_landmarks = 80;
  r.matched_landmarks = 41;
  return r;
}

OverlayNumbers numbers_of(const teach_replay::ReplayResult& r) {
  return overlay_numbers(r, "following", 1, 5, 1.2, 3.0, 0.0246, 0.6234F, 23.44);
}

// A textured grey frame without white (the text is the only white).
cv::Mat frame_of(cv::Size size) {
  cv::Mat f(size, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(f, cv::RNG::UNIFORM, 60, 160);
  return f;
}

int white_pixels(const cv::Mat& img, cv::Rect r) {
  cv::Mat mask;
  cv::inRange(img(r), cv::Scalar(200, 200, 200), cv::Scalar(255, 255, 255), mask);
  return cv::countNonZero(mask);
}

TEST(NavigatorOverlayText, GivenAFollowedFrame_ThenTheLinesCarryModeMatchesConfidenceOmegaAndSegment) {
  const auto lines = overlay_lines(numbers_of(result_with_mode(12.34F)));
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[0], "mode +12.3 px");
  EXPECT_EQ(lines[1], "matches 41/80 of 95");
  EXPECT_EQ(lines[2], "conf 0.62");
  EXPECT_EQ(lines[3], "omega +0.02 rad/s");
  EXPECT_EQ(lines[4], "seg 2/5 1.20/3.00 m");
  EXPECT_EQ(lines[5], "frame 23.4 ms");
}

TEST(NavigatorOverlayText, GivenNoModeAndACutShortFrame_ThenSaidSo) {
  auto r = result_with_mode(0.0F);
  r.mode.valid = false;
  r.cut_short = true;
  const auto lines = overlay_lines(numbers_of(r));
  EXPECT_EQ(lines[0], "mode none");
  EXPECT_EQ(lines[1], "matches 41/80 of 95 CUT");
}

TEST(NavigatorOverlayLayout, GivenSmallAndLargeFrames_ThenTheBoxFitsACornerAndTheFontGrowsWithTheFrame) {
  const auto lines = overlay_lines(numbers_of(result_with_mode(-8.0F)));
  double previous = 0.0;
  for (const cv::Size size : {cv::Size(320, 240), cv::Size(640, 480), cv::Size(1024, 768)}) {
    SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height));
    const OverlayLayout l = overlay_layout(size, lines);
    EXPECT_GT(l.font_scale, previous);
    previous = l.font_scale;
    EXPECT_LE(l.box.width, size.width * 6 / 10);
    EXPECT_LT(l.box.height, size.height * 6 / 10);
    ASSERT_EQ(l.text_origins.size(), lines.size());
    int baseline = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const cv::Size t = cv::getTextSize(lines[i], cv::FONT_HERSHEY_SIMPLEX, l.font_scale, l.thickness, &baseline);
      const cv::Rect text(l.text_origins[i].x, l.text_origins[i].y - t.height, t.width, t.height + baseline);
      EXPECT_EQ(text & l.box, text) << "'" << lines[i] << "' inside the box";
    }
    for (const cv::Rect& s : l.swatches) EXPECT_EQ(s & l.box, s);
  }
}

// GIVEN a frame, features, no taught segment (so no predictions and an empty histogram) and a
//       result with mode -20 px
// WHEN drawn THEN the overlay is the frame over a strip of the asked height; the legend box is
//      darker, each number line has white text at its place, the swatches have the key colours,
//      the features are drawn, and the mode line sits at -20 px of the strip's scale.
TEST(NavigatorOverlayDrawing, GivenAResult_ThenBoxNumbersKeyFeaturesAndModeAreDrawnWhereTheLayoutSays) {
  for (const cv::Size size : {cv::Size(320, 240), cv::Size(640, 480)}) {
    SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height));
    const cv::Mat frame = frame_of(size);
    teach_replay::SegmentReplayer replayer;
    const std::vector<cv::KeyPoint> kps{cv::KeyPoint(size.width * 0.75F, size.height * 0.75F, 7.0F)};
    const auto r = result_with_mode(-20.0F);
    const OverlayNumbers n = numbers_of(r);
    cv::Mat out;
    ASSERT_TRUE(draw_overlay(frame, kps, replayer, r, n, 60, out));
    ASSERT_EQ(out.size(), cv::Size(size.width, size.height + 60));
    const cv::Mat top = out.rowRange(0, size.height);
    const auto lines = overlay_lines(n);
    const OverlayLayout l = overlay_layout(size, lines);
    EXPECT_LT(cv::mean(top(l.box))[0] + 30.0, cv::mean(frame(l.box))[0]) << "dark translucent box";
    int baseline = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const cv::Size t = cv::getTextSize(lines[i], cv::FONT_HERSHEY_SIMPLEX, l.font_scale, l.thickness, &baseline);
      EXPECT_GT(white_pixels(top, {l.text_origins[i].x, l.text_origins[i].y - t.height, t.width, t.height}), t.width / 2)
          << "'" << lines[i] << "'";
    }
    const cv::Vec3b key[] = {{0, 255, 0}, {0, 0, 255}, {0, 255, 255}};
    for (std::size_t i = 0; i < kOverlayLegend.size(); ++i) {
      const cv::Rect& s = l.swatches[i];
      EXPECT_EQ(top.at<cv::Vec3b>(s.y + s.height / 2, s.x + s.width / 2), key[i]) << kOverlayLegend[i];
    }
    // The feature ring passes through (x + radius, y).
    const int thick = std::max(1, static_cast<int>(std::lround(size.height / 240.0)));
    cv::Mat ring;
    cv::inRange(top(cv::Rect(static_cast<int>(kps[0].pt.x) + thick, static_cast<int>(kps[0].pt.y) - 1, 3 * thick, 3)),
                cv::Scalar(0, 150, 0), cv::Scalar(120, 255, 120), ring);
    EXPECT_GT(cv::countNonZero(ring), 0) << "feature drawn";
    // The mode line: magenta at x = (mode + half range) / range * width, in the strip.
    const double half = replayer.histogram().bin_width_px() * replayer.histogram().bins().size() / 2.0;
    const int x = static_cast<int>((-20.0 + half) / (2.0 * half) * size.width);
    EXPECT_EQ(out.at<cv::Vec3b>(size.height + 55, x), cv::Vec3b(255, 0, 255));
    EXPECT_LT(x, size.width / 2) << "a negative mode is left of zero";
  }
}

TEST(NavigatorOverlayDrawing, GivenAnOutputOverAMessageBuffer_ThenItIsDrawnInPlace_AndBadFramesAreRefused) {
  const cv::Mat frame = frame_of({320, 240});
  teach_replay::SegmentReplayer replayer;
  const cv::Size size = overlay_size(frame.size(), 120);
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(size.area()) * 3, 0);
  cv::Mat out(size, CV_8UC3, buffer.data());
  ASSERT_TRUE(draw_overlay(frame, {}, replayer, teach_replay::ReplayResult{}, OverlayNumbers{}, 120, out));
  EXPECT_EQ(out.data, buffer.data());
  cv::Mat grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  cv::Mat from_grey;
  EXPECT_TRUE(draw_overlay(grey, {}, replayer, teach_replay::ReplayResult{}, OverlayNumbers{}, 10, from_grey));
  EXPECT_EQ(from_grey.size(), cv::Size(320, 240 + 40)) << "the strip is at least 40 rows";
  cv::Mat untouched;
  EXPECT_FALSE(draw_overlay(cv::Mat(), {}, replayer, teach_replay::ReplayResult{}, OverlayNumbers{}, 120, untouched));
  EXPECT_FALSE(draw_overlay(cv::Mat(8, 8, CV_32FC1), {}, replayer, teach_replay::ReplayResult{}, OverlayNumbers{}, 120, untouched));
  EXPECT_TRUE(untouched.empty());
}

}  // namespace
}  // namespace exabot::landmark_navigator
