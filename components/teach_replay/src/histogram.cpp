#include "exabot/teach_replay/histogram.hpp"

#include <cmath>
#include <cstdlib>

namespace exabot::teach_replay {

DisplacementHistogram::DisplacementHistogram(const ReplayConfig& config)
    : bin_width_px_(config.bin_width_px), window_px_(config.mode_window_px), min_votes_(config.min_votes) {
  config.validate();
  bins_.assign(static_cast<std::size_t>(config.histogram_bins), 0);
  vertical_bin_width_px_ = config.vertical_bin_width_px;
  peak_by_window_ = config.peak_by_window;
  if (vertical_bin_width_px_ > 0.0F) {
    vertical_bins_ = config.vertical_bins;
    bins2d_.assign(bins_.size() * static_cast<std::size_t>(vertical_bins_), 0);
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
}

void DisplacementHistogram::reset() {
  std::fill(bins_.begin(), bins_.end(), 0);
  std::fill(bins2d_.begin(), bins2d_.end(), 0);
  votes_.clear();
  votes_dy_.clear();
  out_of_range_ = 0;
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

void DisplacementHistogram::add(float difference_px, float dy_px) {
  const int bin = bin_of(difference_px);
  const int vbin = bins2d_.empty() ? 0 : vertical_bin_of(dy_px);
  if (bin < 0 || vbin < 0) {
    ++out_of_range_;
    return;
  }
  ++bins_[static_cast<std::size_t>(bin)];
  if (!bins2d_.empty()) ++bins2d_[static_cast<std::size_t>(vbin) * bins_.size() + static_cast<std::size_t>(bin)];
  votes_.push_back(difference_px);
  votes_dy_.push_back(dy_px);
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
  int best_score = 0;
  for (int vb = 0; vb < vertical_bins_; ++vb) {
    for (int b = 0; b < nb; ++b) {
      const int own = cell(b, vb);
      if (own == 0) continue;
      int score = 0;
      for (int y = std::max(0, vb - rv); y <= std::min(vertical_bins_ - 1, vb + rv); ++y) {
        for (int x = std::max(0, b - r); x <= std::min(nb - 1, b + r); ++x) score += cell(x, y);
      }
      if (score > best_score || (score == best_score && nearer(b, vb))) {
        best_score = score;
        m.peak_votes = own;
        m.peak_bin = b;
        peak_vbin = vb;
      }
    }
  }
  const float centre = bin_centre_px(m.peak_bin);
  const float vcentre = static_cast<float>(peak_vbin - vhalf) * vertical_bin_width_px_;
  double sum = 0.0;
  for (std::size_t i = 0; i < votes_.size(); ++i) {
    if (std::abs(votes_[i] - centre) < window_px_ &&
        (bins2d_.empty() || std::abs(votes_dy_[i] - vcentre) < window_px_)) {
      sum += votes_[i];
      ++m.window_votes;
    }
  }
  m.confidence = static_cast<float>(m.window_votes) / static_cast<float>(m.total_votes);
  if (m.window_votes >= min_votes_) {
    m.valid = true;
    m.mode_px = static_cast<float>(sum / m.window_votes);
  }
  return m;
}

}  // namespace exabot::teach_replay
