#include "replay_common.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include <opencv2/imgproc.hpp>

#ifdef EXABOT_HAVE_FEATURES
#include "exabot/features/features.hpp"
#else
#include <opencv2/features2d.hpp>
#endif

namespace exabot::replay_eval {
namespace fs = std::filesystem;

std::vector<fs::path> list_frames(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw UsageError("'" + dir.string() + "' is not a directory");
  std::vector<fs::path> frames;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".jpg" || ext == ".png") frames.push_back(entry.path());
  }
  std::sort(frames.begin(), frames.end());
  if (frames.empty()) throw UsageError("'" + dir.string() + "' holds no .jpg or .png frames");
  return frames;
}

std::vector<cv::Point2f> read_displacements(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw UsageError("cannot open '" + file.string() + "'");
  std::vector<cv::Point2f> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ls(line);
    float dx = 0.0F;
    float dy = 0.0F;
    if (!(ls >> dx >> dy)) throw UsageError(file.string() + ":" + std::to_string(number) + ": expected 'dx dy'");
    out.emplace_back(dx, dy);
  }
  return out;
}

struct FeatureExtractor::Impl {
  int max_features = 1000;
  std::string name;
#ifdef EXABOT_HAVE_FEATURES
  std::unique_ptr<features::Detector> detector;
  std::unique_ptr<features::Extractor> extractor;
#else
  cv::Ptr<cv::ORB> orb;
#endif
  ExtractOptions options;
  cv::Ptr<cv::CLAHE> clahe;
  cv::Mat gray, equalised, blurred;
};

FeatureExtractor::FeatureExtractor(const std::string& detector, const std::string& extractor, int max_features,
                                   const ExtractOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (max_features <= 0) throw UsageError("--max-features must be > 0");
  if (options.clahe_clip < 0.0 || options.clahe_tiles < 1 || options.clahe_tiles > 64) {
    throw UsageError("--clahe must be >= 0 and --clahe-tiles in [1, 64]");
  }
  if (options.describe_blur_sigma < 0.0 || options.describe_blur_sigma > 20.0) {
    throw UsageError("--describe-blur must be in [0, 20]");
  }
  impl_->max_features = max_features;
  impl_->options = options;
  if (options.clahe_clip > 0.0) {
    impl_->clahe = cv::createCLAHE(options.clahe_clip, cv::Size(options.clahe_tiles, options.clahe_tiles));
  }
#ifdef EXABOT_HAVE_FEATURES
  try {
    features::DetectorConfig dc;
    if (options.star_response_threshold >= 0.0) dc.star_response_threshold = static_cast<float>(options.star_response_threshold);
    if (options.star_max_size_px >= 0) dc.star_max_size_px = options.star_max_size_px;
    if (options.star_line_threshold_projected >= 0.0) {
      dc.star_line_threshold_projected = static_cast<float>(options.star_line_threshold_projected);
    }
    if (options.star_line_threshold_binarized >= 0.0) {
      dc.star_line_threshold_binarized = static_cast<float>(options.star_line_threshold_binarized);
    }
    impl_->detector = features::make_detector(detector, dc);
    features::ExtractorConfig ec;
    ec.grief_pairs_file = options.grief_pairs_file;
    impl_->extractor = features::make_extractor(extractor, ec);
  } catch (const std::exception& e) {
    throw UsageError(std::string("features: ") + e.what());
  }
  if (impl_->extractor->descriptor_bytes() != 32 || impl_->extractor->norm_type() != cv::NORM_HAMMING) {
    throw UsageError("--extractor '" + extractor + "' is not a 32-byte binary descriptor");
  }
  impl_->name = detector + "_" + extractor + "32";
#else
  (void)detector;
  (void)extractor;
  impl_->orb = cv::ORB::create(max_features);
  impl_->name = "orb_orb32";
#endif
}

FeatureExtractor::~FeatureExtractor() = default;

std::string FeatureExtractor::name() const { return impl_->name; }

Features FeatureExtractor::extract(const cv::Mat& image) {
  Features f;
  if (image.channels() == 3) {
    cv::cvtColor(image, impl_->gray, cv::COLOR_BGR2GRAY);
  } else {
    impl_->gray = image;
  }
  const cv::Mat* source = &impl_->gray;
  if (impl_->clahe) {
    impl_->clahe->apply(impl_->gray, impl_->equalised);
    source = &impl_->equalised;
  }
  const cv::Mat* described = source;
  if (impl_->options.describe_blur_sigma > 0.0) {
    cv::GaussianBlur(*source, impl_->blurred, cv::Size(), impl_->options.describe_blur_sigma);
    described = &impl_->blurred;
  }
#ifdef EXABOT_HAVE_FEATURES
  impl_->detector->detect(*source, f.keypoints, impl_->max_features);
  impl_->extractor->compute(*described, f.keypoints, f.descriptors);
#else
  if (described == source) {
    impl_->orb->detectAndCompute(*source, cv::noArray(), f.keypoints, f.descriptors);
  } else {
    impl_->orb->detect(*source, f.keypoints);
    impl_->orb->compute(*described, f.keypoints, f.descriptors);
  }
#endif
  return f;
}

teach_replay::ModeEstimate combined_mode(const std::vector<teach_replay::SegmentReplayer>& replayers,
                                         const std::vector<const Features*>& frame,
                                         teach_replay::DisplacementHistogram& scratch) {
  if (replayers.size() == 1) return replayers.front().histogram().estimate();
  scratch.reset();
  const teach_replay::ReplayConfig& config = replayers.front().config();
  std::optional<teach_replay::ChanceVotes> chance;  // only built when used (per frame)
  if (config.subtract_chance_votes) chance.emplace(config);
  for (std::size_t c = 0; c < replayers.size() && c < frame.size(); ++c) {
    if (chance) chance->set_candidates(frame[c]->keypoints, -1);  // as SegmentReplayer
    for (const auto& corr : replayers[c].correspondences()) {
      const float dy = corr.predicted_px.y - frame[c]->keypoints[corr.feature].pt.y;
      if (scratch.add(corr.difference_px, dy, corr.weight) && chance) {
        chance->add(corr.predicted_px.x, corr.predicted_px.y, corr.difference_px, dy, corr.weight);
      }
    }
  }
  if (chance) scratch.set_chance(chance->expected());
  return scratch.estimate();
}

}  // namespace exabot::replay_eval
