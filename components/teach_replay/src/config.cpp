#include "exabot/teach_replay/config.hpp"

#include <iomanip>
#include <sstream>
#include <utility>

// The one declaration of every teach / replay / navigator field. The ranges are those the core's
// validate() enforced before the tables; where the component shells declared tighter copies
// (ratio, bin_width_px, mode_window_px, weight_exponent >= 0.01; forward_speed_mps,
// max_angular_speed_radps, turn_gain_per_s, max_turn_speed_radps >= 0.01; turn_tolerance_rad
// >= 0.001), the core's open bounds were kept.
namespace exabot::teach_replay {

using config::ParamTable;

namespace {

// vote_weight_names() and the values they stand for, in that order (one list for the table,
// parse_vote_weight() and the tools).
const std::vector<std::pair<std::string, VoteWeight>>& vote_weight_table() {
  static const std::vector<std::pair<std::string, VoteWeight>> names = {{"none", VoteWeight::kNone},
                                                                        {"ratio", VoteWeight::kRatio}};
  return names;
}

void require_odd(int value, const char* key) {
  if (value % 2 == 0) throw ConfigError(key, "must be odd (a middle bin centred on 0)");
}

std::string rad_s(double v) {
  std::ostringstream s;
  s << std::setprecision(3) << v << " rad/s";
  return s.str();
}

}  // namespace

const std::vector<std::string>& vote_weight_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& n : vote_weight_table()) out.push_back(n.first);
    return out;
  }();
  return names;
}

bool parse_vote_weight(const std::string& name, VoteWeight* out) {
  for (const auto& n : vote_weight_table()) {
    if (n.first == name) {
      *out = n.second;
      return true;
    }
  }
  return false;
}

const ParamTable<TeachConfig>& teach_table() {
  static const auto table =
      ParamTable<TeachConfig>()
          .add("ratio", [](auto& c) -> auto& { return c.ratio; },
               ParamInfo("", "ratio test: best < ratio x second Hamming distance (thesis 5.3.3)").above(0.0).at_most(1.0))
          .add("min_count_to_keep", [](auto& c) -> auto& { return c.min_count_to_keep; },
               {"frames", "landmarks seen in fewer frames are not stored (1 = keep all, thesis)", 1, 1000})
          .add("track_landmarks", [](auto& c) -> auto& { return c.track_landmarks; },
               {"", "track landmarks across frames (thesis); false: keyframe map, every feature of every processed "
                    "frame its own landmark (replay with visibility_margin_m >= half of keyframe_spacing_m)"})
          .add("keyframe_spacing_m", [](auto& c) -> auto& { return c.keyframe_spacing_m; },
               {"m", "frames nearer than this (odometry) to the last processed one are skipped (0: every frame, thesis)",
                0.0, 100.0});
  return table;
}

const ParamTable<ReplayConfig>& replay_table() {
  static const auto table =
      ParamTable<ReplayConfig>()
          .add("ratio", [](auto& c) -> auto& { return c.ratio; },
               ParamInfo("", "ratio test: best < ratio x second Hamming distance (thesis 5.3.4; 1 = off)")
                   .above(0.0)
                   .at_most(1.0))
          .add("histogram_bins", [](auto& c) -> auto& { return c.histogram_bins; },
               {"", "bins of the difference histogram, odd (thesis 5.3.5: 31)", 3, 1001})
          .add("bin_width_px", [](auto& c) -> auto& { return c.bin_width_px; },
               ParamInfo("px", "histogram bin width (thesis 5.3.5: 20)").above(0.0).at_most(1000.0))
          .add("mode_window_px", [](auto& c) -> auto& { return c.mode_window_px; },
               ParamInfo("px", "mode = mean of the differences within this of the peak's centre (thesis 5.3.5: 30)")
                   .above(0.0)
                   .at_most(1000.0))
          .add("vertical_bin_width_px", [](auto& c) -> auto& { return c.vertical_bin_width_px; },
               {"px", "2-D voting over (dx, dy) cells of this height (ours; 0 = thesis 1-D histogram)", 0.0, 1000.0})
          .add("vertical_bins", [](auto& c) -> auto& { return c.vertical_bins; },
               {"", "rows of 2-D voting cells, odd (15 x 20 px covers +-150 px)", 1, 1001})
          .add("peak_by_window", [](auto& c) -> auto& { return c.peak_by_window; },
               {"", "peak = the cell with most votes within mode_window_px of its centre (ours; false = thesis "
                    "highest bin)"})
          .add("min_votes", [](auto& c) -> auto& { return c.min_votes; },
               {"", "fewer votes in the window: no mode (the navigator drives straight)", 1, 100000})
          .add("min_landmark_count", [](auto& c) -> auto& { return c.min_landmark_count; },
               {"frames", "landmarks seen in fewer teach frames (k) are ignored (1 = thesis)", 1, 1000})
          .add("max_vertical_difference_px", [](auto& c) -> auto& { return c.max_vertical_difference_px; },
               ParamInfo("px", "reject pairs whose predicted and current y differ more (ours; < 0 = off, thesis)")
                   .at_most(10000.0))
          .add("visibility_margin_m", [](auto& c) -> auto& { return c.visibility_margin_m; },
               {"m", "landmarks active within this of their [f, g] (keyframe maps: >= half the keyframe spacing; "
                     "0 = thesis)",
                0.0, 100.0})
          .add_enum("vote_weight", [](auto& c) -> auto& { return c.vote_weight; }, vote_weight_table(),
                    {"", "histogram weight of a pair: none (1, thesis), ratio (soft ratio test 1 - best/second; ours)"})
          .add("weight_exponent", [](auto& c) -> auto& { return c.weight_exponent; },
               ParamInfo("", "vote weight w^exponent (seasonal profile: ratio weights ^0.5)").above(0.0).at_most(16.0))
          .add("second_peak_separation_px", [](auto& c) -> auto& { return c.second_peak_separation_px; },
               {"px", "confidence only: the second peak's dx centre is farther than this from the peak's", 0.0,
                10000.0})
          .add("frame_budget_ms", [](auto& c) -> auto& { return c.frame_budget_ms; },
               {"ms", "matching budget per frame, landmarks by decreasing k (thesis 5.3.5); 0 = unlimited", 0.0,
                10000.0})
          .add("deadline_check_interval", [](auto& c) -> auto& { return c.deadline_check_interval; },
               {"", "landmarks matched between two clock reads of the budget / deadline", 1, 4096})
          .check([](const ReplayConfig& c) {
            require_odd(c.histogram_bins, "histogram_bins");
            require_odd(c.vertical_bins, "vertical_bins");
          });
  return table;
}

