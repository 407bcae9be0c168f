#include "exabot/robot_io/range_conversion.hpp"

#include <algorithm>
#include <cmath>

namespace exabot::robot_io {

IrLinearizer::IrLinearizer(const DriveConfig& config)
    : count_(std::min(config.ir_table().size(), kMaxPoints)),
      min_valid_raw_(config.ir_min_valid_raw),
      max_valid_raw_(config.ir_max_valid_raw),
      min_range_m_(0),
      max_range_m_(0) {
  const std::vector<IrTablePoint> table = config.ir_table();
  std::copy_n(table.begin(), count_, points_.begin());
  min_range_m_ = table_distance_m(max_valid_raw_);
  max_range_m_ = table_distance_m(min_valid_raw_);
}

double IrLinearizer::table_distance_m(double raw) const noexcept {
  if (count_ == 0) return 0;
  if (raw <= points_[0].raw) return points_[0].distance_m;
  for (std::size_t i = 1; i < count_; ++i) {
    if (raw <= points_[i].raw) {
      const auto& a = points_[i - 1];
      const auto& b = points_[i];
      const double t = (raw - a.raw) / static_cast<double>(b.raw - a.raw);
      return a.distance_m + t * (b.distance_m - a.distance_m);
    }
  }
  return points_[count_ - 1].distance_m;
}

RangeReading IrLinearizer::range(std::uint8_t raw) const noexcept {
  if (raw < min_valid_raw_) return {RangeStatus::too_far, max_range_m_};
  if (raw > max_valid_raw_) return {RangeStatus::too_close, min_range_m_};
  return {RangeStatus::ok, table_distance_m(raw)};
}

std::uint8_t IrLinearizer::raw_for_distance(double d) const noexcept {
  if (count_ == 0 || !(d == d)) return 0;
  if (d >= points_[0].distance_m) return static_cast<std::uint8_t>(points_[0].raw);
  for (std::size_t i = 1; i < count_; ++i) {
    if (d >= points_[i].distance_m) {
      const auto& a = points_[i - 1];
      const auto& b = points_[i];
      const double t = (d - a.distance_m) / (b.distance_m - a.distance_m);
      return static_cast<std::uint8_t>(std::lround(a.raw + t * (b.raw - a.raw)));
    }
  }
  return static_cast<std::uint8_t>(points_[count_ - 1].raw);
}

RangeReading sonar_range(std::uint16_t raw) noexcept {
  if (raw == 0 || raw > kSonarRawMax) return {RangeStatus::too_far, kSonarMaxRangeM};  // 0: no echo
  if (raw < kSonarRawMin) return {RangeStatus::too_close, kSonarMinRangeM};
  const double t = static_cast<double>(raw - kSonarRawMin) / (kSonarRawMax - kSonarRawMin);
  return {RangeStatus::ok, kSonarMinRangeM + t * (kSonarMaxRangeM - kSonarMinRangeM)};
}

std::uint16_t sonar_raw_for_distance(double d) noexcept {
  if (!(d == d)) return 0;
  const double t = std::clamp((d - kSonarMinRangeM) / (kSonarMaxRangeM - kSonarMinRangeM), 0.0, 1.0);
  return static_cast<std::uint16_t>(std::lround(kSonarRawMin + t * (kSonarRawMax - kSonarRawMin)));
}

}  // namespace exabot::robot_io
