#include "exabot/teach_replay/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace exabot::teach_replay {

DisplacementHistogram::DisplacementHistogram(const ReplayConfig& config)
    : bin_width_px_(config.bin_width_px), window_px_(config.mode_window_px), min_votes_(config.min_votes) {
  config.validate();
  bins_.assign(static_cast<std::size_t>(config.histogram_bins), 0);
  weights_.assign(bins_.size(), 0.0F);
  vertical_bin_width_px_ = config.vertical_bin_width_px;
  peak_by_window_ = config.peak_by_window;
  if (vertical_bin_width_px_ > 0.0F) {
    vertical_bins_ = config.vertical_bins;
    bins2d_.assign(bins_.size() * static_cast<std::size_t>(vertical_bins_), 0);
    weights2d_.assign(bins2d_.size(), 0.0F);
  }
}

int DisplacementHistogram::vertical_bin_of(float dy_px) const {
  const float shifted = dy_px / vertical_bin_width_px_ + 0.5F + static_cast<float>(vertical_bins_ / 2);
  if (!(shifted >= 0.0F) || shifted >= static_cast<float>(vertical_bins_)) return -1;
  return static_cast<int>(shifted);
}

void DisplacementHistogram::reserve(std::size_t votes) {
  votes_.reserve(votes);
  votes_dy_.reserve(votes);
  votes_weight_.reserve(votes);
}

void DisplacementHistogram::reset() {
  std::fill(bins_.begin(), bins_.end(), 0);
  std::fill(bins2d_.begin(), bins2d_.end(), 0);
  std::fill(weights_.begin(), weights_.end(), 0.0F);
  std::fill(weights2d_.begin(), weights2d_.end(), 0.0F);
  votes_.clear();
  votes_dy_.clear();
  votes_weight_.clear();
  chance_.clear();
  out_of_range_ = 0;
}

void DisplacementHistogram::set_chance(const std::vector<float>& expected_per_cell) {
  const std::size_t cells = bins2d_.empty() ? bins_.size() : bins2d_.size();
  if (expected_per_cell.size() != cells) {
    throw std::invalid_argument("DisplacementHistogram::set_chance: " + std::to_string(expected_per_cell.size()) +
                                " values for " + std::to_string(cells) + " cells");
  }
  chance_ = expected_per_cell;
}

int DisplacementHistogram::bin_of(float difference_px) const {
  const int half = static_cast<int>(bins_.size()) / 2;
  // Bin b covers [(b - half - 0.5) w, (b - half + 0.5) w).
  const float shifted = difference_px / bin_width_px_ + 0.5F + static_cast<float>(half);
  if (!(shifted >= 0.0F) || shifted >= static_cast<float>(bins_.size())) return -1;
  return static_cast<int>(shifted);
}

float DisplacementHistogram::bin_centre_px(int bin) const {
  return static_cast<float>(bin - static_cast<int>(bins_.size()) / 2) * bin_width_px_;
}

bool DisplacementHistogram::add(float difference_px, float dy_px, float weight) {
  if (!(weight >= 0.0F) || !std::isfinite(weight)) weight = 0.0F;
  const int bin = bin_of(difference_px);
  const int vbin = bins2d_.empty() ? 0 : vertical_bin_of(dy_px);
  if (bin < 0 || vbin < 0) {
    ++out_of_range_;
    return false;
  }
  ++bins_[static_cast<std::size_t>(bin)];
  weights_[static_cast<std::size_t>(bin)] += weight;
  if (!bins2d_.empty()) {
    const std::size_t c = static_cast<std::size_t>(vbin) * bins_.size() + static_cast<std::size_t>(bin);
    ++bins2d_[c];
    weights2d_[c] += weight;
  }
  votes_.push_back(difference_px);
  votes_dy_.push_back(dy_px);
  votes_weight_.push_back(weight);
  return true;
}

