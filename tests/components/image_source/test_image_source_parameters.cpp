// image_source's rate_hz changed at run time over the ROS 2 parameter service (issue 17), on
// simulated time so that the frames' stamps say exactly when the timer fired: 10 Hz (one frame
// per 100 ms step), then set to 20 Hz: one frame per 50 ms step, stamped on the new period; an
// out-of-range rate is refused with the range and the rate stays.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <future>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "exabot/executor/service.hpp"
#include "exabot/testkit/harness.hpp"

using namespace exabot;
using namespace std::chrono_literals;
namespace PT = rcl_interfaces::msg::ParameterType_Constants;

namespace exabot::image_source_param_test {

class RateClient : public Component {
 public:
  explicit RateClient(Context& ctx)
      : set(ctx.create_client<rcl_interfaces::srv::SetParameters>("/image_source/set_parameters")) {}
  Client<rcl_interfaces::srv::SetParameters>::SharedPtr set;
};

}  // namespace exabot::image_source_param_test

EXABOT_REGISTER_TESTING_COMPONENT(exabot::image_source_param_test::RateClient)

namespace {

// A folder of 40 small frames.
std::string frames_folder() {
  char tmpl[] = "/tmp/exabot_image_source_rate_XXXXXX";
  const char* made = mkdtemp(tmpl);
  const std::string dir = made != nullptr ? made : "/tmp";
  for (int k = 0; k < 40; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "/frame_%03d.png", k);
    cv::imwrite(dir + name, cv::Mat(48, 64, CV_8UC3, cv::Scalar(k, 2 * k, 3 * k)));
  }
  return dir;
}

rcl_interfaces::msg::SetParametersResult set_rate(image_source_param_test::RateClient& c, double hz) {
  rcl_interfaces::srv::SetParameters_Request rq;
  rcl_interfaces::msg::Parameter p;
  p.name("rate_hz");
  p.value().type(PT::PARAMETER_DOUBLE);
  p.value().double_value(hz);
  rq.parameters({p});
  auto promise = std::make_shared<std::promise<rcl_interfaces::msg::SetParametersResult>>();
  auto future = promise->get_future();
  c.set->call_async(rq, [promise](std::shared_ptr<const rcl_interfaces::srv::SetParameters_Response> r) {
    promise->set_value(r->results().empty() ? rcl_interfaces::msg::SetParametersResult() : r->results()[0]);
  });
  rcl_interfaces::msg::SetParametersResult none;
  none.reason("no response");
  return future.wait_for(10s) == std::future_status::ready ? future.get() : none;
}

}  // namespace

TEST(ImageSourceParameters, GivenSimulatedTime_WhenRateHzIsSetTo20_ThenFramesComeEvery50ms) {
  exabot::testing::HarnessOptions options;
  options.use_sim_time = true;
  const int64_t t0 = options.start_time_ns;
  exabot::testing::Harness h({.name = "image_source", .library = EXABOT_IMAGE_SOURCE_LIB,
                              .cls = "exabot::image_source::ImageSource",
                              .parameters = "{path: " + frames_folder() + ", rate_hz: 10}",
                              .remappings = "{image_raw: /camera/image_raw}"},
                             "{image_sub: [/camera/image_raw]}", options);
  Executor client_ex(exabot::testing::one_component("client", "builtin", "exabot::image_source_param_test::RateClient", "{}"));
  client_ex.start();
  auto& client = *dynamic_cast<image_source_param_test::RateClient*>(client_ex.component("client"));
  ASSERT_TRUE(h.wait_matched());
  ASSERT_TRUE(client.set->wait_for_service(10s));

  // A frame stamped exactly `t_ns` (the timer fired at that simulated time).
  auto frame_at = [&](int64_t t_ns) {
    return h.wait_for<sensor_msgs::msg::Image>("/camera/image_raw", [&](const sensor_msgs::msg::Image& m) {
      return Time::from_msg(m.header().stamp()).ns == t_ns;
    }) != nullptr;
  };
  // GIVEN 10 Hz: one frame per 100 ms step.
  for (int k = 1; k <= 2; ++k) {
    ASSERT_TRUE(h.set_time(t0 + k * 100'000'000));
    ASSERT_TRUE(frame_at(t0 + k * 100'000'000)) << "10 Hz frame " << k;
  }
  // WHEN rate_hz is set to 20 at t0 + 200 ms THEN a frame every 50 ms from there.
  const auto ok = set_rate(client, 20.0);
  ASSERT_TRUE(ok.successful()) << ok.reason();
  const int64_t changed = t0 + 200'000'000;
  for (int k = 1; k <= 4; ++k) {
    ASSERT_TRUE(h.set_time(changed + k * 50'000'000));
    ASSERT_TRUE(frame_at(changed + k * 50'000'000)) << "20 Hz frame " << k;
  }
  // An out-of-range rate is refused with the range; 20 Hz stays.
  const auto refused = set_rate(client, 1000.0);
  EXPECT_FALSE(refused.successful());
  EXPECT_EQ(refused.reason(), "parameter 'rate_hz': value 1000 is out of range [0.1, 240]");
  const int64_t after = changed + 4 * 50'000'000;
  ASSERT_TRUE(h.set_time(after + 50'000'000));
  EXPECT_TRUE(frame_at(after + 50'000'000));
  client_ex.shutdown();
}
