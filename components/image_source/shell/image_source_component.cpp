// image_source: publishes sensor_msgs/Image on `image_raw` (remap to /camera/image_raw) from a
// camera, a video file or a folder of images.
#include "exabot/executor/component.hpp"
#include "exabot/executor/message_pool.hpp"
#include "exabot/image_conversion/image_conversion.hpp"
#include "exabot/image_source/frame_source.hpp"

namespace exabot::image_source {

class ImageSource : public Component {
 public:
  explicit ImageSource(Context& ctx) : ctx_(ctx) {
    config_ = ctx.declare_table(source_table());
    rate_hz_ = ctx.declare<double>("rate_hz", 10.0, {"Hz", "frames published per second", 0.1, 240.0});
    encoding_ = ctx.declare<std::string>("encoding", "rgb8",
                                         ParamInfo("", "published pixel encoding").one_of({"rgb8", "bgr8", "mono8"}));
    frame_id_ = ctx.declare<std::string>("frame_id", "camera_optical_frame", {"", "header.frame_id of the images"});
    publisher_ = ctx.create_publisher<sensor_msgs::msg::Image>("image_raw", QoS::camera());
    timer_ = make_timer();
    // rate_hz may change while it runs (ros2 param set /image_source rate_hz 5): the next frame
    // comes one new period after the change.
    ctx.allow_parameter_changes({"rate_hz"}, [this](const std::vector<ParameterChange>& changes) {
      rate_hz_ = std::get<double>(changes.front().value);
      timer_->cancel();
      timer_ = make_timer();
      return std::string();
    });
  }

  void start() override {
    try {
      source_ = std::make_unique<FrameSource>(config_);
    } catch (const SourceError& e) {
      throw ComponentError("component '" + ctx_.name() + "': parameter 'path'", e.what());
    }
    EXABOT_INFO(ctx_.logger(), "publishing " << config_.path << " on " << publisher_->topic() << " at " << rate_hz_ << " Hz");
  }

 private:
  Timer::SharedPtr make_timer() {
    return ctx_.create_timer(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz_)), [this] { tick(); });
  }

  void tick() {
    if (!source_ || finished_) return;
    if (!source_->next(frame_)) {
      finished_ = true;
      ctx_.logger().warn("no more frames: " + source_->error());
      return;
    }
    if (source_->dropped_files() != dropped_reported_) {
      dropped_reported_ = source_->dropped_files();
      ctx_.logger().warn("dropped image " + source_->last_dropped() + " (" + std::to_string(dropped_reported_) +
                         " dropped so far)");
    }
    auto msg = pool_.take();
    msg->header().stamp(ctx_.now().to_msg());
    msg->header().frame_id(frame_id_);
    image_conversion::from_mat(frame_, encoding_, *msg);
    publisher_->publish(std::shared_ptr<const sensor_msgs::msg::Image>(msg));
  }

  Context& ctx_;
  SourceConfig config_;
  std::string encoding_, frame_id_;
  double rate_hz_;
  Publisher<sensor_msgs::msg::Image>::SharedPtr publisher_;
  Timer::SharedPtr timer_;
  std::unique_ptr<FrameSource> source_;
  // A message whose subscribers have let go is filled again: no allocation per frame.
  MessagePool<sensor_msgs::msg::Image> pool_;
  cv::Mat frame_;
  bool finished_ = false;
  std::size_t dropped_reported_ = 0;  // dropped files already logged
};

}  // namespace exabot::image_source

EXABOT_REGISTER_COMPONENT(exabot::image_source::ImageSource)
