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

class FeatureExtractor {
 public:
  // detector / extractor names of exabot_features ("star", "brief"); max_features > 0.
  FeatureExtractor(const std::string& detector, const std::string& extractor, int max_features);
  ~FeatureExtractor();
  Features extract(const cv::Mat& image);  // BGR or gray
  std::string name() const;                // e.g. "star_brief32"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes text to path atomically (temp file, fsync, rename, fsync dir); throws
// std::runtime_error naming the file.
using exabot::write_file_atomically;  // exabot/executor/atomic_file.hpp

}  // namespace exabot::replay_eval
