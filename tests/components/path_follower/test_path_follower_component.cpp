#include <opencv2/imgcodecs.hpp>
// The path_follower component with a real participant: images in, commands, detections and the
// debug overlay out; bad frames rejected once with a reason; no path means no motion.
#include <gtest/gtest.h>

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "../../executor/test_support.hpp"
#include "exabot/executor/component.hpp"
#include "exabot/executor/executor.hpp"
#include "synthetic_scene.hpp"

using namespace exabot;
using namespace std::chrono_literals;

namespace exabot::testing {

// Publishes frames handed to it by the test and records what path_follower answers.
class PathProbe : public Component {
 public:
  explicit PathProbe(Context& ctx) {
    image_pub_ = ctx.create_publisher<sensor_msgs::msg::Image>("/camera/image_raw", QoS::camera());
    cmd_sub_ = ctx.create_subscription<geometry_msgs::msg::Twist>(
        "/cmd_vel", QoS::default_profile(), [this](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
          std::lock_guard<std::mutex> lock(mutex);
          cmds.push_back(*m);
        });
    det_sub_ = ctx.create_subscription<exabot_msgs::msg::PathDetection>(
        "/path_follower/detection", QoS::default_profile(), [this](std::shared_ptr<const exabot_msgs::msg::PathDetection> m) {
          std::lock_guard<std::mutex> lock(mutex);
          detections.push_back(*m);
        });
    debug_sub_ = ctx.create_subscription<sensor_msgs::msg::Image>(
        "/path_follower/debug_image", QoS::camera(), [this](std::shared_ptr<const sensor_msgs::msg::Image>) { ++debug_images; });
  }
  void send(const cv::Mat& bgr, const std::string& encoding = "rgb8") {
    auto m = std::make_shared<sensor_msgs::msg::Image>();
    m->width(static_cast<uint32_t>(bgr.cols));
    m->height(static_cast<uint32_t>(bgr.rows));
    m->encoding(encoding);
    m->step(static_cast<uint32_t>(bgr.cols * 3));
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    m->data().assign(rgb.data, rgb.data + rgb.total() * 3);
    image_pub_->publish(std::shared_ptr<const sensor_msgs::msg::Image>(m));
  }
  std::size_t detection_count() {
    std::lock_guard<std::mutex> lock(mutex);
    return detections.size();
  }
  std::mutex mutex;
  std::vector<geometry_msgs::msg::Twist> cmds;
  std::vector<exabot_msgs::msg::PathDetection> detections;
  std::atomic<int> debug_images{0};

 private:
  Publisher<sensor_msgs::msg::Image>::SharedPtr image_pub_;
  Subscription<geometry_msgs::msg::Twist>::SharedPtr cmd_sub_;
  Subscription<exabot_msgs::msg::PathDetection>::SharedPtr det_sub_;
  Subscription<sensor_msgs::msg::Image>::SharedPtr debug_sub_;
};

}  // namespace exabot::testing

EXABOT_REGISTER_COMPONENT(exabot::testing::PathProbe)

namespace {

class PathFollowerComponent : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("ROS_DOMAIN_ID", "59", 1);
    ex_ = std::make_unique<Executor>(parse_composition(
        std::string("components:\n") +
            "  - name: path_follower\n    plugin: {library: " + EXABOT_PATH_FOLLOWER_LIB +
            ", class: exabot::path_follower::PathFollower}\n"
            "    parameters: {max_linear_m_s: 0.3, max_angular_rad_s: 0.8}\n"
            "    remappings: {image_raw: /camera/image_raw, cmd_vel: /cmd_vel}\n"
            "  - name: probe\n    plugin: {library: builtin, class: exabot::testing::PathProbe}\n",
        "path.yaml"));
    ex_->start();
    probe_ = dynamic_cast<exabot::testing::PathProbe*>(ex_->component("probe"));
  }
  void TearDown() override { ex_->shutdown(); }
  // Sends one frame and waits for its detection.
  exabot_msgs::msg::PathDetection roundtrip(const cv::Mat& bgr, const std::string& enc = "rgb8") {
    std::size_t before = probe_->detection_count();
    probe_->send(bgr, enc);
    EXPECT_TRUE(exabot::testing::eventually([&] { return probe_->detection_count() > before; }, 5000ms));
    std::lock_guard<std::mutex> lock(probe_->mutex);
    return probe_->detections.back();
  }
  geometry_msgs::msg::Twist last_cmd() {
    std::lock_guard<std::mutex> lock(probe_->mutex);
    return probe_->cmds.back();
  }
  std::unique_ptr<Executor> ex_;
  exabot::testing::PathProbe* probe_ = nullptr;
};

