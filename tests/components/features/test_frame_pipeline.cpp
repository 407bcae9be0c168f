// The frame pipeline (CLAHE, one detection, every descriptor channel at the same keypoints).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "exabot/features/frame_pipeline.hpp"
#include "test_util.hpp"

namespace exabot::features {
namespace {

TEST(FramePipeline, GivenTwoChannelsThenBothAreDescribedAtTheKeypointsOfOneDetection) {
  const cv::Mat gray = test::load_gray("0101");
  FramePipelineConfig c;
  c.extractors = {"brief", "grief_vote"};
  c.max_features = 500;
  FramePipeline p(c);
  p.process(gray);
  ASSERT_EQ(p.channel_count(), 2U);
  EXPECT_EQ(p.channel_name(0), "star_brief32");
  EXPECT_EQ(p.channel_name(1), "star_grief_vote32");
  EXPECT_TRUE(p.binary32());
  const auto& a = p.channels()[0];
  const auto& b = p.channels()[1];
  ASSERT_GT(a.keypoints.size(), 100U);
  ASSERT_EQ(a.keypoints.size(), b.keypoints.size()) << "same border rule for both BRIEF-family sets";
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) ASSERT_EQ(a.keypoints[i].pt, b.keypoints[i].pt);
  EXPECT_GT(cv::norm(a.descriptors, b.descriptors, cv::NORM_HAMMING), 0.0) << "different pair sets";
  // Each channel equals its own detector + extractor run (what the tools did before).
  auto det = make_detector("star");
  auto ext = make_extractor("grief_vote");
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  det->detect(gray, kps, 500);
  ext->compute(gray, kps, desc);
  ASSERT_EQ(kps.size(), b.keypoints.size());
  EXPECT_EQ(cv::norm(desc, b.descriptors, cv::NORM_HAMMING), 0.0);
}

TEST(FramePipeline, GivenClaheThenTheChannelsSeeTheEqualisedImage) {
  const cv::Mat gray = test::load_gray("0101");
  cv::Mat dim;
  gray.convertTo(dim, -1, 0.25, 10.0);  // low contrast
  FramePipelineConfig c;
  c.max_features = 100000;  // all detections
  FramePipeline plain(c);
  c.clahe_clip = 4.0;
  FramePipeline equalised(c);
  plain.process(dim);
  equalised.process(dim);
  EXPECT_GT(equalised.channels()[0].keypoints.size(), plain.channels()[0].keypoints.size());
  cv::Mat expected;
  apply_clahe(dim, expected, 4.0, 8);
  EXPECT_EQ(cv::norm(expected, equalised.preprocessed(), cv::NORM_INF), 0.0);
}

TEST(FramePipeline, GivenAKeptDetectionThenDescribingItWithAnyExtractorEqualsProcess) {
  // GIVEN a CLAHE pipeline and two frames detected one after the other (kept, as
  // exabot_feature_eval keeps the detections of a whole data set)
  const cv::Mat first = test::load_gray("0101");
  const cv::Mat second = test::load_gray("0201");
  FramePipelineConfig c;
  c.clahe_clip = 4.0;
  c.max_features = 800;
  c.extractors = {"grief_vote"};
  FramePipeline p(c);
  FrameDetection d_first, d_second;
  p.detect(first, d_first);
  p.detect(second, d_second);
  // WHEN the first detection is described with an extractor that is not one of the pipeline's
  auto ext = make_extractor("grief_vote");
  ChannelFeatures described;
  FramePipeline::describe(d_first, *ext, described);
  // THEN it equals process() of that frame: same keypoints, same descriptors (the second
  // detection did not overwrite the first one's image)
  p.process(first);
  const ChannelFeatures& expected = p.channels()[0];
  ASSERT_GT(expected.keypoints.size(), 100U);
  ASSERT_EQ(described.keypoints.size(), expected.keypoints.size());
  for (std::size_t i = 0; i < expected.keypoints.size(); ++i) ASSERT_EQ(described.keypoints[i].pt, expected.keypoints[i].pt);
  EXPECT_EQ(cv::norm(described.descriptors, expected.descriptors, cv::NORM_HAMMING), 0.0);
  EXPECT_EQ(cv::norm(d_first.image, p.preprocessed(), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(d_first.image, d_second.image, cv::NORM_INF), 0.0);
  // AND the detection keeps every keypoint (describing drops border ones from the channel only)
  EXPECT_LE(d_first.keypoints.size(), 800U);
  EXPECT_GE(d_first.keypoints.size(), described.keypoints.size());
}

TEST(FramePipeline, GivenInvalidSettingsThenConfigErrorNamesTheField) {
  auto fails = [](FramePipelineConfig c, const std::string& field) {
    try {
      FramePipeline p(c);
      ADD_FAILURE() << field << " not rejected";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  FramePipelineConfig c;
  c.extractors.clear();
  fails(c, "extractors");
  c = {};
  c.max_features = 0;
  fails(c, "max_features");
  c = {};
  c.clahe_clip = -1.0;
  fails(c, "clahe_clip");
  c = {};
  c.clahe_tiles = 0;
  fails(c, "clahe_tiles");
  c = {};
  c.extractors = {"nope"};
  fails(c, "extractor name");
}

}  // namespace
}  // namespace exabot::features
