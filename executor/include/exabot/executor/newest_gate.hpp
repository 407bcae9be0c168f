// Newest-only processing of a message stream for component shells: keeps the newest message
// until it may be processed — `ready(msg)` holds (e.g. the odometry covering its stamp has
// arrived) or `max_wait` has passed since it arrived — then processes it once, on the
// component's strand, through Context::post. Posting instead of processing in the subscription
// callback lets every sample already taken from DDS replace the pending one first, so a slow
// component always works on the newest frame. Messages replaced before processing are counted.
// Not thread-safe: every call comes from the component's strand (its callbacks and timers).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>

#include "exabot/executor/context.hpp"

namespace exabot {

template <class Msg>
class NewestGate {
 public:
  using Ready = std::function<bool(const Msg&)>;
  using Process = std::function<void(std::shared_ptr<const Msg>)>;

  // `poll_period`: how often the max_wait expiry is checked (a wall timer of the context).
  NewestGate(Context& ctx, std::chrono::nanoseconds max_wait, Ready ready, Process process,
             std::chrono::nanoseconds poll_period = std::chrono::milliseconds(20))
      : ctx_(ctx), max_wait_(max_wait), ready_(std::move(ready)), process_(std::move(process)) {
    timer_ = ctx.create_wall_timer(poll_period, [this] { poll(); });
  }
  NewestGate(const NewestGate&) = delete;
  NewestGate& operator=(const NewestGate&) = delete;

  // From the subscription callback: the message replaces any pending one.
  void push(std::shared_ptr<const Msg> msg) {
    if (pending_) ++replaced_;
    pending_ = std::move(msg);
    pending_since_ = std::chrono::steady_clock::now();
    poll();
  }
  // Whenever `ready` may have changed (a new odometry sample), and from the timer.
  void poll() {
    if (!pending_ || posted_) return;
    const bool waited = std::chrono::steady_clock::now() - pending_since_ >= max_wait_;
    if (!waited && !ready_(*pending_)) return;
    posted_ = true;
    ctx_.post([this] {
      posted_ = false;
      std::shared_ptr<const Msg> msg = std::move(pending_);
      pending_.reset();
      if (msg) process_(std::move(msg));
    });
  }
  std::uint64_t replaced() const { return replaced_; }

 private:
  Context& ctx_;
  std::chrono::nanoseconds max_wait_;
  Ready ready_;
  Process process_;
  Timer::SharedPtr timer_;
  std::shared_ptr<const Msg> pending_;
  std::chrono::steady_clock::time_point pending_since_;
  bool posted_ = false;
  std::uint64_t replaced_ = 0;
};

}  // namespace exabot
