#include <opencv2/imgcodecs.hpp>
// The path_follower component with a real participant: images in, commands, detections and the
// debug overlay out; bad frames rejected once with a reason; no path means no motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "../../executor/test_support.hpp"
#include "exabot/testkit/dds_probe.hpp"
#include "exabot/testkit/image_message.hpp"
#include "exabot/testkit/test_domain.hpp"
#include "exabot/path_follower/config.hpp"
#include "path_model_message.hpp"
#include "sim_frames.hpp"
#include "synthetic_scene.hpp"

using namespace exabot;
using namespace std::chrono_literals;

namespace {

// The probe beside path_follower: publishes the test's frames, records what path_follower answers.
const std::string kProbe =
    "  - name: probe\n    plugin: {library: builtin, class: exabot::testing::DdsProbe}\n"
    "    parameters: {image_pub: [/camera/image_raw], twist_sub: [/cmd_vel], "
    "path_detection_sub: [/path_follower/detection], image_sub: [/path_follower/debug_image]}\n";

// `bgr` as an Image of `encoding` carrying RGB bytes.
void send(exabot::testing::DdsProbe& probe, const cv::Mat& bgr, const std::string& encoding = "rgb8") {
  auto m = std::make_shared<sensor_msgs::msg::Image>();
  m->width(static_cast<uint32_t>(bgr.cols));
  m->height(static_cast<uint32_t>(bgr.rows));
  m->encoding(encoding);
  m->step(static_cast<uint32_t>(bgr.cols * 3));
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  m->data().assign(rgb.data, rgb.data + rgb.total() * 3);
  probe.image_pub["/camera/image_raw"]->publish(std::shared_ptr<const sensor_msgs::msg::Image>(m));
}

class PathFollowerComponent : public ::testing::Test {
 protected:
  void SetUp() override {
    exabot::testing::claim_domain();
    ex_ = std::make_unique<Executor>(parse_composition(
        std::string("components:\n") +
            "  - name: path_follower\n    plugin: {library: " + EXABOT_PATH_FOLLOWER_LIB +
            ", class: exabot::path_follower::PathFollower}\n"
            "    parameters: {max_linear_m_s: 0.3, max_angular_rad_s: 0.8}\n"
            "    remappings: {image_raw: /camera/image_raw, cmd_vel: /cmd_vel}\n" + kProbe,
        "path.yaml"));
    ex_->start();
    probe_ = &exabot::testing::probe_of(*ex_);
  }
  void TearDown() override { ex_->shutdown(); }
  // Sends one frame and waits for its detection.
  exabot_msgs::msg::PathDetection roundtrip(const cv::Mat& bgr, const std::string& enc = "rgb8") {
    auto& detections = probe_->path_detections["/path_follower/detection"];
    const std::size_t before = detections.size();
    send(*probe_, bgr, enc);
    EXPECT_TRUE(detections.wait_for(before + 1, 5000ms));
    auto last = detections.last();
    return last ? *last : exabot_msgs::msg::PathDetection{};
  }
  geometry_msgs::msg::Twist last_cmd() {
    auto last = probe_->twists["/cmd_vel"].last();
    return last ? *last : geometry_msgs::msg::Twist{};
  }
  std::unique_ptr<Executor> ex_;
  exabot::testing::DdsProbe* probe_ = nullptr;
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
  EXPECT_TRUE(probe_->images["/path_follower/debug_image"].wait_for(1, 10000ms))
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
          "\n    remappings: {image_raw: /camera/image_raw, cmd_vel: /cmd_vel}\n" + kProbe,
      "shadow.yaml"));
  ex.start();
  auto& probe = exabot::testing::probe_of(ex);
  auto& detections = probe.path_detections["/path_follower/detection"];
  send(probe, bgr);
  EXPECT_TRUE(detections.wait_for(1, 5000ms));
  int row = -1;
  const auto last = detections.last();
  if (last && last->found()) {
    const auto& ys = last->middle_y();
    if (!ys.empty()) row = static_cast<int>(*std::min_element(ys.begin(), ys.end()));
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
  exabot::testing::claim_domain();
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
  exabot::testing::claim_domain();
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
  exabot::testing::claim_domain();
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

// A path_follower composition with `params` (YAML flow map), loaded, not started.
std::unique_ptr<Executor> load_with(const std::string& params) {
  auto ex = std::make_unique<Executor>(parse_composition(
      std::string("components:\n  - name: pf\n    plugin: {library: ") + EXABOT_PATH_FOLLOWER_LIB +
          ", class: exabot::path_follower::PathFollower}\n    parameters: " + params + "\n",
      "params.yaml"));
  ex->load();
  return ex;
}

// GIVEN the core's parameter table WHEN the component is loaded THEN it declares every table
// entry (same key, default, range) in table order, then its own three parameters.
TEST(PathFollowerParams, GivenTheCoreTable_ThenEveryFieldIsAComponentParameter) {
  exabot::testing::claim_domain();
  const auto ex = load_with("{}");
  const auto params = ex->parameters();
  ASSERT_EQ(params.size(), 1u);
  const auto& declared = params.front().second;
  const auto& table = path_follower::path_follower_table().entries();
  ASSERT_EQ(declared.size(), table.size() + 3);
  for (std::size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(declared[i].name, table[i].key);
    EXPECT_EQ(declared[i].default_value, table[i].get(path_follower::PathFollowerConfig{})) << table[i].key;
    EXPECT_EQ(declared[i].info.min, table[i].info.min) << table[i].key;
    EXPECT_EQ(declared[i].info.max, table[i].info.max) << table[i].key;
  }
  EXPECT_EQ(declared[table.size()].name, "max_linear_m_s");
  EXPECT_EQ(declared[table.size() + 1].name, "max_angular_rad_s");
  EXPECT_EQ(declared[table.size() + 2].name, "min_width_px");
}

// GIVEN a field that had no component parameter before the table (horizon.erosion_size_px)
// WHEN set in a composition THEN it is taken; WHEN out of its range [1, 15] THEN the load is
// refused naming the key.
TEST(PathFollowerParams, GivenAConfigOnlyField_ThenSettableAndOutOfRangeRefusedWithItsKey) {
  exabot::testing::claim_domain();
  const auto ex = load_with("{horizon.erosion_size_px: 7, segmentation.method: quickshift}");
  int found = 0;
  const auto params = ex->parameters();
  for (const auto& d : params.front().second) {
    if (d.name == "horizon.erosion_size_px") {
      EXPECT_EQ(d.value, ParamValue(int64_t{7}));
      ++found;
    }
    if (d.name == "segmentation.method") {
      EXPECT_EQ(d.value, ParamValue(std::string("quickshift")));
      ++found;
    }
  }
  EXPECT_EQ(found, 2);
  for (const std::string bad : {"{horizon.erosion_size_px: 16}", "{horizon.erosion_size_px: 0}"}) {
    try {
      load_with(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.key(), "horizon.erosion_size_px") << e.what();
    }
  }
}

// ---- Path entrances (issue 13): ~/model out, ~/seed_model in ------------------------------

}  // namespace

