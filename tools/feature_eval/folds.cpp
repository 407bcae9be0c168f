#include "folds.hpp"

#include <stdexcept>
#include <string>

namespace exabot::feature_eval {

Fold fold_without(const Dataset& ds, int held) {
  const int n_loc = static_cast<int>(ds.locations.size());
  if (held < 0 || held >= n_loc) {
    throw std::out_of_range("fold_without: location " + std::to_string(held) + " of " + std::to_string(n_loc));
  }
  Fold f;
  f.held = held;
  for (int l = 0; l < n_loc; ++l) {
    if (l != held) f.train_locations.push_back(l);
  }
  for (int k = 0; k < static_cast<int>(ds.comparisons.size()); ++k) {
    (ds.comparisons[k].location == held ? f.test_comparisons : f.train_comparisons).push_back(k);
  }
  return f;
}

std::vector<Fold> leave_one_location_out(const Dataset& ds) {
  std::vector<Fold> folds;
  for (int l = 0; l < static_cast<int>(ds.locations.size()); ++l) folds.push_back(fold_without(ds, l));
  return folds;
}

std::vector<int> locations_except(const Dataset& ds, const std::string& excluded_name) {
  std::vector<int> out;
  for (int l = 0; l < static_cast<int>(ds.locations.size()); ++l) {
    if (ds.locations[l] != excluded_name) out.push_back(l);
  }
  return out;
}

}  // namespace exabot::feature_eval
