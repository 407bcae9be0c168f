// landmark_navigator: replays a taught landmark map (thesis 5.3.4, Algorithm 5).
//
// Subscribes `image_raw` (sensor_msgs/Image, camera QoS), `odom` (nav_msgs/Odometry),
// `/teach/command` (exabot_msgs/TeachCommand: START_REPLAY [argument = map directory; edge_ids =
// only these landmark edges, in order; azimuth_offset_rad added to every azimuth], STOP; remapped
// to /mission/navigator_command in hybrid compositions).
// Publishes `cmd_vel` (geometry_msgs/Twist; remapped to /cmd_vel or /landmark_navigator/cmd_vel),
// `~/status` (exabot_msgs/LandmarkNavStatus, per processed frame and per phase change) and
// `~/debug_image` (bgr8, thesis Fig. 5.2 with a legend and the numbers: overlay/; drawn only
// while someone subscribes, in this process or any other).
//
// Per segment: turn in place to the azimuth by odometry (on every /odom), then follow it with
// omega = c * mode until the odometer says s. Each frame gets the odometer interpolated at
// its stamp; only the newest frame is processed (replaced ones are counted as skipped);
// extraction and matching run on the executor strand and are bounded by frame_deadline_ms
// (landmarks by decreasing k, so a cut-short frame still has a mode, thesis 5.3.5).
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "exabot/executor/component.hpp"
#include "exabot/executor/planar_pose.hpp"
#include "exabot/landmark_shell/frame_input.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/image_conversion/image_conversion.hpp"
#include "exabot/landmark_navigator/overlay.hpp"
#include "exabot/teach_replay/navigator.hpp"

namespace exabot::landmark_navigator {

namespace {
namespace TC = exabot_msgs::msg::TeachCommand_Constants;
using teach_replay::NavigationPhase;


const char* state_name(NavigationPhase p) {
  switch (p) {
    case NavigationPhase::kIdle: return "idle";
    case NavigationPhase::kTurning: return "turning";
    case NavigationPhase::kFollowing: return "following";
    case NavigationPhase::kFinished: return "done";
  }
  return "idle";
}

// The parameters of this shell only (the core's: teach_replay::navigator_table(); the input's:
// landmark_shell::frame_input_table()).
struct NavigatorShellConfig {
  std::string map_path;
  bool autostart = true;
  double frame_deadline_ms = 0.0;
  int debug_histogram_height_px = 120;
};

const config::ParamTable<NavigatorShellConfig>& navigator_shell_table() {
  static const auto table =
      config::ParamTable<NavigatorShellConfig>()
          .add("map_path", [](auto& c) -> auto& { return c.map_path; },
               ParamInfo("", "map directory loaded at start (autostart) or on START_REPLAY without argument")
                   .names(PathRole::kInputDir))
          .add("autostart", [](auto& c) -> auto& { return c.autostart; },
               {"", "load map_path and start replaying at start()"})
          .add("frame_deadline_ms", [](auto& c) -> auto& { return c.frame_deadline_ms; },
               {"ms", "per-frame budget from the start of processing (extraction + matching); 0 = unlimited", 0.0,
                10000.0})
          .add("debug_histogram_height_px", [](auto& c) -> auto& { return c.debug_histogram_height_px; },
               {"px", "height of the histogram strip of the debug image", 20, 1000});
  return table;
}
}  // namespace

class LandmarkNavigator : public Component {
 public:
  explicit LandmarkNavigator(Context& ctx) : ctx_(ctx) {
    const NavigatorShellConfig shell = ctx.declare_table(navigator_shell_table());
    map_path_ = shell.map_path;
    autostart_ = shell.autostart;
    frame_deadline_ms_ = shell.frame_deadline_ms;
    debug_height_px_ = shell.debug_histogram_height_px;
    input_ = std::make_unique<landmark_shell::FrameInput>(ctx);
    // Every NavigatorConfig field (ReplayConfig's included, flat keys), validated with its rules.
    nav_config_ = ctx.declare_table(teach_replay::navigator_table());
    try {
      navigator_ = std::make_unique<teach_replay::Navigator>(nav_config_);
    } catch (const config::ConfigError& e) {  // the key of the field (nav_config_ was validated above)
      throw ParameterError(ctx.name(), e.field(), e.reason());
    }
    // Speeds and gains may change while it runs (ros2 param set /landmark_navigator
    // steering_gain_radps_per_px 0.003), from the next /odom or frame on, checked by the table
    // (ranges, and the turn gain against min_turn_speed_radps). min_turn_speed_radps is the
    // drive's, the matching settings are the map's: read once.
    ctx.allow_table_changes(teach_replay::navigator_table(), nav_config_,
                            {"forward_speed_mps", "steering_gain_radps_per_px", "max_angular_speed_radps",
                             "turn_gain_per_s", "max_turn_speed_radps", "turn_tolerance_rad"},
                            [this](const teach_replay::NavigatorConfig& c) { navigator_->set_motion(c); });
    cmd_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel");
    status_pub_ = ctx.create_publisher<exabot_msgs::msg::LandmarkNavStatus>("~/status");
    debug_pub_ = ctx.create_publisher<sensor_msgs::msg::Image>("~/debug_image", QoS::camera());
    input_->subscribe([this](const nav_msgs::msg::Odometry& m) { on_odom(m); },
                      [this](std::shared_ptr<const sensor_msgs::msg::Image> m) { process_frame(std::move(m)); });
    command_sub_ = ctx.create_subscription<exabot_msgs::msg::TeachCommand>(
        "/teach/command", QoS::default_profile(),
        [this](std::shared_ptr<const exabot_msgs::msg::TeachCommand> m) { on_command(*m); });
  }

