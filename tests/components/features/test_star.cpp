// STAR detector properties (thesis 6.3).
#include "detectors.hpp"
#include "test_util.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <map>

namespace exabot::features {
namespace {

using test::load_gray;

// Brute-force star sum: upright square of radius n plus the two half-pixel-offset diamonds
// (boxes of 2n x 2n values in u = x + y, w = y - x), the definition star.cpp documents.
long brute_star_sum(const cv::Mat& g, int cx, int cy, int n) {
  long s = 0;
  const int cu = cx + cy, cw = cy - cx;
  for (int y = std::max(0, cy - n - 1); y <= std::min(g.rows - 1, cy + n + 1); ++y) {
    for (int x = std::max(0, cx - n - 1); x <= std::min(g.cols - 1, cx + n + 1); ++x) {
      const int v = g.at<std::uint8_t>(y, x), u = x + y, w = y - x;
      if (std::abs(x - cx) <= n && std::abs(y - cy) <= n) s += v;
      if (u >= cu - n && u <= cu + n - 1 && w >= cw - n && w <= cw + n - 1) s += v;
      if (u >= cu - n + 1 && u <= cu + n && w >= cw - n + 1 && w <= cw + n) s += v;
    }
  }
  return s;
}

TEST(Star, GivenRealImage_WhenSummingFromIntegralImages_ThenEqualsBruteForceAtEveryRadius) {
  const cv::Mat g = load_gray("0301");
  detail::StarDetector det(DetectorConfig{});
  std::vector<cv::KeyPoint> kps;
  det.detect(g, kps, 10);
  cv::RNG rng(7);
  for (int n : {1, 2, 3, 4, 6, 8, 11, 12, 16, 22}) {
    for (int k = 0; k < 20; ++k) {
      const int cx = rng.uniform(n + 1, g.cols - n - 2), cy = rng.uniform(n + 2, g.rows - n - 2);
      EXPECT_EQ(det.star_sum(cx, cy, n), brute_star_sum(g, cx, cy, n)) << "n=" << n << " at " << cx << "," << cy;
    }
  }
}

TEST(Star, GivenMaxFeatures_WhenDetecting_ThenStrongestFirstAndCountLimited) {
  const cv::Mat g = load_gray("0101");
  auto det = make_detector("star");
  std::vector<cv::KeyPoint> all, top;
  det->detect(g, all, 0);
  det->detect(g, top, 300);
  ASSERT_GT(all.size(), 300u);
  ASSERT_EQ(top.size(), 300u);
  for (std::size_t i = 1; i < all.size(); ++i) EXPECT_GE(all[i - 1].response, all[i].response);
  // The N strongest are the first N of the full list: selection by response, nothing else.
  for (std::size_t i = 0; i < top.size(); ++i) {
    EXPECT_EQ(top[i].pt, all[i].pt);
    EXPECT_FLOAT_EQ(top[i].response, all[i].response);
  }
}

TEST(Star, GivenImageShiftedByWholePixels_WhenDetecting_ThenKeypointsShiftAlike) {
  const cv::Mat g = load_gray("0502");
  const int dx = 7, dy = 5;
  const cv::Rect ra(0, 0, g.cols - 16, g.rows - 16), rb(dx, dy, g.cols - 16, g.rows - 16);
  const cv::Mat a = g(ra).clone(), b = g(rb).clone();
  auto det = make_detector("star");
  std::vector<cv::KeyPoint> ka, kb;
  det->detect(a, ka, 0);
  det->detect(b, kb, 0);
  std::map<std::pair<int, int>, float> in_b;
  for (const auto& k : kb) in_b[{static_cast<int>(k.pt.x), static_cast<int>(k.pt.y)}] = k.response;
  // Keypoints of a far enough from the borders of both crops must reappear at (x - dx, y - dy).
  const int margin = 60;
  int checked = 0, found = 0;
  for (const auto& k : ka) {
    const int x = static_cast<int>(k.pt.x), y = static_cast<int>(k.pt.y);
    if (x < margin + dx || y < margin + dy || x >= a.cols - margin || y >= a.rows - margin) continue;
    ++checked;
    const auto it = in_b.find({x - dx, y - dy});
    if (it != in_b.end() && std::fabs(it->second - k.response) < 1e-3f) ++found;
  }
  ASSERT_GT(checked, 200);
  EXPECT_EQ(found, checked);
}

// Repeatability: share of keypoints of the original found within 2.5 px (and one scale step) in
// the blurred, noisy copy. Measured 0.83-0.90 on these images with sigma 0.7 blur and sigma 2
// noise; the stated threshold is 0.70.
TEST(Star, GivenSmallBlurAndNoise_WhenDetecting_ThenRepeatabilityAboveSeventyPercent) {
  auto det = make_detector("star");
  for (const char* name : {"0101", "0604", "1103"}) {
    const cv::Mat g = load_gray(name);
    cv::Mat blurred, noise(g.size(), CV_16S), noisy;
    cv::GaussianBlur(g, blurred, cv::Size(0, 0), 0.7);
    cv::RNG rng(42);
    rng.fill(noise, cv::RNG::NORMAL, 0, 2.0);
    blurred.convertTo(noisy, CV_16S);
    noisy += noise;
    noisy.convertTo(noisy, CV_8U);
    std::vector<cv::KeyPoint> ka, kb;
    det->detect(g, ka, 500);
    det->detect(noisy, kb, 1000);
    int repeated = 0;
    for (const auto& a : ka) {
      for (const auto& b : kb) {
        if (cv::norm(a.pt - b.pt) <= 2.5 && std::abs(a.class_id - b.class_id) <= 1) {
          ++repeated;
          break;
        }
      }
    }
    const double rate = static_cast<double>(repeated) / ka.size();
    EXPECT_GT(rate, 0.70) << name << ": repeatability " << rate;
    RecordProperty(std::string("repeatability_") + name, std::to_string(rate));
  }
}

TEST(Star, GivenFlatOrTinyImage_WhenDetecting_ThenNoKeypointsAndNoThrow) {
  auto det = make_detector("star");
  std::vector<cv::KeyPoint> kps{cv::KeyPoint(1, 1, 1)};
  det->detect(cv::Mat(200, 300, CV_8U, cv::Scalar(128)), kps, 100);
  EXPECT_TRUE(kps.empty());
  det->detect(cv::Mat(20, 20, CV_8U, cv::Scalar(0)), kps, 100);
  EXPECT_TRUE(kps.empty());
  det->detect(cv::Mat(), kps, 100);
  EXPECT_TRUE(kps.empty());
}

TEST(Star, GivenBrightBlob_WhenDetecting_ThenStrongestKeypointAtBlobCentreWithMatchingScale) {
  cv::Mat img(160, 200, CV_8U, cv::Scalar(60));
  cv::circle(img, cv::Point(100, 80), 6, cv::Scalar(200), cv::FILLED);
  auto det = make_detector("star");
  std::vector<cv::KeyPoint> kps;
  det->detect(img, kps, 5);
  ASSERT_FALSE(kps.empty());
  EXPECT_NEAR(kps[0].pt.x, 100, 1.0);
  EXPECT_NEAR(kps[0].pt.y, 80, 1.0);
  // A radius-6 disc is best matched by an inner star of radius 4-8 (scales 3..5).
  EXPECT_GE(kps[0].class_id, 2);
  EXPECT_LE(kps[0].class_id, 5);
}

TEST(Star, GivenStraightEdge_WhenDetecting_ThenLineSuppressionRejectsIt) {
  cv::Mat img(160, 200, CV_8U, cv::Scalar(60));
  img(cv::Rect(100, 0, 100, 160)).setTo(200);
  auto det = make_detector("star");
  std::vector<cv::KeyPoint> kps;
  det->detect(img, kps, 0);
  EXPECT_TRUE(kps.empty()) << kps.size() << " keypoints on a straight edge";
}

}  // namespace
}  // namespace exabot::features
