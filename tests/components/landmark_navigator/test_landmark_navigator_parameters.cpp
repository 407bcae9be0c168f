// landmark_navigator's runtime parameters over the ROS 2 parameter services (issue 17): while it
// follows a taught segment, a new steering gain set over /landmark_navigator/set_parameters
// changes omega = c x mode on /cmd_vel from the next frame on; an out-of-range gain, a read-only
// parameter and a turn gain the drive cannot follow are refused with the reason, and the gain
// then stays what it was. Real Fast DDS between three executors (navigator, probe, client).
#include <gtest/gtest.h>

#include <stdlib.h>

#include <cmath>
#include <future>
#include <thread>

#include "exabot/executor/service.hpp"
#include "exabot/features/features.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/teach_replay/teacher.hpp"
#include "exabot/testkit/service_call.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/eventually.hpp"
#include "exabot/testkit/test_domain.hpp"
#include "test_frames.hpp"

using namespace exabot;
using namespace std::chrono_literals;
using exabot::testing::eventually;
namespace PT = rcl_interfaces::msg::ParameterType_Constants;

namespace exabot::nav_param_test {

// Clients of the navigator's set_parameters and get_parameters.
class ParamClient : public Component {
 public:
  explicit ParamClient(Context& ctx)
      : set(ctx.create_client<rcl_interfaces::srv::SetParameters>("/landmark_navigator/set_parameters")),
        get(ctx.create_client<rcl_interfaces::srv::GetParameters>("/landmark_navigator/get_parameters")) {}
  Client<rcl_interfaces::srv::SetParameters>::SharedPtr set;
  Client<rcl_interfaces::srv::GetParameters>::SharedPtr get;
};

}  // namespace exabot::nav_param_test

EXABOT_REGISTER_TESTING_COMPONENT(exabot::nav_param_test::ParamClient)

namespace {

const std::string kLib = EXABOT_NAVIGATOR_LIB;
constexpr int kMaxFeatures = 1000;
constexpr double kStepM = 0.2;
constexpr int kFrames = 8;
constexpr double kAzimuth = 0.5;  // rad: the taught segment's heading

cv::Mat gray(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

// A map of season_00 frames 0..kFrames-1 at kStepM per frame, heading kAzimuth (STAR + BRIEF,
// the navigator's defaults).
std::string taught_map() {
  char tmpl[] = "/tmp/exabot_nav_params_XXXXXX";
  const char* made = mkdtemp(tmpl);
  const std::string dir = std::string(made != nullptr ? made : "/tmp") + "/map";
  auto detector = features::make_detector("star");
  auto extractor = features::make_extractor("brief");
  teach_replay::Mapper mapper;
  mapper.command(teach_replay::TeachCommand::kStartSegment, 0.0, kAzimuth);
  for (int i = 0; i < kFrames; ++i) {
    const cv::Mat g = gray(exabot::testing::season_frame("season_00", i, 1.0));
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    detector->detect(g, kps, kMaxFeatures);
    extractor->compute(g, kps, desc);
    mapper.process(kps, desc, kStepM * i);
  }
  mapper.command(teach_replay::TeachCommand::kEndSegment, kStepM * (kFrames - 1), kAzimuth);
  maps::save_map(mapper.map(), dir);
  return dir;
}

// Taught frame `i` moved `shift_px` to the right: the map's landmarks lie at -shift (mode).
cv::Mat shifted(int i, double shift_px) {
  cv::Mat frame = exabot::testing::season_frame("season_00", i, 1.0);
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, shift_px, 0, 1, 0);
  cv::warpAffine(frame, frame, m, frame.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return frame;
}

int64_t stamp(int step) { return int64_t{1000000000} + int64_t{50000000} * step; }

using exabot::testing::call_service;

// The result of setting one double (or string) parameter over set_parameters.
rcl_interfaces::msg::SetParametersResult set_one(nav_param_test::ParamClient& c, const std::string& name,
                                                 const ParamValue& value) {
  rcl_interfaces::srv::SetParameters_Request rq;
  rcl_interfaces::msg::Parameter p;
  p.name(name);
  p.value().type(std::holds_alternative<double>(value) ? PT::PARAMETER_DOUBLE : PT::PARAMETER_STRING);
  if (const auto* d = std::get_if<double>(&value)) p.value().double_value(*d);
  if (const auto* s = std::get_if<std::string>(&value)) p.value().string_value(*s);
  rq.parameters({p});
  const auto rs = call_service(*c.set, rq);
  rcl_interfaces::msg::SetParametersResult r;
  r.reason("no response from set_parameters");
  if (rs != nullptr && rs->results().size() == 1) r = rs->results()[0];
  return r;
}

double get_double(nav_param_test::ParamClient& c, const std::string& name) {
  rcl_interfaces::srv::GetParameters_Request rq;
  rq.names({name});
  const auto rs = call_service(*c.get, rq);
  return rs != nullptr && rs->values().size() == 1 ? rs->values()[0].double_value() : -1.0;
}

}  // namespace

TEST(LandmarkNavigatorParameters, GivenAFollowedSegment_WhenTheSteeringGainIsSetOverTheService_ThenCmdVelUsesIt) {
  exabot::testing::claim_domain();
  const std::string map = taught_map();
  // A drive that needs 0.1 rad/s to turn in place: the turn gain x tolerance must stay above it.
  Executor nav(exabot::testing::one_component(
      "landmark_navigator", kLib, "exabot::landmark_navigator::LandmarkNavigator",
      "{map_path: " + map + ", max_features: " + std::to_string(kMaxFeatures) +
          ", odom_wait_ms: 2000, min_turn_speed_radps: 0.1, turn_gain_per_s: 4.0}",
      "{image_raw: /camera/image_raw, odom: /odom, cmd_vel: /landmark_navigator/cmd_vel}"));
  Executor probe_ex(exabot::testing::one_component(
      "probe", "builtin", "exabot::testing::DdsProbe",
      "{image_pub: [/camera/image_raw], odom_pub: [/odom], twist_sub: [/landmark_navigator/cmd_vel], "
      "nav_status_sub: [/landmark_navigator/status]}"));
  Executor client_ex(exabot::testing::one_component("client", "builtin", "exabot::nav_param_test::ParamClient", "{}"));
  nav.start();
  probe_ex.start();
  client_ex.start();
  auto& probe = *dynamic_cast<exabot::testing::DdsProbe*>(probe_ex.component("probe"));
  auto& client = *dynamic_cast<nav_param_test::ParamClient*>(client_ex.component("client"));
  auto& status = probe.nav_status["/landmark_navigator/status"];
  auto& cmd = probe.twists["/landmark_navigator/cmd_vel"];
  ASSERT_TRUE(eventually([&] {
    return probe.image_pub["/camera/image_raw"]->subscription_count() > 0 &&
           probe.odom_pub["/odom"]->subscription_count() > 0 &&
           probe.publishers_of["/landmark_navigator/status"]() > 0 &&
           probe.publishers_of["/landmark_navigator/cmd_vel"]() > 0;
  }));
  ASSERT_TRUE(client.set->wait_for_service(10s) && client.get->wait_for_service(10s));
  std::this_thread::sleep_for(300ms);  // the navigator's writers learn of the probe's readers a little later

  // The status of the frame stamped `t`, once it came.
  auto status_of = [&](int64_t t) {
    std::shared_ptr<const exabot_msgs::msg::LandmarkNavStatus> found;
    eventually([&] {
      for (const auto& s : status.copy()) {
        if (Time::from_msg(s->header().stamp()).ns == t) found = s;
      }
      return found != nullptr;
    }, 15000ms);
    return found;
  };
  int step = 0;
  // A frame at taught distance i, shifted 60 px: mode about -60 px.
  auto frame = [&](int i) {
    const int64_t t = stamp(step++);
    const double d = kStepM * i;
    probe.odom_pub["/odom"]->publish(
        exabot::testing::odom_message(t, d * std::cos(kAzimuth), d * std::sin(kAzimuth), kAzimuth));
    probe.image_pub["/camera/image_raw"]->publish(exabot::testing::image_message(shifted(i, 60.0), t));
    return status_of(t);
  };
  // GIVEN the robot on the taught heading: it follows the segment with the default gain 0.002.
  probe.odom_pub["/odom"]->publish(exabot::testing::odom_message(stamp(step++), 0.0, 0.0, kAzimuth));
  auto s = frame(1);
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->state(), "following");
  EXPECT_NEAR(s->mode_px(), -60.0, 5.0);
  EXPECT_NEAR(s->angular_cmd(), 0.002 * s->mode_px(), 1e-6);