  void start() override {
    if (autostart_) {
      if (map_path_.empty()) throw ParameterError(ctx_.name(), "map_path", "empty, but autostart is true");
      std::string reason;
      if (!load_and_start(map_path_, reason)) throw ComponentError("component '" + ctx_.name() + "': parameter 'map_path'", reason);
    }
  }

  void stop() override {
    navigator_->stop();
    publish_twist(0.0, 0.0);
  }

 private:
  // The map's chain (edge_ids empty) or the edges edge_ids of a hybrid map, azimuths + offset
  // (teach_replay::landmark_segments); false with the reason (the map, the channels, an edge).
  bool load_and_start(const std::string& dir, std::string& reason, std::span<const maps::EdgeId> edge_ids = {},
                      double azimuth_offset_rad = 0.0) {
    try {
      const maps::TopologicalMap map = maps::load_map(dir);
      if (map.descriptor_types() != input_->descriptor_types()) {
        std::string have, want;
        for (const auto& t : map.descriptor_types()) have += (have.empty() ? "" : "+") + t;
        for (const auto& t : input_->descriptor_types()) want += (want.empty() ? "" : "+") + t;
        reason = "map '" + dir + "' has descriptors " + have + ", the detector/extractor/extractor2 parameters give " + want;
        return false;
      }
      auto segments = teach_replay::landmark_segments(map, edge_ids, azimuth_offset_rad);
      if (segments.empty()) {
        reason = "map '" + dir + "' has no landmark segment";
        return false;
      }
      segment_count_ = static_cast<uint32_t>(segments.size());
      navigator_->start(std::move(segments));
    } catch (const std::exception& e) {
      reason = e.what();
      return false;
    }
    last_phase_ = NavigationPhase::kIdle;
    EXABOT_INFO(ctx_.logger(), "replaying " << dir << ": " << segment_count_ << " segments"
                                            << (edge_ids.empty() ? std::string() : " (edges " + edge_list(edge_ids) + ")")
                                            << ", azimuth offset " << azimuth_offset_rad << " rad");
    return true;
  }

