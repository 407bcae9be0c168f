#pragma once
// Shared by exabot_replay_eval and exabot_bench_replay: frame lists, feature extraction
// (STAR + BRIEF-32 from exabot_features; OpenCV ORB only when that library is not built),
// and atomic file output.

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include "exabot/executor/atomic_file.hpp"
#include "exabot/teach_replay/replayer.hpp"

namespace exabot::replay_eval {

// A command-line or input problem; main() prints it and exits with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Sorted *.jpg / *.png files of a folder; throws UsageError naming the folder if none.
std::vector<std::filesystem::path> list_frames(const std::filesystem::path& dir);

// "dx dy" per line; throws UsageError naming the file and line.
std::vector<cv::Point2f> read_displacements(const std::filesystem::path& file);

struct Features {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  // CV_8U, 32 bytes per row
};

// Optional changes to the image and the detector before extraction (all off by default).
struct ExtractOptions {
  double clahe_clip = 0.0;       // > 0: CLAHE (OpenCV) with this clip limit before detection
  int clahe_tiles = 8;           // CLAHE grid: tiles x tiles
  double describe_blur_sigma = 0.0;  // > 0: Gaussian blur of the image the descriptor sees
  // STAR detector settings (exabot_features DetectorConfig); < 0 = that library's default.
  double star_response_threshold = -1.0;
  int star_max_size_px = -1;
  double star_line_threshold_projected = -1.0;
  double star_line_threshold_binarized = -1.0;
  std::string grief_pairs_file;  // non-empty: the pair set of extractor "grief" (exabot_features)
};

class FeatureExtractor {
 public:
  // detector / extractor names of exabot_features ("star", "brief"); max_features > 0.
  FeatureExtractor(const std::string& detector, const std::string& extractor, int max_features,
                   const ExtractOptions& options = {});
  ~FeatureExtractor();
  Features extract(const cv::Mat& image);  // BGR or gray
  std::string name() const;                // e.g. "star_brief32"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The mode of one frame over several feature channels (e.g. BRIEF and GRIEF, each with its own
// map and replayer, already run on this frame): with one replayer its own estimate; with more,
// scratch (configured like the replayers) is reset and gets every channel's correspondences with
// their weights and dy = p_y - u_y (frame[c] holds channel c's features of this frame).
teach_replay::ModeEstimate combined_mode(const std::vector<teach_replay::SegmentReplayer>& replayers,
                                         const std::vector<const Features*>& frame,
                                         teach_replay::DisplacementHistogram& scratch);

// Writes text to path atomically (temp file, fsync, rename, fsync dir); throws
// std::runtime_error naming the file.
using exabot::write_file_atomically;  // exabot/executor/atomic_file.hpp

}  // namespace exabot::replay_eval
