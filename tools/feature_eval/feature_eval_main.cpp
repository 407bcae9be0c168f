// exabot_feature_eval: the feature evaluation of thesis Ch. 6 (Tables 6.1/6.2, Fig. 6.18).
// Results (Markdown table) on stdout, progress on stderr, --json FILE written atomically.
#include "dataset.hpp"
#include "grief_training.hpp"
#include "voting.hpp"

#include <opencv2/imgproc.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>
#include "exabot/executor/atomic_file.hpp"

namespace {

using namespace exabot;
using namespace exabot::feature_eval;

const char* kUsage = R"(usage: exabot_feature_eval (--dataset DIR | --pairs-dataset DIR) [options]

Scores heading estimation from matched features (thesis Ch. 6).
  --dataset DIR          folder laid out like shared/data/stromovka (images/MMLL.png,
                         ground_truth/location_L.txt): all ordered month pairs per location
  --pairs-dataset DIR    folder laid out like shared/data/season_pair: frame i of season_00
                         against frame i of season_01 (truth: season_01/displacements.txt)
  --detector NAME        star (default), usurf, sift, orb, brisk, fast
  --descriptor NAME      brief (default), brief16, brief64, grief, usurf, sift, orb, brisk
  --method M             histogram (default, thesis 6.10.3), epipolar (6.10.2) or vote (the
                         teach_replay core's 2-D windowed voting with soft ratio weights and a
                         confidence score; with --cross-validate a failure threshold on the
                         confidence is calibrated per fold on the training locations only)
  --features N           strongest detections per image (default 1000)
  --tolerance-px T       an estimate within T px of the truth is correct (default 35)
  --ratio R              ratio test (default 0.8)
  --e E                  histogram voting margin: failure when h_max <= h_sec + E (default 2)
  --bin-width PX         histogram bin width (default 20)
  --cross-check          keep only mutual nearest neighbours
  --max-dy PX            vertical-difference limit for matches (default: none)
  --grief-pairs FILE     pair set for --descriptor grief (default: the shipped set)
  --cross-validate       with --descriptor grief: score each location with a pair set evolved
                         without it (leave-one-location-out); --generations G (default 250)
  --calibrate-e PCT      with --cross-validate: choose e per fold on the training locations
                         so that at most PCT/2 % of their comparisons are incorrect
  vote method: --weight-exponent W (soft ratio weight (1-d1/d2)^W, 0 = unit, default 0.5),
                         --vertical-bin-px PX (default 20, 0 = 1-D), --separation-px PX (second
                         peak distance, default 60), --confidence share|wshare|margin|relmargin|auto
                         (default auto: per fold, the score keeping most training comparisons),
                         --max-train-incorrect PCT (default 0.5: training incorrect <= PCT %),
                         --with-brief (grief: also BRIEF votes in the same histogram);
                         --config-grid: each fold also picks the voting configuration from a
                         fixed grid (CLAHE 0/4, 1000/3000 features, ratio 0.8/1.0, 1-D/2-D,
                         exponent 0/0.5) on its training locations (grief: chosen with BRIEF
                         votes, then the pairs are evolved and voted in that configuration);
                         --cross-validate also works with --descriptor brief (nothing evolved)
  --clahe CLIP           OpenCV CLAHE on every grey image first (0 = off, default); --clahe-tiles N (8)
  --all                  every detector/descriptor pair of the thesis' table
  --no-sweep             skip by_features (success rate for 100..1600 features)
  --threads N            worker threads for matching (default 2)
  --json FILE            write the results as JSON (atomically)
  --two-way PX           --method vote: accept a comparison only when the reverse comparison
                         (same two images, swapped) estimates the opposite shift within PX
                         (e.g. the tolerance, 35); with --cross-validate also in training
  --dump FILE            --method vote --cross-validate: one line per held-out comparison
                         (query, train, truth, estimate, confidence, accepted), atomically
  --help                 this text
)";

struct Thesis {
  double correct, incorrect, failure;
};
// Thesis Table 6.2 (histogram voting) and Table 6.1 (epipolar, BRIEF only), percent of 660.
const std::map<std::string, Thesis> kThesisHistogram = {
    {"star+brief", {68.7, 1.0, 30.1}}, {"sift+sift", {45.4, 0.1, 54.3}}, {"usurf+usurf", {35.1, 0.2, 64.4}},
    {"star+star", {20.1, 0.5, 79.1}},  {"brisk+brisk", {31.6, 0.0, 68.2}}, {"orb+orb", {34.3, 0.4, 65.1}}};
const std::map<std::string, Thesis> kThesisEpipolar = {{"star+brief", {43.7, 25.2, 30.8}}};

struct Args {
  std::string dataset, pairs_dataset, detector = "star", descriptor = "brief", method = "histogram", json, grief_pairs;
  int features = 1000, threads = 2, generations = 250, e = 2, bin_width = 20;
  float tolerance_px = 35.0f, ratio = 0.8f, max_dy = -1.0f, calibrate_pct = -1.0f;
  bool cross_check = false, all = false, cross_validate = false, sweep = true;
  // --method vote
  float weight_exponent = 0.5f, vertical_bin_px = 20.0f, separation_px = 60.0f, max_train_incorrect_pct = 0.5f;
  std::string confidence = "auto";
  std::string dump;  // per held-out comparison lines (vote cross-validation)
  float two_way_px = -1.0f;       // vote CV: >= 0: A->B and B->A must agree within this
  bool with_brief = false, config_grid = false;
  double clahe = 0.0;
  int clahe_tiles = 8;
};

