// landmark_mapper: teaches a landmark map (thesis 5.3.3, Algorithm 4) from camera frames,
// odometry and teach commands, and writes it with maps::save_map.
//
// Subscribes `image_raw` (sensor_msgs/Image, camera QoS), `odom` (nav_msgs/Odometry),
// `/teach/command` (exabot_msgs/TeachCommand: START_SEGMENT, END_SEGMENT, SAVE_MAP, STOP).
// Publishes `~/status` (exabot_msgs/LandmarkTeachStatus per processed frame and per command:
// tracked-landmark counts of the current segment, frames processed and skipped).
//
// Each frame gets the odometer and heading interpolated at its own stamp; a frame newer than
// the latest odometry waits (up to odom_wait_ms) for the pose that covers it. Only the newest
// waiting frame is processed; replaced ones are counted as skipped. Feature extraction and
// Algorithm 4 run on the executor strand, never on a DDS thread.
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <sstream>

#include "exabot/executor/component.hpp"
#include "exabot/landmark_shell/frame_input.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/teach_replay/teacher.hpp"

namespace exabot::landmark_mapper {

namespace {
namespace TC = exabot_msgs::msg::TeachCommand_Constants;

// The parameters of this shell only (the core's: teach_replay::teach_table(); the input's:
// landmark_shell::frame_input_table()).
struct MapperShellConfig {
  std::string map_path;
  bool save_on_stop = true;
};

const config::ParamTable<MapperShellConfig>& mapper_shell_table() {
  static const auto table =
      config::ParamTable<MapperShellConfig>()
          .add("map_path", [](auto& c) -> auto& { return c.map_path; },
               ParamInfo("", "map directory written on SAVE_MAP without argument and at shutdown (empty: only "
                             "SAVE_MAP with argument)")
                   .names(PathRole::kOutput))
          .add("save_on_stop", [](auto& c) -> auto& { return c.save_on_stop; },
               {"", "write the map to map_path at shutdown if it changed"});
  return table;
}

}  // namespace

class LandmarkMapper : public Component {
 public:
  explicit LandmarkMapper(Context& ctx) : ctx_(ctx) {
    const MapperShellConfig shell = ctx.declare_table(mapper_shell_table());
    map_path_ = shell.map_path;
    save_on_stop_ = shell.save_on_stop;
    const teach_replay::TeachConfig teach = ctx.declare_table(teach_replay::teach_table());  // validated
    input_ = std::make_unique<landmark_shell::FrameInput>(ctx);
    try {
      mapper_ = std::make_unique<teach_replay::Mapper>(teach, input_->descriptor_types());
    } catch (const config::ConfigError& e) {  // the key of the field (teach was validated above)
      throw ParameterError(ctx.name(), e.field(), e.reason());
    } catch (const std::exception& e) {  // descriptor types the map format refuses
      throw ComponentError("component '" + ctx.name() + "'", e.what());
    }
    status_pub_ = ctx.create_publisher<exabot_msgs::msg::LandmarkTeachStatus>("~/status");
    input_->subscribe(nullptr, [this](std::shared_ptr<const sensor_msgs::msg::Image> m) { process_frame(std::move(m)); });
    command_sub_ = ctx.create_subscription<exabot_msgs::msg::TeachCommand>(
        "/teach/command", QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::TeachCommand> m) { on_command(*m); });
  }

  void start() override {
    EXABOT_INFO(ctx_.logger(), "teaching from " << input_->image_topic() << " and " << input_->odom_topic()
                                                << "; map_path '" << map_path_ << "'");
  }

  void stop() override {
    if (mapper_->learning()) end_segment();
    if (save_on_stop_ && dirty_ && !map_path_.empty()) save(map_path_);
  }

 private:
  // The newest frame, once odometry covers its stamp (or odom_wait_ms passed).
  void process_frame(std::shared_ptr<const sensor_msgs::msg::Image> msg) {
    if (input_->odometry().empty()) {
      if (!warned_no_odom_) ctx_.logger().warn("frames arrive but no odometry on " + input_->odom_topic() + " yet: skipped");
      warned_no_odom_ = true;
      ++skipped_;
      return;
    }
    if (!input_->to_gray(*msg)) {
      ++skipped_;
      return;
    }
    const teach_replay::OdometrySample pose = input_->odometry().at(Time::from_msg(msg->header().stamp()).ns);
    if (!mapper_->learning()) {
      ++frames_;
      publish_status("idle", &msg->header().stamp());  // nothing to learn: extraction skipped
      return;
    }
    if (pose.odometer_m < segment_start_m_) {
      // Stamped before the segment started (it waited for odometry while START arrived):
      // it would get a negative distance f, which no landmark may have.
      ++skipped_;
      publish_status("before_segment", &msg->header().stamp());
      return;
    }
    if (!mapper_->keyframe_due(pose.odometer_m)) {
      ++frames_;
      publish_status("keyframe_skipped", &msg->header().stamp());  // nearer than keyframe_spacing_m
      return;
    }
    input_->extract();
    last_ = mapper_->process(input_->channels(), pose.odometer_m);
    last_distance_m_ = pose.odometer_m - segment_start_m_;
    ++frames_;
    publish_status("frame", &msg->header().stamp());
  }

