// A run report as one self-contained HTML page (exabot_experiment --report DIR, exabot_replay_eval
// --report DIR): inline CSS, the plots as inline SVG, the frames as JPEG data URIs; the page loads
// nothing else, so it opens from a file, a mail or a CI artefact. Middleware-free (OpenCV only
// for the JPEG encoding and the frame overlays).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "exabot/report/svg_plot.hpp"

namespace exabot::report {

// Thrown when a report cannot be made or written; names the file or the reason.
class ReportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A frame of the strip: JPEG bytes and a caption (what, when, how bad).
struct Frame {
  std::string caption;
  std::string jpeg;
};

struct Table {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // each as long as the header
};

// One part of the page. `id` is the element id of its <section> (the sections the tools write:
// summary, trajectories, errors, confidence, frames, parameters).
struct Section {
  std::string id, title;
  std::vector<std::string> paragraphs;  // plain text (escaped)
  std::vector<Plot> plots;
  std::vector<Table> tables;
  std::vector<Frame> frames;
};

struct Document {
  std::string title;     // <title> and the page heading
  std::string subtitle;  // one line under the heading (tool, command, date)
  std::vector<Section> sections;
};

// The page. Throws ReportError for a table row that does not fit its header.
std::string render_html(const Document& doc);

// Writes render_html(doc) to DIR/report.html (creating DIR) atomically; returns the file.
// Throws ReportError naming the file.
std::filesystem::path write_report(const std::filesystem::path& dir, const Document& doc);

// Base64 (RFC 4648, with padding) and back; decode throws ReportError for a bad character.
std::string base64_encode(std::string_view bytes);
std::string base64_decode(std::string_view text);
// "data:MIME;base64,..."
std::string data_uri(std::string_view mime, std::string_view bytes);

// JPEG bytes of a BGR or grey image (quality 1..100); throws ReportError for an empty image or
// a failed encoding.
std::string encode_jpeg(const cv::Mat& image, int quality = 85);

// The tools' own overlay of a frame: `lines` of text on a dark band at the top, the image
// scaled to at least `min_width_px` wide (small camera frames stay readable), and a border in
// `border_bgr`. Returns a new BGR image.
cv::Mat annotate_frame(const cv::Mat& image, const std::vector<std::string>& lines,
                       const cv::Scalar& border_bgr = cv::Scalar(0, 0, 220), int min_width_px = 480);

// The indices of the `count` highest scores (NaN never; +inf, e.g. a failed frame, is highest), each at
// least `min_separation` indices from the ones taken before, highest first: the worst moments of a
// run without picking five neighbouring frames of one bad stretch.
std::vector<std::size_t> worst_indices(const std::vector<double>& score, std::size_t count, std::size_t min_separation);

// A number as text with `digits` after the point ("-" for NaN).
std::string fixed(double v, int digits);

}  // namespace exabot::report
