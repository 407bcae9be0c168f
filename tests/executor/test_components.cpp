#include "test_components.hpp"

#include <fstream>
#include <thread>

namespace exabot::testing {

Talker::Talker(Context& ctx) : ctx_(ctx) {
  double rate = ctx.declare<double>("rate_hz", 50.0, {"Hz", "publishing rate", 0.1, 1000.0});
  count_ = ctx.declare<int64_t>("count", 0, {"", "messages to publish (0: no limit)", 0, 1e9});
  width_ = ctx.declare<int64_t>("width", 64, {"px", "image width", 1, 4096});
  height_ = ctx.declare<int64_t>("height", 48, {"px", "image height", 1, 4096});
  linear_ = ctx.declare<double>("linear_m_s", 0.25, {"m/s", "linear.x of the Twists", -2.0, 2.0});
  wait_for_subscribers_ = ctx.declare<bool>(
      "wait_for_subscribers", false, {"", "publish nothing until both topics have a subscriber (e.g. a recorder)"});
  twist_pub_ = ctx.create_publisher<geometry_msgs::msg::Twist>("cmd_vel");
  image_pub_ = ctx.create_publisher<sensor_msgs::msg::Image>("image_raw", QoS::camera());
  timer_ = ctx.create_wall_timer(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate)), [this] { tick(); });
}

void Talker::start() { started = true; }
void Talker::stop() { stopped = true; }

void Talker::tick() {
  if (count_ > 0 && published >= count_) return;
  if (wait_for_subscribers_ && (twist_pub_->subscription_count() == 0 || image_pub_->subscription_count() == 0)) return;
  int n = published.load();
  geometry_msgs::msg::Twist t;
  t.linear().x(linear_);
  t.angular().z(0.001 * n);
  twist_pub_->publish(t);
  auto img = std::make_shared<sensor_msgs::msg::Image>();
  img->header().stamp(ctx_.now().to_msg());
  img->header().frame_id(std::to_string(n));
  img->width(static_cast<uint32_t>(width_));
  img->height(static_cast<uint32_t>(height_));
  img->encoding("rgb8");
  img->step(static_cast<uint32_t>(width_ * 3));
  img->data().resize(static_cast<std::size_t>(width_ * height_ * 3));
  for (std::size_t i = 0; i < img->data().size(); ++i) img->data()[i] = static_cast<uint8_t>((i + n) & 0xFF);
  {
    std::lock_guard<std::mutex> lock(mutex);
    published_images.push_back(img.get());
  }
  image_pub_->publish(std::shared_ptr<const sensor_msgs::msg::Image>(img));
  ++published;
}

Listener::Listener(Context& ctx) : ctx_(ctx) {
  result_file = ctx.declare<std::string>("result_file", "",
                                         ParamInfo("", "write counts here on stop (cross-process tests)").names(PathRole::kOutput));
  twist_sub_ = ctx.create_subscription<geometry_msgs::msg::Twist>(
      "cmd_vel", QoS::default_profile(), [this](std::shared_ptr<const geometry_msgs::msg::Twist> m) {
        std::lock_guard<std::mutex> lock(mutex);
        twists.push_back(*m);
      });
  image_sub_ = ctx.create_subscription<sensor_msgs::msg::Image>(
      "image_raw", QoS::camera(), [this](std::shared_ptr<const sensor_msgs::msg::Image> m) {
        int c = ++concurrent;
        int prev = max_concurrent.load();
        while (c > prev && !max_concurrent.compare_exchange_weak(prev, c)) {
        }
        {
          std::lock_guard<std::mutex> lock(mutex);
          image_addresses.push_back(m.get());
          images.push_back(m);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        --concurrent;
      });
}

void Listener::stop() {
  stopped = true;
  if (result_file.empty()) return;
  std::lock_guard<std::mutex> lock(mutex);
  std::ofstream out(result_file);
  out << "twists " << twists.size() << "\nimages " << images.size() << "\n";
  if (!images.empty()) {
    const auto& im = *images.back();
    out << "last_image " << im.width() << "x" << im.height() << " " << im.encoding() << " " << im.data().size() << "\n";
  }
  if (!twists.empty()) out << "last_linear_x " << twists.back().linear().x() << "\n";
}

ParamProbe::ParamProbe(Context& ctx) {
  gain = ctx.declare<double>("gain", 0.5, {"1/px", "a bounded double", 0.0, 1.0});
  count = ctx.declare<int64_t>("count", 3, {"", "a bounded int", 1, 10});
  enabled = ctx.declare<bool>("enabled", false, {"", "a bool"});
  mode = ctx.declare<std::string>("mode", "fast", ParamInfo("", "one of two").one_of({"fast", "slow"}));
  weights = ctx.declare<std::vector<double>>("weights", {1.0, 2.0}, {"", "a list", 0.0, 100.0});
}

PathProbe::PathProbe(Context& ctx) {
  input_dir = ctx.declare<std::string>("input_dir", "", ParamInfo("", "a folder read").names(PathRole::kInputDir));
  input_file = ctx.declare<std::string>("input_file", "", ParamInfo("", "a file read").names(PathRole::kInputFile));
  output = ctx.declare<std::string>("output", "", ParamInfo("", "a file written").names(PathRole::kOutput));
  device = ctx.declare<std::string>("device", "", ParamInfo("", "a device").names(PathRole::kDevice));
  source = ctx.declare<std::string>("source", "", ParamInfo("", "a file, folder or device").names(PathRole::kInputOrDevice));
  input_files = ctx.declare<std::vector<std::string>>("input_files", {}, ParamInfo("", "files read").names(PathRole::kInputFile));
}

void FailingStart::start() {
  throw ComponentError("component '" + ctx_.name() + "': parameter 'device'", "'/dev/video99' does not exist");
}

Ticker::Ticker(Context& ctx) : ctx_(ctx) {
  double period_s = ctx.declare<double>("period_s", 0.1, {"s", "tick period on the context clock", 0.001, 10.0});
  timer_ = ctx.create_timer(std::chrono::nanoseconds(static_cast<int64_t>(period_s * 1e9)), [this] {
    ++ticks;
    last_tick_ns = ctx_.now().ns;
  });
}

ClockSource::ClockSource(Context& ctx) {
  double start_s = ctx.declare<double>("start_s", 1000.0, {"s", "first simulated time", 0.0, 1e9});
  double step_s = ctx.declare<double>("step_s", 0.01, {"s", "simulated time per tick", 0.0, 10.0});
  double period_ms = ctx.declare<double>("period_ms", 1.0, {"ms", "wall time per tick", 0.1, 1000.0});
  sim_ns = static_cast<int64_t>(start_s * 1e9);
  step_ns_ = static_cast<int64_t>(step_s * 1e9);
  pub_ = ctx.create_publisher<rosgraph_msgs::msg::Clock>("/clock");
  timer_ = ctx.create_wall_timer(std::chrono::nanoseconds(static_cast<int64_t>(period_ms * 1e6)), [this] {
    rosgraph_msgs::msg::Clock c;
    c.clock(Time{sim_ns.load()}.to_msg());
    pub_->publish(c);
    sim_ns += step_ns_;
  });
}

}  // namespace exabot::testing

EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::Talker)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::Listener)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::ParamProbe)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::PathProbe)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::FailingStart)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::FailingStop)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::Ticker)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::testing::ClockSource)