  void on_command(const exabot_msgs::msg::TeachCommand& c) {
    const auto& odometry = input_->odometry();
    const teach_replay::OdometrySample pose = odometry.empty() ? teach_replay::OdometrySample{} : odometry.latest();
    switch (c.command()) {
      case TC::START_SEGMENT:
        if (mapper_->learning()) end_segment();
        mapper_->command(teach_replay::TeachCommand::kStartSegment, pose.odometer_m, pose.heading_rad);
        segment_start_m_ = pose.odometer_m;
        last_ = {};
        EXABOT_INFO(ctx_.logger(), "segment " << mapper_->map().edges().size() << " started, azimuth "
                                              << pose.heading_rad << " rad");
        publish_status("started");
        break;
      case TC::END_SEGMENT:
      case TC::STOP:
        if (mapper_->learning()) end_segment();
        break;
      case TC::SAVE_MAP:
        if (mapper_->learning()) end_segment();
        if (!c.argument().empty()) {
          save(c.argument());
        } else if (!map_path_.empty()) {
          save(map_path_);
        } else {
          ctx_.logger().error("SAVE_MAP without argument and parameter map_path is empty: map not saved");
        }
        break;
      default:
        break;  // path-edge and replay commands belong to other components
    }
  }

  void end_segment() {
    const auto& odometry = input_->odometry();
    const teach_replay::OdometrySample pose = odometry.empty() ? teach_replay::OdometrySample{} : odometry.latest();
    mapper_->command(teach_replay::TeachCommand::kEndSegment, pose.odometer_m, pose.heading_rad);
    dirty_ = true;
    last_distance_m_ = pose.odometer_m - segment_start_m_;
    EXABOT_INFO(ctx_.logger(), "segment ended after " << last_distance_m_ << " m");
    publish_status("ended");
  }

  void save(const std::string& dir) {
    if (mapper_->map().edges().empty()) {
      ctx_.logger().warn("no segment taught yet: map '" + dir + "' not written");
      return;
    }
    try {
      maps::save_map(mapper_->map(), dir);
      dirty_ = false;
      saved_path_ = dir;
      EXABOT_INFO(ctx_.logger(), "map with " << mapper_->map().edges().size() << " segments written to " << dir);
      publish_status("saved");
    } catch (const std::exception& e) {
      ctx_.logger().error(std::string("cannot save the map: ") + e.what());
      publish_status("save_failed");
    }
  }

  // stamp: the processed frame's, else now (commands, saving).
  void publish_status(const char* event, const builtin_interfaces::msg::Time* stamp = nullptr) {
    auto out = std::make_shared<exabot_msgs::msg::LandmarkTeachStatus>();
    out->header().stamp(stamp != nullptr ? *stamp : ctx_.now().to_msg());
    out->event(event);
    out->learning(mapper_->learning());
    out->segments(static_cast<uint32_t>(mapper_->map().edges().size()));
    out->distance_m(static_cast<float>(last_distance_m_));
    out->tracked(static_cast<uint32_t>(last_.tracked));
    out->continued(static_cast<uint32_t>(last_.continued));
    out->started(static_cast<uint32_t>(last_.started));
    out->finished(static_cast<uint32_t>(last_.finished));
    out->map_landmarks(static_cast<uint32_t>(last_.map_landmarks));
    out->frames_processed(frames_);
    out->frames_skipped(skipped_ + input_->replaced());
    out->saved_path(saved_path_);
    status_pub_->publish(std::shared_ptr<const exabot_msgs::msg::LandmarkTeachStatus>(std::move(out)));
  }

  Context& ctx_;
  std::string map_path_;
  bool save_on_stop_ = true;
  std::unique_ptr<teach_replay::Mapper> mapper_;
  Publisher<exabot_msgs::msg::LandmarkTeachStatus>::SharedPtr status_pub_;
  Subscription<exabot_msgs::msg::TeachCommand>::SharedPtr command_sub_;
  std::unique_ptr<landmark_shell::FrameInput> input_;
  teach_replay::TeachFrameResult last_;
  double segment_start_m_ = 0.0, last_distance_m_ = 0.0;
  std::uint64_t frames_ = 0, skipped_ = 0;
  bool dirty_ = false, warned_no_odom_ = false;
  std::string saved_path_;
};

}  // namespace exabot::landmark_mapper

EXABOT_REGISTER_COMPONENT(exabot::landmark_mapper::LandmarkMapper)
