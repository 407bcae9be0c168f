// replay_common: extraction options (STAR settings, CLAHE, descriptor blur) and the mode of
// several feature channels voting into one histogram.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "replay_common.hpp"

namespace exabot::replay_eval {
namespace {

cv::Mat frame() {
  const std::string path = std::string(EXABOT_SHARED_DIR) + "/data/season_pair/season_00/000000010.jpg";
  cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(img.empty()) << "cannot read " << path;
  return img;
}

#if EXABOT_HAVE_FEATURES
TEST(FeatureExtractor, GivenAStarMaxSizeThenNoKeypointIsLarger) {
  const cv::Mat img = frame();
  FeatureExtractor plain("star", "brief", 3000);
  ExtractOptions small;
  small.star_max_size_px = 25;
  FeatureExtractor limited("star", "brief", 3000, small);
  const Features a = plain.extract(img);
  const Features b = limited.extract(img);
  ASSERT_GT(a.keypoints.size(), 500U);
  ASSERT_GT(b.keypoints.size(), 500U);
  const auto largest = [](const Features& f) {
    float m = 0.0F;
    for (const auto& k : f.keypoints) m = std::max(m, k.size);
    return m;
  };
  EXPECT_GT(largest(a), 25.0F) << "the default (45 px) uses larger scales";
  EXPECT_LE(largest(b), 25.0F);
}

TEST(FeatureExtractor, GivenALowContrastImageThenClaheRestoresKeypoints) {
  cv::Mat dull;
  frame().convertTo(dull, CV_8U, 0.2, 100.0);  // contrast / 5
  FeatureExtractor plain("star", "brief", 5000);
  ExtractOptions o;
  o.clahe_clip = 4.0;
  o.clahe_tiles = 4;
  FeatureExtractor equalised("star", "brief", 5000, o);
  const std::size_t n_plain = plain.extract(dull).keypoints.size();
  const std::size_t n_clahe = equalised.extract(dull).keypoints.size();
  EXPECT_GT(n_clahe, n_plain + n_plain / 2) << n_plain << " vs " << n_clahe;
}

TEST(FeatureExtractor, GivenDescriptorBlurThenKeypointsStayAndDescriptorsChange) {
  const cv::Mat img = frame();
  FeatureExtractor plain("star", "brief", 1000);
  ExtractOptions o;
  o.describe_blur_sigma = 1.5;
  FeatureExtractor blurred("star", "brief", 1000, o);
  const Features a = plain.extract(img);
  const Features b = blurred.extract(img);
  ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) ASSERT_EQ(a.keypoints[i].pt, b.keypoints[i].pt);
  int differing = 0;
  for (int r = 0; r < a.descriptors.rows; ++r) differing += cv::norm(a.descriptors.row(r), b.descriptors.row(r), cv::NORM_HAMMING) > 0;
  EXPECT_GT(differing, a.descriptors.rows / 2);
}
#endif

TEST(FeatureExtractor, GivenInvalidOptionsThenUsageErrors) {
  ExtractOptions o;
  o.clahe_clip = -1.0;
  EXPECT_THROW(FeatureExtractor("star", "brief", 100, o), UsageError);
  o = ExtractOptions{};
  o.clahe_tiles = 0;
  EXPECT_THROW(FeatureExtractor("star", "brief", 100, o), UsageError);
  o = ExtractOptions{};
  o.describe_blur_sigma = 50.0;
  EXPECT_THROW(FeatureExtractor("star", "brief", 100, o), UsageError);
  EXPECT_THROW(FeatureExtractor("star", "brief", 0), UsageError);
}

// A one-landmark-per-vote segment: landmark i has descriptor bytes fill[i] at (x[i], 50).
maps::LandmarkSegment segment_of(const std::vector<std::uint8_t>& fill, const std::vector<float>& x) {
  maps::LandmarkSegment s;
  s.length_m = 1.0;
  for (std::size_t i = 0; i < fill.size(); ++i) {
    maps::Landmark l;
    l.descriptor.fill(fill[i]);
    l.first_position = l.last_position = {x[i], 50.0F};
    l.last_distance_m = 1.0;
    s.landmarks.push_back(l);
  }
  return s;
}

Features features_of(const std::vector<std::uint8_t>& fill, const std::vector<float>& x) {
  Features f;
  f.descriptors = cv::Mat(static_cast<int>(fill.size()), 32, CV_8U);
  for (std::size_t i = 0; i < fill.size(); ++i) {
    f.keypoints.emplace_back(x[i], 50.0F, 7.0F);
    f.descriptors.row(static_cast<int>(i)).setTo(cv::Scalar(fill[i]));
  }
  return f;
}

TEST(CombinedMode, GivenTwoChannelsThenTheirVotesShareOneHistogram) {
  // Channel A alone: +10 and -40 tie, so the peak nearest 0 (+10) wins. Channel B votes -40
  // once; together -40 has two votes and wins. 0x33 rows are 128 bits from every landmark.
  teach_replay::ReplayConfig c;
  std::vector<teach_replay::SegmentReplayer> replayers;
  replayers.emplace_back(c);
  replayers.back().set_segment(segment_of({0x0F, 0xF0}, {110.0F, 260.0F}));
  replayers.emplace_back(c);
  replayers.back().set_segment(segment_of({0xCC}, {562.0F}));
  const Features a = features_of({0x0F, 0xF0, 0x33}, {100.0F, 300.0F, 700.0F});
  const Features b = features_of({0xCC, 0x33}, {600.0F, 800.0F});
  ASSERT_EQ(replayers[0].process(a.keypoints, a.descriptors, 0.5).status, teach_replay::ReplayStatus::kOk);
  ASSERT_EQ(replayers[1].process(b.keypoints, b.descriptors, 0.5).status, teach_replay::ReplayStatus::kOk);
  teach_replay::DisplacementHistogram scratch(c);
  const auto alone = combined_mode({replayers[0]}, {&a}, scratch);
  EXPECT_FLOAT_EQ(alone.mode_px, 10.0F);
  const auto both = combined_mode(replayers, {&a, &b}, scratch);
  ASSERT_TRUE(both.valid);
  EXPECT_FLOAT_EQ(both.mode_px, -39.0F);
  EXPECT_EQ(both.total_votes, 3);
  EXPECT_EQ(both.window_votes, 2);
}

}  // namespace
}  // namespace exabot::replay_eval
