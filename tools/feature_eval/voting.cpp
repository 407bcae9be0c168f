#include "voting.hpp"

#include "exabot/teach_replay/hamming.hpp"
#include "exabot/teach_replay/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace exabot::feature_eval {

teach_replay::ReplayConfig VotingOptions::replay_config() const {
  teach_replay::ReplayConfig c;
  c.ratio = ratio;
  c.histogram_bins = histogram_bins;
  c.bin_width_px = bin_width_px;
  c.mode_window_px = mode_window_px;
  c.vertical_bin_width_px = vertical_bin_width_px;
  c.vertical_bins = vertical_bins;
  c.peak_by_window = peak_by_window;
  c.subtract_chance_votes = subtract_chance_votes;
  return c;
}

std::vector<Vote> collect_votes(const std::vector<cv::KeyPoint>& q_kps, const cv::Mat& q_desc,
                                const std::vector<cv::KeyPoint>& t_kps, const cv::Mat& t_desc,
                                const VotingOptions& options) {
  std::vector<Vote> votes;
  if (q_desc.empty() || t_desc.empty()) return votes;
  if (q_desc.type() != CV_8U || t_desc.type() != CV_8U ||
      q_desc.cols != static_cast<int>(teach_replay::kDescriptorBytes) || t_desc.cols != q_desc.cols) {
    throw std::invalid_argument("collect_votes: needs 32-byte binary descriptors");
  }
  if (static_cast<int>(q_kps.size()) != q_desc.rows || static_cast<int>(t_kps.size()) != t_desc.rows) {
    throw std::invalid_argument("collect_votes: keypoints and descriptor rows differ in number");
  }
  const cv::Mat t = t_desc.isContinuous() ? t_desc : t_desc.clone();
  votes.reserve(static_cast<std::size_t>(q_desc.rows));
  for (int i = 0; i < q_desc.rows; ++i) {
    const teach_replay::BestTwo m = teach_replay::best_two(q_desc.ptr<std::uint8_t>(i), t.ptr<std::uint8_t>(0),
                                                           static_cast<std::size_t>(t.rows));
    if (!teach_replay::passes_ratio(m, options.ratio)) continue;
    Vote v;
    v.dx_px = t_kps[static_cast<std::size_t>(m.best_index)].pt.x - q_kps[static_cast<std::size_t>(i)].pt.x;
    v.dy_px = t_kps[static_cast<std::size_t>(m.best_index)].pt.y - q_kps[static_cast<std::size_t>(i)].pt.y;
    v.anchor_x_px = q_kps[static_cast<std::size_t>(i)].pt.x;
    v.anchor_y_px = q_kps[static_cast<std::size_t>(i)].pt.y;
    if (options.weight_exponent > 0.0f) {
      const float base = m.second_distance > 0
                             ? 1.0f - static_cast<float>(m.best_distance) / static_cast<float>(m.second_distance)
                             : 0.0f;
      v.weight = std::pow(std::max(0.0f, base), options.weight_exponent);
    }
    votes.push_back(v);
  }
  return votes;
}

void add_chance(teach_replay::ChanceVotes& chance, const std::vector<Vote>& votes,
                const std::vector<cv::KeyPoint>& train_kps) {
  chance.set_candidates(train_kps, +1);  // dx = x_train - x_query: a wrong match picks some train x
  for (const Vote& v : votes) chance.add(v.anchor_x_px, v.anchor_y_px, v.dx_px, v.dy_px, v.weight);
}

