#pragma once
// One descriptor channel of a camera frame, as the teach and replay cores read it.

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "exabot/features/frame_pipeline.hpp"

namespace exabot::teach_replay {

// keypoints[i] <-> descriptors.row(i) (CV_8U, 32 bytes per row); views, not copies: the
// caller keeps both alive during the call.
struct FrameChannel {
  const std::vector<cv::KeyPoint>* keypoints = nullptr;
  const cv::Mat* descriptors = nullptr;
};

inline constexpr std::size_t kMaxChannels = 4;  // maps::TopologicalMap's limit

// Views of a features::FramePipeline frame (at most kMaxChannels); no allocation.
struct FrameChannels {
  explicit FrameChannels(const std::vector<features::ChannelFeatures>& frame) {
    count = frame.size() < kMaxChannels ? frame.size() : kMaxChannels;
    for (std::size_t c = 0; c < count; ++c) views[c] = FrameChannel{&frame[c].keypoints, &frame[c].descriptors};
  }
  std::span<const FrameChannel> span() const { return {views.data(), count}; }
  std::array<FrameChannel, kMaxChannels> views{};
  std::size_t count = 0;
};

}  // namespace exabot::teach_replay
