#include "exabot/teach_replay/config.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace exabot::teach_replay {
namespace {

void require(bool ok, const char* field, const std::string& reason) {
  if (!ok) throw ConfigError(std::string(field) + ": " + reason);
}

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

}  // namespace

const std::vector<std::string>& vote_weight_names() {
  static const std::vector<std::string> names = {"none", "ratio"};
  return names;
}

bool parse_vote_weight(const std::string& name, VoteWeight* out) {
  static constexpr VoteWeight kValues[] = {VoteWeight::kNone, VoteWeight::kRatio};
  const auto& names = vote_weight_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) {
      *out = kValues[i];
      return true;
    }
  }
  return false;
}

void TeachConfig::validate() const {
  require(in(ratio, 0.0, 1.0) && ratio > 0.0F, "teach.ratio", "must be in (0, 1]");
  require(min_count_to_keep >= 1 && min_count_to_keep <= 1000, "teach.min_count_to_keep", "must be in [1, 1000]");
  require(in(keyframe_spacing_m, 0.0, 100.0), "teach.keyframe_spacing_m", "must be in [0, 100] m");
}

void ReplayConfig::validate() const {
  require(in(ratio, 0.0, 1.0) && ratio > 0.0F, "replay.ratio", "must be in (0, 1]");
  require(histogram_bins >= 3 && histogram_bins <= 1001 && histogram_bins % 2 == 1, "replay.histogram_bins",
          "must be odd and in [3, 1001] (a middle bin centred on 0)");
  require(in(bin_width_px, 0.0, 1000.0) && bin_width_px > 0.0F, "replay.bin_width_px", "must be in (0, 1000]");
  require(in(mode_window_px, 0.0, 1000.0) && mode_window_px > 0.0F, "replay.mode_window_px",
          "must be in (0, 1000]");
  require(vertical_bin_width_px == 0.0F || (in(vertical_bin_width_px, 0.0, 1000.0) && vertical_bin_width_px > 0.0F),
          "replay.vertical_bin_width_px", "must be 0 (off) or in (0, 1000]");
  require(vertical_bins >= 1 && vertical_bins <= 1001 && vertical_bins % 2 == 1, "replay.vertical_bins",
          "must be odd and in [1, 1001]");
  require(min_votes >= 1 && min_votes <= 100000, "replay.min_votes", "must be in [1, 100000]");
  require(min_landmark_count >= 1 && min_landmark_count <= 1000, "replay.min_landmark_count",
          "must be in [1, 1000]");
  require(max_vertical_difference_px < 0.0F || in(max_vertical_difference_px, 0.0, 10000.0),
          "replay.max_vertical_difference_px", "must be < 0 (off) or in [0, 10000]");
  require(in(visibility_margin_m, 0.0, 100.0), "replay.visibility_margin_m", "must be in [0, 100]");
  require(vote_weight == VoteWeight::kNone || vote_weight == VoteWeight::kRatio, "replay.vote_weight",
          "must be none or ratio");
  require(in(weight_exponent, 0.0, 16.0) && weight_exponent > 0.0F, "replay.weight_exponent", "must be in (0, 16]");
  require(in(second_peak_separation_px, 0.0, 10000.0), "replay.second_peak_separation_px", "must be in [0, 10000]");
  require(in(frame_budget_ms, 0.0, 10000.0), "replay.frame_budget_ms", "must be in [0, 10000] (0 = unlimited)");
  require(deadline_check_interval >= 1 && deadline_check_interval <= 4096, "replay.deadline_check_interval",
          "must be in [1, 4096]");
}

void NavigatorConfig::validate() const {
  replay.validate();
  require(in(forward_speed_mps, 0.0, 1.3) && forward_speed_mps > 0.0, "forward_speed_mps", "must be in (0, 1.3]");
  require(in(steering_gain_radps_per_px, 0.0, 1.0), "steering_gain_radps_per_px", "must be in [0, 1]");
  require(in(max_angular_speed_radps, 0.0, 5.0) && max_angular_speed_radps > 0.0, "max_angular_speed_radps",
          "must be in (0, 5]");
  require(in(turn_gain_per_s, 0.0, 20.0) && turn_gain_per_s > 0.0, "turn_gain_per_s", "must be in (0, 20]");
  require(in(max_turn_speed_radps, 0.0, 5.0) && max_turn_speed_radps > 0.0, "max_turn_speed_radps",
          "must be in (0, 5]");
  require(in(turn_tolerance_rad, 0.0, 0.5) && turn_tolerance_rad > 0.0, "turn_tolerance_rad", "must be in (0, 0.5]");
  require(in(min_turn_speed_radps, 0.0, 5.0), "min_turn_speed_radps", "must be in [0, 5] rad/s");
  const auto rad_s = [](double v) {
    std::ostringstream s;
    s << std::setprecision(3) << v << " rad/s";
    return s.str();
  };
  require(max_turn_speed_radps >= min_turn_speed_radps, "max_turn_speed_radps",
          rad_s(max_turn_speed_radps) + " is below min_turn_speed_radps " + rad_s(min_turn_speed_radps) +
              ": the drive cannot turn in place that slowly");
  // The turn command at the tolerance is the smallest one sent before the turn counts as done.
  if (turn_gain_per_s * turn_tolerance_rad < min_turn_speed_radps) {
    std::ostringstream s;
    s << std::setprecision(3) << turn_gain_per_s << " /s commands " << rad_s(turn_gain_per_s * turn_tolerance_rad)
      << " at turn_tolerance_rad " << turn_tolerance_rad << ", below min_turn_speed_radps " << rad_s(min_turn_speed_radps)
      << " (the smallest turn that moves the wheels): the turn would stall short of the azimuth; needs at least "
      << min_turn_speed_radps / turn_tolerance_rad << " /s";
    require(false, "turn_gain_per_s", s.str());
  }
}

}  // namespace exabot::teach_replay
