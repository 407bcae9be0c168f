#pragma once
// Histogram voting for the steering correction (thesis 5.3.5): bins of bin_width_px centred on
// 0 (the middle bin covers [-w/2, w/2)); differences outside all bins are counted as
// out_of_range and do not vote. The mode is the mean of the votes closer than mode_window_px to
// the centre of the highest bin (ties: the bin nearest to 0, then the lower one). Optional
// 2-D voting over (dx, dy) cells: see ReplayConfig::vertical_bin_width_px. It can be
// read at any time, so a frame cut short by its deadline still has a mode.

#include <cstddef>
#include <cstdint>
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
  // With chance votes set (ReplayConfig::subtract_chance_votes): the expected chance weight in
  // the peak's score window; the peak was chosen by its score minus this. 0 otherwise.
  float chance_weight = 0.0F;
};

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
  // Expected chance weight per cell (ChanceVotes::expected(), same layout); the peak is then
  // chosen by votes minus chance. Cleared by reset(). Throws std::invalid_argument on a size
  // that is not the number of cells.
  void set_chance(const std::vector<float>& expected_per_cell);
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
  std::vector<float> chance_;     // empty = raw votes choose the peak
  float bin_width_px_;
  float window_px_;
  int min_votes_;
  int out_of_range_ = 0;
};

// Chance votes (our extension; ReplayConfig::subtract_chance_votes). Most votes are wrong
// matches when the ratio test is off, and a wrong match's difference is the difference of two
// image positions: such votes pile up near 0 (a triangle for uniformly spread features), so a
// peak chosen by raw votes favours small corrections. For each vote, ChanceVotes spreads its
// weight over the histogram cells in proportion to the candidate features (those the match
// could have picked) that would have put it in each cell; DisplacementHistogram::set_chance()
// then chooses the peak by observed minus expected weight. No parameter.
// Cost per vote: (bins + 1) x (vertical bins + 1) reads of an integral image of the candidates.
class ChanceVotes {
 public:
  explicit ChanceVotes(const ReplayConfig& config);  // the histogram's cells; throws ConfigError
  // The features a match could have picked and the sign of the difference:
  // difference = sign * (candidate - anchor) in x and in y. sign -1: the replayer (p - u, anchor
  // = the landmark's prediction p, candidates = the frame's features); +1: x_train - x_query
  // (anchor = the query feature, candidates = the train image's features). Keeps expected().
  void set_candidates(const std::vector<cv::KeyPoint>& candidates, int sign);
  // One vote (its anchor, its actual difference and dy, its weight). Votes out of the
  // histogram's range, and votes for which no candidate is in range, add nothing.
  void add(float anchor_x_px, float anchor_y_px, float difference_px, float dy_px, float weight);
  void reset();  // clears expected(), keeps the candidates
  const std::vector<float>& expected() const { return expected_; }  // [vertical][horizontal]

 private:
  float edge(int k, float width, int half) const { return (static_cast<float>(k - half) - 0.5F) * width; }
  int column(float x) const;  // integral-image index of x, clamped
  int row(float y) const;
  int bins_, vertical_bins_;
  float bin_width_px_, vertical_bin_width_px_;  // vertical 0: 1-D
  int sign_ = 1;
  int x0_ = 0, y0_ = 0, width_ = 0, height_ = 0;  // candidate bounding box (integer pixels)
  std::vector<std::uint32_t> integral_;            // (height_ + 1) x (width_ + 1)
  std::vector<float> cell_counts_;
  std::vector<float> expected_;
  std::vector<int> lattice_cols_, lattice_rows_;  // per-vote scratch: cell edges in the integral image
};

}  // namespace exabot::teach_replay