namespace exabot::testing {

// The mission's side of the path model topics: publishes seeds on /path_follower/seed_model and
// records /path_follower/model. Run in an executor of its own, so the models cross DDS.
class PathModelProbe : public Component {
 public:
  explicit PathModelProbe(Context& ctx)
      : seed_pub(ctx.create_publisher<exabot_msgs::msg::PathModel>("/path_follower/seed_model")),
        model_sub_(ctx.create_subscription<exabot_msgs::msg::PathModel>(
            "/path_follower/model", QoS::default_profile(),
            [this](std::shared_ptr<const exabot_msgs::msg::PathModel> m) { models.record(std::move(m)); })) {}
  bool matched() const { return seed_pub->subscription_count() > 0 && model_sub_->publisher_count() > 0; }

  Publisher<exabot_msgs::msg::PathModel>::SharedPtr seed_pub;
  Recorded<exabot_msgs::msg::PathModel> models;

 private:
  Subscription<exabot_msgs::msg::PathModel>::SharedPtr model_sub_;
};

}  // namespace exabot::testing

EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::PathModelProbe)

namespace {

using exabot::path_follower::test::along_polyline;
using exabot::path_follower::test::beside;

// A path_follower with the park's V floor (params/experiments/path_recovery.yaml) and the image
// probe in one executor, the model probe in a second one (its own participant).
class PathFollowerEntrance : public PathFollowerComponent {
 protected:
  void SetUp() override {
    exabot::testing::claim_domain();
    ex_ = std::make_unique<Executor>(parse_composition(
        std::string("components:\n") + "  - name: path_follower\n    plugin: {library: " + EXABOT_PATH_FOLLOWER_LIB +
            ", class: exabot::path_follower::PathFollower}\n"
            "    parameters: {model.classify_min_variance: [400.0, 400.0, 12000.0]}\n"
            "    remappings: {image_raw: /camera/image_raw, cmd_vel: /cmd_vel}\n" + kProbe,
        "entrance.yaml"));
    ex_->start();
    probe_ = &exabot::testing::probe_of(*ex_);
    mission_ = std::make_unique<Executor>(exabot::testing::one_component(
        "mission", "builtin", "exabot::testing::PathModelProbe", "{}"));
    mission_->start();
    models_ = dynamic_cast<exabot::testing::PathModelProbe*>(mission_->component("mission"));
    ASSERT_NE(models_, nullptr);
    for (int i = 0; i < 1000 && !models_->matched(); ++i) std::this_thread::sleep_for(10ms);
    ASSERT_TRUE(models_->matched()) << "the model topics of the two participants never matched";
  }
  void TearDown() override {
    if (mission_) mission_->shutdown();
    PathFollowerComponent::TearDown();
  }
  cv::Mat frame(const sim::Pose2D& pose) { return park_.render(pose, 0.0, 1).bgr; }
  sim::Pose2D on_loop(double lateral_m, double yaw_offset_deg) {
    return beside(along_polyline(park_.region("loop"), 38.0), lateral_m, yaw_offset_deg);
  }
  // Sends `bgr` stamped with the next second (1, 2, ...) and waits for its detection.
  exabot_msgs::msg::PathDetection stamped(const cv::Mat& bgr) {
    auto m = std::make_shared<sensor_msgs::msg::Image>();
    m->header().stamp().sec(++stamp_sec_);
    m->width(static_cast<uint32_t>(bgr.cols));
    m->height(static_cast<uint32_t>(bgr.rows));
    m->encoding("bgr8");
    m->step(static_cast<uint32_t>(bgr.cols * 3));
    m->data().assign(bgr.data, bgr.data + bgr.total() * 3);
    auto& detections = probe_->path_detections["/path_follower/detection"];
    const std::size_t before = detections.size();
    probe_->image_pub["/camera/image_raw"]->publish(std::shared_ptr<const sensor_msgs::msg::Image>(m));
    EXPECT_TRUE(detections.wait_for(before + 1, 5000ms));
    auto last = detections.last();
    return last ? *last : exabot_msgs::msg::PathDetection{};
  }
  // The seed and the frames travel on different topics, so a frame may overtake a seed: send
  // `bgr` until its detection's status begins with `status` (at most 50 frames).
  exabot_msgs::msg::PathDetection until_status(const cv::Mat& bgr, const std::string& status) {
    exabot_msgs::msg::PathDetection det;
    for (int i = 0; i < 50; ++i) {
      det = stamped(bgr);
      if (det.status().rfind(status, 0) == 0) break;
    }
    return det;
  }
  // True once a ~/model with stamp `sec` arrived (false after 5 s).
  bool model_for(int sec) {
    for (int i = 0; i < 500; ++i) {
      for (const auto& m : models_->models.copy()) {
        if (m->header().stamp().sec() == sec) return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  exabot::path_follower::test::Park park_;
  int stamp_sec_ = 0;
  std::unique_ptr<Executor> mission_;
  exabot::testing::PathModelProbe* models_ = nullptr;
};

// GIVEN the robot on the path WHEN a frame is processed THEN ~/model carries the kept
//       elements (1 weight, 3 means, 9 covariances each) with the frame's stamp;
// GIVEN that model as the seed and a frame with the ROI on grass (0.5 m outside the edge,
//       heading 30 deg towards the path on the left) THEN status "entrance", found, a left
//       turn, and no model published while seeded;
// GIVEN a meadow frame THEN no path with the seed's reason and a zero command;
// GIVEN an empty seed (clear) THEN the off-path frame is processed as in the thesis again: "ok",
//       following the grass (a right turn).
TEST_F(PathFollowerEntrance, GivenTheLearnedModelAsSeed_ThenThePathIsEnteredAndClearedAgain) {
  auto det = stamped(frame(on_loop(0.0, 0.0)));
  ASSERT_TRUE(det.found()) << det.status();
  EXPECT_EQ(det.status(), "ok");
  ASSERT_TRUE(model_for(det.header().stamp().sec())) << "no ~/model for a frame with found == true";
  const auto model = *models_->models.last();
  const std::size_t n = model.weight().size();
  ASSERT_GE(n, 1u);
  EXPECT_EQ(model.mean_hsv().size(), 3 * n);
  EXPECT_EQ(model.cov_hsv().size(), 9 * n);
  EXPECT_GT(model.weight()[0], 0.0f);

  const cv::Mat off_path = frame(on_loop(-1.3, 30.0));
  EXPECT_EQ(stamped(off_path).status(), "ok") << "unseeded, the grass in the ROI is followed";
  EXPECT_LT(last_cmd().angular().z(), 0.0) << "unseeded: a right turn, away from the path";

  std::set<int> seeded_stamps;
  models_->seed_pub->publish(model);
  det = until_status(off_path, "entrance");
  ASSERT_EQ(det.status(), "entrance");
  seeded_stamps.insert(det.header().stamp().sec());
  EXPECT_TRUE(det.found());
  EXPECT_GT(det.confidence(), 0.0f);
  EXPECT_GT(det.angular_cmd(), 0.2f) << "the path is on the left";
  EXPECT_GT(last_cmd().angular().z(), 0.0);
  EXPECT_GT(last_cmd().linear().x(), 0.0);

  det = stamped(frame({0.0, -14.0, -M_PI / 2}));
  seeded_stamps.insert(det.header().stamp().sec());
  EXPECT_FALSE(det.found());
  EXPECT_EQ(det.status(), "no_path: no path-like region (seed model)");
  EXPECT_EQ(last_cmd().linear().x(), 0.0);
  EXPECT_EQ(last_cmd().angular().z(), 0.0);

  models_->seed_pub->publish(exabot_msgs::msg::PathModel{});
  det = until_status(off_path, "ok");
  EXPECT_EQ(det.status(), "ok") << "an empty seed ends the entrance";
  EXPECT_LT(last_cmd().angular().z(), 0.0);
  // ~/model comes from one writer in order: once the model of this frame is in, every earlier
  // one is, and none may carry a seeded frame's stamp.
  ASSERT_TRUE(model_for(det.header().stamp().sec())) << "learning (and ~/model) resumes";
  for (const auto& m : models_->models.copy()) {
    EXPECT_EQ(seeded_stamps.count(m->header().stamp().sec()), 0u) << "a ~/model for a seeded frame";
  }
}

// GIVEN malformed seeds (sizes that do not match the weights, a NaN mean) WHEN published THEN
// the component ignores them (it keeps following the grass in the ROI) and a good seed after
// them still starts the entrance.
TEST_F(PathFollowerEntrance, GivenMalformedSeeds_ThenIgnoredAndAGoodSeedStillWorks) {
  const auto det = stamped(frame(on_loop(0.0, 0.0)));
  ASSERT_TRUE(det.found());
  ASSERT_TRUE(model_for(det.header().stamp().sec()));
  const auto good = *models_->models.last();
  auto sizes = good;
  sizes.mean_hsv().pop_back();
  auto nan = good;
  nan.mean_hsv()[1] = std::numeric_limits<float>::quiet_NaN();
  models_->seed_pub->publish(sizes);
  models_->seed_pub->publish(nan);
  const cv::Mat off_path = frame(on_loop(-1.3, 30.0));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(stamped(off_path).status(), "ok");
  models_->seed_pub->publish(good);  // after the bad ones on the same writer: delivered in order
  EXPECT_EQ(until_status(off_path, "entrance").status(), "entrance");
}

// GIVEN models as messages WHEN converted THEN a round trip keeps every value (to float
// precision) and malformed messages are refused with the reason, sizes first.
TEST(PathModelMessage, GivenModels_ThenRoundTripAndRefusals) {
  using exabot::path_follower::HsvGaussian;
  const std::vector<HsvGaussian> model = {{1200.0, {35.5, 70.0, 180.0}, cv::Matx33d(90, 2, 3, 2, 80, 4, 3, 4, 300)},
                                          {300.0, {20.0, 40.0, 120.0}, cv::Matx33d::eye() * 50.0}};
  std_msgs::msg::Header header;
  header.stamp().sec(12);
  const auto m = exabot::path_follower::to_message(model, header);
  ASSERT_EQ(m.weight().size(), 2u);
  ASSERT_EQ(m.mean_hsv().size(), 6u);
  ASSERT_EQ(m.cov_hsv().size(), 18u);
  EXPECT_EQ(m.header().stamp().sec(), 12);
  EXPECT_EQ(m.cov_hsv()[1], 2.0f);  // row-major: (0, 1)
  EXPECT_EQ(m.cov_hsv()[9 + 8], 50.0f);
  std::vector<HsvGaussian> back;
  EXPECT_EQ(exabot::path_follower::from_message(m, back), "");
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].pixel_count, model[i].pixel_count);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[i].mean[c], model[i].mean[c], 1e-4);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(back[i].cov.val[k], model[i].cov.val[k], 1e-3);
  }
  EXPECT_EQ(exabot::path_follower::from_message(exabot_msgs::msg::PathModel{}, back), "");
  EXPECT_TRUE(back.empty()) << "an empty message is the empty model (clear)";
  auto short_cov = m;
  short_cov.cov_hsv().resize(17);
  EXPECT_EQ(exabot::path_follower::from_message(short_cov, back),
            "2 weights need 6 mean_hsv and 18 cov_hsv values, got 6 and 17");
  auto inf = m;
  inf.cov_hsv()[4] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(exabot::path_follower::from_message(inf, back), "element 0: covariance not finite");
}

}  // namespace