ModeEstimate DisplacementHistogram::estimate() const {
  ModeEstimate m;
  m.out_of_range = out_of_range_;
  m.total_votes = static_cast<int>(votes_.size());
  if (m.total_votes == 0) return m;
  const int half = static_cast<int>(bins_.size()) / 2;
  const int vhalf = vertical_bins_ / 2;
  int peak_vbin = 0;
  auto nearer = [&](int b, int vb) {  // tie-break: nearer to (0, 0), horizontal first
    const int db = std::abs(b - half), dv = std::abs(vb - vhalf);
    const int pb = std::abs(m.peak_bin - half), pv = std::abs(peak_vbin - vhalf);
    return db < pb || (db == pb && dv < pv);
  };
  // Score of a cell: its own votes, or with peak_by_window the votes of the cells within the
  // mode window around it (a box filter), so a peak split across two bins is not lost.
  const int nb = static_cast<int>(bins_.size());
  const int r = peak_by_window_ ? std::max(0, static_cast<int>(window_px_ / bin_width_px_)) : 0;
  const int rv = peak_by_window_ && !bins2d_.empty()
                     ? std::max(0, static_cast<int>(window_px_ / vertical_bin_width_px_)) : 0;
  auto cell = [&](int b, int vb) {
    return bins2d_.empty() ? bins_[static_cast<std::size_t>(b)]
                           : bins2d_[static_cast<std::size_t>(vb) * bins_.size() + static_cast<std::size_t>(b)];
  };
  // Scores are summed weights; with unit weights these are exact integers (float holds them
  // exactly up to 2^24), so the unweighted choice is the thesis' vote count.
  auto cell_weight = [&](int b, int vb) {
    return bins2d_.empty() ? weights_[static_cast<std::size_t>(b)]
                           : weights2d_[static_cast<std::size_t>(vb) * bins_.size() + static_cast<std::size_t>(b)];
  };
  // With chance votes the score is the window's weight minus its expected chance weight; a cell
  // still needs a vote of positive weight in its window to be a candidate.
  const bool chance = !chance_.empty();
  auto cell_chance = [&](int b, int vb) {
    return chance_[static_cast<std::size_t>(vb) * bins_.size() + static_cast<std::size_t>(b)];
  };
  float best_score = 0.0F;
  float best_chance = 0.0F;
  for (int vb = 0; vb < vertical_bins_; ++vb) {
    for (int b = 0; b < nb; ++b) {
      const int own = cell(b, vb);
      if (own == 0) continue;
      float weight = 0.0F;
      float expected = 0.0F;
      for (int y = std::max(0, vb - rv); y <= std::min(vertical_bins_ - 1, vb + rv); ++y) {
        for (int x = std::max(0, b - r); x <= std::min(nb - 1, b + r); ++x) {
          weight += cell_weight(x, y);
          if (chance) expected += cell_chance(x, y);
        }
      }
      if (!(weight > 0.0F)) continue;  // only zero-weight votes here
      const float score = weight - expected;
      if (m.peak_bin < 0 || score > best_score || (score == best_score && nearer(b, vb))) {
        best_score = score;
        best_chance = expected;
        m.peak_votes = own;
        m.peak_bin = b;
        peak_vbin = vb;
      }
    }
  }
  m.chance_weight = best_chance;
  for (const float w : votes_weight_) m.total_weight += w;
  if (m.peak_bin < 0) return m;  // every vote has weight 0
  const float centre = bin_centre_px(m.peak_bin);
  const float vcentre = static_cast<float>(peak_vbin - vhalf) * vertical_bin_width_px_;
  double sum = 0.0;
  double weight_sum = 0.0;
  for (std::size_t i = 0; i < votes_.size(); ++i) {
    if (std::abs(votes_[i] - centre) < window_px_ &&
        (bins2d_.empty() || std::abs(votes_dy_[i] - vcentre) < window_px_)) {
      sum += static_cast<double>(votes_weight_[i]) * votes_[i];
      weight_sum += votes_weight_[i];
      ++m.window_votes;
    }
  }
  m.window_weight = static_cast<float>(weight_sum);
  m.confidence = static_cast<float>(m.window_votes) / static_cast<float>(m.total_votes);
  if (m.window_votes >= min_votes_ && weight_sum > 0.0) {
    m.valid = true;
    m.mode_px = static_cast<float>(sum / weight_sum);
  }
  return m;
}

ChanceVotes::ChanceVotes(const ReplayConfig& config)
    : bins_(config.histogram_bins),
      vertical_bins_(config.vertical_bin_width_px > 0.0F ? config.vertical_bins : 1),
      bin_width_px_(config.bin_width_px),
      vertical_bin_width_px_(config.vertical_bin_width_px) {
  config.validate();
  cell_counts_.assign(static_cast<std::size_t>(bins_ * vertical_bins_), 0.0F);
  expected_.assign(cell_counts_.size(), 0.0F);
  lattice_cols_.assign(static_cast<std::size_t>(bins_) + 1, 0);
  lattice_rows_.assign(static_cast<std::size_t>(std::max(vertical_bins_, 1)) + 1, 0);
}

void ChanceVotes::reset() { std::fill(expected_.begin(), expected_.end(), 0.0F); }

