#include "runtime.hpp"

namespace exabot::detail {

void Dispatcher::post(const std::shared_ptr<Strand>& strand, std::function<void()> work) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_) return;
  strand->queue.push_back(std::move(work));
  if (!strand->scheduled) {
    strand->scheduled = true;
    ready_.push_back(strand);
    cv_.notify_one();
  }
}

void Dispatcher::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (running_) return;
  running_ = true;
  stopping_ = false;
  for (int i = 0; i < thread_count_; ++i) threads_.emplace_back([this] { run(); });
}

void Dispatcher::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!running_ && threads_.empty()) {
      stopping_ = true;
      return;
    }
    stopping_ = true;
    running_ = false;
  }
  cv_.notify_all();
  for (auto& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& s : ready_) {
    s->queue.clear();
    s->scheduled = false;
  }
  ready_.clear();
}

void Dispatcher::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    cv_.wait(lock, [this] { return stopping_ || !ready_.empty(); });
    if (stopping_) return;
    std::shared_ptr<Strand> strand = ready_.front();
    ready_.pop_front();
    std::function<void()> work = std::move(strand->queue.front());
    strand->queue.pop_front();
    lock.unlock();
    try {
      work();
    } catch (const std::exception& e) {
      Logger("executor").error(std::string("callback threw: ") + e.what());
    }
    lock.lock();
    // The strand stays "scheduled" while it runs, so no other thread picks it meanwhile.
    if (strand->queue.empty()) {
      strand->scheduled = false;
    } else {
      ready_.push_back(strand);
      cv_.notify_one();
    }
  }
}

namespace {
int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

int64_t TimerManager::now_for(const TimerImpl& t) const {
  return t.sim_time ? clock_.now().ns : steady_ns();
}

void TimerManager::add(const std::shared_ptr<TimerImpl>& timer) {
  std::lock_guard<std::mutex> lock(mutex_);
  timer->next_ns = now_for(*timer) + timer->period.count();
  timers_.push_back(timer);
  cv_.notify_all();
}

void TimerManager::reset(TimerImpl& timer) {
  std::lock_guard<std::mutex> lock(mutex_);
  timer.next_ns = now_for(timer) + timer.period.count();
  cv_.notify_all();
}

void TimerManager::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (running_) return;
  running_ = true;
  // Periods count from start, not from construction.
  for (auto& t : timers_) t->next_ns = now_for(*t) + t->period.count();
  thread_ = std::thread([this] { run(); });
}

void TimerManager::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!running_) return;
    running_ = false;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void TimerManager::notify_clock() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    clock_changed_ = true;
  }
  cv_.notify_all();
}

void TimerManager::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (running_) {
    int64_t next_wall = steady_ns() + 100'000'000;  // re-check at least every 100 ms
    for (auto& t : timers_) {
      if (t->cancelled) continue;
      int64_t now = now_for(*t);
      if (t->sim_time && clock_.now().ns == 0) continue;  // no /clock yet: simulated time stopped
      if (now >= t->next_ns) {
        if (!t->in_flight.exchange(true)) {
          std::shared_ptr<TimerImpl> timer = t;
          dispatcher_.post(t->strand, [timer] {
            timer->in_flight = false;
            if (!timer->cancelled) timer->callback();
          });
        }
        t->next_ns += t->period.count();
        // After a stall (or a jump of simulated time) do not fire a burst of late ticks.
        if (t->next_ns <= now) t->next_ns = now + t->period.count();
        if (now < t->next_ns - 10 * t->period.count()) t->next_ns = now + t->period.count();
      }
      if (!t->sim_time) next_wall = std::min(next_wall, t->next_ns);
    }
    clock_changed_ = false;
    auto deadline = std::chrono::steady_clock::time_point(std::chrono::nanoseconds(next_wall));
    cv_.wait_until(lock, deadline, [this] { return !running_ || clock_changed_; });
  }
}

}  // namespace exabot::detail
