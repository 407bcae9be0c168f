#include "frame_sets.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <deque>
#include <stdexcept>

#include "exabot/bench_graph/matching.hpp"
#include "exabot/features/frame_pipeline.hpp"
#include "exabot/image_source/frame_source.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/path_follower/path_detector.hpp"
#include "exabot/teach_replay/teacher.hpp"

namespace fs = std::filesystem;

namespace exabot::bench_graph {

namespace {

void write_frame(const fs::path& dir, int index, const cv::Mat& bgr) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d.bmp", index);
  const fs::path p = dir / name;
  if (!cv::imwrite(p.string(), bgr)) throw std::runtime_error("cannot write frame " + p.string());
}

cv::Mat read_image(const std::string& file) {
  cv::Mat img = cv::imread(file, cv::IMREAD_COLOR);
  if (img.empty()) throw std::runtime_error("cannot read image " + file);
  return img;
}

}  // namespace

FrameSet make_path_frames(const fs::path& images, const path_follower::PathFollowerConfig& config,
                          double max_linear_m_s, double max_angular_rad_s, const robot_io::DriveConfig& drive,
                          int width, int height, int max_pairs, const fs::path& out_dir) {
  path_follower::PathDetector detector(config);
  path_follower::PathResult r;
  const auto packet_of = [&](const cv::Mat& bgr, Packet& out) {
    detector.process(bgr, r);
    if (!r.found) return false;
    out = expected_packet(r.linear * max_linear_m_s, r.angular * max_angular_rad_s, drive);
    return true;
  };
  std::deque<Packet> recent;  // the packets of the last frames written
  const auto is_recent = [&](const Packet& p) { return std::find(recent.begin(), recent.end(), p) != recent.end(); };
  int pairs = 0, candidates = 0;
  FrameSet set;
  for (const std::string& file : image_source::list_images(images.string())) {
    if (pairs == max_pairs) break;
    ++candidates;
    cv::Mat frame, mirror;
    cv::resize(read_image(file), frame, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    cv::flip(frame, mirror, 1);
    Packet a{}, b{};
    if (!packet_of(frame, a) || !packet_of(mirror, b) || a == b || is_recent(a) || is_recent(b)) continue;
    write_frame(out_dir, set.count++, frame);
    write_frame(out_dir, set.count++, mirror);
    for (const Packet& p : {a, b}) {
      recent.push_back(p);
      if (recent.size() > 3) recent.pop_front();
    }
    ++pairs;
  }
  if (pairs < 2) {
    throw std::runtime_error("only " + std::to_string(pairs) + " of " + std::to_string(candidates) + " images in " +
                             images.string() + " give a path whose mirror image commands other wheel speeds");
  }
  set.width = width;
  set.height = height;
  set.description = std::to_string(set.count) + " frames: " + std::to_string(pairs) + " images of " + images.string() +
                    " (of " + std::to_string(candidates) + " tried) at " + std::to_string(width) + "x" +
                    std::to_string(height) + ", each followed by its mirror image";
  return set;
}

FrameSet make_landmark_frames(const fs::path& images, const landmark_shell::FrameInputConfig& input, int teach_frames,
                              int margin_px, const fs::path& map_dir, const fs::path& out_dir) {
  if (margin_px < 30) throw std::runtime_error("the crop margin must be at least the largest shift, 30 px");
  const std::vector<std::string> files = image_source::list_images(images.string());
  if (static_cast<int>(files.size()) < teach_frames) {
    throw std::runtime_error(images.string() + " has " + std::to_string(files.size()) + " images, " +
                             std::to_string(teach_frames) + " are taught");
  }
  const cv::Mat first = read_image(files[0]);
  const int width = first.cols - 2 * margin_px;
  if (width < 64) throw std::runtime_error(files[0] + " is too narrow for a " + std::to_string(margin_px) + " px margin");
  const auto crop = [&](const cv::Mat& img, int x) { return img(cv::Rect(x, 0, width, img.rows)).clone(); };

  // Teach: the mapper core, fed what the navigator's FrameInput extracts (same pipeline).
  features::FramePipeline pipeline(input.pipeline_config());
  std::vector<std::string> types;
  for (std::size_t c = 0; c < pipeline.channel_count(); ++c) types.push_back(pipeline.channel_name(c));
  teach_replay::Mapper mapper(teach_replay::TeachConfig{}, types);
  constexpr double kStepM = 0.2;
  mapper.command(teach_replay::TeachCommand::kStartSegment, 0.0, 0.0);
  for (int k = 0; k < teach_frames; ++k) {
    const cv::Mat img = k == 0 ? first : read_image(files[static_cast<std::size_t>(k)]);
    if (img.size() != first.size()) throw std::runtime_error(files[static_cast<std::size_t>(k)] + ": another size than the first image");
    pipeline.process(crop(img, margin_px));
    mapper.process(pipeline.channels(), kStepM * k);
  }
  mapper.command(teach_replay::TeachCommand::kEndSegment, kStepM * (teach_frames - 1), 0.0);
  maps::save_map(mapper.map(), map_dir);

  // Replay: the robot stands at the segment start; the scene shifted by +30, -10, +10, -30 px.
  FrameSet set;
  for (int shift_px : {30, -10, 10, -30}) {
    // Cropping further left shows the scene further right: a point at x in the taught crop
    // appears at x + shift in this one.
    write_frame(out_dir, set.count++, crop(first, margin_px - shift_px));
  }
  set.width = width;
  set.height = first.rows;
  set.description = "map taught on " + std::to_string(teach_frames) + " frames of " + images.string() + " (" +
                    std::to_string(width) + "x" + std::to_string(first.rows) + " crops, 0.2 m apart); played: its first frame shifted by +30, -10, +10, -30 px";
  return set;
}

}  // namespace exabot::bench_graph
