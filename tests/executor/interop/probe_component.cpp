// exabot::interop::Probe: a test component that proves what reached it over DDS.
// - echoes every geometry_msgs/Twist received on `cmd_vel` to `cmd_vel_echo` (a foreign DDS
//   program can then check the round trip), and counts them;
// - counts the sensor_msgs/Image frames received on `image` and remembers the last frame's
//   geometry and encoding;
// - writes both counts to `result_file` (key=value lines, written atomically: temp file, fsync,
//   rename) every `write_period_ms` and at stop(), so that a test process can poll it.
// Used by tests/executor/interop (Cyclone DDS) and tests/executor/netns (two network namespaces).
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <sstream>

#include "exabot/executor/component.hpp"

namespace exabot::interop {

class Probe : public Component {
 public:
  explicit Probe(Context& ctx) : ctx_(ctx) {
    result_file_ = ctx.declare<std::string>(
        "result_file", "", ParamInfo("", "file the counts are written to (empty: none)").names(PathRole::kOutput));
    write_period_ms_ = ctx.declare<int64_t>("write_period_ms", 200, {"ms", "how often result_file is rewritten", 10, 10000});
    image_reliable_ = ctx.declare<bool>("image_reliable", false,
                                        {"", "RELIABLE image reader (lost UDP fragments are resent) instead of the camera preset's BEST_EFFORT"});
    echo_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel_echo");
    cmd_sub_ = ctx.create_subscription<geometry_msgs::msg::Twist>(
        "cmd_vel", QoS::default_profile(), [this](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
          ++cmd_vel_count_;
          last_cmd_ = *m;
          echo_pub_->publish(m);
        });
    QoS image_qos = QoS::camera();
    if (image_reliable_) image_qos.best_effort_readers = false;
    image_sub_ = ctx.create_subscription<sensor_msgs::msg::Image>(
        "image", image_qos, [this](std::shared_ptr<const sensor_msgs::msg::Image> m) {
          ++image_count_;
          width_ = m->width();
          height_ = m->height();
          step_ = m->step();
          encoding_ = m->encoding();
          data_bytes_ = m->data().size();
        });
    timer_ = ctx.create_wall_timer(std::chrono::milliseconds(write_period_ms_), [this] { write_result(); });
  }

  void stop() override { write_result(); }

 private:
  void write_result() {
    if (result_file_.empty()) return;
    std::ostringstream os;
    os << "images=" << image_count_ << "\nwidth=" << width_ << "\nheight=" << height_ << "\nstep=" << step_
       << "\nencoding=" << encoding_ << "\ndata_bytes=" << data_bytes_ << "\ncmd_vel=" << cmd_vel_count_
       << "\nlast_linear_x=" << last_cmd_.linear().x() << "\nlast_angular_z=" << last_cmd_.angular().z() << "\n";
    const std::string text = os.str();
    const std::string tmp = result_file_ + ".tmp";
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) {
      ctx_.logger().throttled(LogLevel::Warn, "open", std::chrono::seconds(5), "cannot write " + tmp);
      return;
    }
    bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
    ok = ::fsync(fd) == 0 && ok;
    ::close(fd);
    if (!ok || std::rename(tmp.c_str(), result_file_.c_str()) != 0) {
      ctx_.logger().throttled(LogLevel::Warn, "write", std::chrono::seconds(5), "cannot write " + result_file_);
    }
  }

  Context& ctx_;
  std::string result_file_;
  int64_t write_period_ms_ = 200;
  bool image_reliable_ = false;
  Publisher<geometry_msgs::msg::Twist>::SharedPtr echo_pub_;
  Subscription<geometry_msgs::msg::Twist>::SharedPtr cmd_sub_;
  Subscription<sensor_msgs::msg::Image>::SharedPtr image_sub_;
  Timer::SharedPtr timer_;
  // Touched only on this component's strand (callbacks and timer never run concurrently).
  uint64_t image_count_ = 0, cmd_vel_count_ = 0;
  uint32_t width_ = 0, height_ = 0, step_ = 0;
  std::size_t data_bytes_ = 0;
  std::string encoding_;
  geometry_msgs::msg::Twist last_cmd_;
};

}  // namespace exabot::interop

EXABOT_REGISTER_TESTING_COMPONENT(exabot::interop::Probe)
