// Synthetic test scenes built in code: a grey trapezoid path on a green field under a sky.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace exabot::path_follower::test {

struct Scene {
  cv::Mat bgr;        // the frame
  cv::Mat path;       // CV_8UC1 ground-truth path mask (255 = path)
  int horizon_row;    // first field row (sky above)
};

// `top_shift_px` moves the far end of the path sideways (negative = left). Noise is seeded
// so that every run sees the same frame.
inline Scene make_scene(cv::Size size = {320, 240}, int top_shift_px = 0, double horizon_fraction = 0.35,
                        unsigned seed = 7) {
  Scene s;
  s.horizon_row = static_cast<int>(horizon_fraction * size.height);
  s.bgr.create(size, CV_8UC3);
  s.bgr.setTo(cv::Scalar(60, 150, 70));                                     // grass
  s.bgr.rowRange(0, s.horizon_row).setTo(cv::Scalar(230, 190, 150));        // sky
  const int w = size.width, h = size.height;
  const std::vector<cv::Point> trapezoid{{w / 2 - w * 3 / 10, h - 1},
                                         {w / 2 + w * 3 / 10, h - 1},
                                         {w / 2 + w / 20 + top_shift_px, s.horizon_row},
                                         {w / 2 - w / 20 + top_shift_px, s.horizon_row}};
  s.path = cv::Mat::zeros(size, CV_8UC1);
  cv::fillConvexPoly(s.path, trapezoid, cv::Scalar(255));
  s.bgr.setTo(cv::Scalar(128, 128, 132), s.path);                           // gravel
  cv::Mat noise(size, CV_16SC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, 6);
  cv::Mat noisy;
  s.bgr.convertTo(noisy, CV_16SC3);
  noisy += noise;
  noisy.convertTo(s.bgr, CV_8UC3);
  return s;
}

inline double iou(const cv::Mat& a, const cv::Mat& b) {
  const double inter = cv::countNonZero(a & b);
  const double uni = cv::countNonZero(a | b);
  return uni > 0 ? inter / uni : 1.0;
}

}  // namespace exabot::path_follower::test
