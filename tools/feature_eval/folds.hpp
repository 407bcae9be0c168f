// Fold selection of the leave-one-location-out protocols: which locations and comparisons train
// and which are scored in each fold. Nothing of a fold's held-out location may be on its training
// side (issue 8: honest cross-validation), so this is the one place that decides it.
#pragma once

#include <vector>

#include "dataset.hpp"

namespace exabot::feature_eval {

struct Fold {
  int held = 0;                        // the held-out (scored) location, index into ds.locations
  std::vector<int> train_locations;    // every other location, ascending
  std::vector<int> train_comparisons;  // indices into ds.comparisons of the training locations, ascending
  std::vector<int> test_comparisons;   // indices of the held-out location's comparisons, ascending
  // Whether image i belongs to the training side.
  bool trains_on_image(const Dataset& ds, int image) const { return ds.images[image].location != held; }
};

// One fold per location of ds, in location order (fold l holds out location l).
std::vector<Fold> leave_one_location_out(const Dataset& ds);

// The fold holding out location `held` (0 <= held < ds.locations.size(); std::out_of_range else).
Fold fold_without(const Dataset& ds, int held);

// The locations whose name is not `excluded_name` (exabot_train_grief --exclude-location), ascending.
std::vector<int> locations_except(const Dataset& ds, const std::string& excluded_name);

}  // namespace exabot::feature_eval
