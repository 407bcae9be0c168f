#include "vote_grid.hpp"

#include <iostream>
#include <sstream>

#include "common.hpp"

namespace exabot::feature_eval {

Candidates grid_votes(const Dataset& raw, const Options& o) {
  Candidates out;
  const int n_cmp = static_cast<int>(raw.comparisons.size());
  for (const double clahe : {0.0, 4.0}) {
    const Dataset ds = with_clahe(raw, clahe);
    for (const int n : {1000, 3000}) {
      auto pipeline = make_pipeline(o.detector, "brief", n);
      const auto detections = detect_all(ds, pipeline, nullptr);
      auto brief = features::make_extractor("brief");
      const auto fs = describe_all(detections, *brief, nullptr);
      const std::vector<const std::vector<FeatureSet>*> channels = {&fs};
      for (const float ratio : {0.8f, 1.0f}) {
        for (const float vertical : {0.0f, 20.0f}) {
          for (const float exponent : {0.0f, 0.5f}) {
            teach_replay::ReplayConfig vo = o.vote;
            vo.ratio = ratio;
            vo.vertical_bin_width_px = vertical;
            set_weight_exponent(vo, exponent);
            std::ostringstream name;
            name << "clahe " << clahe << ", " << n << " features, ratio " << ratio << ", vertical " << vertical
                 << " px, exponent " << exponent;
            auto& v = out.votes.emplace_back(static_cast<std::size_t>(n_cmp));
            parallel_for(n_cmp, o.threads, [&](int k) { v[k] = vote_comparison(ds.comparisons[k], channels, vo); });
            out.names.push_back(name.str());
            out.configs.push_back(GridConfig{clahe, n, ratio, vertical, exponent});
            std::cerr << "  grid " << out.votes.size() << "/32: " << name.str() << "\n";
          }
        }
      }
    }
  }
  return out;
}

}  // namespace exabot::feature_eval
