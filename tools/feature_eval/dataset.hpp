// Data sets and scoring shared by exabot_feature_eval and exabot_train_grief (thesis 6.11).
#pragma once

#include "exabot/features/features.hpp"
#include "exabot/features/heading.hpp"
#include "exabot/features/matching.hpp"

#include <opencv2/core.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace exabot::feature_eval {

class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Image {
  std::string path;
  int location = 0;  // index into Dataset::locations
  cv::Mat gray;      // CV_8UC1
};

// One ordered comparison: features of image `query` matched against image `train`; the truth is
// the horizontal displacement of scene points from query to train (x_train = x_query + truth).
struct Comparison {
  int query = 0, train = 0;
  int location = 0;
  float truth_dx_px = 0.0f;
};

struct Dataset {
  std::string name;
  std::vector<std::string> locations;
  std::vector<Image> images;
  std::vector<Comparison> comparisons;
};

// A folder laid out like shared/data/stromovka: images/MMLL.png and ground_truth/location_L.txt
// (entry (i, j) = displacement from month i to month j). All ordered pairs of months of every
// location (12 months x 5 locations: 660 comparisons). Throws DatasetError naming the file.
Dataset load_grid_dataset(const std::string& dir);
// A folder laid out like shared/data/season_pair: season_00/*.jpg|png (reference) and season_01/
// with displacements.txt ("dx dy" per frame); frame i of season_00 against frame i of season_01.
Dataset load_pairs_dataset(const std::string& dir);
// The images of `raw` after OpenCV CLAHE with clip `clahe` on tiles x tiles; unchanged for 0.
Dataset with_clahe(const Dataset& raw, double clahe, int tiles = 8);

struct FeatureSet {
  std::vector<cv::KeyPoint> kps;  // in detection order (decreasing response)
  cv::Mat descriptors;            // one row per keypoint
  // Number of leading rows that belong to the n strongest detections.
  int prefix_rows(int n) const;
};

enum class Outcome { kCorrect, kIncorrect, kFailure };

struct ScoreOptions {
  std::string method = "histogram";  // "histogram" (6.10.3) or "epipolar" (6.10.2)
  float tolerance_px = 35.0f;        // |estimate - truth| <= tolerance: correct
  float ratio = 0.8f;
  int bin_width_px = 20;
  int e = 2;
  features::MatchOptions match;
  features::EpipolarConfig epipolar;
};

struct ComparisonResult {
  Outcome outcome = Outcome::kFailure;
  float estimate_px = 0.0f;
  int margin = -1;        // histogram: h_max - h_sec (-1: no vote)
  float error_px = 1e9f;  // |estimate - truth| (1e9 when there is no estimate)
};

// Smallest histogram margin e such that at most max_incorrect_fraction of the given results
// would be incorrect (margin > e and error > tolerance). Used to calibrate e on training data
// only: the held-out data never influences it.
int calibrate_e(const std::vector<ComparisonResult>& results, float tolerance_px, double max_incorrect_fraction);

// Matches the first n_features detections of q against those of t (n <= 0: all) and scores
// the heading estimate against truth.
ComparisonResult score_comparison(const FeatureSet& q, const FeatureSet& t, int norm, float truth_dx_px,
                                  int n_features, const cv::Size& image_size, const ScoreOptions& options);

struct Tally {
  int correct = 0, incorrect = 0, failure = 0;
  int total() const { return correct + incorrect + failure; }
  void add(Outcome o) { (o == Outcome::kCorrect ? correct : o == Outcome::kIncorrect ? incorrect : failure)++; }
  double pct(int v) const { return total() > 0 ? 100.0 * v / total() : 0.0; }
};

// Runs fn(i) for i in [0, n) on `threads` threads (work stealing by an atomic counter).
void parallel_for(int n, int threads, const std::function<void(int)>& fn);

// Writes text to path atomically (temporary file, fsync, rename); throws DatasetError.

}  // namespace exabot::feature_eval