  // WHEN the steering gain is set to 0.001 over the parameter service
  const auto ok = set_one(client, "steering_gain_radps_per_px", 0.001);
  ASSERT_TRUE(ok.successful()) << ok.reason();
  EXPECT_EQ(get_double(client, "steering_gain_radps_per_px"), 0.001);
  // THEN the next frame steers with omega = 0.001 x mode, on the status and on /cmd_vel.
  s = frame(2);
  ASSERT_NE(s, nullptr);
  ASSERT_NE(s->mode_px(), 0.0F);
  const double expected = 0.001 * s->mode_px();
  EXPECT_NEAR(s->angular_cmd(), expected, 1e-6);
  EXPECT_TRUE(eventually([&] { return std::abs(cmd.last()->angular().z() - expected) < 1e-6; }))
      << "cmd_vel " << cmd.last()->angular().z() << " vs 0.001 x mode " << expected;

  // WHEN an out-of-range gain is set THEN it is refused with the range, and 0.001 stays.
  const auto out_of_range = set_one(client, "steering_gain_radps_per_px", 5.0);
  EXPECT_FALSE(out_of_range.successful());
  EXPECT_EQ(out_of_range.reason(), "parameter 'steering_gain_radps_per_px': value 5 is out of range [0, 1]");
  // A read-only parameter names how to change it; a turn gain whose smallest turn (2 x 0.03
  // rad/s) the drive cannot make is refused by the table's rule, naming the key.
  const auto read_only = set_one(client, "map_path", std::string("/elsewhere"));
  EXPECT_FALSE(read_only.successful());
  EXPECT_EQ(read_only.reason(),
            "parameter 'map_path' is read-only: read once at start: restart with --set landmark_navigator.map_path=VALUE");
  const auto stalls = set_one(client, "turn_gain_per_s", 2.0);
  EXPECT_FALSE(stalls.successful());
  EXPECT_EQ(stalls.reason().rfind("turn_gain_per_s: ", 0), 0u) << stalls.reason();
  EXPECT_NE(stalls.reason().find("min_turn_speed_radps"), std::string::npos) << stalls.reason();
  EXPECT_EQ(get_double(client, "steering_gain_radps_per_px"), 0.001);
  EXPECT_EQ(get_double(client, "turn_gain_per_s"), 4.0);
  s = frame(3);
  ASSERT_NE(s, nullptr);
  EXPECT_NEAR(s->angular_cmd(), 0.001 * s->mode_px(), 1e-6) << "the refused gain never reached the navigator";

  client_ex.shutdown();
  probe_ex.shutdown();
  nav.shutdown();
}
