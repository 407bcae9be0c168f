// exabot_replay_eval: teaches a one-segment landmark map (thesis Algorithm 4) from the frames of
// a teach run at a fixed nominal distance per frame, replays the frames of a repeat run at the
// same distances through the navigator's core (Algorithm 5, histogram voting 5.3.5) and scores
// each frame's mode against the repeat run's displacements.txt.
//
// Sign: the navigator's mode is p_x - u_x (map prediction minus current position). The data
// README defines dx by "a point at column x in the teach frame appears at x + dx in the repeat
// frame", so p_x ~ x and u_x ~ x + dx: estimated dx = -mode.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "exabot/maps/map_storage.hpp"
#include "exabot/teach_replay/debug_view.hpp"
#include "exabot/teach_replay/replayer.hpp"
#include "exabot/teach_replay/teacher.hpp"
#include "replay_common.hpp"

namespace fs = std::filesystem;
using namespace exabot;

namespace {

constexpr const char* kHelp = R"(usage: exabot_replay_eval --teach DIR --repeat DIR [options]

Teaches a one-segment landmark map from the teach frames (thesis Algorithm 4), replays the
repeat frames at the same distances (Algorithm 5) and scores each frame's mode against
DIR/displacements.txt of the repeat run (estimated dx = -mode; see the tool's README).

options:
  --teach DIR               teach-run frames (*.jpg/*.png, sorted by name)       (required)
  --repeat DIR              repeat-run frames and displacements.txt              (required)
  --json FILE               write the results as JSON (atomically)
  --distance-per-frame M    nominal odometric distance between frames, m (default 0.2)
  --max-features N          strongest keypoints per frame (default 1000, thesis Ch. 6)
  --detector NAME           exabot_features detector (default star)
  --extractor NAME          exabot_features 32-byte binary extractor (default brief)
  --tolerance-px PX         correctness threshold, px (default 35, GRIEF benchmark)
  --ratio R                 ratio test of teach and replay (default 0.8, thesis)
  --replay-ratio R          ratio test of replay only (default: --ratio)
  --min-landmark-count K    replay ignores landmarks seen in fewer frames (default 1, thesis)
  --max-vertical-px PX      replay rejects pairs further apart vertically (default off)
  --mutual-check            replay keeps only mutual nearest pairs (default off, thesis)
  --visibility-margin M     replay uses landmarks seen within M of d (default 0, thesis)
  --stromovka DIR           instead of --teach/--repeat: the 660 ordered month pairs of
                            DIR/images and DIR/ground_truth (one-frame map per image), to
                            choose parameters on data that is not scored here
  --vertical-bin-px PX      2-D (dx, dy) voting with this vertical cell size (default 0 =
                            off, thesis 1-D); --vertical-bins N cells (default 15)
  --peak-by-window          choose the histogram peak by its +-window votes (default off)
  --no-tracking             teach a keyframe map: every feature of every teach frame its own
                            landmark (TeachConfig::track_landmarks false; default: thesis
                            tracking). Frames are replayed at their teach distances, so no
                            visibility margin is needed here
  --chance-votes            choose the peak by votes minus the votes expected from wrong
                            matches (teach_replay ChanceVotes; default off)
  --vote-weight W           none (default, thesis) | ratio (w = 1 - best/second Hamming
                            distance, a soft ratio test) | distance (w = 1 - best/S)
  --weight-scale-bits S     distance weighting: S bits give weight 0 (default 128)
  --weight-exponent G       w^G (default 1)
  --lower-rows-from PX      votes of features at row y >= PX are multiplied by
  --lower-rows-weight W     W in [0, 1] (default off / 1)
  --extractor2 NAME         a second extractor (e.g. grief with brief): its own map and
                            matching, all votes in one histogram (default none)
  --grief-pairs FILE        pair set for the grief extractor (default: the shipped set)
  --clahe CLIP              CLAHE with this clip limit before detection (default 0 = off);
                            --clahe-tiles N grid (default 8)
  --describe-blur SIGMA     Gaussian blur of the image the descriptor sees (default 0 = off)
  --star-threshold T, --star-max-size PX, --star-line-projected T, --star-line-binarized T
                            STAR detector settings (default: exabot_features defaults)
  --save-map DIR            save the taught map there and replay the reloaded copy
  --debug-dir DIR           write the Fig. 5.2 overlay of every repeat frame as PNG
  --help                    this text
Results go to stdout (a summary line) and --json; progress to stderr.
)";

struct Options {
  fs::path teach, repeat, json, save_map, debug_dir;
  double distance_per_frame_m = 0.2;
  int max_features = 1000;
  std::string detector = "star", extractor = "brief";
  double tolerance_px = 35.0;
  float ratio = 0.8F;
  float replay_ratio = -1.0F;  // < 0: same as ratio
  unsigned min_landmark_count = 1;
  float max_vertical_px = -1.0F;
  bool mutual_check = false;
  bool peak_by_window = false;
  bool chance_votes = false;
  bool no_tracking = false;
  float vertical_bin_px = 0.0F;
  int vertical_bins = 15;
  double visibility_margin_m = 0.0;
  std::string vote_weight = "none";
  float weight_scale_bits = 128.0F;
  float weight_exponent = 1.0F;
  float lower_rows_from_px = -1.0F;
  float lower_rows_weight = 1.0F;
  std::string extractor2;
  replay_eval::ExtractOptions extract;
  fs::path stromovka;
};

double parse_number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) {
    throw replay_eval::UsageError(flag + ": '" + text + "' is not a number");
  }
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kHelp;
      std::exit(0);
    }
    if (a == "--peak-by-window") {
      o.peak_by_window = true;
      continue;
    }
    if (a == "--no-tracking") {
      o.no_tracking = true;
      continue;
    }
    if (a == "--chance-votes") {
      o.chance_votes = true;
      continue;
    }
    if (a == "--mutual-check") {
      o.mutual_check = true;
      continue;
    }
    if (i + 1 >= argc) throw replay_eval::UsageError(a + ": missing value (see --help)");
    const std::string v = argv[++i];
    if (a == "--teach") o.teach = v;
    else if (a == "--repeat") o.repeat = v;
    else if (a == "--json") o.json = v;
    else if (a == "--save-map") o.save_map = v;
    else if (a == "--debug-dir") o.debug_dir = v;
    else if (a == "--detector") o.detector = v;
    else if (a == "--extractor") o.extractor = v;
    else if (a == "--distance-per-frame") o.distance_per_frame_m = parse_number(a, v);
    else if (a == "--max-features") o.max_features = static_cast<int>(parse_number(a, v));
    else if (a == "--tolerance-px") o.tolerance_px = parse_number(a, v);
    else if (a == "--ratio") o.ratio = static_cast<float>(parse_number(a, v));
    else if (a == "--replay-ratio") o.replay_ratio = static_cast<float>(parse_number(a, v));
    else if (a == "--min-landmark-count") o.min_landmark_count = static_cast<unsigned>(parse_number(a, v));
    else if (a == "--visibility-margin") o.visibility_margin_m = parse_number(a, v);
    else if (a == "--vertical-bin-px") o.vertical_bin_px = static_cast<float>(parse_number(a, v));
    else if (a == "--vertical-bins") o.vertical_bins = static_cast<int>(parse_number(a, v));
    else if (a == "--stromovka") o.stromovka = v;
    else if (a == "--max-vertical-px") o.max_vertical_px = static_cast<float>(parse_number(a, v));
    else if (a == "--vote-weight") o.vote_weight = v;
    else if (a == "--weight-scale-bits") o.weight_scale_bits = static_cast<float>(parse_number(a, v));
    else if (a == "--weight-exponent") o.weight_exponent = static_cast<float>(parse_number(a, v));
    else if (a == "--lower-rows-from") o.lower_rows_from_px = static_cast<float>(parse_number(a, v));
    else if (a == "--lower-rows-weight") o.lower_rows_weight = static_cast<float>(parse_number(a, v));
    else if (a == "--extractor2") o.extractor2 = v;
    else if (a == "--grief-pairs") o.extract.grief_pairs_file = v;
    else if (a == "--clahe") o.extract.clahe_clip = parse_number(a, v);
    else if (a == "--clahe-tiles") o.extract.clahe_tiles = static_cast<int>(parse_number(a, v));
    else if (a == "--describe-blur") o.extract.describe_blur_sigma = parse_number(a, v);
    else if (a == "--star-threshold") o.extract.star_response_threshold = parse_number(a, v);
    else if (a == "--star-max-size") o.extract.star_max_size_px = static_cast<int>(parse_number(a, v));
    else if (a == "--star-line-projected") o.extract.star_line_threshold_projected = parse_number(a, v);
    else if (a == "--star-line-binarized") o.extract.star_line_threshold_binarized = parse_number(a, v);
    else throw replay_eval::UsageError("unknown option '" + a + "' (see --help)");
  }
  if (teach_replay::VoteWeight w; !teach_replay::parse_vote_weight(o.vote_weight, &w)) {
    throw replay_eval::UsageError("--vote-weight must be none, ratio or distance");
  }
  if (!o.stromovka.empty()) return o;
  if (o.teach.empty()) throw replay_eval::UsageError("--teach DIR is required (see --help)");
  if (o.repeat.empty()) throw replay_eval::UsageError("--repeat DIR is required (see --help)");
  if (!(o.distance_per_frame_m > 0.0)) throw replay_eval::UsageError("--distance-per-frame must be > 0");
  if (!(o.tolerance_px > 0.0)) throw replay_eval::UsageError("--tolerance-px must be > 0");
  return o;
}

cv::Mat read_image(const fs::path& p) {
  cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
  if (img.empty()) throw replay_eval::UsageError("cannot read image '" + p.string() + "'");
  return img;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

teach_replay::ReplayConfig replay_config_of(const Options& o) {
  teach_replay::ReplayConfig c;
  c.ratio = o.replay_ratio < 0.0F ? o.ratio : o.replay_ratio;
  c.min_landmark_count = o.min_landmark_count;
  c.max_vertical_difference_px = o.max_vertical_px;
  c.mutual_check = o.mutual_check;
  c.visibility_margin_m = o.visibility_margin_m;
  c.vertical_bin_width_px = o.vertical_bin_px;
  c.vertical_bins = o.vertical_bins;
  c.peak_by_window = o.peak_by_window;
  c.subtract_chance_votes = o.chance_votes;
  teach_replay::parse_vote_weight(o.vote_weight, &c.vote_weight);  // checked in parse()
  c.weight_distance_scale_bits = o.weight_scale_bits;
  c.weight_exponent = o.weight_exponent;
  c.lower_rows_from_px = o.lower_rows_from_px;
  c.lower_rows_weight = o.lower_rows_weight;
  try {
    c.validate();
  } catch (const teach_replay::ConfigError& e) {
    throw replay_eval::UsageError(e.what());
  }
  return c;
}

// One feature channel per extractor (--extractor, and --extractor2 when given).
std::vector<std::unique_ptr<replay_eval::FeatureExtractor>> make_extractors(const Options& o) {
  std::vector<std::unique_ptr<replay_eval::FeatureExtractor>> out;
  out.push_back(std::make_unique<replay_eval::FeatureExtractor>(o.detector, o.extractor, o.max_features, o.extract));
  if (!o.extractor2.empty()) {
    out.push_back(std::make_unique<replay_eval::FeatureExtractor>(o.detector, o.extractor2, o.max_features, o.extract));
  }
  return out;
}

std::string channels_name(const std::vector<std::unique_ptr<replay_eval::FeatureExtractor>>& extractors) {
  std::string name;
  for (const auto& e : extractors) {
    if (!name.empty()) name += '+';
    name += e->name();
  }
  return name;
}

// Thesis Ch. 6 protocol with the replay core: for each location and ordered month pair (i, j)
// a one-frame segment taught from month i is replayed on month j at d = 0; the truth is
// location_L.txt entry (i, j) (a point at x in month i is at x + M[i][j] in month j).
int run_stromovka(const Options& o) {
  auto extractors = make_extractors(o);
  const std::size_t channels = extractors.size();
  const teach_replay::ReplayConfig replay_config = replay_config_of(o);
  teach_replay::DisplacementHistogram combined(replay_config);
  teach_replay::TeachConfig teach_config;
  teach_config.ratio = o.ratio;
  teach_config.track_landmarks = !o.no_tracking;
  int within = 0, failures = 0, total = 0;
  std::vector<double> abs_errors;
  std::string per_location;
  double inlier_share_sum = 0.0;
  for (int location = 1; location <= 5; ++location) {
    const fs::path truth_file = o.stromovka / "ground_truth" / ("location_" + std::to_string(location) + ".txt");
    std::ifstream in(truth_file);
    if (!in) throw replay_eval::UsageError("cannot open '" + truth_file.string() + "'");
    double truth[12][12];
    for (auto& row : truth) {
      for (double& v : row) {
        if (!(in >> v)) throw replay_eval::UsageError(truth_file.string() + ": expected a 12x12 matrix");
      }
    }
    std::vector<std::vector<replay_eval::Features>> months(channels);  // [channel][month]
    for (int m = 1; m <= 12; ++m) {
      char name[32];
      std::snprintf(name, sizeof name, "%02d%02d.png", m, location);
      const cv::Mat image = read_image(o.stromovka / "images" / name);
      for (std::size_t c = 0; c < channels; ++c) months[c].push_back(extractors[c]->extract(image));
    }
    int location_within = 0;
    for (int i = 0; i < 12; ++i) {
      std::vector<teach_replay::SegmentReplayer> replayers;
      for (std::size_t c = 0; c < channels; ++c) {
        const auto& taught = months[c][static_cast<std::size_t>(i)];
        teach_replay::SegmentTeacher teacher(teach_config);
        teacher.start(0.0);
        teacher.process(taught.keypoints, taught.descriptors, 0.0);
        replayers.emplace_back(replay_config);
        replayers.back().set_segment(teacher.finish(0.0));
      }
      for (int j = 0; j < 12; ++j) {
        if (i == j) continue;
        std::vector<const replay_eval::Features*> frame;
        for (std::size_t c = 0; c < channels; ++c) {
          const auto& f = months[c][static_cast<std::size_t>(j)];
          replayers[c].process(f.keypoints, f.descriptors, 0.0);
          frame.push_back(&f);
        }
        const teach_replay::ModeEstimate mode = replay_eval::combined_mode(replayers, frame, combined);
        // Diagnostic: share of the (weighted) votes within 30 px of the truth.
        double agreeing = 0.0, all = 0.0;
        for (const auto& rep : replayers) {
          for (const auto& corr : rep.correspondences()) {
            all += corr.weight;
            if (std::abs(-corr.difference_px - truth[i][j]) < 30.0) agreeing += corr.weight;
          }
        }
        inlier_share_sum += all > 0.0 ? agreeing / all : 0.0;
        ++total;
        if (!mode.valid) {
          ++failures;
          continue;
        }
        const double error = std::abs(-mode.mode_px - truth[i][j]);
        abs_errors.push_back(error);
        if (error <= o.tolerance_px) {
          ++within;
          ++location_within;
        }
      }
    }
    per_location += ' ';
    per_location += std::to_string(location_within);
    std::cerr << "location " << location << " done\n";
  }
  std::sort(abs_errors.begin(), abs_errors.end());
  const double median = abs_errors.empty() ? NAN : abs_errors[abs_errors.size() / 2];
  std::printf("stromovka comparisons %d  within_%.0fpx %.3f  failures %d  (%s)  median_abs_error_px %.1f  per_location%s /132  "
              "inlier_share %.4f\n",
              total, o.tolerance_px, static_cast<double>(within) / total, failures, channels_name(extractors).c_str(),
              median, per_location.c_str(), inlier_share_sum / total);
  return 0;
}

int run(const Options& o) {
  if (!o.stromovka.empty()) return run_stromovka(o);
  const auto teach_frames = replay_eval::list_frames(o.teach);
  const auto repeat_frames = replay_eval::list_frames(o.repeat);
  const auto truth = replay_eval::read_displacements(o.repeat / "displacements.txt");
  const std::size_t frames = std::min(teach_frames.size(), repeat_frames.size());
  if (truth.size() < repeat_frames.size()) {
    throw replay_eval::UsageError((o.repeat / "displacements.txt").string() + ": " + std::to_string(truth.size()) +
                                  " lines for " + std::to_string(repeat_frames.size()) + " frames");
  }
  auto extractors = make_extractors(o);
  const std::size_t channels = extractors.size();
  if (channels > 1 && (!o.save_map.empty() || !o.debug_dir.empty())) {
    throw replay_eval::UsageError("--save-map and --debug-dir need a single extractor (no --extractor2)");
  }

  teach_replay::TeachConfig teach_config;
  teach_config.ratio = o.ratio;
  teach_config.track_landmarks = !o.no_tracking;
  teach_config.validate();
  const teach_replay::ReplayConfig replay_config = replay_config_of(o);

  // Teach: frame i at d_i = i * distance_per_frame (one segment per channel).
  std::vector<teach_replay::SegmentTeacher> teachers;
  for (std::size_t c = 0; c < channels; ++c) {
    teachers.emplace_back(teach_config);
    teachers.back().start(0.0);
  }
  double teach_ms = 0.0;
  for (std::size_t i = 0; i < frames; ++i) {
    const cv::Mat image = read_image(teach_frames[i]);
    for (std::size_t c = 0; c < channels; ++c) {
      const replay_eval::Features f = extractors[c]->extract(image);
      const auto t0 = teach_replay::Clock::now();
      const auto r = teachers[c].process(f.keypoints, f.descriptors, static_cast<double>(i) * o.distance_per_frame_m);
      teach_ms += std::chrono::duration<double, std::milli>(teach_replay::Clock::now() - t0).count();
      if ((i + 1) % 20 == 0 || i + 1 == frames) {
        std::cerr << "teach " << i + 1 << "/" << frames << " (" << extractors[c]->name() << "): " << f.keypoints.size()
                  << " features, " << r.tracked << " tracked, " << r.map_landmarks << " finished\n";
      }
    }
  }
  std::vector<maps::LandmarkSegment> segments;
  std::size_t segment_landmarks = 0;
  for (auto& t : teachers) {
    segments.push_back(t.finish(static_cast<double>(frames - 1) * o.distance_per_frame_m));
    segment_landmarks += segments.back().landmarks.size();
    std::cerr << "segment: s = " << segments.back().length_m << " m, " << segments.back().landmarks.size()
              << " landmarks\n";
  }
  if (!o.save_map.empty()) {
    maps::TopologicalMap map(extractors.front()->name());
    map.append_edge(segments.front());
    maps::save_map(map, o.save_map);
    segments.front() = std::get<maps::LandmarkSegment>(maps::load_map(o.save_map).edges().front().kind);
    std::cerr << "map saved to and reloaded from " << o.save_map << "\n";
  }
  if (!o.debug_dir.empty()) fs::create_directories(o.debug_dir);

  std::vector<teach_replay::SegmentReplayer> replayers;
  for (std::size_t c = 0; c < channels; ++c) {
    replayers.emplace_back(replay_config);
    replayers.back().set_segment(segments[c]);
  }
  teach_replay::DisplacementHistogram combined(replay_config);
  std::ostringstream per_frame;
  int within = 0;
  int failures = 0;
  std::vector<double> abs_errors;
  std::vector<double> replay_ms;
  for (std::size_t i = 0; i < frames; ++i) {
    const cv::Mat image = read_image(repeat_frames[i]);
    const double d = static_cast<double>(i) * o.distance_per_frame_m;
    std::vector<replay_eval::Features> features;
    std::vector<const replay_eval::Features*> frame;
    features.reserve(channels);
    teach_replay::ReplayResult r;  // channel 0's result; counts summed over channels
    double elapsed_ms = 0.0;
    int active = 0, matched = 0;
    std::size_t feature_count = 0;
    for (std::size_t c = 0; c < channels; ++c) {
      features.push_back(extractors[c]->extract(image));
      frame.push_back(&features.back());
      const teach_replay::ReplayResult rc = replayers[c].process(features[c].keypoints, features[c].descriptors, d);
      if (c == 0) r = rc;
      elapsed_ms += rc.elapsed_ms;
      active += rc.active_landmarks;
      matched += rc.matched_landmarks;
      feature_count += features[c].keypoints.size();
    }
    const teach_replay::ModeEstimate mode = replay_eval::combined_mode(replayers, frame, combined);
    const char* status = channels == 1 ? teach_replay::to_string(r.status) : (mode.valid ? "ok" : "no_mode");
    replay_ms.push_back(elapsed_ms);
    const double truth_dx = truth[i].x;
    const bool ok = mode.valid;
    const double estimate = ok ? -static_cast<double>(mode.mode_px) : NAN;
    const double error = ok ? estimate - truth_dx : NAN;
    // Diagnostic: how many votes agree with the truth (a mode is possible only if enough do).
    int truth_votes = 0;
    for (const auto& rep : replayers) {
      for (const auto& c : rep.correspondences()) {
        if (std::abs(-c.difference_px - truth_dx) < 30.0) ++truth_votes;
      }
    }
    if (ok) {
      abs_errors.push_back(std::abs(error));
      if (std::abs(error) <= o.tolerance_px) ++within;
    } else {
      ++failures;
    }
    per_frame << (i == 0 ? "\n    " : ",\n    ") << "{\"frame\": \"" << repeat_frames[i].filename().string()
              << "\", \"distance_m\": " << json_number(d) << ", \"truth_dx_px\": " << json_number(truth_dx)
              << ", \"estimated_dx_px\": " << json_number(estimate) << ", \"error_px\": " << json_number(error)
              << ", \"status\": \"" << status << "\", \"features\": " << feature_count
              << ", \"active_landmarks\": " << active << ", \"matched\": " << matched
              << ", \"peak_votes\": " << mode.peak_votes << ", \"truth_window_votes\": " << truth_votes
              << ", \"confidence\": " << json_number(mode.confidence)
              << ", \"window_weight\": " << json_number(mode.window_weight)
              << ", \"total_weight\": " << json_number(mode.total_weight)
              << ", \"replay_ms\": " << json_number(elapsed_ms) << "}";
    if (!o.debug_dir.empty()) {
      cv::imwrite((o.debug_dir / (repeat_frames[i].stem().string() + ".png")).string(),
                  teach_replay::draw_debug(image, features[0].keypoints, replayers[0], r));
    }
  }
  std::sort(abs_errors.begin(), abs_errors.end());
  const double median = abs_errors.empty() ? NAN
                        : abs_errors.size() % 2 == 1
                            ? abs_errors[abs_errors.size() / 2]
                            : 0.5 * (abs_errors[abs_errors.size() / 2 - 1] + abs_errors[abs_errors.size() / 2]);
  std::sort(replay_ms.begin(), replay_ms.end());
  const double within_fraction = static_cast<double>(within) / static_cast<double>(frames);
  const std::string name = channels_name(extractors);

  std::ostringstream json;
  json << "{\n  \"tool\": \"exabot_replay_eval\",\n  \"features\": \"" << name
       << "\",\n  \"teach\": \"" << o.teach.string() << "\",\n  \"repeat\": \"" << o.repeat.string()
       << "\",\n  \"distance_per_frame_m\": " << json_number(o.distance_per_frame_m)
       << ",\n  \"max_features\": " << o.max_features << ",\n  \"ratio\": " << json_number(o.ratio)
       << ",\n  \"replay_ratio\": " << json_number(replay_config.ratio)
       << ",\n  \"min_landmark_count\": " << o.min_landmark_count
       << ",\n  \"max_vertical_px\": " << json_number(o.max_vertical_px)
       << ",\n  \"mutual_check\": " << (o.mutual_check ? "true" : "false")
       << ",\n  \"visibility_margin_m\": " << json_number(o.visibility_margin_m)
       << ",\n  \"vertical_bin_px\": " << json_number(o.vertical_bin_px)
       << ",\n  \"vertical_bins\": " << o.vertical_bins
       << ",\n  \"peak_by_window\": " << (o.peak_by_window ? "true" : "false")
       << ",\n  \"chance_votes\": " << (o.chance_votes ? "true" : "false")
       << ",\n  \"track_landmarks\": " << (o.no_tracking ? "false" : "true")
       << ",\n  \"grief_pairs\": \"" << (o.extract.grief_pairs_file.empty() ? "builtin" : o.extract.grief_pairs_file) << "\""
       << ",\n  \"vote_weight\": \"" << o.vote_weight << "\""
       << ",\n  \"weight_scale_bits\": " << json_number(o.weight_scale_bits)
       << ",\n  \"weight_exponent\": " << json_number(o.weight_exponent)
       << ",\n  \"lower_rows_from_px\": " << json_number(o.lower_rows_from_px)
       << ",\n  \"lower_rows_weight\": " << json_number(o.lower_rows_weight)
       << ",\n  \"clahe_clip\": " << json_number(o.extract.clahe_clip)
       << ",\n  \"clahe_tiles\": " << o.extract.clahe_tiles
       << ",\n  \"describe_blur_sigma\": " << json_number(o.extract.describe_blur_sigma)
       << ",\n  \"star_response_threshold\": " << json_number(o.extract.star_response_threshold)
       << ",\n  \"star_max_size_px\": " << o.extract.star_max_size_px
       << ",\n  \"tolerance_px\": " << json_number(o.tolerance_px)
       << ",\n  \"segment_landmarks\": " << segment_landmarks << ",\n  \"frames\": " << frames
       << ",\n  \"within_35px\": " << json_number(within_fraction) << ",\n  \"within_tolerance\": " << within
       << ",\n  \"median_abs_error_px\": " << json_number(median) << ",\n  \"failures\": " << failures
       << ",\n  \"teach_ms_per_frame\": " << json_number(teach_ms / static_cast<double>(frames))
       << ",\n  \"replay_ms_median\": " << json_number(replay_ms[replay_ms.size() / 2])
       << ",\n  \"replay_ms_max\": " << json_number(replay_ms.back()) << ",\n  \"per_frame\": [" << per_frame.str()
       << "\n  ]\n}\n";
  if (!o.json.empty()) replay_eval::write_file_atomically(o.json, json.str());
  std::printf("frames %zu  within_%.0fpx %.3f  median_abs_error_px %.1f  failures %d  landmarks %zu  (%s)\n", frames,
              o.tolerance_px, within_fraction, median, failures, segment_landmarks, name.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const replay_eval::UsageError& e) {
    std::cerr << "exabot_replay_eval: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "exabot_replay_eval: " << e.what() << "\n";
    return 1;
  }
}
