#include "exabot/landmark_navigator/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace exabot::landmark_navigator {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Darkens `r` of `img` to 35 %: the box behind the text, so white text reads on any scene.
void darken(cv::Mat& img, cv::Rect r) {
  r &= cv::Rect(0, 0, img.cols, img.rows);
  if (r.empty()) return;
  cv::Mat box = img(r);
  box.convertTo(box, -1, 0.35, 0.0);
}

double font_scale_for(int rows) { return std::clamp(0.35 * rows / 240.0, 0.35, 2.0); }

}  // namespace

OverlayNumbers overlay_numbers(const teach_replay::ReplayResult& result, const std::string& state, int segment,
                               int segment_count, double distance_m, double segment_length_m, double omega_radps,
                               float confidence, double frame_ms) {
  OverlayNumbers n;
  n.state = state;
  n.segment = segment;
  n.segment_count = segment_count;
  n.distance_m = distance_m;
  n.segment_length_m = segment_length_m;
  n.omega_radps = omega_radps;
  n.confidence = confidence;
  n.mode_valid = result.mode.valid;
  n.mode_px = result.mode.mode_px;
  n.matched = result.matched_landmarks;
  n.processed = result.processed_landmarks;
  n.active = result.active_landmarks;
  n.cut_short = result.cut_short;
  n.frame_ms = frame_ms;
  return n;
}

std::vector<std::string> overlay_lines(const OverlayNumbers& n) {
  char text[96];
  std::vector<std::string> lines;
  lines.reserve(6);
  if (n.mode_valid) {
    std::snprintf(text, sizeof text, "mode %+.1f px", static_cast<double>(n.mode_px));
  } else {
    std::snprintf(text, sizeof text, "mode none");
  }
  lines.emplace_back(text);
  std::snprintf(text, sizeof text, "matches %d/%d of %d%s", n.matched, n.processed, n.active, n.cut_short ? " CUT" : "");
  lines.emplace_back(text);
  std::snprintf(text, sizeof text, "conf %.2f", static_cast<double>(n.confidence));
  lines.emplace_back(text);
  std::snprintf(text, sizeof text, "omega %+.2f rad/s", n.omega_radps);
  lines.emplace_back(text);
  std::snprintf(text, sizeof text, "seg %d/%d %.2f/%.2f m", n.segment + 1, n.segment_count, n.distance_m,
                n.segment_length_m);
  lines.emplace_back(text);
  std::snprintf(text, sizeof text, "frame %.1f ms", n.frame_ms);
  lines.emplace_back(text);
  return lines;
}

OverlayLayout overlay_layout(cv::Size frame, const std::vector<std::string>& lines) {
  OverlayLayout l;
  l.font_scale = font_scale_for(frame.height);
  l.thickness = l.font_scale >= 0.8 ? 2 : 1;
  int baseline = 0;
  const cv::Size digit = cv::getTextSize("0", kFont, l.font_scale, l.thickness, &baseline);
  l.line_height_px = static_cast<int>(std::lround(digit.height * 1.9));
  const int pad = std::max(2, l.line_height_px / 4);
  int width = 0;
  for (const auto& s : lines) width = std::max(width, cv::getTextSize(s, kFont, l.font_scale, l.thickness, &baseline).width);
  int y = pad + digit.height;
  for (std::size_t i = 0; i < lines.size(); ++i, y += l.line_height_px) l.text_origins.emplace_back(pad, y);
  // Legend: one line, a swatch of one digit height before each name.
  const int swatch = digit.height;
  int x = pad;
  for (const char* s : kOverlayLegend) {
    l.swatches.emplace_back(x, y - swatch, swatch, swatch);
    l.legend_origins.emplace_back(x + swatch + pad, y);
    x += swatch + pad + cv::getTextSize(s, kFont, l.font_scale, l.thickness, &baseline).width + 2 * pad;
  }
  width = std::max(width, x - 2 * pad);
  l.box = cv::Rect(0, 0, std::min(frame.width, width + 2 * pad), std::min(frame.height, y + pad + baseline));
  return l;
}

cv::Size overlay_size(cv::Size frame, int histogram_height_px) {
  return {std::max(frame.width, 1), frame.height + std::max(histogram_height_px, 40)};
}

