#include "exabot/teach_replay/replayer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

#include "exabot/features/hamming.hpp"

namespace exabot::teach_replay {

using features::BestTwo;
using features::kBinaryDescriptorBytes;
constexpr std::size_t kDescriptorBytes = kBinaryDescriptorBytes;

const char* to_string(ReplayStatus status) {
  switch (status) {
    case ReplayStatus::kOk: return "ok";
    case ReplayStatus::kNoSegment: return "no_segment";
    case ReplayStatus::kBadFeatures: return "bad_features";
    case ReplayStatus::kNoFeatures: return "no_features";
    case ReplayStatus::kNoActiveLandmarks: return "no_active_landmarks";
    case ReplayStatus::kNoMode: return "no_mode";
  }
  return "unknown";
}

SegmentReplayer::SegmentReplayer(const ReplayConfig& config) : config_(config), histogram_(config) {}

float vote_weight(const ReplayConfig& config, int best_distance, int second_distance) {
  if (config.vote_weight == VoteWeight::kNone) return 1.0F;
  float w = second_distance > 0 && second_distance <= 256
                ? 1.0F - static_cast<float>(best_distance) / static_cast<float>(second_distance)
                : 0.0F;
  w = std::max(w, 0.0F);
  return config.weight_exponent == 1.0F ? w : std::pow(w, config.weight_exponent);
}

void SegmentReplayer::set_segment(const maps::LandmarkSegment& segment) {
  if (segment.extra_channels.size() + 1 > kMaxChannels) {
    throw std::invalid_argument("SegmentReplayer::set_segment: more than " + std::to_string(kMaxChannels) +
                                " descriptor channels");
  }
  channels_ = 1 + segment.extra_channels.size();
  auto list = [&](std::size_t c) -> const std::vector<maps::Landmark>& {
    return c == 0 ? segment.landmarks : segment.extra_channels[c - 1];
  };
  // (channel, index) of every landmark, channel by channel, then stably by decreasing k.
  std::vector<std::pair<std::uint8_t, std::uint32_t>> order;
  for (std::size_t c = 0; c < channels_; ++c) {
    for (std::size_t i = 0; i < list(c).size(); ++i) {
      order.emplace_back(static_cast<std::uint8_t>(c), static_cast<std::uint32_t>(i));
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
    return list(a.first)[a.second].count > list(b.first)[b.second].count;
  });
  const std::size_t n = order.size();
  descriptors_.resize(n * kDescriptorBytes);
  channel_.resize(n);
  count_.resize(n);
  original_index_.resize(n);
  first_px_.resize(n);
  last_px_.resize(n);
  first_m_.resize(n);
  last_m_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const maps::Landmark& l = list(order[i].first)[order[i].second];
    std::memcpy(descriptors_.data() + i * kDescriptorBytes, l.descriptor.data(), kDescriptorBytes);
    channel_[i] = order[i].first;
    count_[i] = l.count;
    original_index_[i] = order[i].second;
    first_px_[i] = {l.first_position.x_px, l.first_position.y_px};
    last_px_[i] = {l.last_position.x_px, l.last_position.y_px};
    first_m_[i] = l.first_distance_m;
    last_m_[i] = l.last_distance_m;
  }
  frame_descriptors_.resize(channels_);
  histogram_.reserve(n);
  correspondences_.reserve(n);
  predictions_.reserve(n);
  length_m_ = segment.length_m;
  azimuth_rad_ = segment.azimuth_rad;
  has_segment_ = true;
}

ReplayResult SegmentReplayer::process(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& descriptors,
                                      double distance_m, std::optional<Clock::time_point> deadline) {
  const FrameChannel channel{&keypoints, &descriptors};
  return process(std::span<const FrameChannel>(&channel, 1), distance_m, deadline);
}

ReplayResult SegmentReplayer::process(const std::vector<features::ChannelFeatures>& frame, double distance_m,
                                      std::optional<Clock::time_point> deadline) {
  return process(FrameChannels(frame).span(), distance_m, deadline);
}

