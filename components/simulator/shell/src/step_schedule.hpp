// When the simulator renders a frame, in whole firmware PID periods. Middleware-free so that
// the lock-step timing can be tested without a participant.
#pragma once

#include <cstdint>

namespace exabot::sim {

// Frames are due at t_k = k / fps of simulated time; physics advances in PID periods. A frame
// is rendered at the first PID boundary at or after t_k (within 1 ns), so the frame times are
// exact multiples of the period and do not drift with the floating-point sum of periods.
class StepSchedule {
 public:
  // period_s: PID period (0.0081 s), fps: frames per simulated second, (0, 1000].
  StepSchedule(double period_s, double fps);

  // True when the frame for the current step index is due (call before advancing the step).
  bool frame_due(std::int64_t step_index) const noexcept;
  // Marks the current frame as rendered; the next one is due at (frame + 1) / fps.
  void frame_done() noexcept { ++next_frame_; }
  std::int64_t frames_done() const noexcept { return next_frame_; }
  // Simulated time of a step index, s.
  double time_s(std::int64_t step_index) const noexcept { return static_cast<double>(step_index) * period_s_; }
  // Time in nanoseconds (exact integer arithmetic on the period in ns).
  std::int64_t time_ns(std::int64_t step_index) const noexcept { return step_index * period_ns_; }

 private:
  double period_s_;
  double fps_;
  std::int64_t period_ns_;
  std::int64_t next_frame_ = 0;
};

}  // namespace exabot::sim