[[noreturn]] void usage_error(const std::string& msg) {
  std::cerr << "exabot_feature_eval: " << msg << "\n(see --help)\n";
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  auto need = [&](int& i, const std::string& flag) -> std::string {
    if (i + 1 >= argc) usage_error(flag + " needs a value");
    return argv[++i];
  };
  auto to_int = [&](const std::string& flag, const std::string& v, int lo, int hi) {
    char* end = nullptr;
    const long x = std::strtol(v.c_str(), &end, 10);
    if (!end || *end || x < lo || x > hi) {
      usage_error(flag + " '" + v + "': expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return static_cast<int>(x);
  };
  auto to_float = [&](const std::string& flag, const std::string& v, float lo, float hi) {
    char* end = nullptr;
    const float x = std::strtof(v.c_str(), &end);
    if (!end || *end || !(x >= lo && x <= hi)) {
      usage_error(flag + " '" + v + "': expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return x;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (f == "--help" || f == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else if (f == "--dataset") a.dataset = need(i, f);
    else if (f == "--pairs-dataset") a.pairs_dataset = need(i, f);
    else if (f == "--detector") a.detector = need(i, f);
    else if (f == "--descriptor") a.descriptor = need(i, f);
    else if (f == "--method") a.method = need(i, f);
    else if (f == "--features") a.features = to_int(f, need(i, f), 1, 100000);
    else if (f == "--tolerance-px") a.tolerance_px = to_float(f, need(i, f), 0.0f, 10000.0f);
    else if (f == "--ratio") a.ratio = to_float(f, need(i, f), 0.0f, 1.0f);
    else if (f == "--max-dy") a.max_dy = to_float(f, need(i, f), 0.0f, 10000.0f);
    else if (f == "--cross-check") a.cross_check = true;
    else if (f == "--e") a.e = to_int(f, need(i, f), 0, 1000);
    else if (f == "--bin-width") a.bin_width = to_int(f, need(i, f), 1, 512);
    else if (f == "--grief-pairs") a.grief_pairs = need(i, f);
    else if (f == "--cross-validate") a.cross_validate = true;
    else if (f == "--generations") a.generations = to_int(f, need(i, f), 1, 100000);
    else if (f == "--all") a.all = true;
    else if (f == "--calibrate-e") a.calibrate_pct = to_float(f, need(i, f), 0.0f, 100.0f);
    else if (f == "--no-sweep") a.sweep = false;
    else if (f == "--threads") a.threads = to_int(f, need(i, f), 1, 64);
    else if (f == "--json") a.json = need(i, f);
    else if (f == "--dump") a.dump = need(i, f);
    else if (f == "--two-way") a.two_way_px = to_float(f, need(i, f), 0.0f, 10000.0f);
    else if (f == "--weight-exponent") a.weight_exponent = to_float(f, need(i, f), 0.0f, 16.0f);
    else if (f == "--vertical-bin-px") a.vertical_bin_px = to_float(f, need(i, f), 0.0f, 1000.0f);
    else if (f == "--separation-px") a.separation_px = to_float(f, need(i, f), 0.0f, 1000.0f);
    else if (f == "--max-train-incorrect") a.max_train_incorrect_pct = to_float(f, need(i, f), 0.0f, 100.0f);
    else if (f == "--confidence") a.confidence = need(i, f);
    else if (f == "--with-brief") a.with_brief = true;
    else if (f == "--config-grid") a.config_grid = true;
    else if (f == "--clahe") a.clahe = to_float(f, need(i, f), 0.0f, 1000.0f);
    else if (f == "--clahe-tiles") a.clahe_tiles = to_int(f, need(i, f), 1, 64);
    else usage_error("unknown argument '" + f + "'");
  }
  if (a.dataset.empty() == a.pairs_dataset.empty()) usage_error("give exactly one of --dataset DIR or --pairs-dataset DIR");
  if (a.method != "histogram" && a.method != "epipolar" && a.method != "vote") {
    usage_error("--method '" + a.method + "': use histogram, epipolar or vote");
  }
  if (a.cross_validate && a.descriptor != "grief" && !(a.method == "vote" && a.descriptor == "brief")) {
    usage_error("--cross-validate needs --descriptor grief (or brief with --method vote)");
  }
  Confidence c;
  if (a.confidence != "auto" && !parse_confidence(a.confidence, &c)) {
    usage_error("--confidence '" + a.confidence + "': use share, wshare, margin, relmargin or auto");
  }
  if (a.config_grid && (a.method != "vote" || !a.cross_validate || a.clahe > 0.0 || a.with_brief)) {
    usage_error("--config-grid needs --method vote --cross-validate and no --clahe or --with-brief");
  }
  if (!a.dump.empty() && (a.method != "vote" || !a.cross_validate)) usage_error("--dump needs --method vote --cross-validate");
  if (a.two_way_px >= 0.0f && a.method != "vote") usage_error("--two-way needs --method vote");
  if (a.method == "vote" && !a.cross_validate && a.all) usage_error("--method vote does not combine with --all");
  if (a.cross_validate && !a.pairs_dataset.empty()) usage_error("--cross-validate needs a --dataset with several locations");
  return a;
}

struct RunResult {
  std::string detector, descriptor, method;
  int features = 0;
  Tally total;
  std::vector<Tally> per_location;
  double ms_per_image = 0;
  std::vector<std::pair<int, double>> by_features;  // features -> percent correct
  std::string note;
  std::string extra_json;  // more JSON members (--method vote)
};

std::vector<FeatureSet> extract_all(const Dataset& ds, features::Detector& det, features::Extractor& ext, int n,
                                    double* ms_per_image, const std::string& what) {
  std::vector<FeatureSet> out(ds.images.size());
  double total_ms = 0;
  for (std::size_t i = 0; i < ds.images.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    det.detect(ds.images[i].gray, out[i].kps, n);
    ext.compute(ds.images[i].gray, out[i].kps, out[i].descriptors);
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if ((i + 1) % 20 == 0 || i + 1 == ds.images.size()) {
      std::cerr << "  " << what << ": features of " << (i + 1) << "/" << ds.images.size() << " images\n";
    }
  }
  if (ms_per_image) *ms_per_image = total_ms / std::max<std::size_t>(1, ds.images.size());
  return out;
}

void score_into(const Dataset& ds, const std::vector<int>& cmps, const std::vector<FeatureSet>& fs, int norm, int n,
                const ScoreOptions& so, int threads, Tally& total, std::vector<Tally>& per_location) {
  std::vector<Outcome> outcomes(cmps.size());
  parallel_for(static_cast<int>(cmps.size()), threads, [&](int k) {
    const Comparison& c = ds.comparisons[cmps[k]];
    outcomes[k] = score_comparison(fs[c.query], fs[c.train], norm, c.truth_dx_px, n, ds.images[c.query].gray.size(), so)
                      .outcome;
  });
  for (std::size_t k = 0; k < cmps.size(); ++k) {
    total.add(outcomes[k]);
    per_location[ds.comparisons[cmps[k]].location].add(outcomes[k]);
  }
}

std::vector<int> all_comparisons(const Dataset& ds) {
  std::vector<int> v(ds.comparisons.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int>(i);
  return v;
}

RunResult run_one(const Dataset& ds, const Args& a, const std::string& det_name, const std::string& desc_name,
                  bool sweep) {
  RunResult r;
  r.detector = det_name;
  r.descriptor = desc_name;
  r.method = a.method;
  r.features = a.features;
  features::ExtractorConfig ec;
  ec.grief_pairs_file = a.grief_pairs;
  auto det = features::make_detector(det_name);
  auto ext = features::make_extractor(desc_name, ec);
  ScoreOptions so;
  so.method = a.method;
  so.tolerance_px = a.tolerance_px;
  so.ratio = a.ratio;
  so.match.cross_check = a.cross_check;
  so.match.max_vertical_difference_px = a.max_dy;
  so.e = a.e;
  so.bin_width_px = a.bin_width;
  std::cerr << "[" << det_name << "+" << desc_name << "] " << ds.images.size() << " images, "
            << ds.comparisons.size() << " comparisons\n";
  const auto fs = extract_all(ds, *det, *ext, a.features, &r.ms_per_image, det_name + "+" + desc_name);
  r.per_location.assign(ds.locations.size(), Tally{});
  score_into(ds, all_comparisons(ds), fs, ext->norm_type(), 0, so, a.threads, r.total, r.per_location);
  if (sweep) {
    const int max_n = 1600;
    const auto fs_sweep = a.features == max_n ? fs : extract_all(ds, *det, *ext, max_n, nullptr, "sweep");
    for (int n = 100; n <= max_n; n += 100) {
      Tally t;
      std::vector<Tally> pl(ds.locations.size());
      score_into(ds, all_comparisons(ds), fs_sweep, ext->norm_type(), n, so, a.threads, t, pl);
      r.by_features.emplace_back(n, t.pct(t.correct));
      std::cerr << "  by_features " << n << ": " << t.pct(t.correct) << " % correct\n";
    }
  }
  return r;
}

// Leave-one-location-out for GRIEF: location L is scored with a pair set evolved on the others.
// GRIEF pairs evolved on every location but `held` (leave-one-location-out), from BRIEF's
// pairs, for the matching that is scored (a.ratio); progress on stderr.
// Evolves a pair set on every location but `held` (and `also_held` when >= 0).
features::PairSet evolve_without_location(const Dataset& ds, int held, const std::vector<std::vector<cv::KeyPoint>>& kps,
                                          const Args& a, TrainReport& rep, int also_held = -1) {
  std::vector<int> train_locs;
  for (int l = 0; l < static_cast<int>(ds.locations.size()); ++l) {
    if (l != held && l != also_held) train_locs.push_back(l);
  }
  TrainOptions to;
  to.generations = a.generations;
  to.threads = a.threads;
  to.seed = 1;
  to.ratio = a.ratio;  // evolve for the matching that is scored
  std::cerr << "[cross-validate] evolving without " << ds.locations[held]
            << (also_held >= 0 ? " and " + ds.locations[also_held] + " (inner fold)" : std::string()) << "\n";
  return evolve_pairs(ds, training_comparisons(ds, train_locs), kps, features::brief_pairs(32), to, &rep,
                      [&](int g, double f) {
                        if (g % 25 == 0) std::cerr << "  generation " << g << " fitness " << f << "\n";
                      });
}

RunResult run_cross_validation(const Dataset& ds, const Args& a) {
  RunResult r;
  r.detector = a.detector;
  r.descriptor = "grief (leave-one-location-out)";
  r.method = a.method;
  r.features = a.features;
  auto det = features::make_detector(a.detector);
  std::vector<std::vector<cv::KeyPoint>> kps(ds.images.size());
  double det_ms = 0;
  for (std::size_t i = 0; i < ds.images.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    det->detect(ds.images[i].gray, kps[i], a.features);
    det_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  ScoreOptions so;
  so.method = a.method;
  so.tolerance_px = a.tolerance_px;
  so.ratio = a.ratio;
  so.match.cross_check = a.cross_check;
  so.match.max_vertical_difference_px = a.max_dy;
  so.e = a.e;
  so.bin_width_px = a.bin_width;
  r.per_location.assign(ds.locations.size(), Tally{});
  double ext_ms = 0;
  for (int held = 0; held < static_cast<int>(ds.locations.size()); ++held) {
    TrainReport rep;
    const auto set = evolve_without_location(ds, held, kps, a, rep);
    auto ext = features::make_pair_extractor(set, "grief");
    ScoreOptions fold = so;
    if (a.calibrate_pct >= 0.0f) {
      // e from the training locations only (ordered comparisons, scored with e = 0).
      std::vector<FeatureSet> train_fs(ds.images.size());
      for (std::size_t i = 0; i < ds.images.size(); ++i) {
        if (ds.images[i].location == held) continue;
        train_fs[i].kps = kps[i];
        ext->compute(ds.images[i].gray, train_fs[i].kps, train_fs[i].descriptors);
      }
      std::vector<int> train_cmps;
      for (int c = 0; c < static_cast<int>(ds.comparisons.size()); ++c) {
        if (ds.comparisons[c].location != held) train_cmps.push_back(c);
      }
      ScoreOptions e0 = so;
      e0.e = 0;
      std::vector<ComparisonResult> res(train_cmps.size());
      parallel_for(static_cast<int>(train_cmps.size()), a.threads, [&](int k) {
        const Comparison& c = ds.comparisons[train_cmps[k]];
        res[k] = score_comparison(train_fs[c.query], train_fs[c.train], cv::NORM_HAMMING, c.truth_dx_px, 0,
                                  ds.images[c.query].gray.size(), e0);
      });
      fold.e = calibrate_e(res, a.tolerance_px, a.calibrate_pct / 200.0);
      std::cerr << "  calibrated e = " << fold.e << " on the training locations\n";
      r.note += ds.locations[held] + ": e=" + std::to_string(fold.e) + "; ";
    }
    std::vector<FeatureSet> fs(ds.images.size());
    std::vector<int> cmps;
    for (int c = 0; c < static_cast<int>(ds.comparisons.size()); ++c) {
      if (ds.comparisons[c].location == held) cmps.push_back(c);
    }
    for (std::size_t i = 0; i < ds.images.size(); ++i) {
      if (ds.images[i].location != held) continue;
      fs[i].kps = kps[i];
      const auto t0 = std::chrono::steady_clock::now();
      ext->compute(ds.images[i].gray, fs[i].kps, fs[i].descriptors);
      ext_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    Tally t;
    std::vector<Tally> pl(ds.locations.size());
    score_into(ds, cmps, fs, cv::NORM_HAMMING, 0, fold, a.threads, t, pl);
    r.total.correct += t.correct;
    r.total.incorrect += t.incorrect;
    r.total.failure += t.failure;
    r.per_location[held] = pl[held];
    std::cerr << "  " << ds.locations[held] << ": " << t.pct(t.correct) << " % correct, " << t.pct(t.incorrect)
              << " % incorrect (fitness " << rep.start_fitness << " -> " << rep.final_fitness << ")\n";
  }
  r.ms_per_image = (det_ms + ext_ms) / std::max<std::size_t>(1, ds.images.size());
  return r;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

std::string tally_json(const Tally& t) {
  std::ostringstream o;
  o << "{\"comparisons\": " << t.total() << ", \"correct\": " << fmt(t.pct(t.correct))
    << ", \"incorrect\": " << fmt(t.pct(t.incorrect)) << ", \"failure\": " << fmt(t.pct(t.failure)) << "}";
  return o.str();
}

VotingOptions voting_options(const Args& a) {
  VotingOptions vo;
  vo.ratio = a.ratio;
  vo.weight_exponent = a.weight_exponent;
  vo.bin_width_px = static_cast<float>(a.bin_width);
  vo.vertical_bin_width_px = a.vertical_bin_px;
  vo.separation_px = a.separation_px;
  return vo;
}

// Votes of comparison c: descriptors of each channel (one FeatureSet vector per descriptor), all
// votes in one histogram.
VoteResult vote_comparison(const Dataset& ds, const Comparison& c, const std::vector<const std::vector<FeatureSet>*>& channels,
                           const VotingOptions& vo) {
  std::array<teach_replay::FrameChannel, teach_replay::kMaxChannels> query{}, train{};
  const std::size_t n = std::min(channels.size(), teach_replay::kMaxChannels);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& fs = *channels[k];
    query[k] = teach_replay::FrameChannel{&fs[c.query].kps, &fs[c.query].descriptors};
    train[k] = teach_replay::FrameChannel{&fs[c.train].kps, &fs[c.train].descriptors};
  }
  (void)ds;
  return vote(std::span(query.data(), n), std::span(train.data(), n), vo);
}

std::vector<FeatureSet> describe(const Dataset& ds, const std::vector<std::vector<cv::KeyPoint>>& kps,
                                 features::Extractor& ext, double* ms) {
  std::vector<FeatureSet> fs(ds.images.size());
  for (std::size_t i = 0; i < ds.images.size(); ++i) {
    fs[i].kps = kps[i];
    const auto t0 = std::chrono::steady_clock::now();
    ext.compute(ds.images[i].gray, fs[i].kps, fs[i].descriptors);
    if (ms) *ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  return fs;
}

// --config-grid: a predeclared grid (voted with BRIEF) of voting configurations, every one voted on all
// comparisons; each fold then picks configuration, confidence kind and threshold on its
// training locations only (nested: nothing about the held-out location enters the choice).
struct GridConfig {
  double clahe = 0.0;
  int features = 1000;
  float ratio = 0.8f, vertical_px = 0.0f, exponent = 0.0f;
};

// --two-way: a comparison and its reverse (same images swapped) agree when both have a mode
// and their estimates are opposite within max_px.
bool two_way_consistent(const VoteResult& forward, const VoteResult& backward, float max_px) {
  return forward.ok && backward.ok && std::fabs(forward.estimate_px + backward.estimate_px) <= max_px;
}

std::vector<std::vector<VoteResult>> grid_votes(const Dataset& raw, const Args& a, std::vector<std::string>* names,
                                                std::vector<GridConfig>* configs) {
  std::vector<std::vector<VoteResult>> out;
  const int n_cmp = static_cast<int>(raw.comparisons.size());
  for (const double clahe : {0.0, 4.0}) {
    const Dataset ds = with_clahe(raw, clahe);
    for (const int n : {1000, 3000}) {
      auto det = features::make_detector(a.detector);
      auto ext = features::make_extractor("brief");
      std::vector<std::vector<cv::KeyPoint>> kps(ds.images.size());
      for (std::size_t i = 0; i < ds.images.size(); ++i) det->detect(ds.images[i].gray, kps[i], n);
      const auto fs = describe(ds, kps, *ext, nullptr);
      const std::vector<const std::vector<FeatureSet>*> channels = {&fs};
      for (const float ratio : {0.8f, 1.0f}) {
        for (const float vertical : {0.0f, 20.0f}) {
          for (const float exponent : {0.0f, 0.5f}) {
            VotingOptions vo = voting_options(a);
            vo.ratio = ratio;
            vo.vertical_bin_width_px = vertical;
            vo.weight_exponent = exponent;
            std::ostringstream name;
            name << "clahe " << clahe << ", " << n << " features, ratio " << ratio << ", vertical " << vertical
                 << " px, exponent " << exponent;
            out.emplace_back(static_cast<std::size_t>(n_cmp));
            auto& v = out.back();
            parallel_for(n_cmp, a.threads, [&](int k) { v[k] = vote_comparison(ds, ds.comparisons[k], channels, vo); });
            names->push_back(name.str());
            configs->push_back(GridConfig{clahe, n, ratio, vertical, exponent});
            std::cerr << "  grid " << out.size() << "/32: " << name.str() << "\n";
          }
        }
      }
    }
  }
  return out;
}

// Leave-one-location-out with the teach_replay voting: per fold (held-out location L) the pair
// set (grief) is evolved without L, every comparison is voted, the confidence kind (auto) and
// its failure threshold are chosen on the other locations' comparisons only, then L is scored.
RunResult run_vote_cross_validation(const Dataset& ds, const Args& a) {
  RunResult r;
  r.detector = a.detector;
  r.descriptor = a.descriptor + (a.with_brief && a.descriptor == "grief" ? "+brief" : "") +
                 (a.descriptor == "grief" ? " (leave-one-location-out)" : " (threshold leave-one-location-out)");
  r.method = "vote";
  r.features = a.features;
  const VotingOptions vo = voting_options(a);
  auto det = features::make_detector(a.detector);
  std::vector<std::vector<cv::KeyPoint>> kps(ds.images.size());
  double det_ms = 0, ext_ms = 0;
  for (std::size_t i = 0; i < ds.images.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    det->detect(ds.images[i].gray, kps[i], a.features);
    det_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  std::vector<FeatureSet> brief_fs;
  const bool need_brief = a.descriptor == "brief" || a.with_brief;
  if (need_brief) {
    auto ext = features::make_extractor("brief");
    brief_fs = describe(ds, kps, *ext, &ext_ms);
  }
  std::vector<Confidence> kinds;
  Confidence fixed;
  if (a.confidence == "auto") kinds = all_confidences();
  else if (parse_confidence(a.confidence, &fixed)) kinds = {fixed};
  const int n_cmp = static_cast<int>(ds.comparisons.size());
  // --two-way: the reverse of each comparison (query and train swapped; -1 when absent).
  std::vector<int> reverse(static_cast<std::size_t>(n_cmp), -1);
  {
    std::map<std::pair<int, int>, int> by_pair;
    for (int k = 0; k < n_cmp; ++k) by_pair[{ds.comparisons[k].query, ds.comparisons[k].train}] = k;
    for (int k = 0; k < n_cmp; ++k) {
      auto it = by_pair.find({ds.comparisons[k].train, ds.comparisons[k].query});
      if (it != by_pair.end()) reverse[k] = it->second;
    }
  }
  // The confidence of comparison k, or -2 (below every threshold: failure) when --two-way is on
  // and the reverse comparison does not estimate the opposite shift.
  auto score_of = [&](const std::vector<VoteResult>& v, int k, Confidence kind) {
    if (a.two_way_px >= 0.0f) {
      const int rev = reverse[k];
      if (rev < 0 || !two_way_consistent(v[k], v[rev], a.two_way_px)) return -2.0;
    }
    return confidence(v[k], kind);
  };
  auto correct_in = [&](const std::vector<VoteResult>& v, int k) {
    return v[k].ok && std::fabs(v[k].estimate_px - ds.comparisons[k].truth_dx_px) <= a.tolerance_px;
  };
  // The candidate vote set, confidence kind and threshold that keep the most training
  // comparisons correct with at most max_train_incorrect_pct incorrect (ties: the earlier).
  struct Selection {
    std::size_t cand = 0;
    Confidence kind = Confidence::kShare;
    Calibration cal;
  };
  auto select_on_training = [&](const std::vector<std::vector<VoteResult>>& cands, const std::vector<std::string>& names,
                                const std::vector<int>& train_cmps, const std::vector<VoteResult>* calib_override,
                                std::ostringstream* per_kind) {
    Selection best;
    best.kind = kinds.front();
    bool have = false;
    for (std::size_t ci = 0; ci < cands.size(); ++ci) {
      const std::vector<VoteResult>& calib = calib_override != nullptr ? *calib_override : cands[ci];
      std::vector<char> train_correct;
      for (int k : train_cmps) train_correct.push_back(correct_in(calib, k) ? 1 : 0);
      for (const Confidence kind : kinds) {
        std::vector<double> scores;
        for (int k : train_cmps) scores.push_back(score_of(calib, k, kind));
        const Calibration cal = calibrate_threshold(scores, train_correct, a.max_train_incorrect_pct / 100.0);
        if (per_kind != nullptr) {
          *per_kind << (per_kind->tellp() > 0 ? ", " : "") << "{\"config\": \"" << names[ci] << "\", \"confidence\": \""
                    << confidence_name(kind) << "\", \"threshold\": " << cal.threshold << ", \"train_correct\": "
                    << cal.accepted_correct << ", \"train_incorrect\": " << cal.accepted_incorrect << "}";
        }
        if (!have || cal.accepted_correct > best.cal.accepted_correct) {
          best = Selection{ci, kind, cal};
          have = true;
        }
      }
    }
    return best;
  };
  // --config-grid with grief: each fold picks its voting configuration with BRIEF votes on its
  // training locations (cheap, nothing evolved), then evolves and votes GRIEF in it.
  std::vector<std::vector<VoteResult>> grid_brief;
  std::vector<std::string> grid_names;
  std::vector<GridConfig> grid_configs;
  if (a.descriptor == "grief" && a.config_grid) grid_brief = grid_votes(ds, a, &grid_names, &grid_configs);
  std::vector<std::vector<VoteResult>> shared_votes;  // brief only: the same votes for every fold
  std::vector<std::string> shared_names;
  std::vector<GridConfig> shared_configs;
  r.per_location.assign(ds.locations.size(), Tally{});
  Tally no_threshold;
  std::ostringstream folds, dump;
  folds << "[";
  for (int held = 0; held < static_cast<int>(ds.locations.size()); ++held) {
    std::vector<std::vector<VoteResult>> fold_votes;
    std::vector<std::string> fold_names;
    std::ostringstream fold_note;
    std::vector<int> train_cmps, test_cmps;  // training side: the other locations' comparisons
    for (int k = 0; k < n_cmp; ++k) (ds.comparisons[k].location == held ? test_cmps : train_cmps).push_back(k);
    if (a.descriptor == "grief") {
      // The fold's voting configuration: as given, or chosen on the training side (grid).
      Dataset fold_ds_storage;
      const Dataset* fold_ds = &ds;
      std::vector<std::vector<cv::KeyPoint>> fold_kps_storage;
      const std::vector<std::vector<cv::KeyPoint>>* fold_kps = &kps;
      Args fold_args = a;
      VotingOptions fold_vo = vo;
      std::string fold_name = "as given";
      if (a.config_grid) {
        const Selection pick = select_on_training(grid_brief, grid_names, train_cmps, nullptr, nullptr);
        const GridConfig& g = grid_configs[pick.cand];
        fold_ds_storage = with_clahe(ds, g.clahe);
        fold_ds = &fold_ds_storage;
        auto fold_det = features::make_detector(a.detector);
        fold_kps_storage.resize(ds.images.size());
        for (std::size_t i = 0; i < ds.images.size(); ++i) fold_det->detect(fold_ds->images[i].gray, fold_kps_storage[i], g.features);
        fold_kps = &fold_kps_storage;
        fold_args.ratio = g.ratio;
        fold_args.features = g.features;
        fold_vo.ratio = g.ratio;
        fold_vo.vertical_bin_width_px = g.vertical_px;
        fold_vo.weight_exponent = g.exponent;
        fold_name = grid_names[pick.cand] + " (chosen with BRIEF on the training locations)";
        std::cerr << "  " << ds.locations[held] << ": " << fold_name << "\n";
      }
      TrainReport rep;
      const auto set = evolve_without_location(*fold_ds, held, *fold_kps, fold_args, rep);
      fold_note << ", \"fitness\": [" << rep.start_fitness << ", " << rep.final_fitness << "]";
      auto ext = features::make_pair_extractor(set, "grief");
      const auto grief_fs = describe(*fold_ds, *fold_kps, *ext, &ext_ms);
      std::vector<const std::vector<FeatureSet>*> channels = {&grief_fs};
      if (a.with_brief) channels.push_back(&brief_fs);
      fold_votes.assign(1, std::vector<VoteResult>(static_cast<std::size_t>(n_cmp)));
      fold_names.assign(1, fold_name);
      parallel_for(n_cmp, a.threads, [&](int k) {
        fold_votes[0][k] = vote_comparison(*fold_ds, fold_ds->comparisons[k], channels, fold_vo);
      });
    } else {
      if (shared_votes.empty()) {
        if (a.config_grid) {
          shared_votes = grid_votes(ds, a, &shared_names, &shared_configs);
        } else {
          std::vector<const std::vector<FeatureSet>*> channels = {&brief_fs};
          shared_votes.emplace_back(static_cast<std::size_t>(n_cmp));
          parallel_for(n_cmp, a.threads,
                       [&](int k) { shared_votes[0][k] = vote_comparison(ds, ds.comparisons[k], channels, vo); });
          shared_names.push_back("as given");
        }
      }
    }
    // Candidates: one vote set per voting configuration (several only with --config-grid).
    const std::vector<std::vector<VoteResult>>& cands = a.descriptor == "grief" ? fold_votes : shared_votes;
    const std::vector<std::string>& cand_names = a.descriptor == "grief" ? fold_names : shared_names;
    std::ostringstream per_kind;
    const Selection sel = select_on_training(cands, cand_names, train_cmps, nullptr,
                                             &per_kind);
    const std::size_t best_cand = sel.cand;
    const Confidence best_kind = sel.kind;
    const Calibration best_cal = sel.cal;
    const std::vector<VoteResult>& votes = cands[best_cand];
    auto is_correct = [&](int k) { return correct_in(votes, k); };
    Tally t, raw;
    for (int k : test_cmps) {
      const bool ok = votes[k].ok;
      const bool correct = is_correct(k);
      if (!a.dump.empty()) {
        const Comparison& c = ds.comparisons[k];
        dump << ds.images[c.query].path << ' ' << ds.images[c.train].path << " truth " << c.truth_dx_px
             << " estimate " << (ok ? std::to_string(votes[k].estimate_px) : std::string("none")) << ' '
             << confidence_name(best_kind) << ' ' << score_of(votes, k, best_kind) << " threshold "
             << best_cal.threshold << ' ' << (score_of(votes, k, best_kind) > best_cal.threshold ? "accepted" : "failure")
             << ' ' << (correct ? "correct" : "wrong") << '\n';
      }
      raw.add(!ok ? Outcome::kFailure : correct ? Outcome::kCorrect : Outcome::kIncorrect);
      const bool accepted = score_of(votes, k, best_kind) > best_cal.threshold;
      t.add(!accepted ? Outcome::kFailure : correct ? Outcome::kCorrect : Outcome::kIncorrect);
    }
    r.total.correct += t.correct;
    r.total.incorrect += t.incorrect;
    r.total.failure += t.failure;
    r.per_location[held] = t;
    no_threshold.correct += raw.correct;
    no_threshold.incorrect += raw.incorrect;
    no_threshold.failure += raw.failure;
    r.note += ds.locations[held] + ": " + (cands.size() > 1 ? cand_names[best_cand] + ", " : std::string()) +
              confidence_name(best_kind) + " > " + std::to_string(best_cal.threshold) + "; ";
    folds << (held ? ", " : "") << "{\"held_out\": \"" << ds.locations[held] << "\", \"config\": \""
          << cand_names[best_cand] << "\", \"confidence\": \""
          << confidence_name(best_kind) << "\", \"threshold\": " << best_cal.threshold
          << ", \"train_comparisons\": " << best_cal.n << ", \"train_correct\": " << best_cal.accepted_correct
          << ", \"train_incorrect\": " << best_cal.accepted_incorrect << ", \"held_out_no_threshold\": "
          << tally_json(raw) << ", \"held_out\": " << tally_json(t) << fold_note.str() << ", \"candidates\": ["
          << per_kind.str() << "]}";
    std::cerr << "  " << ds.locations[held] << ": " << cand_names[best_cand] << ", " << confidence_name(best_kind) << " > " << best_cal.threshold
              << " (train " << best_cal.accepted_correct << " correct, " << best_cal.accepted_incorrect << " incorrect of "
              << best_cal.n << "); held out " << t.pct(t.correct) << " / " << t.pct(t.incorrect) << " / "
              << t.pct(t.failure) << " %, without threshold " << raw.pct(raw.correct) << " % correct\n";
  }
  folds << "]";
  std::ostringstream extra;
  extra << "\"vote\": {\"ratio\": " << vo.ratio << ", \"weight_exponent\": " << vo.weight_exponent
        << ", \"bin_width_px\": " << vo.bin_width_px << ", \"vertical_bin_width_px\": " << vo.vertical_bin_width_px
        << ", \"separation_px\": " << vo.separation_px << ", \"clahe\": " << a.clahe << ", \"clahe_tiles\": "
        << a.clahe_tiles << ", \"confidence\": \"" << a.confidence << "\", \"max_train_incorrect_pct\": "
        << a.max_train_incorrect_pct << ", \"generations\": " << (a.descriptor == "grief" ? a.generations : 0)
        << ", \"with_brief\": " << (a.with_brief ? "true" : "false") << ", \"two_way_px\": " << a.two_way_px << ", \"config_grid\": "
        << (a.config_grid ? "true" : "false")
        << "}, \"no_threshold\": " << tally_json(no_threshold)
        << ", \"folds\": " << folds.str();
  r.extra_json = extra.str();
  r.ms_per_image = (det_ms + ext_ms) / std::max<std::size_t>(1, ds.images.size());
  if (!a.dump.empty()) exabot::write_file_atomically(a.dump, dump.str());
  return r;
}

// --method vote without --cross-validate: every comparison voted, no confidence threshold (a
// comparison fails only when there is no mode). In-sample by construction of nothing learnt.
RunResult run_vote_plain(const Dataset& ds, const Args& a) {
  RunResult r;
  r.detector = a.detector;
  r.descriptor = a.descriptor;
  r.method = "vote";
  r.features = a.features;
  const VotingOptions vo = voting_options(a);
  features::ExtractorConfig ec;
  ec.grief_pairs_file = a.grief_pairs;
  auto det = features::make_detector(a.detector);
  auto ext = features::make_extractor(a.descriptor, ec);
  const auto fs = extract_all(ds, *det, *ext, a.features, &r.ms_per_image, a.detector + "+" + a.descriptor);
  const int n_cmp = static_cast<int>(ds.comparisons.size());
  std::vector<VoteResult> votes(static_cast<std::size_t>(n_cmp));
  const std::vector<const std::vector<FeatureSet>*> channels = {&fs};
  parallel_for(n_cmp, a.threads, [&](int k) { votes[k] = vote_comparison(ds, ds.comparisons[k], channels, vo); });
  // --two-way: each comparison is also voted the other way round (train as query); it counts
  // only when that estimate is the opposite shift within two_way_px, else it is a failure.
  std::vector<char> consistent(static_cast<std::size_t>(n_cmp), 1);
  if (a.two_way_px >= 0.0f) {
    parallel_for(n_cmp, a.threads, [&](int k) {
      const Comparison& c = ds.comparisons[k];
      const VoteResult back = vote_comparison(ds, Comparison{c.train, c.query, c.location, -c.truth_dx_px}, channels, vo);
      consistent[k] = two_way_consistent(votes[k], back, a.two_way_px);
    });
  }
  r.per_location.assign(ds.locations.size(), Tally{});
  for (int k = 0; k < n_cmp; ++k) {
    const Comparison& c = ds.comparisons[k];
    const Outcome o = !votes[k].ok || !consistent[k] ? Outcome::kFailure
                      : std::fabs(votes[k].estimate_px - c.truth_dx_px) <= a.tolerance_px ? Outcome::kCorrect
                                                                                           : Outcome::kIncorrect;
    r.total.add(o);
    r.per_location[c.location].add(o);
  }
  r.extra_json = "\"vote\": {\"two_way_px\": " + std::to_string(a.two_way_px) + "}";
  return r;
}

std::string result_json(const Dataset& ds, const RunResult& r, const Args& a) {
  std::ostringstream o;
  o << "{\"dataset\": \"" << ds.name << "\", \"detector\": \"" << r.detector << "\", \"descriptor\": \"" << r.descriptor
    << "\", \"method\": \"" << r.method << "\", \"features\": " << r.features << ", \"tolerance_px\": " << a.tolerance_px
    << ", \"comparisons\": " << r.total.total() << ", \"total\": " << tally_json(r.total) << ", \"per_location\": [";
  for (std::size_t l = 0; l < r.per_location.size(); ++l) {
    const std::string t = tally_json(r.per_location[l]);
    o << (l ? ", " : "") << "{\"location\": \"" << ds.locations[l] << "\", " << t.substr(1);
  }
  o << "], \"ms_per_image\": " << fmt(r.ms_per_image) << ", \"ratio\": " << a.ratio << ", \"e\": " << a.e;
  if (!r.note.empty()) o << ", \"note\": \"" << r.note << "\"";
  if (!r.extra_json.empty()) o << ", " << r.extra_json;
  if (!r.by_features.empty()) {
    o << ", \"by_features\": [";
    for (std::size_t i = 0; i < r.by_features.size(); ++i) {
      o << (i ? ", " : "") << "{\"features\": " << r.by_features[i].first << ", \"correct\": " << fmt(r.by_features[i].second)
        << "}";
    }
    o << "]";
  }
  o << "}";
  return o.str();
}

void print_table(const Dataset& ds, const std::vector<RunResult>& results, const Args& a) {
  std::cout << "Dataset " << ds.name << ", " << results.front().total.total() << " comparisons, method " << a.method
            << ", " << a.features << " features, tolerance " << a.tolerance_px << " px, ratio " << a.ratio
            << ", e " << a.e << "\n";
  if (!results.front().note.empty()) std::cout << "Calibrated per fold: " << results.front().note << "\n";
  if (a.method == "vote") {
    std::cout << "Vote: ratio " << a.ratio << ", weight exponent " << a.weight_exponent << ", vertical bin "
              << a.vertical_bin_px << " px, CLAHE " << a.clahe << "/" << a.clahe_tiles << ", confidence "
              << a.confidence << ", training incorrect <= " << a.max_train_incorrect_pct << " %"
              << (a.two_way_px >= 0.0f ? ", two-way within " + std::to_string(a.two_way_px) + " px" : std::string()) << "\n";
  }
  std::cout << "\n";
  std::cout << "| Detector | Descriptor | Correct % | Incorrect % | Failure % | Thesis (C/I/F %) | ms/image |\n";
  std::cout << "|---|---|---|---|---|---|---|\n";
  const auto& thesis = a.method == "epipolar" ? kThesisEpipolar : kThesisHistogram;
  for (const auto& r : results) {
    const auto it = thesis.find(r.detector + "+" + r.descriptor);
    const std::string th = ds.name == "stromovka" && it != thesis.end()
                               ? fmt(it->second.correct) + " / " + fmt(it->second.incorrect) + " / " + fmt(it->second.failure)
                               : "-";
    std::cout << "| " << r.detector << " | " << r.descriptor << " | " << fmt(r.total.pct(r.total.correct)) << " | "
              << fmt(r.total.pct(r.total.incorrect)) << " | " << fmt(r.total.pct(r.total.failure)) << " | " << th << " | "
              << fmt(r.ms_per_image) << " |\n";
  }
  if (results.size() == 1 && ds.locations.size() > 1) {
    std::cout << "\n| Location | Correct % | Incorrect % | Failure % |\n|---|---|---|---|\n";
    for (std::size_t l = 0; l < ds.locations.size(); ++l) {
      const Tally& t = results[0].per_location[l];
      std::cout << "| " << ds.locations[l] << " | " << fmt(t.pct(t.correct)) << " | " << fmt(t.pct(t.incorrect)) << " | "
                << fmt(t.pct(t.failure)) << " |\n";
    }
  }
  if (results.size() == 1 && !results[0].by_features.empty()) {
    std::cout << "\n| Features | Correct % |\n|---|---|\n";
    for (const auto& [n, p] : results[0].by_features) std::cout << "| " << n << " | " << fmt(p) << " |\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  try {
    const Dataset ds = with_clahe(a.dataset.empty() ? load_pairs_dataset(a.pairs_dataset) : load_grid_dataset(a.dataset),
                                  a.clahe, a.clahe_tiles);
    std::vector<RunResult> results;
    if (a.cross_validate && a.method == "vote") {
      results.push_back(run_vote_cross_validation(ds, a));
    } else if (a.method == "vote") {
      results.push_back(run_vote_plain(ds, a));
    } else if (a.cross_validate) {
      results.push_back(run_cross_validation(ds, a));
    } else if (a.all) {
      const std::vector<std::pair<std::string, std::string>> pairs = {
          {"star", "brief"}, {"sift", "sift"}, {"usurf", "usurf"}, {"star", "usurf"}, {"brisk", "brisk"},
          {"orb", "orb"},    {"fast", "brief"}, {"star", "brief64"}, {"star", "grief"}};
      for (const auto& [d, e] : pairs) results.push_back(run_one(ds, a, d, e, false));
    } else {
      results.push_back(run_one(ds, a, a.detector, a.descriptor, a.sweep));
    }
    print_table(ds, results, a);
    if (!a.json.empty()) {
      std::string text;
      if (results.size() == 1) {
        text = result_json(ds, results[0], a) + "\n";
      } else {
        text = "{\"results\": [\n";
        for (std::size_t i = 0; i < results.size(); ++i) text += (i ? ",\n" : "") + result_json(ds, results[i], a);
        text += "\n]}\n";
      }
      exabot::write_file_atomically(a.json, text);
      std::cerr << "wrote " << a.json << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "exabot_feature_eval: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