void ChanceVotes::set_candidates(const std::vector<cv::KeyPoint>& candidates, int sign) {
  sign_ = sign < 0 ? -1 : 1;
  width_ = height_ = 0;
  integral_.clear();
  if (candidates.empty()) return;
  int x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  bool first = true;
  for (const cv::KeyPoint& k : candidates) {
    if (!std::isfinite(k.pt.x) || !std::isfinite(k.pt.y)) continue;
    const int x = static_cast<int>(std::floor(k.pt.x)), y = static_cast<int>(std::floor(k.pt.y));
    if (first) {
      x_min = x_max = x;
      y_min = y_max = y;
      first = false;
    }
    x_min = std::min(x_min, x);
    x_max = std::max(x_max, x);
    y_min = std::min(y_min, y);
    y_max = std::max(y_max, y);
  }
  if (first) return;
  x0_ = x_min;
  y0_ = y_min;
  width_ = x_max - x_min + 1;
  height_ = y_max - y_min + 1;
  const std::size_t stride = static_cast<std::size_t>(width_) + 1;
  integral_.assign(stride * (static_cast<std::size_t>(height_) + 1), 0U);
  for (const cv::KeyPoint& k : candidates) {
    if (!std::isfinite(k.pt.x) || !std::isfinite(k.pt.y)) continue;
    const int x = static_cast<int>(std::floor(k.pt.x)) - x0_, y = static_cast<int>(std::floor(k.pt.y)) - y0_;
    ++integral_[(static_cast<std::size_t>(y) + 1) * stride + static_cast<std::size_t>(x) + 1];
  }
  for (int y = 1; y <= height_; ++y) {
    for (int x = 1; x <= width_; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(x);
      integral_[i] += integral_[i - 1] + integral_[i - stride] - integral_[i - stride - 1];
    }
  }
}

// Index into the integral image: the number of candidates with floor(x) < floor(v) is read at
// column(v) (the candidates' integer pixel is their bin).
int ChanceVotes::column(float x) const {
  const float c = std::floor(x) - static_cast<float>(x0_);
  return c <= 0.0F ? 0 : (c >= static_cast<float>(width_) ? width_ : static_cast<int>(c));
}

int ChanceVotes::row(float y) const {
  const float r = std::floor(y) - static_cast<float>(y0_);
  return r <= 0.0F ? 0 : (r >= static_cast<float>(height_) ? height_ : static_cast<int>(r));
}

void ChanceVotes::add(float anchor_x_px, float anchor_y_px, float difference_px, float dy_px, float weight) {
  if (integral_.empty() || !(weight > 0.0F) || !std::isfinite(weight)) return;
  const int half = bins_ / 2, vhalf = vertical_bins_ / 2;
  const bool two_d = vertical_bin_width_px_ > 0.0F;
  // The vote itself must be in range, as in DisplacementHistogram::add().
  if (!(difference_px >= edge(0, bin_width_px_, half)) || !(difference_px < edge(bins_, bin_width_px_, half))) return;
  if (two_d && (!(dy_px >= edge(0, vertical_bin_width_px_, vhalf)) ||
                !(dy_px < edge(vertical_bins_, vertical_bin_width_px_, vhalf)))) {
    return;
  }
  // Lattice of cell edges in candidate coordinates: candidate = anchor + sign * difference.
  // With sign -1 both axes run backwards, so the rectangle sums below stay non-negative.
  const float s = static_cast<float>(sign_);
  std::vector<int>& cols = lattice_cols_;
  std::vector<int>& rows = lattice_rows_;
  for (int k = 0; k <= bins_; ++k) cols[static_cast<std::size_t>(k)] = column(anchor_x_px + s * edge(k, bin_width_px_, half));
  if (two_d) {
    for (int k = 0; k <= vertical_bins_; ++k) {
      rows[static_cast<std::size_t>(k)] = row(anchor_y_px + s * edge(k, vertical_bin_width_px_, vhalf));
    }
  } else {
    rows[0] = sign_ > 0 ? 0 : height_;
    rows[1] = sign_ > 0 ? height_ : 0;
  }
  const std::size_t stride = static_cast<std::size_t>(width_) + 1;
  auto at = [&](int c, int r) {
    return static_cast<std::int64_t>(integral_[static_cast<std::size_t>(r) * stride + static_cast<std::size_t>(c)]);
  };
  double total = 0.0;
  for (int vb = 0; vb < vertical_bins_; ++vb) {
    const int r0 = rows[static_cast<std::size_t>(vb)], r1 = rows[static_cast<std::size_t>(vb) + 1];
    for (int b = 0; b < bins_; ++b) {
      const int c0 = cols[static_cast<std::size_t>(b)], c1 = cols[static_cast<std::size_t>(b) + 1];
      const std::int64_t n = at(c1, r1) - at(c0, r1) - at(c1, r0) + at(c0, r0);
      const float v = static_cast<float>(n);
      cell_counts_[static_cast<std::size_t>(vb * bins_ + b)] = v;
      total += v;
    }
  }
  if (!(total > 0.0)) return;
  const float scale = static_cast<float>(weight / total);
  for (std::size_t i = 0; i < expected_.size(); ++i) expected_[i] += scale * cell_counts_[i];
}

}  // namespace exabot::teach_replay