ReplayResult SegmentReplayer::process(std::span<const FrameChannel> frame, double distance_m,
                                      std::optional<Clock::time_point> deadline) {
  const Clock::time_point start = Clock::now();
  ReplayResult result;
  histogram_.reset();
  correspondences_.clear();
  predictions_.clear();
  auto finish = [&](ReplayStatus status) {
    result.status = status;
    result.elapsed_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return result;
  };
  if (!has_segment_) return finish(ReplayStatus::kNoSegment);
  if (frame.size() < channels_) return finish(ReplayStatus::kBadFeatures);
  // Per channel: contiguous descriptor rows and feature count.
  std::array<const std::uint8_t*, kMaxChannels> rows{};
  std::array<std::size_t, kMaxChannels> n_features{};
  bool any_two = false;
  for (std::size_t c = 0; c < channels_; ++c) {
    if (frame[c].keypoints == nullptr || frame[c].descriptors == nullptr) return finish(ReplayStatus::kBadFeatures);
    const cv::Mat& descriptors = *frame[c].descriptors;
    const std::size_t nf = frame[c].keypoints->size();
    if (!descriptors.empty() &&
        (descriptors.type() != CV_8UC1 || descriptors.cols != static_cast<int>(kDescriptorBytes) ||
         descriptors.rows != static_cast<int>(nf))) {
      return finish(ReplayStatus::kBadFeatures);
    }
    if (descriptors.empty() && nf > 0) return finish(ReplayStatus::kBadFeatures);
    n_features[c] = nf;
    any_two = any_two || nf >= 2;
    rows[c] = nf > 0 ? descriptors.ptr<std::uint8_t>(0) : nullptr;
    if (nf > 0 && !descriptors.isContinuous()) {
      std::vector<std::uint8_t>& copy = frame_descriptors_[c];
      copy.resize(nf * kDescriptorBytes);
      for (std::size_t r = 0; r < nf; ++r) {
        std::memcpy(copy.data() + r * kDescriptorBytes, descriptors.ptr<std::uint8_t>(static_cast<int>(r)),
                    kDescriptorBytes);
      }
      rows[c] = copy.data();
    }
  }
  if (!any_two) return finish(ReplayStatus::kNoFeatures);

  std::optional<Clock::time_point> limit = deadline;
  if (config_.frame_budget_ms > 0.0) {
    const auto budget = start + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double, std::milli>(config_.frame_budget_ms));
    limit = limit ? std::min(*limit, budget) : budget;
  }

  const std::size_t n = count_.size();
  const int check_every = config_.deadline_check_interval;
  int since_check = 0;
  const bool vertical_gate = config_.max_vertical_difference_px >= 0.0F;
  const double margin_m = config_.visibility_margin_m;
  auto vote = [&](std::uint32_t landmark, std::uint32_t feature, const cv::Point2f& p, float weight) {
    const std::uint8_t c = channel_[landmark];
    const cv::KeyPoint& k = (*frame[c].keypoints)[feature];
    const float difference = p.x - k.pt.x;
    ++result.matched_landmarks;
    histogram_.add(difference, p.y - k.pt.y, weight);
    correspondences_.push_back(Correspondence{original_index_[landmark], feature, c, p, difference, weight});
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (count_[i] < config_.min_landmark_count) break;  // sorted by decreasing k
    if (!(first_m_[i] - margin_m <= distance_m && distance_m <= last_m_[i] + margin_m)) continue;
    ++result.active_landmarks;
    if (result.cut_short) continue;  // keep counting T for the status
    if (limit && since_check >= check_every) {
      since_check = 0;
      if (Clock::now() >= *limit) {
        result.cut_short = true;
        continue;
      }
    }
    ++since_check;
    ++result.processed_landmarks;
    const double span_m = last_m_[i] - first_m_[i];
    const float t =
        span_m > 0.0 ? static_cast<float>(std::clamp((distance_m - first_m_[i]) / span_m, 0.0, 1.0)) : 0.0F;
    const cv::Point2f p = first_px_[i] + t * (last_px_[i] - first_px_[i]);
    predictions_.push_back(p);
    const std::uint8_t c = channel_[i];
    const std::uint8_t* e = descriptors_.data() + i * kDescriptorBytes;
    const BestTwo m = features::best_two(e, rows[c], n_features[c]);
    if (!features::passes_ratio(m, config_.ratio)) continue;
    const auto feature = static_cast<std::uint32_t>(m.best_index);
    if (vertical_gate && std::abs((*frame[c].keypoints)[feature].pt.y - p.y) > config_.max_vertical_difference_px) {
      continue;
    }
    const float w = vote_weight(config_, m.best_distance, m.second_distance);
    vote(static_cast<std::uint32_t>(i), feature, p, w);
  }
  result.mode = histogram_.estimate();
  if (result.active_landmarks == 0) return finish(ReplayStatus::kNoActiveLandmarks);
  return finish(result.mode.valid ? ReplayStatus::kOk : ReplayStatus::kNoMode);
}

}  // namespace exabot::teach_replay
