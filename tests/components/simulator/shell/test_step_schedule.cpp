// The simulator's frame timing in PID periods (components/simulator/shell/src/step_schedule.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "step_schedule.hpp"

using exabot::sim::StepSchedule;

// GIVEN the 8.1 ms PID period and a sweep of frame rates
// WHEN stepping 100 simulated seconds
// THEN exactly fps * 100 (+1 for t = 0) frames are due, each at the first step at or after k/fps.
TEST(StepSchedule, GivenFrameRates_WhenStepping100s_ThenFramesAtFirstStepAfterEachDueTime) {
  for (double fps : {1.0, 10.0, 15.0, 30.0, 60.0, 123.0}) {
    StepSchedule s(0.0081, fps);
    const std::int64_t steps = static_cast<std::int64_t>(std::llround(100.0 / 0.0081));
    for (std::int64_t i = 0; i <= steps; ++i) {
      if (s.frame_due(i)) {
        const double due = static_cast<double>(s.frames_done()) / fps;
        EXPECT_GE(s.time_s(i) + 1e-9, due) << "fps " << fps << " step " << i;
        EXPECT_LT(s.time_s(i) - 0.0081, due + 1e-9) << "fps " << fps << " step " << i << ": a step late";
        s.frame_done();
      }
    }
    const double expected = std::floor(s.time_s(steps) * fps + 1e-6) + 1;
    EXPECT_EQ(static_cast<double>(s.frames_done()), expected) << "fps " << fps;
  }
}

// GIVEN a frame rate above the PID rate (200 fps > 123.5 Hz)
// WHEN stepping
// THEN a frame is due at most once per step call sequence (the caller renders one per step) and
// frames fall behind instead of piling up without bound.
TEST(StepSchedule, GivenFpsAbovePidRate_WhenStepping_ThenOneFramePerStep) {
  StepSchedule s(0.0081, 200.0);
  int frames = 0;
  for (std::int64_t i = 0; i < 1000; ++i) {
    if (s.frame_due(i)) {
      s.frame_done();
      ++frames;
    }
  }
  EXPECT_EQ(frames, 1000);
  EXPECT_EQ(s.time_ns(1000), 1000 * 8100000LL);
}
