// path_follower: segmentation-based path following (thesis Ch. 4) as a component. Subscribes
// camera images, runs the middleware-free PathDetector on the newest frame, publishes the
// velocity command, the detection, the learned appearance model and (only while someone
// subscribes) the Fig. 4.5 overlay. A seed model on ~/seed_model starts a path entrance
// (issue 13): frames are classified against it until the robot is on the path.
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "exabot/executor/component.hpp"
#include "exabot/executor/planar_pose.hpp"
#include "exabot/image_conversion/image_conversion.hpp"
#include "exabot/path_follower/overlay.hpp"
#include "exabot/path_follower/path_detector.hpp"
#include "path_model_message.hpp"

namespace exabot::path_follower {

namespace {

// The shell's own parameters (not the detector's): speeds of a normalised command and the
// smallest frame accepted.
struct ShellConfig {
  double max_linear_m_s = 0.3;
  double max_angular_rad_s = 0.8;
  int min_width_px = 64;
};

const config::ParamTable<ShellConfig>& shell_table() {
  static const auto table =
      config::ParamTable<ShellConfig>()
          .add("max_linear_m_s", [](auto& c) -> auto& { return c.max_linear_m_s; },
               {"m/s", "linear speed for a normalised command of 1", 0.0, 1.3})
          .add("max_angular_rad_s", [](auto& c) -> auto& { return c.max_angular_rad_s; },
               {"rad/s", "angular speed for a normalised command of 1", 0.0, 6.0})
          .add("min_width_px", [](auto& c) -> auto& { return c.min_width_px; },
               {"px", "smaller frames are rejected", 16, 8192});
  return table;
}

}  // namespace

class PathFollower : public Component {
 public:
  explicit PathFollower(Context& ctx) : ctx_(ctx) {
    // Every core field is a parameter, keyed by its field path (path_follower_table(), core
    // config.cpp); declare_table validates the whole config and names the key of a bad value.
    config_ = ctx.declare_table(path_follower_table());
    shell_ = ctx.declare_table(shell_table());
    detector_ = std::make_unique<PathDetector>(config_);
    // Gains and speeds may change while it runs (ros2 param set /path_follower control.alpha 3),
    // from the next frame on; every other parameter is read once.
    ctx.allow_table_changes(path_follower_table(), config_, {"control.alpha", "control.beta"},
                            [this](const PathFollowerConfig& c) { detector_->set_control(c.control); });
    ctx.allow_table_changes(shell_table(), shell_, {"max_linear_m_s", "max_angular_rad_s"});
    cmd_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel");
    detection_pub_ = ctx.create_publisher<exabot_msgs::msg::PathDetection>("~/detection");
    model_pub_ = ctx.create_publisher<exabot_msgs::msg::PathModel>("~/model");
    seed_sub_ = ctx.create_subscription<exabot_msgs::msg::PathModel>(
        "~/seed_model", QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::PathModel> m) { on_seed(*m); });
    debug_pub_ = ctx.create_publisher<sensor_msgs::msg::Image>("~/debug_image", QoS::camera());
    image_sub_ = ctx.create_subscription<sensor_msgs::msg::Image>(
        "image_raw", QoS::camera(), [this](std::shared_ptr<const sensor_msgs::msg::Image> m) { on_image(*m); });
  }

  void stop() override { cmd_pub_->publish(geometry_msgs::msg::Twist{}); }

 private:
  // Returns an empty string when the frame can be processed; `bgr_` then holds it.
  std::string to_bgr(const sensor_msgs::msg::Image& m) {
    if (static_cast<int>(m.width()) < shell_.min_width_px || m.height() < 16) {
      return "frame " + std::to_string(m.width()) + "x" + std::to_string(m.height()) + " is smaller than " +
             std::to_string(shell_.min_width_px) + "x16";
    }
    return image_conversion::to_mat(m, image_conversion::Target::Bgr, bgr_);
  }

  // Non-empty: start (or restart) a path entrance with this seed; empty: end it. A bad model is
  // ignored with one warning per reason; the detector keeps its state.
  void on_seed(const exabot_msgs::msg::PathModel& m) {
    std::vector<HsvGaussian> model;
    const std::string problem = from_message(m, model);
    if (!problem.empty()) {
      ctx_.logger().once(LogLevel::Warn, "seed:" + problem,
                         "seed model on " + seed_sub_->topic() + " ignored: " + problem);
      return;
    }
    if (model.empty()) {
      if (detector_->seeded()) ctx_.logger().info("seed cleared: learning the path model in the ROI");
      detector_->clear_seed();
      return;
    }
    detector_->seed(std::move(model));
    ctx_.logger().info("path entrance: seed model of " + std::to_string(m.weight().size()) + " elements");
  }

