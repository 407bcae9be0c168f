// Shared by exabot_path_eval and exabot_bench_path: config overrides from the command line,
// image listing, atomic file writes.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "exabot/path_follower/config.hpp"
#include "exabot/executor/atomic_file.hpp"

namespace exabot::path_follower::tools {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Applies "section.field=value" (e.g. "model.coverage_fraction=0.2",
// "model.classify_min_variance=400,300,300", "segmentation.method=graph|quickshift|opencv").
// Throws UsageError naming the key when unknown or unparsable.
void apply_override(PathFollowerConfig& config, const std::string& assignment);
// The list of keys apply_override understands (for --help).
std::string override_keys();

// Image files (png, jpg, jpeg, bmp, ppm) of `dir`, sorted by name; throws UsageError if `dir`
// is not a readable directory or holds none.
std::vector<std::filesystem::path> list_images(const std::filesystem::path& dir);

// Writes `text` to `path` through a temporary file, fsync and rename. Throws std::runtime_error.
using exabot::write_file_atomically;  // exabot/executor/atomic_file.hpp

}  // namespace exabot::path_follower::tools
