#pragma once
// Histogram voting for the steering correction (thesis 5.3.5): bins of bin_width_px centred on
// 0 (the middle bin covers [-w/2, w/2)); differences outside all bins are counted as
// out_of_range and do not vote. The mode is the mean of the votes closer than mode_window_px to
// the centre of the highest bin (ties: the bin nearest to 0, then the lower one). Optional
// 2-D voting over (dx, dy) cells: see ReplayConfig::vertical_bin_width_px. It can be
// read at any time, so a frame cut short by its deadline still has a mode.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "exabot/teach_replay/config.hpp"

namespace exabot::teach_replay {

struct ModeEstimate {
  bool valid = false;        // false: fewer than min_votes in the window (or no votes at all)
  float mode_px = 0.0F;      // mean difference (p_x - u_x of the thesis), pixels
  int peak_bin = -1;         // index of the highest bin; -1 when no votes
  int peak_votes = 0;        // votes in the highest bin
  int window_votes = 0;      // votes averaged into the mode
  int total_votes = 0;       // votes in all bins
  int out_of_range = 0;      // differences beyond the outer bins
  // window_votes / total_votes in [0, 1]: near 1 for a clear peak, about 3/31 for a flat
  // histogram (thesis 5.3.5: a flat histogram means an unreliable steering value).
  float confidence = 0.0F;
  float window_weight = 0.0F;  // summed weights of the window votes (= window_votes unweighted)
  float total_weight = 0.0F;   // summed weights of all votes in range
  // The best window score (summed weights of the cells within mode_window_px, in both axes
  // with 2-D voting) of a cell whose dx centre is farther than
  // ReplayConfig::second_peak_separation_px from the peak's; 0 when there is none.
  float second_weight = 0.0F;
};

// Confidence scores of a mode (higher = more trustworthy; our extension: a caller may treat a
// mode whose score is at or below a calibrated threshold as no mode, as exabot_feature_eval's
// cross-validation does). thesis 5.3.5: a flat histogram means an unreliable steering value.
enum class Confidence {
  kShare,        // window_votes / total_votes (ModeEstimate::confidence)
  kWeightShare,  // window_weight / total_weight
  kMargin,       // window_weight - second_weight (the thesis' h_max - h_sec rule, weighted)
  kRelMargin,    // 1 - second_weight / window_weight
};
const std::vector<Confidence>& all_confidences();
const char* confidence_name(Confidence c);                  // share, wshare, margin, relmargin
bool parse_confidence(const std::string& name, Confidence* out);  // false: unknown name
// The score of m; -1 when !m.valid (below every threshold >= -1).
double confidence_score(const ModeEstimate& m, Confidence c);

class DisplacementHistogram {
 public:
  // Throws ConfigError via config.validate().
  explicit DisplacementHistogram(const ReplayConfig& config = {});
  // Preallocates room for `votes` differences so add() does not allocate.
  void reserve(std::size_t votes);
  void reset();
  // dy_px is used only with 2-D voting (config.vertical_bin_width_px > 0); votes outside the
  // vertical range then count as out_of_range. weight (>= 0; non-finite or negative -> 0)
  // scales the vote in the peak choice and the window mean; 1 = the thesis' plain vote.
  // Returns false when the vote is out of range (counted, not stored).
  bool add(float difference_px, float dy_px = 0.0F, float weight = 1.0F);
  ModeEstimate estimate() const;

  const std::vector<int>& bins() const { return bins_; }
  float bin_centre_px(int bin) const;
  float bin_width_px() const { return bin_width_px_; }

 private:
  int bin_of(float difference_px) const;  // -1 outside
  int vertical_bin_of(float dy_px) const;  // -1 outside
  std::vector<int> bins_;     // horizontal histogram (the marginal with 2-D voting)
  std::vector<int> bins2d_;   // [vertical][horizontal] when 2-D voting is on
  std::vector<float> votes_;
  std::vector<float> votes_dy_;
  std::vector<float> votes_weight_;
  std::vector<float> weights_;    // summed weights per horizontal bin / per 2-D cell
  std::vector<float> weights2d_;
  float vertical_bin_width_px_ = 0.0F;
  int vertical_bins_ = 1;
  bool peak_by_window_ = false;
  float separation_px_ = 60.0F;
  float bin_width_px_;
  float window_px_;
  int min_votes_;
  int out_of_range_ = 0;
};

}  // namespace exabot::teach_replay