VoteResult vote(const std::vector<Vote>& votes, const VotingOptions& options, const std::vector<float>* chance) {
  const teach_replay::ReplayConfig config = options.replay_config();
  if (options.subtract_chance_votes && chance == nullptr) {
    throw std::invalid_argument("vote: subtract_chance_votes needs the chance votes (add_chance)");
  }
  const bool use_chance = options.subtract_chance_votes;
  teach_replay::DisplacementHistogram h(config);
  h.reserve(votes.size());
  for (const Vote& v : votes) h.add(v.dx_px, v.dy_px, v.weight);
  if (use_chance) h.set_chance(*chance);
  const teach_replay::ModeEstimate m = h.estimate();
  VoteResult r;
  r.ok = m.valid;
  r.estimate_px = m.mode_px;
  r.total_votes = m.total_votes;
  r.window_votes = m.window_votes;
  r.total_weight = m.total_weight;
  r.window_weight = m.window_weight;
  r.chance_weight = m.chance_weight;
  if (m.peak_bin < 0) return r;
  // Second peak: the same box score as the windowed peak (cells within the mode window), over
  // cells whose dx centre is farther than separation_px from the peak's.
  const int nb = config.histogram_bins;
  const bool two_d = config.vertical_bin_width_px > 0.0f;
  const int nv = two_d ? config.vertical_bins : 1;
  std::vector<float> grid(static_cast<std::size_t>(nb * nv), 0.0f);
  const int half = nb / 2, vhalf = nv / 2;
  for (const Vote& v : votes) {
    const float sx = v.dx_px / config.bin_width_px + 0.5f + static_cast<float>(half);
    if (!(sx >= 0.0f) || sx >= static_cast<float>(nb)) continue;
    int vb = 0;
    if (two_d) {
      const float sy = v.dy_px / config.vertical_bin_width_px + 0.5f + static_cast<float>(vhalf);
      if (!(sy >= 0.0f) || sy >= static_cast<float>(nv)) continue;
      vb = static_cast<int>(sy);
    }
    const float w = (v.weight >= 0.0f && std::isfinite(v.weight)) ? v.weight : 0.0f;
    grid[static_cast<std::size_t>(vb * nb + static_cast<int>(sx))] += w;
  }
  const int rx = std::max(0, static_cast<int>(config.mode_window_px / config.bin_width_px));
  const int ry = two_d ? std::max(0, static_cast<int>(config.mode_window_px / config.vertical_bin_width_px)) : 0;
  const float peak_centre = h.bin_centre_px(m.peak_bin);
  if (use_chance) {
    for (std::size_t i = 0; i < grid.size(); ++i) grid[i] -= (*chance)[i];
  }
  float second = 0.0f;
  bool any = false;
  for (int vb = 0; vb < nv; ++vb) {
    for (int b = 0; b < nb; ++b) {
      if (std::abs(h.bin_centre_px(b) - peak_centre) <= options.separation_px) continue;
      float s = 0.0f;
      for (int y = std::max(0, vb - ry); y <= std::min(nv - 1, vb + ry); ++y) {
        for (int x = std::max(0, b - rx); x <= std::min(nb - 1, b + rx); ++x) {
          s += grid[static_cast<std::size_t>(y * nb + x)];
        }
      }
      // Without chance the scores are >= 0 and 0 stands for "no second peak", as before.
      second = any ? std::max(second, s) : (use_chance ? s : std::max(0.0f, s));
      any = true;
    }
  }
  r.second_weight = second;
  return r;
}

const std::vector<Confidence>& all_confidences() {
  static const std::vector<Confidence> v = {Confidence::kShare, Confidence::kWeightShare, Confidence::kMargin,
                                            Confidence::kRelMargin};
  return v;
}

std::string confidence_name(Confidence c) {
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
    if (confidence_name(c) == name) {
      *out = c;
      return true;
    }
  }
  return false;
}

double confidence(const VoteResult& r, Confidence c) {
  if (!r.ok) return -1.0;
  switch (c) {
    case Confidence::kShare:
      return r.total_votes > 0 ? static_cast<double>(r.window_votes) / r.total_votes : 0.0;
    case Confidence::kWeightShare:
      return r.total_weight > 0.0f ? static_cast<double>(r.window_weight) / r.total_weight : 0.0;
    case Confidence::kMargin:
      return static_cast<double>(r.window_weight - r.chance_weight) - static_cast<double>(r.second_weight);
    case Confidence::kRelMargin: {
      const double peak = static_cast<double>(r.window_weight - r.chance_weight);
      return peak > 0.0 ? 1.0 - static_cast<double>(r.second_weight) / peak : 0.0;
    }
  }
  return -1.0;
}

Calibration calibrate_threshold(const std::vector<double>& scores, const std::vector<char>& correct,
                                double max_incorrect_fraction) {
  if (scores.size() != correct.size()) throw std::invalid_argument("calibrate_threshold: sizes differ");
  Calibration cal;
  cal.n = static_cast<int>(scores.size());
  const double limit = max_incorrect_fraction * cal.n;
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  // Threshold -1: everything with score > -1 accepted.
  int acc_c = 0, acc_i = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (scores[i] > -1.0) (correct[i] ? acc_c : acc_i)++;
  }
  double t = -1.0;
  std::size_t k = 0;
  while (k < order.size() && scores[order[k]] <= t) ++k;
  while (acc_i > limit && k < order.size()) {
    t = scores[order[k]];
    while (k < order.size() && scores[order[k]] <= t) {
      (correct[order[k]] ? acc_c : acc_i)--;
      ++k;
    }
  }
  cal.threshold = t;
  cal.accepted_correct = acc_c;
  cal.accepted_incorrect = acc_i;
  return cal;
}

}  // namespace exabot::feature_eval
