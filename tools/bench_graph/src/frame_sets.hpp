#pragma once
// The camera frames exabot_bench_graph plays, written as BMP files (lossless, cheap to decode)
// into a folder that image_source loops over. Each set is made so that consecutive frames
// command different wheel packets, which is what lets a datagram be matched to its frame
// (README.md, "Method").
#include <filesystem>
#include <string>

#include "exabot/landmark_shell/frame_input_config.hpp"
#include "exabot/path_follower/config.hpp"
#include "exabot/robot_io/drive_config.hpp"

namespace exabot::bench_graph {

struct FrameSet {
  int count = 0;            // files written
  int width = 0, height = 0;
  std::string description;  // one line for the report
};

// Path following: real frames of `images` (camvid_val), resized to width x height, each
// followed by its mirror image (the path bends the other way: the turn changes sign). A pair
// is kept when the core PathDetector (this `config`, the shell's speeds) finds the path in both
// and their packets differ from each other and from the three frames before; at most
// `max_pairs` pairs. Throws std::runtime_error when fewer than 2 pairs qualify.
FrameSet make_path_frames(const std::filesystem::path& images, const path_follower::PathFollowerConfig& config,
                          double max_linear_m_s, double max_angular_rad_s, const robot_io::DriveConfig& drive,
                          int width, int height, int max_pairs, const std::filesystem::path& out_dir);

// Landmark navigation: teaches one segment (azimuth 0, `teach_frames` frames 0.2 m apart) from
// the first frames of `images` (season_00), each cropped by `margin_px` on both sides, with the
// navigator's feature settings `input`, and saves the map to `map_dir`. The frames to play are
// frame 0 (where the robot stands: odometer 0) cropped at offsets margin + shift for the
// shifts +30, -10, +10, -30 px: the scene appears shifted by those amounts, so the mode and
// omega = c x mode follow a four-step cycle of distinct commands.
FrameSet make_landmark_frames(const std::filesystem::path& images, const landmark_shell::FrameInputConfig& input,
                              int teach_frames, int margin_px, const std::filesystem::path& map_dir,
                              const std::filesystem::path& out_dir);

}  // namespace exabot::bench_graph