const ParamTable<NavigatorConfig>& navigator_table() {
  static const auto table =
      ParamTable<NavigatorConfig>()
          .include("", replay_table(), [](auto& c) -> auto& { return c.replay; })
          .add("forward_speed_mps", [](auto& c) -> auto& { return c.forward_speed_mps; },
               ParamInfo("m/s", "speed while following a segment (ExaBot max 1.3)").above(0.0).at_most(1.3))
          .add("steering_gain_radps_per_px", [](auto& c) -> auto& { return c.steering_gain_radps_per_px; },
               {"rad/s/px", "c of omega = c x mode; mode > 0 (map right of the frame) turns left", 0.0, 1.0})
          .add("max_angular_speed_radps", [](auto& c) -> auto& { return c.max_angular_speed_radps; },
               ParamInfo("rad/s", "|omega| limit while following").above(0.0).at_most(5.0))
          .add("turn_gain_per_s", [](auto& c) -> auto& { return c.turn_gain_per_s; },
               ParamInfo("1/s", "turning in place: omega = gain x heading error").above(0.0).at_most(20.0))
          .add("max_turn_speed_radps", [](auto& c) -> auto& { return c.max_turn_speed_radps; },
               ParamInfo("rad/s", "|omega| limit while turning in place").above(0.0).at_most(5.0))
          .add("turn_tolerance_rad", [](auto& c) -> auto& { return c.turn_tolerance_rad; },
               ParamInfo("rad", "the turn is done below this heading error").above(0.0).at_most(0.5))
          .add("min_turn_speed_radps", [](auto& c) -> auto& { return c.min_turn_speed_radps; },
               {"rad/s",
                "smallest turn in place that moves the wheels (the drive's; 0 = unknown, unchecked); a "
                "max_turn_speed_radps or turn_gain_per_s x turn_tolerance_rad below it is refused",
                0.0, 5.0})
          .check([](const NavigatorConfig& c) {
            if (c.max_turn_speed_radps < c.min_turn_speed_radps) {
              throw ConfigError("max_turn_speed_radps", rad_s(c.max_turn_speed_radps) +
                                                            " is below min_turn_speed_radps " +
                                                            rad_s(c.min_turn_speed_radps) +
                                                            ": the drive cannot turn in place that slowly");
            }
            // The turn command at the tolerance is the smallest one sent before the turn counts as
            // done: below what moves the wheels it rounds to zero pulses and the turn stalls.
            if (c.turn_gain_per_s * c.turn_tolerance_rad < c.min_turn_speed_radps) {
              std::ostringstream s;
              s << std::setprecision(3) << c.turn_gain_per_s << " /s commands "
                << rad_s(c.turn_gain_per_s * c.turn_tolerance_rad) << " at turn_tolerance_rad " << c.turn_tolerance_rad
                << ", below min_turn_speed_radps " << rad_s(c.min_turn_speed_radps)
                << " (the smallest turn that moves the wheels): the turn would stall short of the azimuth; needs at "
                   "least "
                << c.min_turn_speed_radps / c.turn_tolerance_rad << " /s";
              throw ConfigError("turn_gain_per_s", s.str());
            }
          });
  return table;
}

void TeachConfig::validate() const { teach_table().validate(*this); }
void ReplayConfig::validate() const { replay_table().validate(*this); }
void NavigatorConfig::validate() const { navigator_table().validate(*this); }

}  // namespace exabot::teach_replay
