// BRIEF / pair-set properties (thesis 6.5).
#include "exabot/features/features.hpp"
#include "exabot/features/matching.hpp"
#include "test_util.hpp"

#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace exabot::features {
namespace {

using test::load_gray;

// Golden values (see the test at the bottom for what they guard and how to regenerate).
constexpr int kGoldenRows = 50;
constexpr const char* kGoldenHash = "8e6bd2b5d1dcfddd";
constexpr const char* kGoldenFirstBytes = "113 77 246 146 18 199 60 245 ";

std::uint64_t fnv1a(const std::uint8_t* p, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

TEST(Brief, GivenConstantBrightnessOffset_WhenDescribing_ThenNoBitChanges) {
  const cv::Mat g = load_gray("0702");
  cv::Mat dark, bright;
  g.convertTo(dark, CV_8U, 200.0 / 255.0);  // 0..200, so +40 cannot saturate
  dark.convertTo(bright, CV_8U, 1.0, 40.0);
  auto det = make_detector("star");
  for (const char* name : {"brief16", "brief", "brief64", "grief"}) {
    auto ext = make_extractor(name);
    std::vector<cv::KeyPoint> ka, kb;
    det->detect(dark, ka, 500);
    kb = ka;
    cv::Mat da, db;
    ext->compute(dark, ka, da);
    ext->compute(bright, kb, db);
    ASSERT_GT(da.rows, 100) << name;
    ASSERT_EQ(da.rows, db.rows);
    EXPECT_EQ(cv::norm(da, db, cv::NORM_HAMMING), 0.0) << name;
  }
}

TEST(Brief, GivenVariants_WhenDescribing_ThenShorterDescriptorIsPrefixOfLonger) {
  const cv::Mat g = load_gray("0101");
  auto det = make_detector("star");
  std::vector<cv::KeyPoint> k16, k32, k64;
  det->detect(g, k16, 200);
  k32 = k64 = k16;
  cv::Mat d16, d32, d64;
  make_extractor("brief16")->compute(g, k16, d16);
  make_extractor("brief")->compute(g, k32, d32);
  make_extractor("brief64")->compute(g, k64, d64);
  ASSERT_EQ(d16.cols, 16);
  ASSERT_EQ(d32.cols, 32);
  ASSERT_EQ(d64.cols, 64);
  ASSERT_EQ(d16.rows, d64.rows);
  EXPECT_EQ(cv::norm(d16, d32.colRange(0, 16), cv::NORM_HAMMING), 0.0);
  EXPECT_EQ(cv::norm(d32, d64.colRange(0, 32), cv::NORM_HAMMING), 0.0);
}

TEST(Brief, GivenKeypointsNearTheBorder_WhenDescribing_ThenTheyAreRemovedAndRowsStayAligned) {
  const cv::Mat g = load_gray("0101");
  std::vector<cv::KeyPoint> kps = {cv::KeyPoint(5, 100, 7), cv::KeyPoint(500, 200, 7),
                                   cv::KeyPoint(500, g.rows - 3, 7), cv::KeyPoint(kBriefBorder, kBriefBorder, 7),
                                   cv::KeyPoint(g.cols - kBriefBorder - 1, 100, 7), cv::KeyPoint(g.cols - kBriefBorder, 100, 7)};
  cv::Mat d;
  make_extractor("brief")->compute(g, kps, d);
  ASSERT_EQ(kps.size(), 3u);
  EXPECT_EQ(d.rows, 3);
  EXPECT_EQ(kps[0].pt, cv::Point2f(500, 200));
  EXPECT_EQ(kps[1].pt, cv::Point2f(kBriefBorder, kBriefBorder));
  EXPECT_EQ(kps[2].pt, cv::Point2f(g.cols - kBriefBorder - 1, 100));
}

TEST(Brief, GivenTheStoredPairs_ThenTheyFollowTheGaussianSamplingAndStayInThePatch) {
  const PairSet p = brief_pairs(64);
  ASSERT_EQ(p.size(), 512u);
  double sum = 0, sum2 = 0;
  for (const auto& t : p) {
    for (int v : {t.x1, t.y1, t.x2, t.y2}) {
      EXPECT_LE(std::abs(v), kPairOffsetLimit);
      sum += v;
      sum2 += v * v;
    }
    EXPECT_FALSE(t.x1 == t.x2 && t.y1 == t.y2);
  }
  const double n = 4.0 * p.size(), mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 1.0);
  // sigma = S/5 = 9.6 px before truncation at +-19 px (about 2 sigma): about 8.3 after.
  EXPECT_NEAR(sd, 8.3, 0.8);
  EXPECT_EQ(brief_pairs(16), PairSet(p.begin(), p.begin() + 128));
  EXPECT_THROW(brief_pairs(24), ConfigError);
}

// Golden descriptors: BRIEF-32 of the 50 strongest STAR keypoints of a fixed image, hashed
// (FNV-1a over keypoint coordinates and descriptor bytes). This guards against unintended
// changes of the pair set, the smoothing kernel, the bit order or the detector. If such a change
// is deliberate, regenerate: print the hash below and replace the constant, and say why in the
// commit message (stored teach runs become incompatible).
TEST(Brief, GivenFixedImage_WhenDescribing_ThenDescriptorsEqualTheGoldenOnes) {
  const cv::Mat g = load_gray("0101");
  auto det = make_detector("star");
  auto ext = make_extractor("brief");
  std::vector<cv::KeyPoint> kps;
  det->detect(g, kps, 50);
  cv::Mat d;
  ext->compute(g, kps, d);
  ASSERT_EQ(d.rows, static_cast<int>(kps.size()));
  std::uint64_t h = 1469598103934665603ull;
  for (int i = 0; i < d.rows; ++i) {
    const std::int32_t xy[2] = {static_cast<std::int32_t>(kps[i].pt.x), static_cast<std::int32_t>(kps[i].pt.y)};
    h = fnv1a(reinterpret_cast<const std::uint8_t*>(xy), sizeof xy, h);
    h = fnv1a(d.ptr<std::uint8_t>(i), d.cols, h);
  }
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  EXPECT_EQ(d.rows, kGoldenRows);
  EXPECT_STREQ(hex, kGoldenHash);
  // First descriptor's first 8 bytes, readable in a failure message.
  std::string first;
  for (int b = 0; b < 8; ++b) first += std::to_string(d.at<std::uint8_t>(0, b)) + " ";
  EXPECT_EQ(first, kGoldenFirstBytes);
}

TEST(PairSet, GivenSavedSet_WhenLoaded_ThenIdenticalAndMalformedFilesThrow) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string path = (dir / "exabot_pairs_test.inc").string();
  const PairSet p = brief_pairs(32);
  save_pair_set(path, p);
  EXPECT_EQ(load_pair_set(path), p);
  {
    std::ofstream bad(path);
    bad << "{1, 2, 3},\n";
  }
  EXPECT_THROW(load_pair_set(path), PairSetError);
  {
    std::ofstream bad(path);
    bad << "{1, 2, 3, 40},\n";
  }
  EXPECT_THROW(load_pair_set(path), PairSetError);
  {
    std::ofstream bad(path);
    bad << "{1, 2, 3, 4},\n";  // 1 test: not a multiple of 8
  }
  EXPECT_THROW(load_pair_set(path), PairSetError);
  EXPECT_THROW(load_pair_set((dir / "does_not_exist_exabot.inc").string()), PairSetError);
  std::filesystem::remove(path);
  EXPECT_THROW(make_pair_extractor(PairSet(7, PairTest{1, 1, 2, 2}), "x"), ConfigError);
  EXPECT_THROW(make_pair_extractor(PairSet(8, PairTest{1, 1, 2, 30}), "x"), ConfigError);
}

}  // namespace
}  // namespace exabot::features