  void on_image(const sensor_msgs::msg::Image& m) {
    exabot_msgs::msg::PathDetection det;
    det.header(m.header());
    det.image_width(m.width());
    det.image_height(m.height());
    geometry_msgs::msg::Twist cmd;
    std::string bad = to_bgr(m);
    if (!bad.empty()) {
      // One clear error per kind of bad frame, not one per frame; the frame is skipped.
      ctx_.logger().once(LogLevel::Error, bad, "frame skipped: " + bad);
      det.found(false);
      det.status("bad_frame: " + bad);
      detection_pub_->publish(det);
      cmd_pub_->publish(cmd);
      return;
    }
    detector_->process(bgr_, result_);
    det.found(result_.found);
    // "entrance": found while classifying against the seed (found and confidence keep their
    // meaning; confidence is then the share of the bottom band's rows the region reaches).
    const char* found_status = result_.seeded ? "entrance" : "ok";
    det.status(result_.found ? std::string(found_status)
                             : std::string("no_path") + (result_.message.empty() ? "" : ": " + result_.message));
    det.horizon_row(result_.horizon_row);
    for (const auto& p : result_.contour) {
      det.contour_x().push_back(p.x);
      det.contour_y().push_back(p.y);
    }
    for (const auto& p : result_.middle_points) {
      det.middle_x().push_back(p.x);
      det.middle_y().push_back(p.y);
    }
    det.confidence(static_cast<float>(result_.confidence));
    if (result_.found) {
      det.linear_cmd(static_cast<float>(result_.linear));
      det.angular_cmd(static_cast<float>(result_.angular));
      cmd = planar_twist(result_.linear * shell_.max_linear_m_s, result_.angular * shell_.max_angular_rad_s);
    } else if (!was_lost_) {
      ctx_.logger().warn("no path found: stopping (" + result_.message + ")");
    }
    if (result_.found && was_lost_) ctx_.logger().info("path found again");
    was_lost_ = !result_.found;
    for (std::size_t i = 0; i < kStepNames.size(); ++i) {
      det.step_names().push_back(kStepNames[i]);
      det.step_ms().push_back(static_cast<float>(result_.timings_ms[i]));
    }
    if (result_.entrance_ended) ctx_.logger().info("path entrance done: on the path, seed cleared");
    cmd_pub_->publish(cmd);
    detection_pub_->publish(std::move(det));
    // The model learned in the ROI; none while seeded (nothing is learned then).
    if (result_.found && !result_.seeded) {
      const std::vector<HsvGaussian> model = detector_->model();
      if (!model.empty()) model_pub_->publish(to_message(model, m.header()));
    }
    // The overlay costs one counter read while nobody subscribes: subscription_count() counts
    // this executor's subscriptions and the matched DDS readers of every other participant (a
    // Foxglove bridge or ros2 topic echo elsewhere), so nothing is drawn, allocated or copied
    // for nobody.
    const std::size_t subscribers = debug_pub_->subscription_count();
    if (subscribers > 0) publish_debug(m);
    note_debug_subscribers(subscribers);
  }

  // One info line when the first subscriber comes and when the last one leaves.
  void note_debug_subscribers(std::size_t subscribers) {
    if ((subscribers > 0) == (debug_subscribers_ > 0)) {
      debug_subscribers_ = subscribers;
      return;
    }
    if (subscribers > 0) {
      ctx_.logger().info(debug_pub_->topic() + ": " + std::to_string(subscribers) + " subscriber(s), drawing the overlay");
    } else {
      ctx_.logger().info(debug_pub_->topic() + ": no subscriber, overlay off (" + std::to_string(overlays_drawn_) +
                         " drawn so far)");
    }
    debug_subscribers_ = subscribers;
  }

  // Draws straight into the outgoing message's pixels (bgr8, no intermediate image). The
  // message is reused once every receiver let go of the previous one (intra-process
  // subscribers hold it; a DDS write has serialized it before publish returns).
  void publish_debug(const sensor_msgs::msg::Image& src) {
    if (!debug_msg_ || debug_msg_.use_count() > 1) debug_msg_ = std::make_shared<sensor_msgs::msg::Image>();
    sensor_msgs::msg::Image& img = *debug_msg_;
    img.header(src.header());
    img.width(static_cast<uint32_t>(bgr_.cols));
    img.height(static_cast<uint32_t>(bgr_.rows));
    img.encoding("bgr8");
    img.is_bigendian(0);
    img.step(static_cast<uint32_t>(bgr_.cols * 3));
    img.data().resize(static_cast<std::size_t>(bgr_.cols) * bgr_.rows * 3);
    cv::Mat canvas(bgr_.rows, bgr_.cols, CV_8UC3, img.data().data());
    if (!draw_overlay(bgr_, result_, overlay_numbers(result_, shell_.max_linear_m_s, shell_.max_angular_rad_s), canvas)) {
      return;
    }
    ++overlays_drawn_;
    debug_pub_->publish(std::shared_ptr<const sensor_msgs::msg::Image>(debug_msg_));
  }

  Context& ctx_;
  PathFollowerConfig config_;
  ShellConfig shell_;
  std::unique_ptr<PathDetector> detector_;
  PathResult result_;
  cv::Mat bgr_;
  bool was_lost_ = false;
  std::shared_ptr<sensor_msgs::msg::Image> debug_msg_;  // reused while nobody else holds it
  std::size_t debug_subscribers_ = 0;                   // at the previous frame
  std::uint64_t overlays_drawn_ = 0;
  Publisher<geometry_msgs::msg::Twist>::SharedPtr cmd_pub_;
  Publisher<exabot_msgs::msg::PathDetection>::SharedPtr detection_pub_;
  Publisher<exabot_msgs::msg::PathModel>::SharedPtr model_pub_;
  Subscription<exabot_msgs::msg::PathModel>::SharedPtr seed_sub_;
  Publisher<sensor_msgs::msg::Image>::SharedPtr debug_pub_;
  Subscription<sensor_msgs::msg::Image>::SharedPtr image_sub_;
};

}  // namespace exabot::path_follower

EXABOT_REGISTER_COMPONENT(exabot::path_follower::PathFollower)
