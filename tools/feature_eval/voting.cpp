#include "voting.hpp"

#include "exabot/teach_replay/replayer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace exabot::feature_eval {

teach_replay::ReplayConfig vote_defaults() {
  teach_replay::ReplayConfig c;
  const auto& table = teach_replay::replay_table();
  for (const char* assignment :
       {"vote_weight=ratio", "weight_exponent=0.5", "vertical_bin_width_px=20", "peak_by_window=true"}) {
    table.set_assignment(c, assignment);
  }
  return c;
}

void set_weight_exponent(teach_replay::ReplayConfig& c, float exponent) {
  if (exponent > 0.0f) {
    c.vote_weight = teach_replay::VoteWeight::kRatio;
    c.weight_exponent = exponent;
  } else {
    c.vote_weight = teach_replay::VoteWeight::kNone;
  }
}

float weight_exponent_of(const teach_replay::ReplayConfig& c) {
  return c.vote_weight == teach_replay::VoteWeight::kRatio ? c.weight_exponent : 0.0f;
}

namespace {

// Point reflection (x, y) -> (-x, -y) of both images: the replayer votes p - u, i.e.
// x_query - x_train; reflected, that is exactly x_train - x_query (IEEE subtraction is
// symmetric), the truth's sign, and dy likewise. The histogram's bin edges are half-open, so
// negating the mode instead would move votes that lie on an edge.
void reflect(const std::vector<cv::KeyPoint>& in, std::vector<cv::KeyPoint>& out) {
  out.assign(in.begin(), in.end());
  for (cv::KeyPoint& k : out) k.pt = {-k.pt.x, -k.pt.y};
}

void check(const teach_replay::FrameChannel& c) {
  if (c.keypoints == nullptr || c.descriptors == nullptr) throw std::invalid_argument("vote: missing channel");
  const cv::Mat& d = *c.descriptors;
  if (d.empty()) return;
  if (d.type() != CV_8U || d.cols != 32) throw std::invalid_argument("vote: needs 32-byte binary descriptors");
  if (static_cast<int>(c.keypoints->size()) != d.rows) {
    throw std::invalid_argument("vote: keypoints and descriptor rows differ in number");
  }
}

}  // namespace

VoteResult vote(std::span<const teach_replay::FrameChannel> query, std::span<const teach_replay::FrameChannel> train,
                const teach_replay::ReplayConfig& config, VoteOrientation orientation) {
  const bool as_navigator = orientation == VoteOrientation::kNavigator;
  if (query.size() != train.size() || query.empty() || query.size() > teach_replay::kMaxChannels) {
    throw std::invalid_argument("vote: query and train need the same number (1-4) of channels");
  }
  maps::LandmarkSegment segment;
  std::array<std::vector<cv::KeyPoint>, teach_replay::kMaxChannels> reflected;
  std::array<teach_replay::FrameChannel, teach_replay::kMaxChannels> frame{};
  std::vector<cv::KeyPoint> query_reflected;
  for (std::size_t c = 0; c < query.size(); ++c) {
    check(query[c]);
    check(train[c]);
    if (as_navigator) {
      query_reflected.assign(query[c].keypoints->begin(), query[c].keypoints->end());
    } else {
      reflect(*query[c].keypoints, query_reflected);
    }
    std::vector<maps::Landmark> landmarks(query_reflected.size());
    const cv::Mat& qd = *query[c].descriptors;
    for (std::size_t i = 0; i < landmarks.size(); ++i) {
      maps::Landmark& l = landmarks[i];
      std::copy_n(qd.ptr<std::uint8_t>(static_cast<int>(i)), l.descriptor.size(), l.descriptor.begin());
      l.first_position = l.last_position = {query_reflected[i].pt.x, query_reflected[i].pt.y};
    }
    if (c == 0) {
      segment.landmarks = std::move(landmarks);
    } else {
      segment.extra_channels.push_back(std::move(landmarks));
    }
    if (as_navigator) {
      reflected[c].assign(train[c].keypoints->begin(), train[c].keypoints->end());
    } else {
      reflect(*train[c].keypoints, reflected[c]);
    }
    frame[c] = teach_replay::FrameChannel{&reflected[c], train[c].descriptors};
  }
  teach_replay::SegmentReplayer replayer(config);
  replayer.set_segment(segment);
  const teach_replay::ReplayResult rr = replayer.process(std::span(frame.data(), query.size()), 0.0);
  if (rr.status == teach_replay::ReplayStatus::kBadFeatures) throw std::invalid_argument("vote: malformed features");
  VoteResult r;
  r.mode = rr.mode;
  r.ok = rr.mode.valid;
  r.estimate_px = as_navigator ? -rr.mode.mode_px : rr.mode.mode_px;
  r.total_votes = rr.mode.total_votes;
  r.window_votes = rr.mode.window_votes;
  r.total_weight = rr.mode.total_weight;
  r.window_weight = rr.mode.window_weight;
  r.second_weight = rr.mode.second_weight;
  return r;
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
