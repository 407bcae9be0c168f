#include <gtest/gtest.h>

#include "exabot/image_conversion/image_conversion.hpp"

using namespace exabot::image_conversion;

namespace {

cv::Mat pattern() {
  cv::Mat bgr(4, 5, CV_8UC3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(uint8_t(10 * x), uint8_t(20 * y), uint8_t(x + y));
  return bgr;
}

TEST(ImageConversion, GivenBgrImage_WhenRoundTrippedThroughEachEncoding_ThenPixelsSurvive) {
  for (std::string enc : {"rgb8", "bgr8"}) {
    sensor_msgs::msg::Image msg;
    from_mat(pattern(), enc, msg);
    EXPECT_EQ(msg.step(), 15u);
    EXPECT_EQ(msg.data().size(), 60u);
    cv::Mat back;
    ASSERT_EQ(to_mat(msg, Target::Bgr, back), "");
    EXPECT_EQ(cv::norm(back, pattern(), cv::NORM_INF), 0.0) << enc;
  }
  sensor_msgs::msg::Image rgb;
  from_mat(pattern(), "rgb8", rgb);
  EXPECT_EQ(rgb.data()[3 * 2 + 0], 2u + 0u) << "R of pixel (2,0) first in rgb8";
}

TEST(ImageConversion, GivenMono8_ThenGreyAndBgrTargetsWork) {
  cv::Mat grey(3, 3, CV_8UC1, cv::Scalar(77));
  sensor_msgs::msg::Image msg;
  from_mat(grey, "mono8", msg);
  cv::Mat out;
  ASSERT_EQ(to_mat(msg, Target::Gray, out), "");
  EXPECT_EQ(out.type(), CV_8UC1);
  ASSERT_EQ(to_mat(msg, Target::Bgr, out), "");
  EXPECT_EQ(out.at<cv::Vec3b>(1, 1), cv::Vec3b(77, 77, 77));
}

TEST(ImageConversion, GivenMalformedMessages_ThenReasonNamesTheProblem) {
  sensor_msgs::msg::Image msg;
  from_mat(pattern(), "rgb8", msg);
  cv::Mat out;
  auto bad = msg;
  bad.encoding("32FC1");
  EXPECT_NE(to_mat(bad, Target::Bgr, out).find("encoding '32FC1'"), std::string::npos);
  bad = msg;
  bad.data().resize(10);
  EXPECT_NE(to_mat(bad, Target::Bgr, out).find("data size 10"), std::string::npos);
  bad = msg;
  bad.step(3);
  EXPECT_NE(to_mat(bad, Target::Bgr, out).find("step 3"), std::string::npos);
  bad = msg;
  bad.width(0);
  EXPECT_NE(to_mat(bad, Target::Bgr, out).find("empty frame"), std::string::npos);
}

TEST(ImageConversion, GivenPaddedRows_ThenStepIsRespected) {
  sensor_msgs::msg::Image msg;
  msg.width(2);
  msg.height(2);
  msg.encoding("mono8");
  msg.step(4);
  msg.data({1, 2, 99, 99, 3, 4, 99, 99});
  cv::Mat out;
  ASSERT_EQ(to_mat(msg, Target::Gray, out), "");
  EXPECT_EQ(out.at<uint8_t>(1, 0), 3);
  EXPECT_EQ(out.at<uint8_t>(1, 1), 4);
}

}  // namespace
