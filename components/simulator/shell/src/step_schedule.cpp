#include "step_schedule.hpp"

#include <cmath>

namespace exabot::sim {

StepSchedule::StepSchedule(double period_s, double fps)
    : period_s_(period_s), fps_(fps), period_ns_(static_cast<std::int64_t>(std::llround(period_s * 1e9))) {}

bool StepSchedule::frame_due(std::int64_t step_index) const noexcept {
  // frame k is due when step * period >= k / fps, compared in ns to avoid accumulated error.
  const double due_ns = static_cast<double>(next_frame_) * 1e9 / fps_;
  return static_cast<double>(time_ns(step_index)) + 1.0 >= due_ns;
}

}  // namespace exabot::sim
