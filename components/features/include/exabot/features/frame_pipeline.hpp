// The one frame pipeline of the project: grey image -> optional CLAHE -> detect once ->
// describe with one or more descriptor channels at the same keypoints. Used by the landmark
// shells (landmark_shell::FrameInput), exabot_replay_eval / exabot_bench_replay,
// exabot_feature_eval and exabot_train_grief, so that what is measured is what runs.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>  // cv::CLAHE

#include <memory>
#include <string>
#include <vector>

#include "exabot/features/features.hpp"

namespace exabot::features {

struct FramePipelineConfig {
  std::string detector = "star";                 // make_detector() name
  std::vector<std::string> extractors{"brief"};  // one descriptor channel per name, 1..4; all
                                                 // described at the same detected keypoints
  int max_features = 1000;                       // strongest keypoints per frame; [1, 100000]
  double clahe_clip = 0.0;                       // OpenCV CLAHE clip limit before detection and
                                                 // description; 0 = off (thesis); [0, 100]
  int clahe_tiles = 8;                           // CLAHE grid: tiles x tiles; [1, 64]
  DetectorConfig detector_config{};
  ExtractorConfig extractor_config{};
  void validate() const;  // throws ConfigError naming the field
};

// The features of one descriptor channel: keypoints[i] <-> descriptors.row(i).
struct ChannelFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

// One frame's detection, kept by a tool that describes it later, possibly several times with
// extractors of its own (exabot_feature_eval votes one detection with a GRIEF pair set evolved
// per fold; exabot_train_grief describes it with the set it evolved).
struct FrameDetection {
  cv::Mat image;                        // the preprocessed grey image the keypoints are on
  std::vector<cv::KeyPoint> keypoints;  // at most max_features, strongest first
};

// Applies CLAHE (clip > 0) or copies the reference (clip 0). The same operation as the pipeline
// (for tools that preprocess whole data sets once).
void apply_clahe(const cv::Mat& gray, cv::Mat& out, double clip, int tiles);

class FramePipeline {
 public:
  // Throws ConfigError (bad config, unknown names).
  explicit FramePipeline(const FramePipelineConfig& config);
  ~FramePipeline();
  FramePipeline(FramePipeline&&) noexcept;
  FramePipeline& operator=(FramePipeline&&) noexcept;

  // image: CV_8UC1, or CV_8UC3 (BGR, converted to grey). Fills channels(); a keypoint that a
  // channel's extractor cannot describe is dropped from that channel only. Scratch buffers are
  // kept, so the per-frame path does not allocate once warmed up. Not thread-safe.
  void process(const cv::Mat& image);

  // The same preprocessing and detection as process(), into `out` and without describing.
  // out.image is never a buffer the pipeline reuses (a grey frame without CLAHE is shared as
  // it is, else a new image), so the detections of many frames can be kept. Not thread-safe.
  void detect(const cv::Mat& image, FrameDetection& out);
  // The description step of process() for any extractor: out.keypoints = the detection's
  // keypoints less those `extractor` cannot describe, out.descriptors one row each.
  static void describe(const FrameDetection& detection, Extractor& extractor, ChannelFeatures& out);

  const std::vector<ChannelFeatures>& channels() const { return channels_; }
  std::vector<ChannelFeatures>& channels() { return channels_; }
  std::size_t channel_count() const { return channels_.size(); }
  // The image the detector and extractors saw (the CLAHE image when clahe_clip > 0).
  const cv::Mat& preprocessed() const { return clahe_ ? equalized_ : gray_; }
  const FramePipelineConfig& config() const { return config_; }
  const Extractor& extractor(std::size_t channel) const { return *extractors_[channel]; }
  // "<detector>_<extractor><bytes>", e.g. "star_brief32": the map descriptor type of a channel.
  std::string channel_name(std::size_t channel) const;
  // Every channel is a 32-byte Hamming descriptor (what the teach_replay core needs).
  bool binary32() const;

 private:
  FramePipelineConfig config_;
  std::unique_ptr<Detector> detector_;
  std::vector<std::unique_ptr<Extractor>> extractors_;
  cv::Ptr<cv::CLAHE> clahe_;
  // Grey conversion and CLAHE of `image`; returns the image to detect on (`image` itself,
  // gray or equalized).
  const cv::Mat& preprocess(const cv::Mat& image, cv::Mat& gray, cv::Mat& equalized) const;
  // gray_: the last frame in grey, either the caller's own grey image (no copy) or converted_
  // (owned, so that converting a colour frame never writes into a caller's earlier image);
  // equalized_: its CLAHE image.
  cv::Mat gray_, converted_, equalized_;
  std::vector<cv::KeyPoint> detected_;
  std::vector<ChannelFeatures> channels_;
};

}  // namespace exabot::features
