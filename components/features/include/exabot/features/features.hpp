// Feature detectors and descriptor extractors shared by teach-and-replay and the tools.
// Thesis Ch. 6: STAR (CenSurE), BRIEF, upright SURF written here because Debian's OpenCV has no
// xfeatures2d; SIFT, ORB, BRISK and FAST adapted from OpenCV. Any detector pairs with any
// extractor by name.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "exabot/config/config_error.hpp"

namespace exabot::features {

// Thrown by validate() and the factories: the project's one configuration error (the field or
// name, and the reason).
using ConfigError = exabot::config::ConfigError;

// Thrown when a pair-set file cannot be read or is malformed.
class PairSetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DetectorConfig {
  // STAR (CenSurE, Agrawal et al. 2008; OpenCV's StarDetector defaults, thesis 6.3).
  int star_max_size_px = 45;              // largest filter diameter; [5, 45] (7 scales at 45)
  float star_response_threshold = 6.0f;   // |mean(inner) - mean(ring)|, grey levels; [0, 255]
  float star_line_threshold_projected = 10.0f;  // Harris trace^2/det on responses; > 0
  float star_line_threshold_binarized = 8.0f;   // same on the scale-index map; > 0
  int star_suppress_nonmax_size_px = 5;   // spatial non-max window (odd); [3, 15]
  // U-SURF (Bay et al. 2008): Fast-Hessian determinant threshold on [0,1]-scaled images.
  double surf_hessian_threshold = 0.0004;  // >= 0
  int surf_octaves = 4;                    // [1, 4]
  // FAST (OpenCV): intensity threshold in grey levels; [1, 255].
  int fast_threshold = 20;
  // ORB and BRISK (OpenCV) use their defaults except the feature count.

  void validate() const;  // throws ConfigError naming the field
};

struct ExtractorConfig {
  // Optional file of 256 "x1 y1 x2 y2" lines for "grief"; empty = the pair set compiled in.
  std::string grief_pairs_file;
  void validate() const;
};

// A keypoint detector. Implementations are not thread-safe (they keep scratch buffers, so the
// per-frame path does not allocate once warmed up); use one instance per thread.
class Detector {
 public:
  virtual ~Detector() = default;
  // gray: CV_8UC1. out: replaced with at most max_features keypoints (<= 0: all), the strongest
  // by response, sorted by decreasing response. Does not throw for a valid gray image; an empty
  // image gives no keypoints.
  virtual void detect(const cv::Mat& gray, std::vector<cv::KeyPoint>& out, int max_features) = 0;
  virtual std::string name() const = 0;
};

class Extractor {
 public:
  virtual ~Extractor() = default;
  // Computes one descriptor row per keypoint; keypoints that cannot be described (too near the
  // border) are removed from kps, so rows and kps stay aligned. Binary descriptors: CV_8U rows;
  // float ones: CV_32F.
  virtual void compute(const cv::Mat& gray, std::vector<cv::KeyPoint>& kps, cv::Mat& descriptors) = 0;
  virtual int norm_type() const = 0;         // cv::NORM_HAMMING or cv::NORM_L2
  virtual int descriptor_bytes() const = 0;  // row size in bytes
  virtual std::string name() const = 0;
};

// Names: "star", "usurf", "sift", "orb", "brisk", "fast". Throws ConfigError for other names
// or an invalid config.
std::unique_ptr<Detector> make_detector(const std::string& name, const DetectorConfig& config = {});
// Names: "brief" (32 bytes), "brief16", "brief64", "grief", "usurf", "sift", "orb", "brisk".
std::unique_ptr<Extractor> make_extractor(const std::string& name, const ExtractorConfig& config = {});

std::vector<std::string> detector_names();
std::vector<std::string> extractor_names();

// ---- BRIEF-family pair sets (data, not code) ----
// One test compares the 9x9-box-smoothed intensity at (x1, y1) with that at (x2, y2), offsets in
// pixels from the keypoint within the 48x48 patch (|offset| <= 19); bit = I(p1) < I(p2).
struct PairTest {
  std::int8_t x1, y1, x2, y2;
  bool operator==(const PairTest&) const = default;
};
using PairSet = std::vector<PairTest>;

constexpr int kBriefPatchSize = 48;     // pixels (Calonder et al.)
constexpr int kBriefKernelSize = 9;     // box smoothing, pixels
constexpr int kPairOffsetLimit = 19;    // |x|,|y| of a test point so the box stays in the patch
constexpr int kBriefBorder = kBriefPatchSize / 2 + kBriefKernelSize / 2;  // 28 px

PairSet brief_pairs(int bytes);   // the fixed-seed set: 16, 32 or 64 bytes (128/256/512 tests)
PairSet grief_pairs_builtin();    // the shipped evolved set (256 tests)
PairSet grief_vote_pairs_builtin();  // evolved for the voting configuration (ratio 1.0, CLAHE)
PairSet load_pair_set(const std::string& path);                  // throws PairSetError
void save_pair_set(const std::string& path, const PairSet& set); // atomic; throws PairSetError
// A BRIEF-style extractor over any pair set (size a multiple of 8). Name given for reports.
std::unique_ptr<Extractor> make_pair_extractor(const PairSet& set, const std::string& name);

}  // namespace exabot::features
