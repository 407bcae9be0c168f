// path_follower: segmentation-based path following (thesis Ch. 4) as a component. Subscribes
// camera images, runs the middleware-free PathDetector on the newest frame, publishes the
// velocity command, the detection and (only while someone subscribes) the Fig. 4.5 overlay.
#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "exabot/executor/component.hpp"
#include "exabot/image_conversion/image_conversion.hpp"
#include "exabot/path_follower/path_detector.hpp"

namespace exabot::path_follower {

class PathFollower : public Component {
 public:
  explicit PathFollower(Context& ctx) : ctx_(ctx) {
    // Each core parameter is declared once here, its default taken from the core's config.
    PathFollowerConfig d;
    auto& c = config_;
    c.horizon.enabled = ctx.declare<bool>("horizon.enabled", d.horizon.enabled, {"", "crop the image above the detected horizon (thesis 4.4)"});
    c.horizon.stripe_count = ctx.declare<int>("horizon.stripe_count", d.horizon.stripe_count, {"", "stripes per pass", 2, 100});
    c.horizon.search_fraction = ctx.declare<double>("horizon.search_fraction", d.horizon.search_fraction, {"", "upper fraction of the frame searched for the horizon", 0.1, 1.0});
    c.blur.median_kernel_px = ctx.declare<int>("blur.median_kernel_px", d.blur.median_kernel_px, {"px", "median blur kernel (odd; 1 = none)", 1, 15});
    c.blur.passes = ctx.declare<int>("blur.passes", d.blur.passes, {"", "median blur passes", 1, 4});
    std::string method = ctx.declare<std::string>("segmentation.method", "graph",
        ParamInfo("", "graph (ours, Felzenszwalb-Huttenlocher), quickshift (ours) or opencv_graph").one_of({"graph", "quickshift", "opencv_graph"}));
    c.segmentation.method = method == "graph" ? SegmentationMethod::kGraph
                            : method == "quickshift" ? SegmentationMethod::kQuickShift
                                                     : SegmentationMethod::kOpenCvGraph;
    c.segmentation.graph_k = ctx.declare<double>("segmentation.graph_k", d.segmentation.graph_k, {"", "Felzenszwalb threshold k (thesis: 140)", 1e-6, 1e5});
    c.segmentation.graph_min_size_px = ctx.declare<int>("segmentation.graph_min_size_px", d.segmentation.graph_min_size_px, {"px", "smallest segment", 1, 10000});
    c.segmentation.graph_grid_step = ctx.declare<int>("segmentation.graph_grid_step", d.segmentation.graph_grid_step, {"px", "segment on a grid subsampled by this factor", 1, 4});
    c.segmentation.quickshift_sigma = ctx.declare<double>("segmentation.quickshift_sigma", d.segmentation.quickshift_sigma, {"px", "Quick shift kernel sigma (thesis: 2)", 1e-3, 10.0});
    c.segmentation.quickshift_tau = ctx.declare<double>("segmentation.quickshift_tau", d.segmentation.quickshift_tau, {"px", "Quick shift max link distance (thesis: 8)", 1e-3, 30.0});
    c.model.roi_width_fraction = ctx.declare<double>("model.roi_width_fraction", d.model.roi_width_fraction, {"", "ROI width / image width", 0.01, 1.0});
    c.model.roi_height_fraction = ctx.declare<double>("model.roi_height_fraction", d.model.roi_height_fraction, {"", "ROI height / image height", 0.01, 1.0});
    c.model.roi_bottom_margin_fraction = ctx.declare<double>("model.roi_bottom_margin_fraction", d.model.roi_bottom_margin_fraction, {"", "gap below the ROI / image height", 0.0, 0.49});
    c.model.coverage_fraction = ctx.declare<double>("model.coverage_fraction", d.model.coverage_fraction, {"", "thesis c: share of the ROI a mixture element must cover", 0.0, 0.99});
    c.model.keep_best_if_none_covers = ctx.declare<bool>("model.keep_best_if_none_covers", d.model.keep_best_if_none_covers, {"", "keep the largest element when none reaches the coverage"});
    c.model.group_threshold = ctx.declare<double>("model.group_threshold", d.model.group_threshold, {"", "eq. 4.3 bound for grouping", 1e-6, 100.0});
    c.model.classify_threshold = ctx.declare<double>("model.classify_threshold", d.model.classify_threshold, {"", "eq. 4.3 bound for classification", 1e-6, 100.0});
    // Eigenvalue floors of the path model (eq. 4.4), H deg^2, S^2, V^2. The V floor decides how
    // much darker path still counts as path: hard sun shadows across a path need a large one
    // (tools/experiment/README.md, park), grey roads beside grey pavement a small one (camvid).
    const auto floors = ctx.declare<std::vector<double>>(
        "model.classify_min_variance",
        std::vector<double>(d.model.classify_min_variance.begin(), d.model.classify_min_variance.end()),
        {"deg^2, 1, 1", "H, S, V variance floors of the path model for classification (eq. 4.4)", 1e-6, 1e6});
    if (floors.size() != 3) {
      throw ParameterError(ctx.name(), "model.classify_min_variance",
                           "expected 3 values (H, S, V), got " + std::to_string(floors.size()));
    }
    std::copy(floors.begin(), floors.end(), c.model.classify_min_variance.begin());
    c.contour.opening_diameter_fraction = ctx.declare<double>("contour.opening_diameter_fraction", d.contour.opening_diameter_fraction, {"", "opening disc / image width (0 = none)", 0.0, 0.2});
    c.contour.fill_holes = ctx.declare<bool>("contour.fill_holes", d.contour.fill_holes, {"", "fill holes of the chosen region"});
    c.control.alpha = ctx.declare<double>("control.alpha", d.control.alpha, {"", "angular gain of the control law (thesis 4.8)", 0.0, 100.0});
    c.control.beta = ctx.declare<double>("control.beta", d.control.beta, {"", "linear gain of the control law (thesis 4.8)", 0.0, 100.0});
    max_linear_m_s_ = ctx.declare<double>("max_linear_m_s", 0.3, {"m/s", "linear speed for a normalised command of 1", 0.0, 1.3});
    max_angular_rad_s_ = ctx.declare<double>("max_angular_rad_s", 0.8, {"rad/s", "angular speed for a normalised command of 1", 0.0, 6.0});
    min_width_px_ = ctx.declare<int>("min_width_px", 64, {"px", "smaller frames are rejected", 16, 8192});
    try {
      config_.validate();
    } catch (const ConfigError& e) {
      throw ParameterError(ctx.name(), e.field(), e.what());
    }
    detector_ = std::make_unique<PathDetector>(config_);
    cmd_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel");
    detection_pub_ = ctx.create_publisher<exabot_msgs::msg::PathDetection>("~/detection");
    debug_pub_ = ctx.create_publisher<sensor_msgs::msg::Image>("~/debug_image", QoS::camera());
    image_sub_ = ctx.create_subscription<sensor_msgs::msg::Image>(
        "image_raw", QoS::camera(), [this](std::shared_ptr<const sensor_msgs::msg::Image> m) { on_image(*m); });
  }

