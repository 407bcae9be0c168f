#pragma once
// Shared by exabot_replay_eval and exabot_bench_replay: frame lists, ground truth, parameter
// profiles and atomic file output. Features come from exabot_features' FramePipeline, voting
// from the teach_replay core (SegmentReplayer with several descriptor channels).

#include <filesystem>
#include <map>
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

// A parameter profile (params/profiles/<name>.yaml): a map keyed by component name
// (landmark_mapper, landmark_navigator), each a map of parameter name -> scalar, kept as text.
// Throws UsageError naming the file for a missing file, bad YAML or a non-scalar value.
using ProfileSection = std::map<std::string, std::string>;
std::map<std::string, ProfileSection> load_profile(const std::filesystem::path& file);

// Writes text to path atomically (temp file, fsync, rename, fsync dir); throws
// std::runtime_error naming the file.
using exabot::write_file_atomically;  // exabot/executor/atomic_file.hpp

}  // namespace exabot::replay_eval
