// exabot_msgs/PathModel <-> the detector's appearance model (a vector of HsvGaussian). Shell
// only (the core never sees messages); a header so that the component test checks the
// conversion and its refusals directly.
#pragma once

#include <string>
#include <vector>

#include "exabot/executor/messages.hpp"
#include "exabot/path_follower/path_detector.hpp"

namespace exabot::path_follower {

// The kept mixture elements as a PathModel: weight = pixel count, 3 means and 9 covariance
// entries (row-major) per element.
inline exabot_msgs::msg::PathModel to_message(const std::vector<HsvGaussian>& model,
                                              const std_msgs::msg::Header& header) {
  exabot_msgs::msg::PathModel m;
  m.header(header);
  for (const HsvGaussian& g : model) {
    m.weight().push_back(static_cast<float>(g.pixel_count));
    for (int c = 0; c < 3; ++c) m.mean_hsv().push_back(static_cast<float>(g.mean[c]));
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m.cov_hsv().push_back(static_cast<float>(g.cov(r, c)));
    }
  }
  return m;
}

// The seed in `m`, or the reason it is not one (sizes, then seed_problem's value checks).
inline std::string from_message(const exabot_msgs::msg::PathModel& m, std::vector<HsvGaussian>& model) {
  const std::size_t n = m.weight().size();
  if (m.mean_hsv().size() != 3 * n || m.cov_hsv().size() != 9 * n) {
    return std::to_string(n) + " weights need " + std::to_string(3 * n) + " mean_hsv and " + std::to_string(9 * n) +
           " cov_hsv values, got " + std::to_string(m.mean_hsv().size()) + " and " +
           std::to_string(m.cov_hsv().size());
  }
  model.assign(n, HsvGaussian{});
  for (std::size_t i = 0; i < n; ++i) {
    model[i].pixel_count = m.weight()[i];
    for (int c = 0; c < 3; ++c) model[i].mean[c] = m.mean_hsv()[3 * i + c];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) model[i].cov(r, c) = m.cov_hsv()[9 * i + 3 * r + c];
    }
  }
  return seed_problem(model);
}

}  // namespace exabot::path_follower
