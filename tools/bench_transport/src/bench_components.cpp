// Components of the transport benchmark (library exabot_bench_transport_component):
// - exabot::bench_transport::FramePublisher: numbered synthetic frames (default 640x480 rgb8 at
//   30 Hz) on `image`, header.stamp = system time just before publish, header.frame_id = the
//   sequence number, which is also written into the first 8 pixel bytes;
// - exabot::bench_transport::FrameReceiver: one FrameRecord per frame received on `image`
//   (latency = system time at the callback - stamp), written to `result_file` at stop().
// In one process the receiver also checks that it got the very object the publisher published
// (the zero-copy contract of the runtime), through a table of published pointers.
#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <charconv>
#include <cstdio>
#include <cstring>

#include "exabot/bench_transport/latency_stats.hpp"
#include "exabot/executor/component.hpp"
#include "exabot/executor/atomic_file.hpp"

namespace exabot::bench_transport {
namespace {

// Published message pointers by sequence number (ring), for the in-process identity check.
constexpr std::size_t kRing = 4096;
std::array<std::atomic<uint64_t>, kRing> g_ring_seq{};  // seq + 1 (0: empty)
std::array<std::atomic<const void*>, kRing> g_ring_ptr{};

void remember_published(uint64_t seq, const void* p) {
  g_ring_ptr[seq % kRing].store(p, std::memory_order_relaxed);
  g_ring_seq[seq % kRing].store(seq + 1, std::memory_order_release);
}
// 1: same object, 0: another object, -1: this process did not publish frame `seq`.
int same_as_published(uint64_t seq, const void* p) {
  if (g_ring_seq[seq % kRing].load(std::memory_order_acquire) != seq + 1) return -1;
  return g_ring_ptr[seq % kRing].load(std::memory_order_relaxed) == p ? 1 : 0;
}


}  // namespace

class FramePublisher : public Component {
 public:
  explicit FramePublisher(Context& ctx) : ctx_(ctx) {
    width_ = ctx.declare<int64_t>("width", 640, {"px", "frame width", 1, 8192});
    height_ = ctx.declare<int64_t>("height", 480, {"px", "frame height", 1, 8192});
    rate_hz_ = ctx.declare<double>("rate_hz", 30.0, {"Hz", "frames per second", 0.1, 1000.0});
    frames_ = ctx.declare<int64_t>("frames", 300, {"", "frames to publish, then stop (0: forever)", 0, 1e9});
    wait_for_subscribers_ = ctx.declare<int64_t>(
        "wait_for_subscribers", 1, {"", "start once this many subscribers (local + remote) are matched", 0, 100});
    wait_timeout_s_ = ctx.declare<double>("wait_timeout_s", 20.0, {"s", "give up (exit code 3) after this long without them", 0.1, 3600});
    settle_s_ = ctx.declare<double>("settle_s", 0.5, {"s", "pause after matching (the reader side matches later)", 0.0, 60});
    linger_s_ = ctx.declare<double>("linger_s", 0.5, {"s", "after the last frame, wait this long before shutting down", 0.0, 60});
    shutdown_when_done_ = ctx.declare<bool>("shutdown_when_done", true, {"", "request the executor's shutdown after the last frame"});
    publisher_ = ctx.create_publisher<sensor_msgs::msg::Image>("image", QoS::camera());
    period_ = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz_));
    timer_ = ctx.create_wall_timer(period_, [this] { tick(); });
  }

 private:
  enum class State { Waiting, Settling, Running, Lingering, Done };

  std::shared_ptr<sensor_msgs::msg::Image> take_message() {
    // Reuse a message no subscriber holds any more: no allocation in the steady state.
    for (auto& m : pool_)
      if (m.use_count() == 1) return m;
    auto m = std::make_shared<sensor_msgs::msg::Image>();
    m->data().reserve(static_cast<std::size_t>(width_ * height_ * 3));
    if (pool_.size() < 8) pool_.push_back(m);
    return m;
  }

  void tick() {
    const auto now = std::chrono::steady_clock::now();
    switch (state_) {
      case State::Waiting:
        if (state_since_ == std::chrono::steady_clock::time_point{}) state_since_ = now;
        if (publisher_->subscription_count() >= static_cast<std::size_t>(wait_for_subscribers_)) {
          enter(State::Settling, now);
        } else if (now - state_since_ > std::chrono::duration<double>(wait_timeout_s_)) {
          ctx_.logger().error("no subscriber on " + publisher_->topic() + " after " + std::to_string(wait_timeout_s_) + " s");
          enter(State::Done, now);
          ctx_.request_shutdown("no subscriber", 3);
        }
        return;
      case State::Settling:
        if (now - state_since_ >= std::chrono::duration<double>(settle_s_)) enter(State::Running, now);
        return;
      case State::Running:
        publish_one();
        if (frames_ > 0 && seq_ >= static_cast<uint64_t>(frames_)) enter(State::Lingering, now);
        return;
      case State::Lingering:
        if (now - state_since_ >= std::chrono::duration<double>(linger_s_)) {
          enter(State::Done, now);
          if (shutdown_when_done_) ctx_.request_shutdown("published " + std::to_string(seq_) + " frames", 0);
        }
        return;
      case State::Done:
        return;
    }
  }

  void enter(State s, std::chrono::steady_clock::time_point now) {
    state_ = s;
    state_since_ = now;
  }

  void publish_one() {
    auto msg = take_message();
    const std::size_t bytes = static_cast<std::size_t>(width_ * height_ * 3);
    auto& data = msg->data();
    data.resize(bytes);
    // Every byte is written, as a camera driver would: the low byte of the sequence number,
    // then the full number in the first 8 bytes (little-endian).
    std::memset(data.data(), static_cast<int>(seq_ & 0xff), bytes);
    for (int b = 0; b < 8 && static_cast<std::size_t>(b) < bytes; ++b) data[static_cast<std::size_t>(b)] = static_cast<uint8_t>(seq_ >> (8 * b));
    msg->height(static_cast<uint32_t>(height_));
    msg->width(static_cast<uint32_t>(width_));
    msg->encoding("rgb8");
    msg->is_bigendian(0);
    msg->step(static_cast<uint32_t>(width_ * 3));
    msg->header().frame_id(std::to_string(seq_));
    remember_published(seq_, msg.get());
    msg->header().stamp(system_now().to_msg());
    publisher_->publish(std::shared_ptr<const sensor_msgs::msg::Image>(msg));
    ++seq_;
  }

  Context& ctx_;
  int64_t width_, height_, frames_, wait_for_subscribers_;
  double rate_hz_, wait_timeout_s_, settle_s_, linger_s_;
  bool shutdown_when_done_;
  std::chrono::nanoseconds period_{};
  Publisher<sensor_msgs::msg::Image>::SharedPtr publisher_;
  Timer::SharedPtr timer_;
  std::vector<std::shared_ptr<sensor_msgs::msg::Image>> pool_;
  State state_ = State::Waiting;
  std::chrono::steady_clock::time_point state_since_{};
  uint64_t seq_ = 0;
};

