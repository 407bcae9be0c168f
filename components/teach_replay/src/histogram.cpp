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
  separation_px_ = config.second_peak_separation_px;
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
  // Summed weight of the cells within rx bins and ry rows of (b, vb).
  auto box = [&](int b, int vb, int rx, int ry) {
    float s = 0.0F;
    for (int y = std::max(0, vb - ry); y <= std::min(vertical_bins_ - 1, vb + ry); ++y) {
      for (int x = std::max(0, b - rx); x <= std::min(nb - 1, b + rx); ++x) s += cell_weight(x, y);
    }
    return s;
  };
  float best_score = 0.0F;
  for (int vb = 0; vb < vertical_bins_; ++vb) {
    for (int b = 0; b < nb; ++b) {
      const int own = cell(b, vb);
      if (own == 0) continue;
      const float score = box(b, vb, r, rv);
      if (!(score > 0.0F)) continue;  // only zero-weight votes here
      if (m.peak_bin < 0 || score > best_score || (score == best_score && nearer(b, vb))) {
        best_score = score;
        m.peak_votes = own;
        m.peak_bin = b;
        peak_vbin = vb;
      }
    }
  }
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
  // Second peak: the window score (box of the mode window, whatever peak_by_window says) of the
  // cells whose dx centre is farther than separation_px_ from the peak's.
  {
    const int wx = std::max(0, static_cast<int>(window_px_ / bin_width_px_));
    const int wy = bins2d_.empty() ? 0 : std::max(0, static_cast<int>(window_px_ / vertical_bin_width_px_));
    float second = 0.0F;
    for (int vb = 0; vb < vertical_bins_; ++vb) {
      for (int b = 0; b < nb; ++b) {
        if (std::abs(bin_centre_px(b) - centre) <= separation_px_) continue;
        second = std::max(second, box(b, vb, wx, wy));
      }
    }
    m.second_weight = second;
  }
  m.confidence = static_cast<float>(m.window_votes) / static_cast<float>(m.total_votes);
  if (m.window_votes >= min_votes_ && weight_sum > 0.0) {
    m.valid = true;
    m.mode_px = static_cast<float>(sum / weight_sum);
  }
  return m;
}

const std::vector<Confidence>& all_confidences() {
  static const std::vector<Confidence> v = {Confidence::kShare, Confidence::kWeightShare, Confidence::kMargin,
                                            Confidence::kRelMargin};
  return v;
}

const char* confidence_name(Confidence c) {
  switch (c) {
    case Confidence::kShare: return "share";
    case Confidence::kWeightShare: return "wshare";
    case Confidence::kMargin: return "margin";
    case Confidence::kRelMargin: return "relmargin";
  }
  return "?";
}

bool parse_confidence(const std::string& name, Confidence* out) {
  for (const Confidence c : all_confidences()) {
    if (name == confidence_name(c)) {
      *out = c;
      return true;
    }
  }
  return false;
}

double confidence_score(const ModeEstimate& m, Confidence c) {
  if (!m.valid) return -1.0;
  switch (c) {
    case Confidence::kShare:
      return m.total_votes > 0 ? static_cast<double>(m.window_votes) / m.total_votes : 0.0;
    case Confidence::kWeightShare:
      return m.total_weight > 0.0F ? static_cast<double>(m.window_weight) / m.total_weight : 0.0;
    case Confidence::kMargin:
      return static_cast<double>(m.window_weight) - static_cast<double>(m.second_weight);
    case Confidence::kRelMargin: {
      const double peak = static_cast<double>(m.window_weight);
      return peak > 0.0 ? 1.0 - static_cast<double>(m.second_weight) / peak : 0.0;
    }
  }
  return -1.0;
}

}  // namespace exabot::teach_replay
