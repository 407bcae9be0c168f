#include "replay_common.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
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
  cv::Mat gray;
};

FeatureExtractor::FeatureExtractor(const std::string& detector, const std::string& extractor, int max_features)
    : impl_(std::make_unique<Impl>()) {
  if (max_features <= 0) throw UsageError("--max-features must be > 0");
  impl_->max_features = max_features;
#ifdef EXABOT_HAVE_FEATURES
  try {
    impl_->detector = features::make_detector(detector);
    impl_->extractor = features::make_extractor(extractor);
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
#ifdef EXABOT_HAVE_FEATURES
  impl_->detector->detect(impl_->gray, f.keypoints, impl_->max_features);
  impl_->extractor->compute(impl_->gray, f.keypoints, f.descriptors);
#else
  impl_->orb->detectAndCompute(impl_->gray, cv::noArray(), f.keypoints, f.descriptors);
#endif
  return f;
}


}  // namespace exabot::replay_eval