bool draw_overlay(const cv::Mat& image, const std::vector<cv::KeyPoint>& keypoints,
                  const teach_replay::SegmentReplayer& replayer, const teach_replay::ReplayResult& result,
                  const OverlayNumbers& numbers, int histogram_height_px, cv::Mat& out) {
  if (image.empty() || (image.type() != CV_8UC1 && image.type() != CV_8UC3)) return false;
  const cv::Size size = overlay_size(image.size(), histogram_height_px);
  out.create(size, CV_8UC3);  // a no-op when `out` already has this size and type
  cv::Mat frame = out(cv::Rect(0, 0, image.cols, image.rows));
  if (image.type() == CV_8UC1) {
    cv::cvtColor(image, frame, cv::COLOR_GRAY2BGR);
  } else {
    image.copyTo(frame);
  }
  cv::Mat strip = out.rowRange(image.rows, size.height);
  strip.setTo(cv::Scalar(0, 0, 0));
  const int thick = std::max(1, static_cast<int>(std::lround(image.rows / 240.0)));
  const int radius = 2 * thick + 1;

  // Features (green rings), predicted landmarks (red dots), and a displacement line from each
  // matched landmark's prediction to its feature (yellow): its horizontal length is the vote.
  // Rings and dots without anti-aliasing: a thousand anti-aliased circles cost more than the
  // whole frame's matching at 320x240 (bench/bench_debug_image.cpp), and look the same.
  for (const cv::KeyPoint& k : keypoints) cv::circle(frame, k.pt, radius, kFeatureColour, 1, cv::LINE_8);
  for (const cv::Point2f& p : replayer.predictions()) cv::circle(frame, p, thick + 1, kLandmarkColour, cv::FILLED, cv::LINE_8);
  for (const teach_replay::Correspondence& c : replayer.correspondences()) {
    if (c.channel == 0 && c.feature < keypoints.size()) {
      cv::line(frame, c.predicted_px, keypoints[c.feature].pt, kMatchColour, thick, cv::LINE_AA);
    }
  }

  // Histogram strip: one bar per bin (peak bin yellow), zero displacement as a grey tick, the
  // mode as a magenta line with its value. Bins are centred on 0 (histogram.hpp), so the
  // strip's middle is zero and its ends are +-bins*width/2.
  const double fs = font_scale_for(image.rows);
  int baseline = 0;
  const int text_h = cv::getTextSize("0", kFont, fs, 1, &baseline).height;
  const int top_margin = text_h + 2 * std::max(2, text_h / 3);
  const auto& bins = replayer.histogram().bins();
  if (!bins.empty()) {
    const int bar_area = std::max(1, strip.rows - top_margin);
    const int max_votes = std::max(1, *std::max_element(bins.begin(), bins.end()));
    const double bar_w = static_cast<double>(strip.cols) / static_cast<double>(bins.size());
    for (std::size_t b = 0; b < bins.size(); ++b) {
      const int bar_h = bins[b] * bar_area / max_votes;
      if (bar_h <= 0) continue;
      const cv::Point tl(static_cast<int>(b * bar_w) + 1, strip.rows - bar_h);
      const cv::Point br(std::max(tl.x, static_cast<int>((b + 1) * bar_w) - 1), strip.rows - 1);
      const bool peak = static_cast<int>(b) == result.mode.peak_bin;
      cv::rectangle(strip, tl, br, peak ? kMatchColour : cv::Scalar(220, 220, 220), cv::FILLED);
    }
    cv::line(strip, {strip.cols / 2, top_margin - 2}, {strip.cols / 2, strip.rows - 1}, cv::Scalar(128, 128, 128), 1);
    if (result.mode.valid) {
      const double half_range = replayer.histogram().bin_width_px() * static_cast<double>(bins.size()) / 2.0;
      const int x = std::clamp(static_cast<int>((result.mode.mode_px + half_range) / (2.0 * half_range) * strip.cols), 0,
                               strip.cols - 1);
      cv::line(strip, {x, top_margin - 2}, {x, strip.rows - 1}, kModeColour, thick + 1);
      char label[32];
      std::snprintf(label, sizeof label, "mode %+.1f px", static_cast<double>(result.mode.mode_px));
      const int w = cv::getTextSize(label, kFont, fs, 1, &baseline).width;
      const int lx = std::clamp(x - w / 2, 0, std::max(0, strip.cols - w));
      cv::putText(strip, label, {lx, text_h + 2}, kFont, fs, kModeColour, 1, cv::LINE_AA);
    }
  }

  const std::vector<std::string> lines = overlay_lines(numbers);
  const OverlayLayout l = overlay_layout(image.size(), lines);
  darken(frame, l.box);
  const cv::Scalar white(255, 255, 255), red(80, 80, 255);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    // The mode line in red without a mode: the steering holds no correction then.
    const cv::Scalar& c = i == 0 && !numbers.mode_valid ? red : white;
    cv::putText(frame, lines[i], l.text_origins[i], kFont, l.font_scale, c, l.thickness, cv::LINE_AA);
  }
  const cv::Scalar colours[kOverlayLegend.size()] = {kFeatureColour, kLandmarkColour, kMatchColour};
  for (std::size_t i = 0; i < kOverlayLegend.size(); ++i) {
    cv::rectangle(frame, l.swatches[i], colours[i], cv::FILLED);
    cv::putText(frame, kOverlayLegend[i], l.legend_origins[i], kFont, l.font_scale, white, l.thickness, cv::LINE_AA);
  }
  return true;
}

}  // namespace exabot::landmark_navigator
