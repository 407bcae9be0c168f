#include "exabot/report/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "exabot/executor/atomic_file.hpp"

namespace exabot::report {

namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

// The page's only style: no fonts, scripts or images from elsewhere.
constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 0 auto; max-width: 1100px; padding: 0 16px 40px; color: #222; }
h1 { font-size: 22px; margin: 18px 0 2px; }
h2 { font-size: 18px; border-bottom: 1px solid #ccc; padding-bottom: 3px; margin-top: 28px; }
p.subtitle { color: #666; margin: 0 0 8px; font-size: 13px; }
nav a { margin-right: 12px; font-size: 13px; }
figure { margin: 10px 0; }
figure.plot svg { max-width: 100%; height: auto; border: 1px solid #eee; }
div.strip { display: flex; flex-wrap: wrap; gap: 10px; }
figure.frame { width: 350px; margin: 0; }
figure.frame img { width: 100%; border: 1px solid #ccc; }
figcaption { font-size: 12px; color: #444; }
table { border-collapse: collapse; font-size: 12px; margin: 8px 0; }
caption { text-align: left; font-weight: bold; padding: 4px 0; }
th, td { border: 1px solid #ddd; padding: 2px 6px; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
td { font-family: monospace; }
)";

std::string esc(const std::string& s) { return escape_xml(s); }

}  // namespace

std::string base64_encode(std::string_view bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string base64_decode(std::string_view text) {
  std::string out;
  unsigned v = 0;
  int bits = 0;
  std::size_t pad = 0;
  for (const char c : text) {
    if (c == '=') {
      ++pad;
      continue;
    }
    const char* at = std::char_traits<char>::find(kAlphabet, 64, c);
    if (at == nullptr || pad > 0) throw ReportError(std::string("base64: unexpected character '") + c + "'");
    v = (v << 6) | static_cast<unsigned>(at - kAlphabet);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((v >> bits) & 0xff);
    }
  }
  if (pad > 2) throw ReportError("base64: more than 2 padding characters");
  return out;
}

std::string data_uri(std::string_view mime, std::string_view bytes) {
  return "data:" + std::string(mime) + ";base64," + base64_encode(bytes);
}

std::string encode_jpeg(const cv::Mat& image, int quality) {
  if (image.empty()) throw ReportError("encode_jpeg: empty image");
  std::vector<std::uint8_t> buf;
  if (!cv::imencode(".jpg", image, buf, {cv::IMWRITE_JPEG_QUALITY, std::clamp(quality, 1, 100)})) {
    throw ReportError("encode_jpeg: OpenCV could not encode the image");
  }
  return std::string(buf.begin(), buf.end());
}

cv::Mat annotate_frame(const cv::Mat& image, const std::vector<std::string>& lines, const cv::Scalar& border_bgr,
                       int min_width_px) {
  cv::Mat bgr;
  if (image.channels() == 1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  } else {
    bgr = image.clone();
  }
  if (bgr.cols > 0 && bgr.cols < min_width_px) {
    const double f = static_cast<double>(min_width_px) / bgr.cols;
    cv::resize(bgr, bgr, cv::Size(), f, f, cv::INTER_LINEAR);
  }
  const double scale = 0.5;
  const int line_h = 18;
  const int band = line_h * static_cast<int>(lines.size()) + 6;
  cv::Mat out(bgr.rows + band, bgr.cols, CV_8UC3, cv::Scalar(30, 30, 30));
  bgr.copyTo(out(cv::Rect(0, band, bgr.cols, bgr.rows)));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    cv::putText(out, lines[i], cv::Point(6, line_h * static_cast<int>(i + 1)), cv::FONT_HERSHEY_SIMPLEX, scale,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  cv::rectangle(out, cv::Rect(0, 0, out.cols, out.rows), border_bgr, 3);
  return out;
}

std::vector<std::size_t> worst_indices(const std::vector<double>& score, std::size_t count, std::size_t min_separation) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < score.size(); ++i) {
    if (!std::isnan(score[i])) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
  std::vector<std::size_t> taken;
  for (const std::size_t i : order) {
    if (taken.size() >= count) break;
    const bool near = std::any_of(taken.begin(), taken.end(), [&](std::size_t t) {
      return (i > t ? i - t : t - i) < min_separation;
    });
    if (!near) taken.push_back(i);
  }
  return taken;
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string render_html(const Document& doc) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>" << esc(doc.title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  h << "<h1>" << esc(doc.title) << "</h1>\n";
  if (!doc.subtitle.empty()) h << "<p class=\"subtitle\">" << esc(doc.subtitle) << "</p>\n";
  h << "<nav>";
  for (const auto& s : doc.sections) h << "<a href=\"#" << esc(s.id) << "\">" << esc(s.title) << "</a>";
  h << "</nav>\n";
  for (const auto& s : doc.sections) {
    h << "<section id=\"" << esc(s.id) << "\">\n<h2>" << esc(s.title) << "</h2>\n";
    for (const auto& p : s.paragraphs) h << "<p>" << esc(p) << "</p>\n";
    for (const auto& plot : s.plots) h << "<figure class=\"plot\">\n" << svg_plot(plot) << "</figure>\n";
    for (const auto& t : s.tables) {
      h << "<table>\n";
      if (!t.caption.empty()) h << "<caption>" << esc(t.caption) << "</caption>\n";
      h << "<thead><tr>";
      for (const auto& c : t.header) h << "<th>" << esc(c) << "</th>";
      h << "</tr></thead>\n<tbody>\n";
      for (const auto& row : t.rows) {
        if (row.size() != t.header.size()) {
          throw ReportError("report table '" + t.caption + "': a row of " + std::to_string(row.size()) + " cells for " +
                            std::to_string(t.header.size()) + " columns");
        }
        h << "<tr>";
        for (const auto& c : row) h << "<td>" << esc(c) << "</td>";
        h << "</tr>\n";
      }
      h << "</tbody>\n</table>\n";
    }
    if (!s.frames.empty()) {
      h << "<div class=\"strip\">\n";
      for (const auto& f : s.frames) {
        h << "<figure class=\"frame\"><img alt=\"" << esc(f.caption) << "\" src=\"" << data_uri("image/jpeg", f.jpeg)
          << "\"><figcaption>" << esc(f.caption) << "</figcaption></figure>\n";
      }
      h << "</div>\n";
    }
    h << "</section>\n";
  }
  h << "</body>\n</html>\n";
  return h.str();
}

std::filesystem::path write_report(const std::filesystem::path& dir, const Document& doc) {
  const std::filesystem::path file = dir / "report.html";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ReportError("cannot create '" + dir.string() + "': " + ec.message());
  try {
    write_file_atomically(file, render_html(doc));
  } catch (const FileWriteError& e) {
    throw ReportError(e.what());
  }
  return file;
}

}  // namespace exabot::report
