#pragma once
// Parameters of the teach and replay cores. The one declaration of every field (key = the field
// name, type, default = the initialiser below, range, unit, description) is its table:
// teach_table(), replay_table(), navigator_table() (config.cpp). From the tables come validate()
// (throws ConfigError naming the key and the reason; never clamps), the landmark_mapper /
// landmark_navigator parameters (same keys), the tools' --set / --profile and the README tables.

#include <string>
#include <vector>

#include "exabot/config/param_table.hpp"

namespace exabot::teach_replay {

using ConfigError = exabot::config::ConfigError;

// Algorithm 4 (learn one segment).
struct TeachConfig {
  float ratio = 0.8F;              // ratio test best < ratio * second; (0, 1]; thesis 5.3.3
  unsigned min_count_to_keep = 1;  // landmarks seen in fewer images are not stored; [1, 1000];
                                   // 1 = keep all, as the thesis
  // Keyframe map (our extension; true / 0 = thesis). Without tracking every feature of every
  // processed frame is its own landmark (k = 1, u = v, f = g), so replay compares the current
  // frame with a taught frame's own descriptors and observed positions; replay such a map with
  // ReplayConfig::visibility_margin_m of at least half the keyframe spacing.
  bool track_landmarks = true;
  double keyframe_spacing_m = 0.0;  // frames nearer than this (odometry) to the last processed
                                    // frame are skipped (status kSkipped); [0, 100]; 0 = all
  void validate() const;  // teach_table().validate(*this)
};

// How much one landmark-feature pair counts in the histogram (our extension; kNone = thesis,
// every accepted pair is one vote). Hamming-distance weights (w = 1 - best / S) were measured
// and did not help (tools/replay_eval/README.md; removed after commit 923cdb5).
enum class VoteWeight {
  kNone,   // weight 1
  kRatio,  // soft ratio test: w = 1 - best / second Hamming distance (0 when they are equal)
};
// The names used by parameters and tools: "none", "ratio" (in that order).
const std::vector<std::string>& vote_weight_names();
// false (out unchanged) for any other name.
bool parse_vote_weight(const std::string& name, VoteWeight* out);

// Algorithm 5 (traverse one segment) and histogram voting (thesis 5.3.5).
struct ReplayConfig {
  float ratio = 0.8F;                  // ratio test; (0, 1]
  int histogram_bins = 31;             // odd, [3, 1001]; thesis 5.3.5
  float bin_width_px = 20.0F;          // (0, 1000]; thesis 5.3.5 (bins cover +-310 px)
  float mode_window_px = 30.0F;        // mode = mean of differences within this of the highest
                                       // bin's centre; (0, 1000]; thesis 5.3.5
  // Optional 2-D voting (our extension, not the thesis): the peak is searched over (dx, dy)
  // cells, dy = p_y - u_y, so that wrong matches, which spread over both axes, dilute less;
  // the mode is still the mean dx of the votes within mode_window_px of the peak cell centre
  // in both axes. Justified by pitch/terrain: all correct pairs share one vertical shift too.
  float vertical_bin_width_px = 0.0F;  // 0 = off (thesis 1-D histogram); else (0, 1000]
  int vertical_bins = 15;              // odd, [1, 1001]; 15 x 20 px covers +-150 px
  bool peak_by_window = false;         // pick the peak by the votes within mode_window_px of a
                                       // cell centre instead of the cell's own votes (our
                                       // extension; false = thesis "highest bin")
  int min_votes = 1;                   // fewer votes in the window -> no mode; [1, 100000]
  unsigned min_landmark_count = 1;     // landmarks with k below are ignored; [1, 1000]; 1 = thesis
  float max_vertical_difference_px = -1.0F;  // reject pairs whose predicted and current y differ
                                             // more; < 0 = off (thesis: off); else [0, 10000]
  double visibility_margin_m = 0.0;    // landmark active when f - margin <= d <= g + margin
                                       // (prediction clamped to [u, v]); [0, 100]; 0 = thesis
  // Vote weights (our extension, off by default). The peak is chosen by the summed weights of
  // its cell (or window) and the mode is the weighted mean of the window; min_votes still counts
  // votes. w = base^weight_exponent.
  VoteWeight vote_weight = VoteWeight::kNone;
  float weight_exponent = 1.0F;               // (0, 16]
  // Confidence (our extension, no effect on the mode): ModeEstimate::second_weight is the best
  // window score of a cell whose dx centre is farther than this from the peak's (kMargin).
  float second_peak_separation_px = 60.0F;    // [0, 10000]
  double frame_budget_ms = 0.0;        // per-frame matching budget; 0 = unlimited; [0, 10000].
                                       // Landmarks are processed by decreasing k (thesis 5.3.5)
  int deadline_check_interval = 16;    // landmarks between clock reads; [1, 4096]
  void validate() const;  // replay_table().validate(*this)
};

// The sequence of segments (thesis 5.3.4) and the steering law omega = c * mode.
struct NavigatorConfig {
  ReplayConfig replay{};
  double forward_speed_mps = 0.2;              // while following a segment; (0, 1.3] (ExaBot max)
  double steering_gain_radps_per_px = 0.002;   // c: omega = c * mode_px; [0, 1]; with the camera's
                                               // x to the right, mode > 0 (map features right of
                                               // the current ones) means turn left (omega > 0)
  double max_angular_speed_radps = 0.6;        // |omega| limit while following; (0, 5]
  double turn_gain_per_s = 1.5;                // turning in place: omega = gain * heading error;
                                               // (0, 20]
  double max_turn_speed_radps = 0.6;           // (0, 5]
  double turn_tolerance_rad = 0.03;            // turn done below this heading error; (0, 0.5]
  // Smallest angular speed that moves the wheels when turning in place, a fact of the drive
  // (robot_io: wheel speeds are whole pulses per PID period, then the dead band), set from the
  // robot model in the composition; [0, 5] rad/s, 0 = drive unknown, not checked. A turn command
  // below it rounds to zero pulses and the turn stalls short of the azimuth forever, so
  // validate() refuses a turn_gain_per_s whose smallest commanded turn (turn_gain_per_s x
  // turn_tolerance_rad) is below it, and a max_turn_speed_radps below it.
  double min_turn_speed_radps = 0.0;
  void validate() const;  // navigator_table().validate(*this)
};

// Keys: the field names ("ratio", "min_count_to_keep", ...), as the landmark_mapper declares them.
const config::ParamTable<TeachConfig>& teach_table();
// Keys: the field names ("ratio", "histogram_bins", "vote_weight", ...).
const config::ParamTable<ReplayConfig>& replay_table();
// replay_table() with no key prefix (the landmark_navigator's parameters are flat: "ratio",
// "histogram_bins", ...), then the navigator's own fields ("forward_speed_mps", ...) and the
// min_turn_speed_radps rules.
const config::ParamTable<NavigatorConfig>& navigator_table();

}  // namespace exabot::teach_replay
