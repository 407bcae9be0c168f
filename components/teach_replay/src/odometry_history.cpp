#include "exabot/teach_replay/odometry_history.hpp"

#include <algorithm>
#include <cmath>

#include "exabot/teach_replay/teacher.hpp"

namespace exabot::teach_replay {

OdometryHistory::OdometryHistory(std::size_t capacity) : ring_(std::max<std::size_t>(capacity, 2)) {}

void OdometryHistory::clear() {
  head_ = 0;
  size_ = 0;
}

const OdometrySample& OdometryHistory::sample(std::size_t age) const {
  return ring_[(head_ + ring_.size() - age) % ring_.size()];
}

const OdometrySample& OdometryHistory::latest() const { return ring_[head_]; }

bool OdometryHistory::add(std::int64_t stamp_ns, double x_m, double y_m, double yaw_rad) {
  const double heading = wrap_angle_rad(yaw_rad);
  if (size_ == 0) {
    ring_[head_] = OdometrySample{stamp_ns, 0.0, heading};
    size_ = 1;
  } else {
    const OdometrySample last = latest();
    if (stamp_ns < last.stamp_ns) return false;
    const double odometer = last.odometer_m + std::hypot(x_m - last_x_m_, y_m - last_y_m_);
    if (stamp_ns != last.stamp_ns) {
      head_ = (head_ + 1) % ring_.size();
      size_ = std::min(size_ + 1, ring_.size());
    }
    ring_[head_] = OdometrySample{stamp_ns, odometer, heading};
  }
  last_x_m_ = x_m;
  last_y_m_ = y_m;
  return true;
}

OdometrySample OdometryHistory::at(std::int64_t stamp_ns) const {
  if (stamp_ns >= latest().stamp_ns) return latest();
  for (std::size_t age = 1; age < size_; ++age) {
    const OdometrySample& older = sample(age);
    if (older.stamp_ns <= stamp_ns) {
      const OdometrySample& newer = sample(age - 1);
      const double span = static_cast<double>(newer.stamp_ns - older.stamp_ns);
      const double t = span > 0.0 ? static_cast<double>(stamp_ns - older.stamp_ns) / span : 1.0;
      OdometrySample out;
      out.stamp_ns = stamp_ns;
      out.odometer_m = older.odometer_m + t * (newer.odometer_m - older.odometer_m);
      out.heading_rad = wrap_angle_rad(older.heading_rad + t * wrap_angle_rad(newer.heading_rad - older.heading_rad));
      return out;
    }
  }
  return sample(size_ - 1);
}

}  // namespace exabot::teach_replay