TEST_F(PathFollowerComponent, GivenPathBendingRight_ThenForwardAndClockwiseCommand) {
  auto scene = exabot::path_follower::test::make_scene({320, 240}, 80);
  auto det = roundtrip(scene.bgr);
  EXPECT_TRUE(det.found());
  EXPECT_EQ(det.status(), "ok");
  EXPECT_GT(det.middle_x().size(), 20u);
  EXPECT_EQ(det.step_names().size(), 9u);
  auto cmd = last_cmd();
  EXPECT_GT(cmd.linear().x(), 0.0);
  EXPECT_LE(cmd.linear().x(), 0.3);
  EXPECT_LT(cmd.angular().z(), 0.0) << "path on the right: turn clockwise";
  EXPECT_TRUE(exabot::testing::eventually([&] { return probe_->debug_images.load() > 0; }, 10000ms))
      << "someone subscribes to the overlay, so it is published";
}

TEST_F(PathFollowerComponent, GivenPathBendingLeft_ThenCounterClockwise) {
  auto det = roundtrip(exabot::path_follower::test::make_scene({320, 240}, -80).bgr);
  EXPECT_TRUE(det.found());
  EXPECT_GT(last_cmd().angular().z(), 0.0);
}

TEST_F(PathFollowerComponent, GivenBadFrames_ThenSkippedWithReasonAndZeroCommand) {
  auto det = roundtrip(exabot::path_follower::test::make_scene().bgr, "32FC1");
  EXPECT_FALSE(det.found());
  EXPECT_NE(det.status().find("bad_frame: encoding '32FC1'"), std::string::npos) << det.status();
  EXPECT_EQ(last_cmd().linear().x(), 0.0);
  det = roundtrip(cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_NE(det.status().find("smaller than"), std::string::npos) << det.status();
  // The next good frame is processed normally.
  EXPECT_TRUE(roundtrip(exabot::path_follower::test::make_scene().bgr).found());
}

TEST_F(PathFollowerComponent, GivenRealTrailFrame_ThenAPathIsFoundAndSpeedBounded) {
  cv::Mat trail = cv::imread(std::string(EXABOT_SHARED_DIR) + "/data/trails/trail_2.jpg");
  ASSERT_FALSE(trail.empty());
  cv::resize(trail, trail, {320, 240}, 0, 0, cv::INTER_AREA);
  auto det = roundtrip(trail);
  EXPECT_TRUE(det.found()) << det.status();
  EXPECT_GT(det.confidence(), 0.3f);
  auto cmd = last_cmd();
  EXPECT_GE(cmd.linear().x(), 0.0);
  EXPECT_LE(std::abs(cmd.angular().z()), 0.8);
}

// The far part of the path (from the horizon down to 60 % of the height) under a shadow that
// darkens it to 60 %, the near part (and the ROI) in the sun.
path_follower::test::Scene shadowed_far_path(int& shadow_bottom_row) {
  path_follower::test::Scene s = path_follower::test::make_scene();
  shadow_bottom_row = static_cast<int>(0.6 * s.bgr.rows);
  cv::Mat far = cv::Mat::zeros(s.path.size(), CV_8UC1);
  s.path.rowRange(s.horizon_row, shadow_bottom_row).copyTo(far.rowRange(s.horizon_row, shadow_bottom_row));
  cv::Mat darker;
  s.bgr.convertTo(darker, -1, 0.6);
  darker.copyTo(s.bgr, far);
  return s;
}

// Runs one frame through a path_follower with `params` (YAML flow map) and returns the
// farthest (smallest) row of its middle points, or -1 without a detection.
int farthest_middle_row(const cv::Mat& bgr, const std::string& params) {
  Executor ex(parse_composition(
      std::string("components:\n  - name: path_follower\n    plugin: {library: ") + EXABOT_PATH_FOLLOWER_LIB +
          ", class: exabot::path_follower::PathFollower}\n    parameters: " + params +
          "\n    remappings: {image_raw: /camera/image_raw, cmd_vel: /cmd_vel}\n"
          "  - name: probe\n    plugin: {library: builtin, class: exabot::testing::PathProbe}\n",
      "shadow.yaml"));
  ex.start();
  auto* probe = dynamic_cast<exabot::testing::PathProbe*>(ex.component("probe"));
  EXPECT_NE(probe, nullptr);
  if (probe == nullptr) return -1;
  probe->send(bgr);
  EXPECT_TRUE(exabot::testing::eventually([&] { return probe->detection_count() > 0; }, 5000ms));
  int row = -1;
  {
    std::lock_guard<std::mutex> lock(probe->mutex);
    if (!probe->detections.empty() && probe->detections.back().found()) {
      const auto& ys = probe->detections.back().middle_y();
      if (!ys.empty()) row = static_cast<int>(*std::min_element(ys.begin(), ys.end()));
    }
  }
  ex.shutdown();
  return row;
}

// GIVEN a straight path whose far part lies in a shadow (60 % brightness), the ROI in the sun
// WHEN the V variance floor of the path model is the core's default (800) or 12000
//      (model.classify_min_variance, tools/experiment's park setting)
// THEN with the default the shaded path is not path: the middle points end at the shadow;
//      with the large V floor they reach into the shadow towards the horizon.
TEST(PathFollowerParams, GivenShadowOverTheFarPath_WhenTheVFloorIsLarge_ThenTheShadedPathIsFollowed) {
  setenv("ROS_DOMAIN_ID", "59", 1);
  int shadow_bottom = 0;
  const auto scene = shadowed_far_path(shadow_bottom);
  const int tight = farthest_middle_row(scene.bgr, "{}");
  const int loose = farthest_middle_row(scene.bgr, "{model.classify_min_variance: [400.0, 400.0, 12000.0]}");
  std::fprintf(stderr, "shadow rows %d..%d: farthest middle point row %d (V floor 800), %d (V floor 12000)\n",
               scene.horizon_row, shadow_bottom, tight, loose);
  ASSERT_GE(tight, 0);
  ASSERT_GE(loose, 0);
  EXPECT_GE(tight, shadow_bottom - 5) << "the default model must not take the 40 % darker path for path";
  EXPECT_LT(loose, shadow_bottom - 30) << "the large V floor must keep the shaded path";
}

TEST(PathFollowerParams, GivenClassifyMinVarianceNotThreeValues_ThenRejectedWithItsName) {
  setenv("ROS_DOMAIN_ID", "59", 1);
  Executor ex(parse_composition(std::string("components:\n  - name: pf\n    plugin: {library: ") + EXABOT_PATH_FOLLOWER_LIB +
                                    ", class: exabot::path_follower::PathFollower}\n"
                                    "    parameters: {model.classify_min_variance: [400.0, 800.0]}\n",
                                "bad.yaml"));
  try {
    ex.load();
    FAIL() << "two values for H, S, V must be rejected";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("classify_min_variance"), std::string::npos) << e.what();
  }
}

TEST(PathFollowerParams, GivenOutOfRangeCoreParameter_ThenRejectedWithItsName) {
  setenv("ROS_DOMAIN_ID", "59", 1);
  Executor ex(parse_composition(std::string("components:\n  - name: pf\n    plugin: {library: ") + EXABOT_PATH_FOLLOWER_LIB +
                                    ", class: exabot::path_follower::PathFollower}\n    parameters: {blur.median_kernel_px: 4}\n",
                                "bad.yaml"));
  try {
    ex.load();
    FAIL() << "an even median kernel must be rejected";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("median_kernel"), std::string::npos) << e.what();
  }
}

}  // namespace
