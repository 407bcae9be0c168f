// Matching (thesis 6.9) and heading estimation (6.10.2, 6.10.3).
#include "exabot/features/features.hpp"
#include "exabot/features/heading.hpp"
#include "exabot/features/matching.hpp"
#include "test_util.hpp"

#include <opencv2/core.hpp>

#include <cmath>
#include <fstream>

namespace exabot::features {
namespace {

using test::load_gray;

int bitwise_hamming(const std::uint8_t* a, const std::uint8_t* b, int n) {
  int d = 0;
  for (int i = 0; i < n; ++i) {
    for (int bit = 0; bit < 8; ++bit) d += ((a[i] >> bit) & 1) != ((b[i] >> bit) & 1);
  }
  return d;
}

TEST(Hamming, GivenRandomBytesOfAnyLength_ThenDistanceEqualsBitByBitCount) {
  cv::RNG rng(3);
  for (int bytes : {1, 7, 8, 15, 16, 31, 32, 33, 64}) {
    for (int k = 0; k < 50; ++k) {
      cv::Mat a(1, bytes, CV_8U), b(1, bytes, CV_8U);
      rng.fill(a, cv::RNG::UNIFORM, 0, 256);
      rng.fill(b, cv::RNG::UNIFORM, 0, 256);
      EXPECT_EQ(hamming_distance(a.data, b.data, bytes), bitwise_hamming(a.data, b.data, bytes)) << bytes;
    }
  }
  std::uint8_t zeros[32] = {}, ones[32];
  std::fill(ones, ones + 32, 0xff);
  EXPECT_EQ(hamming_distance(zeros, ones, 32), 256);
  EXPECT_EQ(hamming_distance(ones, ones, 32), 0);
}

TEST(MatchRatio, GivenConstructedDistances_WhenMatching_ThenRatioTestDecides) {
  // train 1 differs from train 0 in the 8 bits of byte 0.
  // q0 (one bit of byte 5 set): 1 from t0, 9 from t1 -> accepted (1 < 0.8 * 9).
  // q1 (5 bits of byte 0, 1 bit of byte 3): 6 from t0, 4 from t1 -> accepted at 0.8
  //    (4 < 4.8), rejected at 0.6 (4 >= 3.6).
  cv::Mat train = cv::Mat::zeros(2, 32, CV_8U);
  train.at<std::uint8_t>(1, 0) = 0xff;
  cv::Mat query = cv::Mat::zeros(2, 32, CV_8U);
  query.at<std::uint8_t>(0, 5) = 0x01;
  query.at<std::uint8_t>(1, 0) = 0x1f;
  query.at<std::uint8_t>(1, 3) = 0x01;
  const auto m = match_ratio(query, train, cv::NORM_HAMMING, 0.8f);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].queryIdx, 0);
  EXPECT_EQ(m[0].trainIdx, 0);
  EXPECT_FLOAT_EQ(m[0].distance, 1.0f);
  EXPECT_EQ(m[1].trainIdx, 1);
  EXPECT_FLOAT_EQ(m[1].distance, 4.0f);
  EXPECT_EQ(match_ratio(query, train, cv::NORM_HAMMING, 0.6f).size(), 1u);
  // One train row: no second neighbour, no match unless ratio >= 1.
  EXPECT_TRUE(match_ratio(query, train.rowRange(0, 1), cv::NORM_HAMMING, 0.8f).empty());
}

TEST(MatchRatio, GivenOptions_WhenMatchingRealImages_ThenCrossCheckIsSubsetAndVerticalLimitHolds) {
  const cv::Mat a = load_gray("0101"), b = load_gray("0201");
  auto det = make_detector("star");
  auto ext = make_extractor("brief");
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  det->detect(a, ka, 1000);
  det->detect(b, kb, 1000);
  ext->compute(a, ka, da);
  ext->compute(b, kb, db);
  const auto plain = match_ratio(da, db, cv::NORM_HAMMING);
  MatchOptions cc;
  cc.cross_check = true;
  const auto mutual = match_ratio(da, db, cv::NORM_HAMMING, 0.8f, cc);
  ASSERT_GT(plain.size(), 50u);
  EXPECT_LE(mutual.size(), plain.size());
  for (const auto& m : mutual) {
    EXPECT_TRUE(std::any_of(plain.begin(), plain.end(), [&](const cv::DMatch& p) {
      return p.queryIdx == m.queryIdx && p.trainIdx == m.trainIdx;
    }));
  }
  MatchOptions dy;
  dy.max_vertical_difference_px = 10.0f;
  const auto limited = match_ratio(da, db, cv::NORM_HAMMING, 0.8f, dy, &ka, &kb);
  ASSERT_FALSE(limited.empty());
  for (const auto& m : limited) EXPECT_LE(std::fabs(ka[m.queryIdx].pt.y - kb[m.trainIdx].pt.y), 10.0f);
  // Float descriptors go through the L2 path with the same contract.
  auto surf = make_extractor("sift");
  std::vector<cv::KeyPoint> sa(ka.begin(), ka.begin() + 300), sb(kb.begin(), kb.begin() + 300);
  cv::Mat fa, fb;
  surf->compute(a, sa, fa);
  surf->compute(b, sb, fb);
  const auto fl = match_ratio(fa, fb, cv::NORM_L2, 0.8f, dy, &sa, &sb);
  for (const auto& m : fl) EXPECT_LE(std::fabs(sa[m.queryIdx].pt.y - sb[m.trainIdx].pt.y), 10.0f);
}

