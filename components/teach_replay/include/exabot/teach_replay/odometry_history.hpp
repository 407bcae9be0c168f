#pragma once
// The odometer of the teach and replay shells: the planar path length and heading integrated
// from odometry poses, kept for the last `capacity` samples so that a camera frame gets the
// distance and heading *at its own stamp* (linear interpolation), not whatever pose happened
// to arrive last (thesis 5.3.3-5.3.4: f, g, s and d are odometric distances of the frames).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace exabot::teach_replay {

struct OdometrySample {
  std::int64_t stamp_ns = 0;
  double odometer_m = 0.0;   // path length since the first pose, m (never decreases)
  double heading_rad = 0.0;  // yaw of the pose in the odometry frame, (-pi, pi]
};

class OdometryHistory {
 public:
  explicit OdometryHistory(std::size_t capacity = 256);  // capacity >= 2

  // Adds a pose (x, y in m, yaw in rad). The odometer grows by the planar distance from the
  // previous pose. A stamp older than the latest is ignored (returns false); an equal stamp
  // replaces the latest sample. No allocation after construction.
  bool add(std::int64_t stamp_ns, double x_m, double y_m, double yaw_rad);
  void clear();

  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  const OdometrySample& latest() const;  // precondition: !empty()
  // A sample at or after stamp_ns exists, so at(stamp_ns) interpolates instead of clamping.
  bool covers(std::int64_t stamp_ns) const { return !empty() && latest().stamp_ns >= stamp_ns; }
  // Interpolated at stamp_ns (heading along the shorter arc); clamped to the first/latest
  // sample outside the kept range. Precondition: !empty().
  OdometrySample at(std::int64_t stamp_ns) const;

 private:
  const OdometrySample& sample(std::size_t age) const;  // 0 = latest
  std::vector<OdometrySample> ring_;
  std::size_t head_ = 0;  // index of the latest
  std::size_t size_ = 0;
  double last_x_m_ = 0.0, last_y_m_ = 0.0;
};

}  // namespace exabot::teach_replay
