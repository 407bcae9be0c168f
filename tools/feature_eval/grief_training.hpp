// GRIEF: evolving BRIEF's comparison pairs for seasonal change (after Krajnik et al. 2015-17; the
// idea carries over, the code is ours). A generation replaces the tests that contribute worst
// on the training comparisons by new random tests (BRIEF's Gaussian sampling) and keeps the
// change only if the fitness improves.
#pragma once

#include "dataset.hpp"

#include <functional>
#include <vector>

namespace exabot::feature_eval {

struct TrainOptions {
  int generations = 250;           // fitness evaluations; >= 1
  int replace_per_generation = 8;  // tests replaced per generation; [1, 64]
  int features_per_image = 500;    // strongest detections used in training; >= 50
  float match_tolerance_px = 35.0f; // a match is correct when |dx - truth| <= this
  int bin_width_px = 20;           // histogram bins for the margin of the fitness
  float ratio = 0.8f;              // ratio test of the matching the set is evolved for; (0, 1]
  unsigned seed = 1;
  int threads = 2;
  void validate() const;           // throws std::invalid_argument naming the field
};

struct TrainReport {
  double start_fitness = 0, final_fitness = 0;
  int accepted = 0;
};

// Evolves `start` (size a multiple of 64 up to 512) on the given comparisons of ds. kps[i] holds
// the detections of image i in decreasing response (images not used may be empty).
// Fitness: sum over comparisons of clamp(correct matches - largest bin of wrong matches, -10, 20)
// (the histogram voting margin of thesis 6.10.3, capped so that easy pairs do not dominate).
features::PairSet evolve_pairs(const Dataset& ds, const std::vector<int>& comparisons,
                               const std::vector<std::vector<cv::KeyPoint>>& kps, const features::PairSet& start,
                               const TrainOptions& options, TrainReport* report,
                               const std::function<void(int generation, double fitness)>& progress);

// Unordered training comparisons (query < train by index) of the given locations.
std::vector<int> training_comparisons(const Dataset& ds, const std::vector<int>& locations);

}  // namespace exabot::feature_eval