// ---- ~/debug_image only for subscribers, in this process or any other (issue 14)

namespace {

// A viewer in a participant of its own (an exabot::Executor is one DDS participant): to the
// path follower's executor it is a remote DDS reader, as a Foxglove bridge or `ros2 topic echo`
// on another executor or host would be.
std::unique_ptr<Executor> start_viewer(const std::string& topic) {
  auto viewer = std::make_unique<Executor>(exabot::testing::one_component(
      "viewer", "builtin", "exabot::testing::DdsProbe", "{image_sub: [" + topic + "]}"));
  viewer->start();
  return viewer;
}

int64_t frame_stamp(int i) { return int64_t{5'000'000'000} + int64_t{33'000'000} * i; }

}  // namespace

// GIVEN path_follower in one executor with a camera probe beside it that does not subscribe
//       the overlay
// WHEN frames come while nobody subscribes ~/debug_image, then while a DDS reader in another
//      participant subscribes, then after it left and a second one came
// THEN frames are processed throughout; the reader gets overlays (bgr8, the frame's size and
//      stamp, the legend box drawn over the frame) only of frames sent after it subscribed;
//      the second reader likewise, none of the frames sent while nobody subscribed.
TEST(PathFollowerDebugImage, GivenNoSubscriberThenARemoteReaderThenNone_ThenOverlaysOnlyWhileTheReaderIsThere) {
  exabot::testing::claim_domain();
  Executor ex(parse_composition(
      std::string("components:\n  - name: path_follower\n    plugin: {library: ") + EXABOT_PATH_FOLLOWER_LIB +
          ", class: exabot::path_follower::PathFollower}\n    parameters: {}\n"
          "    remappings: {image_raw: /camera/image_raw, cmd_vel: /cmd_vel}\n"
          "  - name: probe\n    plugin: {library: builtin, class: exabot::testing::DdsProbe}\n"
          "    parameters: {image_pub: [/camera/image_raw], path_detection_sub: [/path_follower/detection]}\n",
      "debug.yaml"));
  ex.start();
  auto& probe = exabot::testing::probe_of(ex);
  auto& detections = probe.path_detections["/path_follower/detection"];
  const cv::Mat frame = exabot::path_follower::test::make_scene({320, 240}, 40).bgr;
  int sent = 0;
  auto send_and_wait = [&] {
    const std::size_t before = detections.size();
    probe.image_pub["/camera/image_raw"]->publish(exabot::testing::image_message(frame, frame_stamp(sent++)));
    return detections.wait_for(before + 1, 5000ms);
  };
  // Nobody subscribes: frames are processed (detections come).
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(send_and_wait());
  const int64_t first_with_viewer = frame_stamp(sent);

  // A reader in another participant: overlays come (the writer counts it once discovery
  // matched it: frames are sent until the first overlay arrives).
  auto viewer = start_viewer("/path_follower/debug_image");
  auto& overlays = exabot::testing::probe_of(*viewer, "viewer").images["/path_follower/debug_image"];
  ASSERT_TRUE(exabot::testing::eventually([&] { return send_and_wait() && overlays.size() >= 3; }, 15000ms))
      << "a DDS reader of another participant must be counted as a subscriber";
  for (const auto& img : overlays.copy()) {
    EXPECT_GE(Time::from_msg(img->header().stamp()).ns, first_with_viewer) << "only frames sent after it subscribed";
    EXPECT_EQ(img->encoding(), "bgr8");
    ASSERT_EQ(img->width(), 320u);
    ASSERT_EQ(img->height(), 240u);
  }
  // The overlay is the frame with the legend box (darker) in its top-left corner.
  const auto last = overlays.last();
  const cv::Mat drawn(240, 320, CV_8UC3, const_cast<std::uint8_t*>(last->data().data()));
  const cv::Rect corner(0, 0, 60, 20);
  EXPECT_LT(cv::mean(drawn(corner))[0] + 30.0, cv::mean(frame(corner))[0]);
  const cv::Rect bottom_right(280, 200, 30, 30);
  cv::Mat diff;
  cv::absdiff(drawn(bottom_right), frame(bottom_right), diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0) << "grass far from the path and the box is untouched";

  // The reader leaves; frames go on being processed while nobody subscribes.
  viewer->shutdown();
  viewer.reset();
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(send_and_wait());
  const int64_t first_with_second = frame_stamp(sent);
  auto second = start_viewer("/path_follower/debug_image");
  auto& overlays2 = exabot::testing::probe_of(*second, "viewer").images["/path_follower/debug_image"];
  ASSERT_TRUE(exabot::testing::eventually([&] { return send_and_wait() && overlays2.size() >= 1; }, 15000ms));
  for (const auto& img : overlays2.copy()) {
    EXPECT_GE(Time::from_msg(img->header().stamp()).ns, first_with_second);
  }
  second->shutdown();
  ex.shutdown();
}
