#include "exabot/teach_replay/replayer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include "exabot/teach_replay/hamming.hpp"

namespace exabot::teach_replay {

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

SegmentReplayer::SegmentReplayer(const ReplayConfig& config) : config_(config), histogram_(config), chance_(config) {}

float vote_weight(const ReplayConfig& config, int best_distance, int second_distance) {
  float w = 1.0F;
  switch (config.vote_weight) {
    case VoteWeight::kNone: return 1.0F;
    case VoteWeight::kRatio:
      w = second_distance > 0 && second_distance <= 256
              ? 1.0F - static_cast<float>(best_distance) / static_cast<float>(second_distance)
              : 0.0F;
      break;
    case VoteWeight::kDistance:
      w = 1.0F - static_cast<float>(best_distance) / config.weight_distance_scale_bits;
      break;
  }
  w = std::max(w, 0.0F);
  return config.weight_exponent == 1.0F ? w : std::pow(w, config.weight_exponent);
}

float SegmentReplayer::vote_weight(const BestTwo& m) const {
  return teach_replay::vote_weight(config_, m.best_distance, m.second_distance);
}

void SegmentReplayer::set_segment(const maps::LandmarkSegment& segment) {
  const std::size_t n = segment.landmarks.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0U);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return segment.landmarks[a].count > segment.landmarks[b].count;
  });
  descriptors_.resize(n * kDescriptorBytes);
  count_.resize(n);
  original_index_ = order;
  first_px_.resize(n);
  last_px_.resize(n);
  first_m_.resize(n);
  last_m_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const maps::Landmark& l = segment.landmarks[order[i]];
    std::memcpy(descriptors_.data() + i * kDescriptorBytes, l.descriptor.data(), kDescriptorBytes);
    count_[i] = l.count;
    first_px_[i] = {l.first_position.x_px, l.first_position.y_px};
    last_px_[i] = {l.last_position.x_px, l.last_position.y_px};
    first_m_[i] = l.first_distance_m;
    last_m_[i] = l.last_distance_m;
  }
  histogram_.reserve(n);
  candidates_.reserve(n);
  candidate_weights_.reserve(n);
  correspondences_.reserve(n);
  predictions_.reserve(n);
  length_m_ = segment.length_m;
  azimuth_rad_ = segment.azimuth_rad;
  has_segment_ = true;
}

ReplayResult SegmentReplayer::process(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& descriptors,
                                      double distance_m, std::optional<Clock::time_point> deadline) {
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
  const std::size_t n_features = keypoints.size();
  if (!descriptors.empty() &&
      (descriptors.type() != CV_8UC1 || descriptors.cols != static_cast<int>(kDescriptorBytes) ||
       descriptors.rows != static_cast<int>(n_features))) {
    return finish(ReplayStatus::kBadFeatures);
  }
  if (descriptors.empty() && n_features > 0) return finish(ReplayStatus::kBadFeatures);
  if (n_features < 2) return finish(ReplayStatus::kNoFeatures);
  const std::uint8_t* rows = descriptors.ptr<std::uint8_t>(0);
  if (!descriptors.isContinuous()) {
    frame_descriptors_.resize(n_features * kDescriptorBytes);
    for (std::size_t r = 0; r < n_features; ++r) {
      std::memcpy(frame_descriptors_.data() + r * kDescriptorBytes, descriptors.ptr<std::uint8_t>(static_cast<int>(r)),
                  kDescriptorBytes);
    }
    rows = frame_descriptors_.data();
  }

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
  const bool mutual = config_.mutual_check;
  const double margin_m = config_.visibility_margin_m;
  const bool lower_rows = config_.lower_rows_from_px >= 0.0F;
  std::vector<float>& weights = candidate_weights_;
  if (mutual) weights.clear();
  if (mutual) {
    feature_best_distance_.assign(n_features, 257);
    feature_best_landmark_.assign(n_features, 0);
    candidates_.clear();
  }
  const bool chance = config_.subtract_chance_votes;
  if (chance) {
    chance_.reset();
    chance_.set_candidates(keypoints, -1);  // difference = p - u: a wrong match picks some u
  }
  auto vote = [&](std::uint32_t landmark, std::uint32_t feature, const cv::Point2f& p, float weight) {
    const float difference = p.x - keypoints[feature].pt.x;
    ++result.matched_landmarks;
    if (lower_rows && keypoints[feature].pt.y >= config_.lower_rows_from_px) weight *= config_.lower_rows_weight;
    const float dy = p.y - keypoints[feature].pt.y;
    if (histogram_.add(difference, dy, weight) && chance) chance_.add(p.x, p.y, difference, dy, weight);
    correspondences_.push_back(Correspondence{original_index_[landmark], feature, p, difference, weight});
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
    const std::uint8_t* e = descriptors_.data() + i * kDescriptorBytes;
    const BestTwo m = mutual ? best_two_tracking(e, rows, n_features, feature_best_distance_.data(),
                                                 feature_best_landmark_.data(), static_cast<std::uint32_t>(i))
                             : best_two(e, rows, n_features);
    if (!passes_ratio(m, config_.ratio)) continue;
    const auto feature = static_cast<std::uint32_t>(m.best_index);
    if (vertical_gate && std::abs(keypoints[feature].pt.y - p.y) > config_.max_vertical_difference_px) continue;
    const float w = vote_weight(m);
    if (mutual) {
      candidates_.push_back(Candidate{static_cast<std::uint32_t>(i), feature, p});
      weights.push_back(w);
    } else {
      vote(static_cast<std::uint32_t>(i), feature, p, w);
    }
  }
  if (mutual) {
    for (std::size_t c = 0; c < candidates_.size(); ++c) {
      const Candidate& cand = candidates_[c];
      if (feature_best_landmark_[cand.feature] == cand.landmark) vote(cand.landmark, cand.feature, cand.predicted, weights[c]);
    }
  }
  if (chance) histogram_.set_chance(chance_.expected());
  result.mode = histogram_.estimate();
  if (result.active_landmarks == 0) return finish(ReplayStatus::kNoActiveLandmarks);
  return finish(result.mode.valid ? ReplayStatus::kOk : ReplayStatus::kNoMode);
}

}  // namespace exabot::teach_replay
