// Shared by exabot_path_eval and exabot_bench_path: config overrides from the command line
// (the core's parameter table),
// image listing, atomic file writes.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "exabot/cli/errors.hpp"
#include "exabot/path_follower/config.hpp"
#include "exabot/executor/atomic_file.hpp"

namespace exabot::path_follower::tools {

// The tools' one usage error (exit status 2): exabot/cli/errors.hpp.
using UsageError = exabot::cli::UsageError;

// Applies "KEY=VALUE" through path_follower_table().set_assignment: KEY is the component
// parameter key (e.g. "model.coverage_fraction=0.2", "model.classify_min_variance=400,300,300",
// "segmentation.method=quickshift"), so a value tuned here deploys with the same key in a
// composition. Throws UsageError "--set KEY: reason" when the key is unknown, the value does not
// parse or is out of range (cross-field rules: PathFollowerConfig::validate() afterwards).
void apply_override(PathFollowerConfig& config, const std::string& assignment);
// `--describe`: one line per parameter of path_follower_table() with the value in `config`,
// default, range, unit and description (exabot::config::describe_text).
std::string describe_parameters(const PathFollowerConfig& config);
// The keys apply_override understands, one per line (for --help).
std::string override_keys();

// Image files (png, jpg, jpeg, bmp, ppm) of `dir`, sorted by name; throws UsageError if `dir`
// is not a readable directory or holds none.
std::vector<std::filesystem::path> list_images(const std::filesystem::path& dir);

// Writes `text` to `path` through a temporary file, fsync and rename. Throws std::runtime_error.
using exabot::write_file_atomically;  // exabot/executor/atomic_file.hpp

}  // namespace exabot::path_follower::tools
