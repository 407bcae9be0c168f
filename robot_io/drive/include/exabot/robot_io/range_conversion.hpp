// Raw range readings -> metres (and back, for the firmware emulator).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "exabot/robot_io/drive_config.hpp"

namespace exabot::robot_io {

enum class RangeStatus : std::uint8_t {
  ok,
  too_close,  // reading beyond the near end of the usable range (range_m = min range)
  too_far,    // reading beyond the far end / no echo (range_m = max range)
};

struct RangeReading {
  RangeStatus status = RangeStatus::ok;
  double range_m = 0;
};

// Piecewise-linear IR table (fixed storage, no allocation after construction).
class IrLinearizer {
 public:
  static constexpr std::size_t kMaxPoints = 64;
  explicit IrLinearizer(const DriveConfig& config);  // config must be valid (validate() first)

  RangeReading range(std::uint8_t raw) const noexcept;   // clipped to the usable range
  double table_distance_m(double raw) const noexcept;    // unclipped table interpolation
  std::uint8_t raw_for_distance(double distance_m) const noexcept;  // inverse (emulator)
  double min_range_m() const noexcept { return min_range_m_; }
  double max_range_m() const noexcept { return max_range_m_; }

 private:
  std::array<IrTablePoint, kMaxPoints> points_{};
  std::size_t count_ = 0;
  int min_valid_raw_, max_valid_raw_;
  double min_range_m_, max_range_m_;
};

// SRF05 echo time: linear through 125 -> 0.01 m and 31250 -> 4.00 m (EXABOT_PROTOCOL.md).
inline constexpr std::uint16_t kSonarRawMin = 125;
inline constexpr std::uint16_t kSonarRawMax = 31250;
inline constexpr double kSonarMinRangeM = 0.01;
inline constexpr double kSonarMaxRangeM = 4.0;
RangeReading sonar_range(std::uint16_t raw) noexcept;
std::uint16_t sonar_raw_for_distance(double distance_m) noexcept;  // saturates to 125..31250

}  // namespace exabot::robot_io