class FrameReceiver : public Component {
 public:
  explicit FrameReceiver(Context& ctx) : ctx_(ctx) {
    result_file_ = ctx.declare<std::string>(
        "result_file", "", ParamInfo("", "records are written here at stop() (empty: not written)").names(PathRole::kOutput));
    expected_frames_ = ctx.declare<int64_t>("expected_frames", 300, {"", "records reserved up front (no allocation while measuring)", 0, 1e7});
    reliable_ = ctx.declare<bool>("reliable", false, {"", "RELIABLE reader instead of the camera preset's BEST_EFFORT"});
    records_.reserve(static_cast<std::size_t>(expected_frames_) + 16);
    QoS q = QoS::camera();
    if (reliable_) q.best_effort_readers = false;
    sub_ = ctx.create_subscription<sensor_msgs::msg::Image>(
        "image", q, [this](std::shared_ptr<const sensor_msgs::msg::Image> m) { on_image(m); });
  }

  void stop() override {
    if (result_file_.empty()) return;
    try {
      write_file_atomically(result_file_, format_records(records_));
    } catch (const FileWriteError& e) {
      ctx_.logger().error(std::string("cannot write the frame records: ") + e.what());
    }
  }

 private:
  void on_image(const std::shared_ptr<const sensor_msgs::msg::Image>& m) {
    const Time now = system_now();
    FrameRecord r;
    r.latency_ns = now.ns - Time::from_msg(m->header().stamp()).ns;
    const std::string& id = m->header().frame_id();
    auto parsed = std::from_chars(id.data(), id.data() + id.size(), r.seq);
    uint64_t pixel_seq = 0;
    const auto& d = m->data();
    for (int b = 0; b < 8 && static_cast<std::size_t>(b) < d.size(); ++b) pixel_seq |= static_cast<uint64_t>(d[static_cast<std::size_t>(b)]) << (8 * b);
    r.intact = parsed.ec == std::errc() && pixel_seq == r.seq && !d.empty() && d.back() == static_cast<uint8_t>(r.seq & 0xff);
    r.same_pointer = same_as_published(r.seq, m.get());
    records_.push_back(r);
  }

  Context& ctx_;
  std::string result_file_;
  int64_t expected_frames_;
  bool reliable_;
  Subscription<sensor_msgs::msg::Image>::SharedPtr sub_;
  std::vector<FrameRecord> records_;  // touched on this component's strand only
};

}  // namespace exabot::bench_transport

EXABOT_REGISTER_TESTING_COMPONENT(exabot::bench_transport::FramePublisher)
EXABOT_REGISTER_TESTING_COMPONENT(exabot::bench_transport::FrameReceiver)
