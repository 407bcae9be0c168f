#include "grief_training.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

namespace exabot::feature_eval {
namespace {

using features::PairSet;
using features::PairTest;

// Deterministic Gaussian (Box-Muller on mt19937): std::normal_distribution is not specified
// exactly, so results would differ between standard libraries.
class Sampler {
 public:
  explicit Sampler(unsigned seed) : rng_(seed) {}
  double uniform() { return (static_cast<double>(rng_()) + 0.5) / 4294967296.0; }
  int coordinate() {
    for (;;) {
      const double u1 = uniform(), u2 = uniform();
      const double g = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2) * (features::kBriefPatchSize / 5.0);
      const int v = static_cast<int>(std::lround(g));
      if (std::abs(v) <= features::kPairOffsetLimit) return v;
    }
  }
  PairTest test() {
    for (;;) {
      PairTest t{static_cast<std::int8_t>(coordinate()), static_cast<std::int8_t>(coordinate()),
                 static_cast<std::int8_t>(coordinate()), static_cast<std::int8_t>(coordinate())};
      if (t.x1 != t.x2 || t.y1 != t.y2) return t;
    }
  }
  std::mt19937& rng() { return rng_; }

 private:
  std::mt19937 rng_;
};

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define EXABOT_POPCNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define EXABOT_POPCNT_CLONES
#endif

// Nearest and second-nearest train descriptor (Hamming) of query descriptor da.
EXABOT_POPCNT_CLONES void nearest2(const std::uint64_t* da, const std::uint64_t* train, std::size_t n, int words,
                                   int& best, int& second, int& best_index) {
  best = INT_MAX;
  second = INT_MAX;
  best_index = -1;
  for (std::size_t b = 0; b < n; ++b) {
    const std::uint64_t* db = train + b * words;
    int dist = 0;
    for (int w = 0; w < words; ++w) dist += __builtin_popcountll(da[w] ^ db[w]);
    if (dist < best) {
      second = best;
      best = dist;
      best_index = static_cast<int>(b);
    } else if (dist < second) {
      second = dist;
    }
  }
}

struct TrainImage {
  cv::Mat smoothed;              // CV_16U 9x9 box sums
  std::vector<cv::Point> pts;    // kept keypoints (inside the BRIEF border)
  std::vector<std::uint64_t> d;  // words_ per keypoint
};

}  // namespace

void TrainOptions::validate() const {
  if (generations < 1) throw std::invalid_argument("TrainOptions.generations: must be >= 1");
  if (replace_per_generation < 1 || replace_per_generation > 64)
    throw std::invalid_argument("TrainOptions.replace_per_generation: must be in [1, 64]");
  if (features_per_image < 50) throw std::invalid_argument("TrainOptions.features_per_image: must be >= 50");
  if (!(match_tolerance_px > 0)) throw std::invalid_argument("TrainOptions.match_tolerance_px: must be > 0");
  if (!(ratio > 0.0f && ratio <= 1.0f)) throw std::invalid_argument("TrainOptions.ratio: must be in (0, 1]");
  if (bin_width_px < 1) throw std::invalid_argument("TrainOptions.bin_width_px: must be >= 1");
}

std::vector<int> training_comparisons(const Dataset& ds, const std::vector<int>& locations) {
  std::vector<int> out;
  for (int c = 0; c < static_cast<int>(ds.comparisons.size()); ++c) {
    const auto& cmp = ds.comparisons[c];
    if (cmp.query < cmp.train && std::find(locations.begin(), locations.end(), cmp.location) != locations.end()) {
      out.push_back(c);
    }
  }
  return out;
}

