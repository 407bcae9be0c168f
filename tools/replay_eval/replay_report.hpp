#pragma once
// exabot_replay_eval --report DIR: the evaluation as one self-contained HTML page (exabot_report,
// tools/report): the true and estimated image offset along the route, the error per frame, the
// confidence per frame, the Fig. 5.2 overlays of the worst frames (JPEG data URIs) and every
// parameter of the profile as run.

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "exabot/cli/json.hpp"
#include "exabot/config/param_value.hpp"
#include "replay_common.hpp"

namespace exabot::replay_eval {

// One replayed frame as the report needs it (error NaN: no mode).
struct FrameRecord {
  std::string frame;
  double distance_m = 0, truth_dx_px = 0, estimated_dx_px = 0, error_px = 0, confidence = 0;
  std::string status;
};

// Keeps the overlays of the worst frames while the replay runs, so that only a few are encoded:
// offer() takes a frame's score (|error|, +inf for no mode) and, only when it is among the worst
// so far, calls make_overlay() for the image.
class WorstFrames {
 public:
  explicit WorstFrames(std::size_t keep = 12) : keep_(keep) {}
  template <class MakeOverlay>
  void offer(std::size_t index, double score, MakeOverlay&& make_overlay) {
    if (std::isnan(score) || !wanted(score)) return;
    add(index, score, make_overlay());
  }
  struct Entry {
    std::size_t index;
    double score;
    std::string jpeg;
  };
  // At most `count`, worst first, at least `min_separation` frames apart.
  std::vector<Entry> chosen(std::size_t count, std::size_t min_separation) const;

 private:
  bool wanted(double score) const;
  void add(std::size_t index, double score, const cv::Mat& overlay);
  std::size_t keep_;
  std::vector<Entry> entries_;
};

struct ReplayReportInput {
  std::string command_line;
  const Settings* settings = nullptr;
  const cli::OrderedJson* json = nullptr;  // the tool's result (without per_frame)
  std::vector<FrameRecord> frames;
  const WorstFrames* worst = nullptr;
  double tolerance_px = 35;
};

// The parameters of `s` by component: landmark_navigator (feature input and navigator) and
// landmark_mapper (teach), each with value, default, unit and description.
std::vector<std::pair<std::string, std::vector<ParamDeclaration>>> settings_declarations(const Settings& s);

// Writes DIR/report.html; returns the file. Throws report::ReportError naming it.
std::filesystem::path write_replay_report(const std::filesystem::path& dir, const ReplayReportInput& in);

}  // namespace exabot::replay_eval