TEST(HistogramVote, GivenClusterAndNoise_ThenModeIsTheClusterMean) {
  std::vector<float> d = {48, 50, 51, 52, 49, 53, 50, 47, 51, 50, -200, 300, 120, -40, 7};
  const auto r = histogram_vote(d, 20, 2);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.displacement_px, 50.1f, 0.01f);
  EXPECT_EQ(r.h_max, 10);
  EXPECT_EQ(r.h_sec, 1);
}

TEST(HistogramVote, GivenMarginAroundE_ThenFailureExactlyWhenHmaxAtMostHsecPlusE) {
  // h_max = 5 at 0 px; h_sec = k at 200 px.
  for (int k = 0; k <= 5; ++k) {
    std::vector<float> d(5, 0.0f);
    for (int i = 0; i < k; ++i) d.push_back(200.0f);
    const auto r = histogram_vote(d, 20, 2);
    EXPECT_EQ(r.ok, 5 > k + 2) << "h_sec = " << k;
    EXPECT_EQ(r.h_sec, k);
  }
}

TEST(HistogramVote, GivenClusterSplitByABinEdge_ThenAShiftedHistogramStillCollectsIt) {
  // Values straddle 20 px: a single histogram at offset 0 would split them 3/3.
  const std::vector<float> d = {17, 18, 19, 21, 22, 23, -300, 400};
  const auto r = histogram_vote(d, 20, 2);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.h_max, 6);
  EXPECT_NEAR(r.displacement_px, 20.0f, 1e-4f);
}

TEST(HistogramVote, GivenNoDataOrBadArguments_ThenFailure) {
  EXPECT_FALSE(histogram_vote({}).ok);
  EXPECT_FALSE(histogram_vote({1, 2, 3, 4}, 0, 2).ok);
  EXPECT_FALSE(histogram_vote({1, 2, 3, 4}, 20, -1).ok);
  EXPECT_FALSE(histogram_vote({1, 2, NAN}).ok);
}

TEST(Epipolar, GivenSyntheticViewsRotatedByKnownYaw_ThenYawAndDisplacementRecovered) {
  const double f = 700.0;
  cv::RNG rng(11);
  for (double yaw_deg : {-6.0, -1.5, 2.0, 5.0}) {
    const double yaw = yaw_deg * CV_PI / 180.0;
    // x2 = R x1 + t with R a rotation about y; t a small forward step.
    const cv::Matx33d R(std::cos(yaw), 0, std::sin(yaw), 0, 1, 0, -std::sin(yaw), 0, std::cos(yaw));
    const cv::Vec3d t(0.05, 0.0, -0.5);
    std::vector<cv::Point2f> p1, p2;
    for (int i = 0; i < 200; ++i) {
      const cv::Vec3d X(rng.uniform(-8.0, 8.0), rng.uniform(-2.0, 2.0), rng.uniform(6.0, 30.0));
      const cv::Vec3d Y = R * X + t;
      p1.emplace_back(static_cast<float>(f * X[0] / X[2] + 512), static_cast<float>(f * X[1] / X[2] + 192));
      p2.emplace_back(static_cast<float>(f * Y[0] / Y[2] + 512), static_cast<float>(f * Y[1] / Y[2] + 192));
    }
    EpipolarConfig cfg;
    cfg.focal_px = f;
    const auto r = epipolar_heading(p1, p2, cv::Size(1024, 384), cfg);
    ASSERT_TRUE(r.ok) << yaw_deg;
    EXPECT_NEAR(r.yaw_rad * 180.0 / CV_PI, yaw_deg, 0.3) << yaw_deg;
    EXPECT_NEAR(r.displacement_px, f * std::tan(yaw), 4.0);
  }
  EXPECT_FALSE(epipolar_heading({{1, 1}}, {{2, 2}}, cv::Size(100, 100)).ok);
}

TEST(Heading, GivenRealPairWithKnownOffset_WhenMatchingAndVoting_ThenDisplacementWithin35px) {
  // stromovka location 1, month 1 vs month 2: ground truth +69 px (data README).
  std::ifstream gt(std::string(EXABOT_SHARED_DIR) + "/data/stromovka/ground_truth/location_1.txt");
  float m00, m01;
  ASSERT_TRUE(gt >> m00 >> m01);
  const cv::Mat a = load_gray("0101"), b = load_gray("0201");
  auto det = make_detector("star");
  auto ext = make_extractor("brief");
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  det->detect(a, ka, 1000);
  det->detect(b, kb, 1000);
  ext->compute(a, ka, da);
  ext->compute(b, kb, db);
  std::vector<float> dx;
  for (const auto& m : match_ratio(da, db, cv::NORM_HAMMING)) dx.push_back(kb[m.trainIdx].pt.x - ka[m.queryIdx].pt.x);
  const auto r = histogram_vote(dx);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.displacement_px, m01, 35.0f);
}

TEST(EpipolarConfig, GivenInvalidFields_ThenValidateThrowsNamingTheField) {
  EpipolarConfig c;
  EXPECT_NO_THROW(c.validate());
  c.focal_px = 0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = EpipolarConfig{};
  c.ransac_confidence = 1.0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = EpipolarConfig{};
  c.min_matches = 5;
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("min_matches"), std::string::npos);
  }
}

}  // namespace
}  // namespace exabot::features