PairSet evolve_pairs(const Dataset& ds, const std::vector<int>& comparisons,
                     const std::vector<std::vector<cv::KeyPoint>>& kps, const PairSet& start,
                     const TrainOptions& options, TrainReport* report,
                     const std::function<void(int, double)>& progress) {
  options.validate();
  if (start.empty() || start.size() % 64 != 0 || start.size() > 512) {
    throw std::invalid_argument("evolve_pairs: start set size must be a multiple of 64 up to 512");
  }
  const int tests = static_cast<int>(start.size());
  const int words = tests / 64;
  PairSet pairs = start;
  Sampler sampler(options.seed);

  // Images used by the comparisons: smoothed once, keypoints cached.
  std::vector<TrainImage> images(ds.images.size());
  std::vector<char> used(ds.images.size(), 0);
  for (int c : comparisons) used[ds.comparisons[c].query] = used[ds.comparisons[c].train] = 1;
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (!used[i]) continue;
    const cv::Mat& g = ds.images[i].gray;
    cv::boxFilter(g, images[i].smoothed, CV_16U, cv::Size(features::kBriefKernelSize, features::kBriefKernelSize),
                  cv::Point(-1, -1), false, cv::BORDER_REPLICATE);
    for (const auto& k : kps[i]) {
      const int x = static_cast<int>(std::lround(k.pt.x)), y = static_cast<int>(std::lround(k.pt.y));
      if (x < features::kBriefBorder || y < features::kBriefBorder || x >= g.cols - features::kBriefBorder ||
          y >= g.rows - features::kBriefBorder)
        continue;
      images[i].pts.emplace_back(x, y);
      if (static_cast<int>(images[i].pts.size()) >= options.features_per_image) break;
    }
    images[i].d.assign(images[i].pts.size() * words, 0);
  }
  auto set_bit = [&](TrainImage& im, int j, const PairTest& t) {
    const int w = j / 64;
    const std::uint64_t mask = std::uint64_t{1} << (j % 64);
    for (std::size_t k = 0; k < im.pts.size(); ++k) {
      const int x = im.pts[k].x, y = im.pts[k].y;
      const bool b = im.smoothed.at<std::uint16_t>(y + t.y1, x + t.x1) < im.smoothed.at<std::uint16_t>(y + t.y2, x + t.x2);
      std::uint64_t& word = im.d[k * words + w];
      word = b ? (word | mask) : (word & ~mask);
    }
  };
  auto set_test = [&](int j, const PairTest& t) {
    for (auto& im : images) {
      if (!im.pts.empty()) set_bit(im, j, t);
    }
  };
  for (int j = 0; j < tests; ++j) set_test(j, pairs[j]);

  // Fitness and per-test contributions over all comparisons.
  const int n_cmp = static_cast<int>(comparisons.size());
  std::vector<double> cmp_fitness(n_cmp);
  std::vector<std::vector<int>> cmp_contrib(n_cmp, std::vector<int>(tests));
  auto evaluate = [&](std::vector<double>* contrib_out) {
    parallel_for(n_cmp, options.threads, [&](int ci) {
      const Comparison& c = ds.comparisons[comparisons[ci]];
      const TrainImage& q = images[c.query];
      const TrainImage& t = images[c.train];
      std::vector<int>& contrib = cmp_contrib[ci];
      std::fill(contrib.begin(), contrib.end(), 0);
      int good = 0;
      std::vector<int> wrong_bins(2 * 2048 / options.bin_width_px + 4, 0);
      for (std::size_t a = 0; a < q.pts.size(); ++a) {
        const std::uint64_t* da = &q.d[a * words];
        int best, second, bi;
        nearest2(da, t.d.data(), t.pts.size(), words, best, second, bi);
        if (bi < 0) continue;
        const float dx = static_cast<float>(t.pts[bi].x - q.pts[a].x);
        const bool correct = std::fabs(dx - c.truth_dx_px) <= options.match_tolerance_px &&
                             std::abs(t.pts[bi].y - q.pts[a].y) <= 2 * options.match_tolerance_px;
        // Contributions from every nearest neighbour: a test that differs on a correct pair
        // hurts, one that differs on a wrong pair helps.
        const std::uint64_t* db = &t.d[bi * words];
        for (int w = 0; w < words; ++w) {
          std::uint64_t x = da[w] ^ db[w];
          while (x) {
            const int bit = __builtin_ctzll(x);
            contrib[w * 64 + bit] += correct ? -1 : 1;
            x &= x - 1;
          }
        }
        if (!(static_cast<float>(best) < options.ratio * static_cast<float>(second))) continue;
        if (correct) {
          ++good;
        } else {
          const int bin = static_cast<int>(std::floor((dx + 2048.0f) / options.bin_width_px));
          if (bin >= 0 && bin < static_cast<int>(wrong_bins.size())) wrong_bins[bin]++;
        }
      }
      const int worst_wrong = *std::max_element(wrong_bins.begin(), wrong_bins.end());
      cmp_fitness[ci] = std::clamp(good - worst_wrong, -10, 20);
    });
    double f = 0;
    for (double v : cmp_fitness) f += v;
    if (contrib_out) {
      contrib_out->assign(tests, 0.0);
      for (const auto& c : cmp_contrib) {
        for (int j = 0; j < tests; ++j) (*contrib_out)[j] += c[j];
      }
    }
    return f;
  };

  std::vector<double> contrib;
  double fitness = evaluate(&contrib);
  if (report) report->start_fitness = fitness;
  if (progress) progress(0, fitness);
  for (int g = 1; g <= options.generations; ++g) {
    std::vector<int> order(tests);
    for (int j = 0; j < tests; ++j) order[j] = j;
    std::partial_sort(order.begin(), order.begin() + options.replace_per_generation, order.end(),
                      [&](int a, int b) { return contrib[a] < contrib[b]; });
    // Replace the worst tests, except a random few of them, so that the search does not keep
    // proposing the same positions after a rejected generation.
    std::vector<std::pair<int, PairTest>> old;
    for (int r = 0; r < options.replace_per_generation; ++r) {
      int j = order[r];
      if (sampler.uniform() < 0.25) j = static_cast<int>(sampler.rng()() % tests);
      old.emplace_back(j, pairs[j]);
      pairs[j] = sampler.test();
      set_test(j, pairs[j]);
    }
    std::vector<double> new_contrib;
    const double f = evaluate(&new_contrib);
    if (f > fitness) {
      fitness = f;
      contrib = std::move(new_contrib);
      if (report) report->accepted++;
    } else {
      for (auto it = old.rbegin(); it != old.rend(); ++it) {
        pairs[it->first] = it->second;
        set_test(it->first, it->second);
      }
      // Keep the contributions of the accepted set but push the rejected candidates' slots
      // slightly so the next generation also tries other weak tests.
      for (const auto& [j, t] : old) contrib[j] += 1.0;
    }
    if (progress) progress(g, fitness);
  }
  if (report) report->final_fitness = fitness;
  return pairs;
}

}  // namespace exabot::feature_eval
