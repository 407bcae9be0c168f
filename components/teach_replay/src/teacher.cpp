#include "exabot/teach_replay/teacher.hpp"

#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "exabot/features/hamming.hpp"

namespace exabot::teach_replay {

using features::BestTwo;
using features::best_two;
using features::passes_ratio;
constexpr std::size_t kDescriptorBytes = features::kBinaryDescriptorBytes;

const char* to_string(TeachStatus status) {
  switch (status) {
    case TeachStatus::kOk: return "ok";
    case TeachStatus::kNotLearning: return "not_learning";
    case TeachStatus::kBadFeatures: return "bad_features";
    case TeachStatus::kDistanceBackwards: return "distance_backwards";
    case TeachStatus::kSkipped: return "skipped";
  }
  return "unknown";
}

double wrap_angle_rad(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * std::numbers::pi);  // [-pi, pi]
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

SegmentTeacher::SegmentTeacher(const TeachConfig& config) : config_(config) { config_.validate(); }

void SegmentTeacher::start(double azimuth_rad) {
  learning_ = true;
  azimuth_rad_ = wrap_angle_rad(azimuth_rad);
  last_distance_m_ = 0.0;
  has_keyframe_ = false;
  keyframe_distance_m_ = 0.0;
  tracks_.clear();
  track_descriptors_.clear();
  finished_.clear();
}

TeachFrameResult SegmentTeacher::process(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& descriptors,
                                         double distance_m) {
  TeachFrameResult r;
  auto fill = [&](TeachStatus status) {
    r.status = status;
    r.tracked = static_cast<int>(tracks_.size());
    r.map_landmarks = static_cast<int>(finished_.size());
    return r;
  };
  if (!learning_) return fill(TeachStatus::kNotLearning);
  const std::size_t n = keypoints.size();
  if ((n > 0 || !descriptors.empty()) &&
      (descriptors.type() != CV_8UC1 || descriptors.cols != static_cast<int>(kDescriptorBytes) ||
       descriptors.rows != static_cast<int>(n) || !descriptors.isContinuous())) {
    return fill(TeachStatus::kBadFeatures);
  }
  if (!std::isfinite(distance_m) || distance_m < last_distance_m_ - 1e-3) return fill(TeachStatus::kDistanceBackwards);
  const double d = std::max(distance_m, last_distance_m_);
  last_distance_m_ = d;
  if (!keyframe_due(d)) return fill(TeachStatus::kSkipped);
  has_keyframe_ = true;
  keyframe_distance_m_ = d;
  const std::uint8_t* rows = n > 0 ? descriptors.ptr<std::uint8_t>(0) : nullptr;
  taken_.assign(n, 0);
  next_tracks_.clear();
  next_descriptors_.clear();
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    maps::Landmark& track = tracks_[t];
    const std::uint8_t* e = track_descriptors_.data() + t * kDescriptorBytes;
    // Without tracking every track ends after its one frame.
    const BestTwo m = config_.track_landmarks ? best_two(e, rows, n, taken_.data()) : BestTwo{};
    if (config_.track_landmarks && passes_ratio(m, config_.ratio)) {
      const cv::Point2f& pt = keypoints[static_cast<std::size_t>(m.best_index)].pt;
      track.count += 1;
      track.last_position = {pt.x, pt.y};
      track.last_distance_m = d;
      taken_[static_cast<std::size_t>(m.best_index)] = 1;
      next_tracks_.push_back(track);
      next_descriptors_.insert(next_descriptors_.end(), e, e + kDescriptorBytes);
      ++r.continued;
    } else {
      finished_.push_back(track);  // lost: into L (thesis 5.3.3)
      ++r.finished;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (taken_[i] != 0) continue;
    maps::Landmark l;
    std::memcpy(l.descriptor.data(), rows + i * kDescriptorBytes, kDescriptorBytes);
    l.count = 1;
    l.first_position = l.last_position = {keypoints[i].pt.x, keypoints[i].pt.y};
    l.first_distance_m = l.last_distance_m = d;
    next_tracks_.push_back(l);
    next_descriptors_.insert(next_descriptors_.end(), rows + i * kDescriptorBytes,
                             rows + (i + 1) * kDescriptorBytes);
    ++r.started;
  }
  tracks_.swap(next_tracks_);
  track_descriptors_.swap(next_descriptors_);
  return fill(TeachStatus::kOk);
}

maps::LandmarkSegment SegmentTeacher::finish(double distance_m) {
  if (!learning_) throw std::logic_error("SegmentTeacher::finish: no segment was started");
  maps::LandmarkSegment segment;
  segment.azimuth_rad = azimuth_rad_;
  segment.length_m = std::isfinite(distance_m) ? std::max(distance_m, last_distance_m_) : last_distance_m_;
  segment.landmarks.reserve(finished_.size() + tracks_.size());
  for (const auto* set : {&finished_, &tracks_}) {
    for (const maps::Landmark& l : *set) {
      if (l.count >= config_.min_count_to_keep) segment.landmarks.push_back(l);
    }
  }
  learning_ = false;
  tracks_.clear();
  track_descriptors_.clear();
  finished_.clear();
  return segment;
}

ChannelTeachers::ChannelTeachers(const TeachConfig& config, std::size_t channels) {
  if (channels < 1 || channels > kMaxChannels) {
    throw ConfigError("channels", "must be in [1, " + std::to_string(kMaxChannels) + "]");
  }
  for (std::size_t c = 0; c < channels; ++c) teachers_.emplace_back(config);
}

void ChannelTeachers::start(double azimuth_rad) {
  for (SegmentTeacher& t : teachers_) t.start(azimuth_rad);
}

TeachFrameResult ChannelTeachers::process(std::span<const FrameChannel> frame, double distance_m) {
  TeachFrameResult sum;
  if (frame.size() < teachers_.size()) {
    sum.status = learning() ? TeachStatus::kBadFeatures : TeachStatus::kNotLearning;
    return sum;
  }
  sum.status = TeachStatus::kOk;
  for (std::size_t c = 0; c < teachers_.size(); ++c) {
    static const std::vector<cv::KeyPoint> kNoKeypoints;
    static const cv::Mat kNoDescriptors;
    const auto& kps = frame[c].keypoints != nullptr ? *frame[c].keypoints : kNoKeypoints;
    const auto& desc = frame[c].descriptors != nullptr ? *frame[c].descriptors : kNoDescriptors;
    const TeachFrameResult r = teachers_[c].process(kps, desc, distance_m);
    if (sum.status == TeachStatus::kOk && r.status != TeachStatus::kOk) sum.status = r.status;
    sum.tracked += r.tracked;
    sum.continued += r.continued;
    sum.started += r.started;
    sum.finished += r.finished;
    sum.map_landmarks += r.map_landmarks;
  }
  return sum;
}

maps::LandmarkSegment ChannelTeachers::finish(double distance_m) {
  maps::LandmarkSegment segment = teachers_.front().finish(distance_m);
  for (std::size_t c = 1; c < teachers_.size(); ++c) {
    segment.extra_channels.push_back(std::move(teachers_[c].finish(distance_m).landmarks));
  }
  return segment;
}

std::size_t ChannelTeachers::tracked() const {
  std::size_t n = 0;
  for (const SegmentTeacher& t : teachers_) n += t.tracked();
  return n;
}

Mapper::Mapper(const TeachConfig& config, std::string descriptor_type)
    : teacher_(config, 1), map_(std::move(descriptor_type)) {}

Mapper::Mapper(const TeachConfig& config, std::vector<std::string> descriptor_types)
    : teacher_(config, descriptor_types.size()) {
  map_.set_descriptor_types(std::move(descriptor_types));
}

bool Mapper::command(TeachCommand command, double odometer_m, double heading_rad) {
  if (command == TeachCommand::kEndSegment) {
    if (!teacher_.learning()) return false;
    map_.append_edge(teacher_.finish(odometer_m - segment_start_odometer_m_));
    return true;
  }
  if (teacher_.learning()) map_.append_edge(teacher_.finish(odometer_m - segment_start_odometer_m_));
  segment_start_odometer_m_ = odometer_m;
  teacher_.start(heading_rad);
  return true;
}

TeachFrameResult Mapper::process(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& descriptors,
                                 double odometer_m) {
  const FrameChannel channel{&keypoints, &descriptors};
  return process(std::span<const FrameChannel>(&channel, 1), odometer_m);
}

TeachFrameResult Mapper::process(std::span<const FrameChannel> frame, double odometer_m) {
  return teacher_.process(frame, odometer_m - segment_start_odometer_m_);
}

}  // namespace exabot::teach_replay
