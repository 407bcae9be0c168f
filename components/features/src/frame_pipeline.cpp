#include "exabot/features/frame_pipeline.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace exabot::features {

void FramePipelineConfig::validate() const {
  auto fail = [](const std::string& field, const std::string& why) {
    throw ConfigError("FramePipelineConfig." + field + ": " + why);
  };
  if (extractors.empty() || extractors.size() > 4) fail("extractors", "must name 1 to 4 descriptor channels");
  if (max_features < 1 || max_features > 100000) fail("max_features", "must be in [1, 100000]");
  if (!(std::isfinite(clahe_clip) && clahe_clip >= 0.0 && clahe_clip <= 100.0)) fail("clahe_clip", "must be in [0, 100]");
  if (clahe_tiles < 1 || clahe_tiles > 64) fail("clahe_tiles", "must be in [1, 64]");
  detector_config.validate();
  extractor_config.validate();
}

void apply_clahe(const cv::Mat& gray, cv::Mat& out, double clip, int tiles) {
  if (clip > 0.0) {
    cv::createCLAHE(clip, cv::Size(tiles, tiles))->apply(gray, out);
  } else {
    out = gray;
  }
}

FramePipeline::FramePipeline(const FramePipelineConfig& config) : config_(config) {
  config_.validate();
  detector_ = make_detector(config_.detector, config_.detector_config);
  for (const std::string& name : config_.extractors) extractors_.push_back(make_extractor(name, config_.extractor_config));
  if (config_.clahe_clip > 0.0) clahe_ = cv::createCLAHE(config_.clahe_clip, cv::Size(config_.clahe_tiles, config_.clahe_tiles));
  channels_.resize(extractors_.size());
}

FramePipeline::~FramePipeline() = default;
FramePipeline::FramePipeline(FramePipeline&&) noexcept = default;
FramePipeline& FramePipeline::operator=(FramePipeline&&) noexcept = default;

void FramePipeline::process(const cv::Mat& image) {
  if (image.channels() == 3) {
    cv::cvtColor(image, gray_, cv::COLOR_BGR2GRAY);
  } else {
    gray_ = image;
  }
  preprocessed_ = &gray_;
  if (clahe_) {
    clahe_->apply(gray_, equalized_);
    preprocessed_ = &equalized_;
  }
  // One detection for every channel: the keypoints do not depend on the descriptor.
  detector_->detect(*preprocessed_, detected_, config_.max_features);
  for (std::size_t c = 0; c < extractors_.size(); ++c) {
    channels_[c].keypoints.assign(detected_.begin(), detected_.end());
    extractors_[c]->compute(*preprocessed_, channels_[c].keypoints, channels_[c].descriptors);
  }
}

std::string FramePipeline::channel_name(std::size_t channel) const {
  return config_.detector + "_" + config_.extractors[channel] + std::to_string(extractors_[channel]->descriptor_bytes());
}

bool FramePipeline::binary32() const {
  for (const auto& e : extractors_) {
    if (e->descriptor_bytes() != 32 || e->norm_type() != cv::NORM_HAMMING) return false;
  }
  return true;
}

}  // namespace exabot::features