  void stop() override { cmd_pub_->publish(geometry_msgs::msg::Twist{}); }

 private:
  // Returns an empty string when the frame can be processed; `bgr_` then holds it.
  std::string to_bgr(const sensor_msgs::msg::Image& m) {
    if (static_cast<int>(m.width()) < min_width_px_ || m.height() < 16) {
      return "frame " + std::to_string(m.width()) + "x" + std::to_string(m.height()) + " is smaller than " +
             std::to_string(min_width_px_) + "x16";
    }
    return image_conversion::to_mat(m, image_conversion::Target::Bgr, bgr_);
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
    det.status(result_.found ? "ok" : std::string("no_path") + (result_.message.empty() ? "" : ": " + result_.message));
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
      cmd.linear().x(result_.linear * max_linear_m_s_);
      cmd.angular().z(result_.angular * max_angular_rad_s_);
    } else if (!was_lost_) {
      ctx_.logger().warn("no path found: stopping (" + result_.message + ")");
    }
    if (result_.found && was_lost_) ctx_.logger().info("path found again");
    was_lost_ = !result_.found;
    for (std::size_t i = 0; i < kStepNames.size(); ++i) {
      det.step_names().push_back(kStepNames[i]);
      det.step_ms().push_back(static_cast<float>(result_.timings_ms[i]));
    }
    cmd_pub_->publish(cmd);
    detection_pub_->publish(std::move(det));
    if (debug_pub_->subscription_count() > 0) publish_debug(m);
  }

  void publish_debug(const sensor_msgs::msg::Image& src) {
    cv::Mat overlay = draw_debug(bgr_, result_);
    auto img = std::make_shared<sensor_msgs::msg::Image>();
    img->header(src.header());
    image_conversion::from_mat(overlay, "bgr8", *img);
    debug_pub_->publish(std::shared_ptr<const sensor_msgs::msg::Image>(img));
  }

  Context& ctx_;
  PathFollowerConfig config_;
  double max_linear_m_s_, max_angular_rad_s_;
  int min_width_px_;
  std::unique_ptr<PathDetector> detector_;
  PathResult result_;
  cv::Mat bgr_;
  bool was_lost_ = false;
  Publisher<geometry_msgs::msg::Twist>::SharedPtr cmd_pub_;
  Publisher<exabot_msgs::msg::PathDetection>::SharedPtr detection_pub_;
  Publisher<sensor_msgs::msg::Image>::SharedPtr debug_pub_;
  Subscription<sensor_msgs::msg::Image>::SharedPtr image_sub_;
};

}  // namespace exabot::path_follower

EXABOT_REGISTER_COMPONENT(exabot::path_follower::PathFollower)
