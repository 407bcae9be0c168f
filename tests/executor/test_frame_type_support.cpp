// BoundedFrameTypeSupport: the Image type declared bounded for data sharing keeps the wire
// format of the generated type and refuses (never truncates) a frame over its bound.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "../../executor/src/frame_type_support.hpp"
#include "sensor_msgs/msg/ImagePubSubTypes.h"

namespace {

using exabot::detail::BoundedFrameTypeSupport;
using eprosima::fastrtps::rtps::SerializedPayload_t;

sensor_msgs::msg::Image frame(uint32_t width, uint32_t height) {
  sensor_msgs::msg::Image im;
  im.width(width);
  im.height(height);
  im.encoding("rgb8");
  im.step(width * 3);
  im.header().frame_id("camera");
  im.data().resize(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i < im.data().size(); ++i) im.data()[i] = static_cast<uint8_t>(i * 7);
  return im;
}

TEST(BoundedFrameTypeSupport, GivenAFrameWithinTheBound_ThenItsBytesAreThoseOfTheGeneratedType) {
  BoundedFrameTypeSupport bounded(new sensor_msgs::msg::ImagePubSubType(), 1u << 20);
  sensor_msgs::msg::ImagePubSubType plain;
  EXPECT_STREQ(bounded.getName(), plain.getName());
  EXPECT_TRUE(bounded.is_bounded());
  EXPECT_FALSE(plain.is_bounded());
  EXPECT_EQ(bounded.m_typeSize, 1u << 20);

  sensor_msgs::msg::Image im = frame(320, 240);
  SerializedPayload_t a(bounded.getSerializedSizeProvider(&im)()), b(plain.getSerializedSizeProvider(&im)());
  ASSERT_TRUE(bounded.serialize(&im, &a));
  ASSERT_TRUE(plain.serialize(&im, &b));
  ASSERT_EQ(a.length, b.length);
  EXPECT_EQ(0, std::memcmp(a.data, b.data, a.length));

  sensor_msgs::msg::Image back;
  ASSERT_TRUE(bounded.deserialize(&a, &back));
  EXPECT_EQ(back, im);
}

TEST(BoundedFrameTypeSupport, GivenAFrameOverTheBound_ThenSerializeRefusesIt) {
  BoundedFrameTypeSupport bounded(new sensor_msgs::msg::ImagePubSubType(), 100u * 1000u);
  sensor_msgs::msg::Image small = frame(100, 100);  // 30,000 bytes of pixels
  sensor_msgs::msg::Image large = frame(200, 200);  // 120,000 bytes: over the bound
  SerializedPayload_t p(200u * 1000u);
  EXPECT_TRUE(bounded.serialize(&small, &p));
  SerializedPayload_t q(200u * 1000u);
  EXPECT_FALSE(bounded.serialize(&large, &q));
}

}  // namespace
