#pragma once
// The input side both landmark shells share (landmark_mapper teaches, landmark_navigator
// replays): a 32-byte binary feature pipeline chosen by parameters, /odom kept in an
// OdometryHistory, and the newest camera frame handed on once odometry covers its stamp.
//
// The constructor declares frame_input_table() (frame_input_config.hpp: `detector`, `extractor`,
// `extractor2`, `max_features`, `clahe_clip`, `clahe_tiles`, `odom_wait_ms`) and makes the
// features::FramePipeline (the one tools measure); subscribe() (call it last
// in the component's constructor: its callbacks may use everything built before) subscribes
// `image_raw` (camera QoS) and `odom`. Everything runs on the component's strand: `on_odom`
// after each odometry sample is added, `on_frame` for the newest frame (replaced ones are
// counted in replaced()).
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "exabot/executor/component.hpp"
#include "exabot/executor/newest_gate.hpp"
#include "exabot/executor/planar_pose.hpp"
#include "exabot/features/frame_pipeline.hpp"
#include "exabot/image_conversion/image_conversion.hpp"
#include "exabot/landmark_shell/frame_input_config.hpp"
#include "exabot/teach_replay/odometry_history.hpp"

namespace exabot::landmark_shell {

class FrameInput {
 public:
  using OnOdom = std::function<void(const nav_msgs::msg::Odometry&)>;
  using OnFrame = std::function<void(std::shared_ptr<const sensor_msgs::msg::Image>)>;

  // Declares frame_input_table() (ParameterError naming the key for a value outside it, e.g.
  // extractor2 equal to extractor); throws ParameterError naming `extractor` / `extractor2` for
  // a descriptor that is not 32-byte binary, and ComponentError when the detector or extractor
  // cannot be made.
  explicit FrameInput(Context& ctx) : ctx_(ctx), config_(ctx.declare_table(frame_input_table())) {
    const features::FramePipelineConfig pc = config_.pipeline_config();
    try {
      pipeline_ = std::make_unique<features::FramePipeline>(pc);
    } catch (const std::exception& e) {
      throw ComponentError("component '" + ctx.name() + "'", e.what());
    }
    for (std::size_t c = 0; c < pipeline_->channel_count(); ++c) {
      const auto& x = pipeline_->extractor(c);
      if (x.descriptor_bytes() != 32 || x.norm_type() != cv::NORM_HAMMING) {
        throw ParameterError(ctx.name(), c == 0 ? "extractor" : "extractor2",
                             "'" + pc.extractors[c] + "' is not a 32-byte binary descriptor");
      }
    }
  }

  void subscribe(OnOdom on_odom, OnFrame on_frame) {
    Context& ctx = ctx_;
    // Before the subscriptions: their callbacks use it.
    gate_ = std::make_unique<NewestGate<sensor_msgs::msg::Image>>(
        ctx, std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double, std::milli>(config_.odom_wait_ms)),
        [this](const sensor_msgs::msg::Image& m) { return odometry_.covers(Time::from_msg(m.header().stamp()).ns); },
        std::move(on_frame));
    image_sub_ = ctx.create_subscription<sensor_msgs::msg::Image>(
        "image_raw", QoS::camera(), [this](std::shared_ptr<const sensor_msgs::msg::Image> m) { gate_->push(std::move(m)); });
    odom_sub_ = ctx.create_subscription<nav_msgs::msg::Odometry>(
        "odom", QoS::default_profile(), [this, on_odom = std::move(on_odom)](std::shared_ptr<const nav_msgs::msg::Odometry> m) {
          const auto& p = m->pose().pose();
          odometry_.add(Time::from_msg(m->header().stamp()).ns, p.position().x(), p.position().y(), yaw_of(p.orientation()));
          if (on_odom) on_odom(*m);
          gate_->poll();
        });
  }

  // The frame as 8-bit gray in gray(); false (warned once) when its encoding cannot be read.
  bool to_gray(const sensor_msgs::msg::Image& msg) {
    if (const std::string why = image_conversion::to_mat(msg, image_conversion::Target::Gray, gray_); !why.empty()) {
      if (!warned_encoding_) ctx_.logger().warn("frame skipped: " + why);
      warned_encoding_ = true;
      return false;
    }
    return true;
  }
  // The features of gray() into channels() (keypoints() / descriptors(): channel 0).
  // With clahe_clip > 0 they see the CLAHE image; gray() stays the camera's.
  void extract() { pipeline_->process(gray_); }

  const teach_replay::OdometryHistory& odometry() const { return odometry_; }
  // Every descriptor channel of the last extract() (1 or 2: extractor, extractor2).
  const std::vector<features::ChannelFeatures>& channels() const { return pipeline_->channels(); }
  std::vector<features::ChannelFeatures>& channels() { return pipeline_->channels(); }
  const std::vector<cv::KeyPoint>& keypoints() const { return channels().front().keypoints; }
  std::vector<cv::KeyPoint>& keypoints() { return channels().front().keypoints; }
  const cv::Mat& descriptors() const { return channels().front().descriptors; }
  // The map descriptor type of each channel, e.g. {"star_brief32", "star_grief_vote32"}.
  std::vector<std::string> descriptor_types() const {
    std::vector<std::string> types;
    for (std::size_t c = 0; c < pipeline_->channel_count(); ++c) types.push_back(pipeline_->channel_name(c));
    return types;
  }
  const FrameInputConfig& config() const { return config_; }
  const std::string& detector_name() const { return config_.detector; }
  const std::string& extractor_name() const { return config_.extractor; }
  const std::string& image_topic() const { return image_sub_->topic(); }
  const std::string& odom_topic() const { return odom_sub_->topic(); }
  std::uint64_t replaced() const { return gate_ ? gate_->replaced() : 0; }  // frames replaced before processing

 private:
  Context& ctx_;
  FrameInputConfig config_;
  std::unique_ptr<features::FramePipeline> pipeline_;
  teach_replay::OdometryHistory odometry_;
  std::unique_ptr<NewestGate<sensor_msgs::msg::Image>> gate_;
  Subscription<sensor_msgs::msg::Image>::SharedPtr image_sub_;
  Subscription<nav_msgs::msg::Odometry>::SharedPtr odom_sub_;
  cv::Mat gray_;
  bool warned_encoding_ = false;
};

}  // namespace exabot::landmark_shell
