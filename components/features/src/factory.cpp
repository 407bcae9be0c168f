// Factories, configuration validation and the OpenCV adapters (SIFT, ORB, BRISK, FAST).
#include "detectors.hpp"

#include <algorithm>

namespace exabot::features {

void DetectorConfig::validate() const {
  auto fail = [](const std::string& field, const std::string& why) {
    throw ConfigError("DetectorConfig." + field, why);
  };
  if (star_max_size_px < 5 || star_max_size_px > 45) fail("star_max_size_px", "must be in [5, 45]");
  if (!(star_response_threshold >= 0.0f && star_response_threshold <= 255.0f))
    fail("star_response_threshold", "must be in [0, 255]");
  if (!(star_line_threshold_projected > 0.0f)) fail("star_line_threshold_projected", "must be > 0");
  if (!(star_line_threshold_binarized > 0.0f)) fail("star_line_threshold_binarized", "must be > 0");
  if (star_suppress_nonmax_size_px < 3 || star_suppress_nonmax_size_px > 15 || star_suppress_nonmax_size_px % 2 == 0)
    fail("star_suppress_nonmax_size_px", "must be odd and in [3, 15]");
  if (!(surf_hessian_threshold >= 0.0)) fail("surf_hessian_threshold", "must be >= 0");
  if (surf_octaves < 1 || surf_octaves > 4) fail("surf_octaves", "must be in [1, 4]");
  if (fast_threshold < 1 || fast_threshold > 255) fail("fast_threshold", "must be in [1, 255]");
}

void ExtractorConfig::validate() const {}

std::vector<std::string> detector_names() { return {"star", "usurf", "sift", "orb", "brisk", "fast"}; }
std::vector<std::string> extractor_names() {
  return {"brief", "brief16", "brief64", "grief", "grief_vote", "usurf", "sift", "orb", "brisk"};
}

std::unique_ptr<Detector> make_detector(const std::string& name, const DetectorConfig& config) {
  config.validate();
  if (name == "star") return std::make_unique<detail::StarDetector>(config);
  if (name == "usurf" || name == "surf") return std::make_unique<detail::UsurfDetector>(config);
  if (name == "sift" || name == "orb" || name == "brisk" || name == "fast") {
    return std::make_unique<detail::OpenCvDetector>(name, config);
  }
  throw ConfigError("detector name '" + name + "'", "unknown (star, usurf, sift, orb, brisk, fast)");
}

std::unique_ptr<Extractor> make_extractor(const std::string& name, const ExtractorConfig& config) {
  config.validate();
  if (name == "brief") return make_pair_extractor(brief_pairs(32), name);
  if (name == "brief16") return make_pair_extractor(brief_pairs(16), name);
  if (name == "brief64") return make_pair_extractor(brief_pairs(64), name);
  if (name == "grief") {
    return make_pair_extractor(config.grief_pairs_file.empty() ? grief_pairs_builtin()
                                                               : load_pair_set(config.grief_pairs_file),
                               name);
  }
  if (name == "grief_vote") return make_pair_extractor(grief_vote_pairs_builtin(), name);
  if (name == "usurf" || name == "surf") return std::make_unique<detail::UsurfExtractor>();
  if (name == "sift" || name == "orb" || name == "brisk") return std::make_unique<detail::OpenCvExtractor>(name);
  throw ConfigError("extractor name '" + name + "'", "unknown (brief, brief16, brief64, grief, grief_vote, usurf, sift, orb, brisk)");
}

namespace detail {
namespace {
// OpenCV adapters tag their keypoints (class_id) so that an OpenCV extractor can tell its own
// family's keypoints, whose `octave` field it understands (SIFT packs octave and layer, ORB
// stores the pyramid level), from foreign ones, which it must see at octave 0.
int family_tag(const std::string& name) {
  if (name == "sift") return 1001;
  if (name == "orb") return 1002;
  if (name == "brisk") return 1003;
  if (name == "fast") return 1004;
  return -1;
}

void keep_strongest(std::vector<cv::KeyPoint>& kps, int max_features) {
  std::stable_sort(kps.begin(), kps.end(),
                   [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  if (max_features > 0 && kps.size() > static_cast<std::size_t>(max_features)) kps.resize(max_features);
}
}  // namespace

OpenCvDetector::OpenCvDetector(std::string name, const DetectorConfig& config)
    : name_(std::move(name)), config_(config) {
  if (name_ == "brisk") impl_ = cv::BRISK::create();
  if (name_ == "fast") impl_ = cv::FastFeatureDetector::create(config_.fast_threshold, true);
}

void OpenCvDetector::detect(const cv::Mat& gray, std::vector<cv::KeyPoint>& out, int max_features) {
  out.clear();
  if (gray.empty()) return;
  // SIFT and ORB select their own N strongest; build them for the requested count once.
  if ((name_ == "sift" || name_ == "orb") && impl_features_ != max_features) {
    const int n = max_features > 0 ? max_features : 100000;
    impl_ = name_ == "sift" ? cv::Ptr<cv::Feature2D>(cv::SIFT::create(n)) : cv::Ptr<cv::Feature2D>(cv::ORB::create(n));
    impl_features_ = max_features;
  }
  impl_->detect(gray, out);
  keep_strongest(out, max_features);
  const int tag = family_tag(name_);
  for (auto& k : out) k.class_id = tag;
}

OpenCvExtractor::OpenCvExtractor(std::string name) : name_(std::move(name)) {
  if (name_ == "sift") impl_ = cv::SIFT::create();
  if (name_ == "orb") impl_ = cv::ORB::create();
  if (name_ == "brisk") impl_ = cv::BRISK::create();
}

int OpenCvExtractor::descriptor_bytes() const {
  return impl_->descriptorSize() * static_cast<int>(cv::Mat(1, 1, impl_->descriptorType()).elemSize());
}

void OpenCvExtractor::compute(const cv::Mat& gray, std::vector<cv::KeyPoint>& kps, cv::Mat& descriptors) {
  if (gray.empty() || kps.empty()) {
    kps.clear();
    descriptors.create(0, impl_->descriptorSize(), impl_->descriptorType());
    return;
  }
  const int tag = family_tag(name_);
  for (auto& k : kps) {
    if (k.class_id != tag) k.octave = 0;
  }
  impl_->compute(gray, kps, descriptors);
}

}  // namespace detail
}  // namespace exabot::features
