// The Fig. 4.5 overlay (overlay.hpp). Plain OpenCV drawing, kept apart from the algorithm sources.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "exabot/path_follower/overlay.hpp"

namespace exabot::path_follower {

namespace {

std::string format(const char* fmt, double a) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, a);
  return text;
}

// Darkens `r` of `img` to 35 %: the box behind the text, so white text reads on any scene.
void darken(cv::Mat& img, cv::Rect r) {
  r &= cv::Rect(0, 0, img.cols, img.rows);
  if (r.empty()) return;
  cv::Mat box = img(r);
  box.convertTo(box, -1, 0.35, 0.0);
}

// Blends kPathTint 30 % over the pixels of `mask` (in place, no allocation).
void tint(cv::Mat& img, const cv::Mat& mask) {
  const int tb = static_cast<int>(kPathTint[0]), tg = static_cast<int>(kPathTint[1]),
            tr = static_cast<int>(kPathTint[2]);
  for (int y = 0; y < img.rows; ++y) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    cv::Vec3b* p = img.ptr<cv::Vec3b>(y);
    for (int x = 0; x < img.cols; ++x) {
      if (m[x] == 0) continue;
      p[x][0] = static_cast<std::uint8_t>((7 * p[x][0] + 3 * tb) / 10);
      p[x][1] = static_cast<std::uint8_t>((7 * p[x][1] + 3 * tg) / 10);
      p[x][2] = static_cast<std::uint8_t>((7 * p[x][2] + 3 * tr) / 10);
    }
  }
}

}  // namespace

OverlayNumbers overlay_numbers(const PathResult& result, double max_linear_m_s, double max_angular_rad_s) {
  OverlayNumbers n;
  n.robot_units = true;
  n.linear_mps = result.found ? result.linear * max_linear_m_s : 0.0;
  n.angular_radps = result.found ? result.angular * max_angular_rad_s : 0.0;
  n.frame_ms = result.total_ms;
  return n;
}

std::vector<std::string> overlay_lines(const PathResult& result, const OverlayNumbers& numbers) {
  std::vector<std::string> lines;
  lines.reserve(4);
  lines.push_back(std::string(to_string(result.status)) + (result.seeded ? " seed" : "") +
                  format("  conf %.2f", result.confidence));
  lines.push_back(format(numbers.robot_units ? "steer %+.2f rad/s" : "steer %+.2f norm", numbers.angular_radps));
  lines.push_back(format(numbers.robot_units ? "speed %.2f m/s" : "speed %.2f norm", numbers.linear_mps));
  lines.push_back(format("frame %.1f ms", numbers.frame_ms));
  return lines;
}

OverlayLayout overlay_layout(cv::Size image, const std::vector<std::string>& lines) {
  OverlayLayout l;
  l.font_scale = std::clamp(0.35 * image.height / 240.0, 0.35, 2.0);
  l.thickness = l.font_scale >= 0.8 ? 2 : 1;
  int baseline = 0;
  const cv::Size digit = cv::getTextSize("0", cv::FONT_HERSHEY_SIMPLEX, l.font_scale, l.thickness, &baseline);
  l.line_height_px = static_cast<int>(std::lround(digit.height * 1.9));
  const int pad = std::max(2, l.line_height_px / 4);
  int width = 0;
  for (const auto& s : lines) {
    width = std::max(width, cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, l.font_scale, l.thickness, &baseline).width);
  }
  // Legend: two entries per line, a swatch of one digit height before each name.
  const int swatch = digit.height;
  int name_w = 0;
  for (const char* s : kOverlayLegend) {
    name_w = std::max(name_w, cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, l.font_scale, l.thickness, &baseline).width);
  }
  const int entry_w = swatch + pad + name_w + 2 * pad;
  width = std::max(width, 2 * entry_w);
  const int legend_lines = static_cast<int>((kOverlayLegend.size() + 1) / 2);
  int y = pad + digit.height;
  for (std::size_t i = 0; i < lines.size(); ++i, y += l.line_height_px) l.text_origins.emplace_back(pad, y);
  for (std::size_t i = 0; i < kOverlayLegend.size(); ++i) {
    const int col = static_cast<int>(i % 2), row = static_cast<int>(i / 2);
    const int x = pad + col * entry_w, base = y + row * l.line_height_px;
    l.swatches.emplace_back(x, base - swatch, swatch, swatch);
    l.legend_origins.emplace_back(x + swatch + pad, base);
  }
  const int height = y + (legend_lines - 1) * l.line_height_px + pad + baseline;
  l.box = cv::Rect(0, 0, std::min(image.width, width + 2 * pad), std::min(image.height, height));
  return l;
}

