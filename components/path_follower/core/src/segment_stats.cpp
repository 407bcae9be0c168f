#include <algorithm>
#include <cmath>

#include "exabot/path_follower/steps.hpp"

namespace exabot::path_follower {

double hue_difference_deg(double a_deg, double b_deg) {
  double d = std::fmod(a_deg - b_deg, 360.0);
  if (d < -180.0) d += 360.0;
  if (d >= 180.0) d -= 360.0;
  return d;
}

void compute_segment_models(const cv::Mat& bgr, const cv::Mat& hsv, const cv::Mat& labels, int count,
                            bool saturation_weighted_hue, std::vector<HsvGaussian>& models) {
  CV_Assert(bgr.type() == CV_8UC3 && hsv.type() == CV_8UC3 && labels.type() == CV_32SC1);
  CV_Assert(bgr.size() == hsv.size() && bgr.size() == labels.size() && count >= 0);
  models.assign(static_cast<std::size_t>(count), HsvGaussian{});
  // Pass 1: RGB sums (stored in `mean` until converted) and counts.
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* px = bgr.ptr<std::uint8_t>(y);
    const std::int32_t* lab = labels.ptr<std::int32_t>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      HsvGaussian& m = models[lab[x]];
      m.pixel_count += 1.0;
      m.mean[0] += px[3 * x];
      m.mean[1] += px[3 * x + 1];
      m.mean[2] += px[3 * x + 2];
    }
  }
  for (HsvGaussian& m : models) {
    if (m.pixel_count > 0.0) m.mean = bgr_to_hsv_degrees(m.mean * (1.0 / m.pixel_count));
  }
  // Pass 2: HSV covariance with the hue deviation wrapped (thesis 4.6.1); sums of products
  // are accumulated in `cov` and normalised by N - 1 at the end.
  const double hue_scale = saturation_weighted_hue ? 1.0 / 255.0 : 0.0;
  for (int y = 0; y < hsv.rows; ++y) {
    const std::uint8_t* px = hsv.ptr<std::uint8_t>(y);
    const std::int32_t* lab = labels.ptr<std::int32_t>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      HsvGaussian& m = models[lab[x]];
      double dh = hue_difference_deg(2.0 * px[3 * x], m.mean[0]);
      if (saturation_weighted_hue) dh *= px[3 * x + 1] * hue_scale;
      const double ds = px[3 * x + 1] - m.mean[1];
      const double dv = px[3 * x + 2] - m.mean[2];
      cv::Matx33d& c = m.cov;
      c(0, 0) += dh * dh;
      c(0, 1) += dh * ds;
      c(0, 2) += dh * dv;
      c(1, 1) += ds * ds;
      c(1, 2) += ds * dv;
      c(2, 2) += dv * dv;
    }
  }
  for (HsvGaussian& m : models) {
    const double norm = m.pixel_count > 1.0 ? 1.0 / (m.pixel_count - 1.0) : 0.0;
    cv::Matx33d& c = m.cov;
    c(0, 0) *= norm;
    c(0, 1) *= norm;
    c(0, 2) *= norm;
    c(1, 1) *= norm;
    c(1, 2) *= norm;
    c(2, 2) *= norm;
    c(1, 0) = c(0, 1);
    c(2, 0) = c(0, 2);
    c(2, 1) = c(1, 2);
  }
}

}  // namespace exabot::path_follower
