#pragma once
// Shared by exabot_replay_eval and exabot_bench_replay: frame lists, ground truth, parameter
// profiles and atomic file output. Features come from exabot_features' FramePipeline, voting
// from the teach_replay core (SegmentReplayer with several descriptor channels).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include "exabot/cli/errors.hpp"
#include "exabot/executor/atomic_file.hpp"
#include "exabot/features/frame_pipeline.hpp"
#include "exabot/landmark_shell/frame_input_config.hpp"
#include "exabot/teach_replay/config.hpp"

namespace exabot::replay_eval {

// The tools' one usage error (exit status 2): exabot/cli/errors.hpp.
using UsageError = exabot::cli::UsageError;

// Sorted *.jpg / *.png files of a folder; throws UsageError naming the folder if none.
std::vector<std::filesystem::path> list_frames(const std::filesystem::path& dir);

// "dx dy" per line; throws UsageError naming the file and line.
std::vector<cv::Point2f> read_displacements(const std::filesystem::path& file);

// A parameter profile (params/profiles/<name>.yaml): a map keyed by component name
// (landmark_mapper, landmark_navigator), each a map of parameter name -> scalar, kept as text.
// Throws UsageError naming the file for a missing file, bad YAML or a non-scalar value.
using ProfileSection = std::map<std::string, std::string>;
std::map<std::string, ProfileSection> load_profile(const std::filesystem::path& file);

// The file of `--profile NAME`: NAME itself when it ends in .yaml, else
// <source>/params/profiles/NAME.yaml.
std::filesystem::path profile_file(const std::string& name);

// What one evaluation runs, in the components' own configurations: the feature input (the same
// for teach and replay: a map is replayed with the features it was taught with), the
// landmark_mapper's teach configuration and the landmark_navigator's (its replay part is what
// the tools use; the steering fields are validated, not used).
struct Settings {
  landmark_shell::FrameInputConfig input;
  teach_replay::TeachConfig teach;
  teach_replay::NavigatorConfig navigator;
  std::string grief_pairs_file;  // --grief-pairs; empty = the shipped set (not a component parameter)
};

// Sets one landmark_navigator parameter by its component key (VALUE as text) through the
// tables that own it: landmark_shell::frame_input_table() (detector, extractor, extractor2,
// max_features, clahe_clip, ...), then teach_replay::navigator_table() (ratio, histogram_bins, ...,
// the steering fields). Throws exabot::config::ConfigError(key, reason) for an unknown key or a
// bad value; cross-field rules are checked by validate_settings().
void set_navigator_parameter(Settings& s, const std::string& key, const std::string& value);
// The same for a landmark_mapper parameter: frame_input_table(), then teach_replay::teach_table().
void set_mapper_parameter(Settings& s, const std::string& key, const std::string& value);

// The settings of a profile file: every key of landmark_navigator through
// set_navigator_parameter, every key of landmark_mapper through set_mapper_parameter (on a copy:
// its feature input must equal the navigator's). Throws UsageError naming the file and the key
// ("profile 'F': landmark_navigator.KEY: reason") for an unknown key, a bad value, a missing
// section or feature inputs that differ.
Settings load_settings(const std::filesystem::path& file);

// `--set KEY=VALUE` (after the profile, in order): set_navigator_parameter, a problem thrown as
// UsageError "--set KEY: reason".
void apply_assignments(Settings& s, const std::vector<std::string>& assignments);

// Every rule of the cores over the settings; throws UsageError ("KEY: reason").
void validate_settings(const Settings& s);

// The features::FramePipeline configuration of the settings (input + grief_pairs_file).
features::FramePipelineConfig pipeline_config(const Settings& s);

// `--describe`: the landmark_navigator parameters (feature input + navigator) and the
// landmark_mapper's teach parameters with their values in `s` (exabot::config::describe_text).
std::string describe_settings(const Settings& s);

// Writes text to path atomically (temp file, fsync, rename, fsync dir); throws
// std::runtime_error naming the file.
using exabot::write_file_atomically;  // exabot/executor/atomic_file.hpp

}  // namespace exabot::replay_eval
