// Any detector pairs with any extractor by name; configuration errors are typed and named.
#include "exabot/features/features.hpp"
#include "test_util.hpp"

namespace exabot::features {
namespace {

using test::load_gray;

TEST(Factory, GivenEveryDetectorAndExtractor_WhenCombined_ThenRowsMatchKeypointsAndTypesMatchNorm) {
  const cv::Mat g = load_gray("0903")(cv::Rect(200, 0, 400, 384)).clone();
  for (const auto& dn : detector_names()) {
    auto det = make_detector(dn);
    std::vector<cv::KeyPoint> base;
    det->detect(g, base, 150);
    EXPECT_GT(base.size(), 20u) << dn;
    EXPECT_LE(base.size(), 150u) << dn;
    for (std::size_t i = 1; i < base.size(); ++i) EXPECT_GE(base[i - 1].response, base[i].response) << dn;
    for (const auto& en : extractor_names()) {
      auto ext = make_extractor(en);
      std::vector<cv::KeyPoint> kps = base;
      cv::Mat d;
      ext->compute(g, kps, d);
      EXPECT_EQ(d.rows, static_cast<int>(kps.size())) << dn << "+" << en;
      EXPECT_GT(d.rows, 0) << dn << "+" << en;
      if (ext->norm_type() == cv::NORM_L2) {
        EXPECT_EQ(d.type(), CV_32F) << en;
      } else {
        EXPECT_EQ(d.type(), CV_8U) << en;
      }
      EXPECT_EQ(static_cast<int>(d.cols * d.elemSize()), ext->descriptor_bytes()) << en;
    }
  }
}

TEST(Factory, GivenUnknownNames_ThenConfigErrorNamesThem) {
  try {
    make_detector("surf2");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("surf2"), std::string::npos);
  }
  EXPECT_THROW(make_extractor("freak"), ConfigError);
  ExtractorConfig ec;
  ec.grief_pairs_file = "/nonexistent/pairs.inc";
  EXPECT_THROW(make_extractor("grief", ec), PairSetError);
}

TEST(DetectorConfig, GivenInvalidFields_ThenValidateThrowsNamingTheField) {
  const auto expect_field = [](DetectorConfig c, const std::string& field) {
    try {
      c.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
    EXPECT_THROW(make_detector("star", c), ConfigError);
  };
  DetectorConfig c;
  EXPECT_NO_THROW(c.validate());
  c.star_max_size_px = 47;
  expect_field(c, "star_max_size_px");
  c = {};
  c.star_response_threshold = -1;
  expect_field(c, "star_response_threshold");
  c = {};
  c.star_line_threshold_projected = 0;
  expect_field(c, "star_line_threshold_projected");
  c = {};
  c.star_line_threshold_binarized = -2;
  expect_field(c, "star_line_threshold_binarized");
  c = {};
  c.star_suppress_nonmax_size_px = 4;
  expect_field(c, "star_suppress_nonmax_size_px");
  c = {};
  c.surf_octaves = 0;
  expect_field(c, "surf_octaves");
  c = {};
  c.fast_threshold = 0;
  expect_field(c, "fast_threshold");
}

TEST(Star, GivenSmallerMaxSize_WhenDetecting_ThenNoKeypointLargerThanIt) {
  DetectorConfig c;
  c.star_max_size_px = 17;
  auto det = make_detector("star", c);
  std::vector<cv::KeyPoint> kps;
  det->detect(load_gray("0101"), kps, 500);
  ASSERT_FALSE(kps.empty());
  for (const auto& k : kps) EXPECT_LE(k.size, 17.0f);
}

}  // namespace
}  // namespace exabot::features