bool draw_overlay(const cv::Mat& bgr, const PathResult& result, const OverlayNumbers& numbers, cv::Mat& out) {
  if (bgr.empty() || (bgr.type() != CV_8UC3 && bgr.type() != CV_8UC1)) return false;
  out.create(bgr.size(), CV_8UC3);  // a no-op when `out` already has this size and type
  if (bgr.type() == CV_8UC3) {
    bgr.copyTo(out);
  } else {
    cv::cvtColor(bgr, out, cv::COLOR_GRAY2BGR);
  }
  const int thick = std::max(1, static_cast<int>(std::lround(out.rows / 240.0)));
  if (!result.path_mask.empty() && result.path_mask.size() == out.size() && result.path_mask.type() == CV_8UC1) {
    tint(out, result.path_mask);
  }
  if (result.status != PathStatus::kBadInput) {
    cv::line(out, {0, result.horizon_row}, {out.cols - 1, result.horizon_row}, kMiddleColour, 1);
  }
  if (!result.contour.empty()) {
    cv::polylines(out, result.contour, true, kPathTint, thick, cv::LINE_AA);
  }
  // The middle line (thesis 4.8) and the steering target: the mean middle point, whose offset
  // from the image centre is what the control law turns by (control_law, alpha * mean offset).
  if (!result.middle_points.empty()) {
    cv::Point2f sum(0.0F, 0.0F);
    cv::Point prev = result.middle_points.front();
    for (const cv::Point2f& p : result.middle_points) {
      cv::line(out, prev, p, kMiddleColour, thick, cv::LINE_AA);
      prev = p;
      sum += p;
    }
    const cv::Point target(sum * (1.0F / static_cast<float>(result.middle_points.size())));
    const cv::Point foot(out.cols / 2, out.rows - 1);
    cv::line(out, {out.cols / 2, result.horizon_row}, foot, cv::Scalar(255, 255, 255), 1);  // image centre
    cv::arrowedLine(out, foot, target, kTargetColour, thick + 1, cv::LINE_AA, 0, 0.15);
    cv::circle(out, target, 2 * thick + 1, kTargetColour, cv::FILLED, cv::LINE_AA);
  }
  if (result.roi.area() > 0) cv::rectangle(out, result.roi, kRoiColour, thick);

  const std::vector<std::string> lines = overlay_lines(result, numbers);
  const OverlayLayout l = overlay_layout(out.size(), lines);
  darken(out, l.box);
  const cv::Scalar white(255, 255, 255), red(80, 80, 255);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    // The status line in red when no path was found: the robot is stopping.
    const cv::Scalar& c = i == 0 && !result.found ? red : white;
    cv::putText(out, lines[i], l.text_origins[i], cv::FONT_HERSHEY_SIMPLEX, l.font_scale, c, l.thickness, cv::LINE_AA);
  }
  const cv::Scalar colours[kOverlayLegend.size()] = {kPathTint, kRoiColour, kMiddleColour, kTargetColour};
  for (std::size_t i = 0; i < kOverlayLegend.size(); ++i) {
    cv::rectangle(out, l.swatches[i], colours[i], cv::FILLED);
    cv::putText(out, kOverlayLegend[i], l.legend_origins[i], cv::FONT_HERSHEY_SIMPLEX, l.font_scale, white,
                l.thickness, cv::LINE_AA);
  }
  return true;
}

cv::Mat draw_debug(const cv::Mat& bgr, const PathResult& result) {
  OverlayNumbers n;
  n.robot_units = false;
  n.linear_mps = result.linear;
  n.angular_radps = result.angular;
  n.frame_ms = result.total_ms;
  cv::Mat out;
  draw_overlay(bgr, result, n, out);
  return out;
}

}  // namespace exabot::path_follower
