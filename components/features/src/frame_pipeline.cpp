#include "exabot/features/frame_pipeline.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace exabot::features {

void FramePipelineConfig::validate() const {
  auto fail = [](const std::string& field, const std::string& why) {
    throw ConfigError("FramePipelineConfig." + field, why);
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

const cv::Mat& FramePipeline::preprocess(const cv::Mat& image, cv::Mat& gray, cv::Mat& equalized) const {
  const cv::Mat* out = &image;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    out = &gray;
  }
  if (clahe_) {
    clahe_->apply(*out, equalized);
    out = &equalized;
  }
  return *out;
}

void FramePipeline::process(const cv::Mat& image) {
  preprocess(image, converted_, equalized_);
  gray_ = image.channels() == 3 ? converted_ : image;  // keeps preprocessed() valid after the call
  const cv::Mat& input = preprocessed();
  // One detection for every channel: the keypoints do not depend on the descriptor. Channel 0
  // takes the detection by swap (no copy; both vectors keep their capacity), the others a copy.
  detector_->detect(input, detected_, config_.max_features);
  for (std::size_t c = extractors_.size(); c-- > 1;) channels_[c].keypoints.assign(detected_.begin(), detected_.end());
  channels_[0].keypoints.swap(detected_);
  for (std::size_t c = 0; c < extractors_.size(); ++c) {
    extractors_[c]->compute(input, channels_[c].keypoints, channels_[c].descriptors);
  }
}

void FramePipeline::detect(const cv::Mat& image, FrameDetection& out) {
  cv::Mat gray, equalized;  // fresh buffers: out.image must not share the pipeline's scratch
  out.image = preprocess(image, gray, equalized);
  detector_->detect(out.image, out.keypoints, config_.max_features);
}

void FramePipeline::describe(const FrameDetection& detection, Extractor& extractor, ChannelFeatures& out) {
  out.keypoints.assign(detection.keypoints.begin(), detection.keypoints.end());
  extractor.compute(detection.image, out.keypoints, out.descriptors);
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