  static std::string edge_list(std::span<const maps::EdgeId> ids) {
    std::string s;
    for (const maps::EdgeId id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
    return s;
  }

  // START_REPLAY that cannot start: whatever was being replayed stops (the command asked for
  // another replay), an error log with the reason, state "failed".
  void on_command(const exabot_msgs::msg::TeachCommand& c) {
    if (c.command() == TC::START_REPLAY) {
      const std::string dir = c.argument().empty() ? map_path_ : c.argument();
      const std::vector<maps::EdgeId> edge_ids(c.edge_ids().begin(), c.edge_ids().end());
      std::string reason;
      if (dir.empty()) {
        reason = "START_REPLAY without argument and parameter map_path is empty";
      } else if (load_and_start(dir, reason, edge_ids, static_cast<double>(c.azimuth_offset_rad()))) {
        return;
      }
      ctx_.logger().error("cannot replay: " + reason);
      if (navigator_->phase() != NavigationPhase::kIdle) {
        navigator_->stop();
        publish_twist(0.0, 0.0);
      }
      last_phase_ = NavigationPhase::kIdle;
      publish_idle_status("failed");
    } else if (c.command() == TC::STOP && navigator_->phase() != NavigationPhase::kIdle) {
      navigator_->stop();
      publish_twist(0.0, 0.0);
      publish_idle_status("idle");
    }
  }

  // After FrameInput added the sample to its odometry history (and before it polls the frame gate).
  void on_odom(const nav_msgs::msg::Odometry& m) {
    const NavigationPhase phase = navigator_->phase();
    if (phase == NavigationPhase::kTurning || phase == NavigationPhase::kFollowing) {
      const auto& s = input_->odometry().latest();
      apply(navigator_->update(s.odometer_m, s.heading_rad), nullptr, 0.0, &m.header().stamp());
    }
  }

  // The newest frame, once odometry covers its stamp (or odom_wait_ms passed).
  void process_frame(std::shared_ptr<const sensor_msgs::msg::Image> msg) {
    const NavigationPhase phase = navigator_->phase();
    if (phase == NavigationPhase::kIdle || phase == NavigationPhase::kFinished || input_->odometry().empty()) return;
    const auto t0 = teach_replay::Clock::now();
    if (!input_->to_gray(*msg)) {
      ++skipped_;
      return;
    }
    const teach_replay::OdometrySample pose = input_->odometry().at(Time::from_msg(msg->header().stamp()).ns);
    teach_replay::NavigationOutput out;
    if (phase == NavigationPhase::kFollowing) {
      std::optional<teach_replay::Clock::time_point> deadline;
      if (frame_deadline_ms_ > 0.0) {
        deadline = t0 + std::chrono::duration_cast<teach_replay::Clock::duration>(
                            std::chrono::duration<double, std::milli>(frame_deadline_ms_));
      }
      input_->extract();
      out = navigator_->update(input_->channels(), pose.odometer_m, pose.heading_rad, deadline);
    } else {
      input_->keypoints().clear();
      out = navigator_->update(pose.odometer_m, pose.heading_rad);
    }
    const double elapsed_ms = std::chrono::duration<double, std::milli>(teach_replay::Clock::now() - t0).count();
    apply(out, msg.get(), elapsed_ms);
  }

  // Publishes the command, and the status when a frame was processed or the phase changed.
  // The status stamp is that of the data that caused it: the frame, else the odometry sample
  // (`odom_stamp`), else now — so a replay on simulated time stamps its end deterministically.
  void apply(const teach_replay::NavigationOutput& out, const sensor_msgs::msg::Image* frame, double elapsed_ms,
             const builtin_interfaces::msg::Time* odom_stamp = nullptr) {
    publish_twist(out.linear_mps, out.angular_radps);
    const bool phase_changed = out.phase != last_phase_;
    if (phase_changed) {
      EXABOT_INFO(ctx_.logger(), "segment " << out.segment << ": " << state_name(out.phase));
      last_phase_ = out.phase;
    }
    if (frame == nullptr && !phase_changed) return;
    auto status = std::make_shared<exabot_msgs::msg::LandmarkNavStatus>();
    status->header().stamp(frame != nullptr ? frame->header().stamp() : odom_stamp != nullptr ? *odom_stamp : ctx_.now().to_msg());
    status->header().frame_id(frame != nullptr ? frame->header().frame_id() : std::string());
    status->state(state_name(out.phase));
    status->segment_index(out.segment < 0 ? 0U : static_cast<uint32_t>(out.segment));
    status->segment_count(segment_count_);
    status->distance_m(static_cast<float>(out.distance_m));
    status->segment_length_m(static_cast<float>(navigator_->replayer().has_segment() ? navigator_->replayer().length_m() : 0.0));
    status->angular_cmd(static_cast<float>(out.angular_radps));
    status->processing_ms(static_cast<float>(elapsed_ms));
    status->frames_skipped(skipped_ + input_->replaced());
    // teach_replay::status_confidence of the frame's histogram (0 without a mode, while turning
    // and on odometry-only updates): what the mission compares with landmark_min_confidence.
    status->confidence(out.confidence);
    if (out.replay) {
      const auto& rr = *out.replay;
      status->landmarks_expected(static_cast<uint32_t>(rr.active_landmarks));
      status->landmarks_processed(static_cast<uint32_t>(rr.processed_landmarks));
      status->matches(static_cast<uint32_t>(rr.matched_landmarks));
      const auto& bins = navigator_->replayer().histogram().bins();
      status->histogram().assign(bins.begin(), bins.end());
      status->mode_px(rr.mode.valid ? rr.mode.mode_px : 0.0F);
      // The overlay costs one counter read while nobody subscribes: subscription_count()
      // counts this executor's subscriptions and the matched DDS readers of every other
      // participant (a Foxglove bridge elsewhere), so nothing is drawn, allocated or copied
      // for nobody.
      if (frame != nullptr) {
        const std::size_t subscribers = debug_pub_->subscription_count();
        if (subscribers > 0) publish_debug(*frame, out, rr, elapsed_ms);
        note_debug_subscribers(subscribers);
      }
    }
    status_pub_->publish(std::shared_ptr<const exabot_msgs::msg::LandmarkNavStatus>(std::move(status)));
  }

  // One info line when the first subscriber comes and when the last one leaves.
  void note_debug_subscribers(std::size_t subscribers) {
    if ((subscribers > 0) != (debug_subscribers_ > 0)) {
      ctx_.logger().info(subscribers > 0 ? debug_pub_->topic() + ": " + std::to_string(subscribers) +
                                               " subscriber(s), drawing the overlay"
                                         : debug_pub_->topic() + ": no subscriber, overlay off (" +
                                               std::to_string(overlays_drawn_) + " drawn so far)");
    }
    debug_subscribers_ = subscribers;
  }

  // Draws straight into the outgoing message's pixels (bgr8, no intermediate image). The
  // message is reused once every receiver let go of the previous one (intra-process
  // subscribers hold it; a DDS write has serialized it before publish returns).
  void publish_debug(const sensor_msgs::msg::Image& frame, const teach_replay::NavigationOutput& out,
                     const teach_replay::ReplayResult& rr, double elapsed_ms) {
    if (!image_conversion::to_mat(frame, image_conversion::Target::Bgr, debug_bgr_).empty()) return;
    if (!debug_msg_ || debug_msg_.use_count() > 1) debug_msg_ = std::make_shared<sensor_msgs::msg::Image>();
    sensor_msgs::msg::Image& img = *debug_msg_;
    const cv::Size size = landmark_navigator::overlay_size(debug_bgr_.size(), debug_height_px_);
    img.header(frame.header());
    img.width(static_cast<uint32_t>(size.width));
    img.height(static_cast<uint32_t>(size.height));
    img.encoding("bgr8");
    img.is_bigendian(0);
    img.step(static_cast<uint32_t>(size.width * 3));
    img.data().resize(static_cast<std::size_t>(size.width) * size.height * 3);
    cv::Mat canvas(size, CV_8UC3, img.data().data());
    const auto& replayer = navigator_->replayer();
    const OverlayNumbers numbers =
        overlay_numbers(rr, state_name(out.phase), out.segment, static_cast<int>(segment_count_), out.distance_m,
                        replayer.has_segment() ? replayer.length_m() : 0.0, out.angular_radps, out.confidence, elapsed_ms);
    if (!draw_overlay(debug_bgr_, input_->keypoints(), replayer, rr, numbers, debug_height_px_, canvas)) return;
    ++overlays_drawn_;
    debug_pub_->publish(std::shared_ptr<const sensor_msgs::msg::Image>(debug_msg_));
  }

  void publish_idle_status(const char* state) {
    exabot_msgs::msg::LandmarkNavStatus s;
    s.header().stamp(ctx_.now().to_msg());
    s.state(state);
    s.segment_count(segment_count_);
    status_pub_->publish(std::move(s));
  }

  void publish_twist(double linear_mps, double angular_radps) { cmd_pub_->publish(planar_twist(linear_mps, angular_radps)); }

  Context& ctx_;
  std::string map_path_;
  bool autostart_ = true;
  double frame_deadline_ms_ = 0.0;
  int debug_height_px_ = 120;
  cv::Mat debug_bgr_;                                   // the frame in BGR, while someone subscribes
  std::shared_ptr<sensor_msgs::msg::Image> debug_msg_;  // reused while nobody else holds it
  std::size_t debug_subscribers_ = 0;                   // at the previous processed frame
  std::uint64_t overlays_drawn_ = 0;
  teach_replay::NavigatorConfig nav_config_;
  std::unique_ptr<teach_replay::Navigator> navigator_;
  Publisher<geometry_msgs::msg::Twist>::SharedPtr cmd_pub_;
  Publisher<exabot_msgs::msg::LandmarkNavStatus>::SharedPtr status_pub_;
  Publisher<sensor_msgs::msg::Image>::SharedPtr debug_pub_;
  Subscription<exabot_msgs::msg::TeachCommand>::SharedPtr command_sub_;
  std::unique_ptr<landmark_shell::FrameInput> input_;
  NavigationPhase last_phase_ = NavigationPhase::kIdle;
  uint32_t segment_count_ = 0;
  std::uint64_t skipped_ = 0;
};

}  // namespace exabot::landmark_navigator

EXABOT_REGISTER_COMPONENT(exabot::landmark_navigator::LandmarkNavigator)
