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

#include "exabot/features/frame_pipeline.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/teach_replay/navigator.hpp"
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
The settings come from a profile (params/profiles/NAME.yaml, the landmark_mapper and
landmark_navigator parameters a composition loads); the flags below override it.

options:
  --teach DIR               teach-run frames (*.jpg/*.png, sorted by name)       (required)
  --repeat DIR              repeat-run frames and displacements.txt              (required)
  --profile NAME            parameter profile (default seasonal: the shipped result; thesis:
                            the thesis settings); a path ending in .yaml is read as is
  --json FILE               write the results as JSON (atomically)
  --distance-per-frame M    nominal odometric distance between frames, m (default 0.2)
  --max-features N          strongest keypoints per frame
  --detector NAME           exabot_features detector
  --extractor NAME          exabot_features 32-byte binary extractor (channel 0)
  --extractor2 NAME         a second descriptor channel at the same keypoints, its landmarks
                            in the same map, all votes in one histogram; "none" = one channel
  --tolerance-px PX         correctness threshold, px (default 35, GRIEF benchmark)
  --ratio R                 ratio test of teach (landmark_mapper ratio)
  --replay-ratio R          ratio test of replay (landmark_navigator ratio)
  --min-landmark-count K    replay ignores landmarks seen in fewer frames
  --max-vertical-px PX      replay rejects pairs further apart vertically (< 0 = off)
  --mutual-check            replay keeps only mutual nearest pairs
  --visibility-margin M     replay uses landmarks seen within M of d
  --stromovka DIR           instead of --teach/--repeat: the 660 ordered month pairs of
                            DIR/images and DIR/ground_truth (one-frame map per image), to
                            choose parameters on data that is not scored here
  --vertical-bin-px PX      2-D (dx, dy) voting with this vertical cell size (0 = 1-D);
                            --vertical-bins N cells
  --peak-by-window          choose the histogram peak by its +-window votes
  --tracking / --no-tracking  thesis landmark tracking, or a keyframe map (every feature of
                            every teach frame its own landmark; TeachConfig::track_landmarks)
  --vote-weight W           none (thesis) | ratio (w = 1 - best/second Hamming distance)
  --weight-exponent G       w^G
  --grief-pairs FILE        pair set for the grief extractor (default: the shipped set)
  --clahe CLIP              CLAHE with this clip limit before detection (0 = off);
                            --clahe-tiles N grid
  --save-map DIR            save the taught map there and replay the reloaded copy
  --debug-dir DIR           write the Fig. 5.2 overlay of every repeat frame as PNG
  --help                    this text
Results go to stdout (a summary line) and --json; progress to stderr.
)";

struct Options {
  fs::path teach, repeat, json, save_map, debug_dir;
  std::string profile = "seasonal";
  double distance_per_frame_m = 0.2;
  double tolerance_px = 35.0;
  float ratio = 0.8F;            // teach
  features::FramePipelineConfig pipeline;
  teach_replay::ReplayConfig replay;
  bool track_landmarks = true;
  std::string vote_weight = "none";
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

bool parse_bool(const std::string& flag, const std::string& text) {
  if (text == "true") return true;
  if (text == "false") return false;
  throw replay_eval::UsageError(flag + ": '" + text + "' is not true or false");
}

void set_extractor2(Options& o, const std::string& name) {
  o.pipeline.extractors.resize(1);
  if (!name.empty() && name != "none") o.pipeline.extractors.push_back(name);
}

// The profile's landmark_mapper (teach) and landmark_navigator (replay) parameters; the
// feature pipeline must be the same in both (a map is replayed with the features it was
// taught with). keyframe_spacing_m is not used: every evaluated frame is a keyframe.
void apply_profile(Options& o, const fs::path& file) {
  const auto profile = replay_eval::load_profile(file);
  const auto mapper = profile.find("landmark_mapper");
  const auto navigator = profile.find("landmark_navigator");
  if (mapper == profile.end() || navigator == profile.end()) {
    throw replay_eval::UsageError("profile '" + file.string() + "' needs landmark_mapper and landmark_navigator");
  }
  for (const char* key : {"detector", "extractor", "extractor2", "max_features", "clahe_clip", "clahe_tiles"}) {
    const auto a = mapper->second.find(key), b = navigator->second.find(key);
    const std::string va = a == mapper->second.end() ? "" : a->second, vb = b == navigator->second.end() ? "" : b->second;
    if (va != vb) throw replay_eval::UsageError("profile '" + file.string() + "': " + key + " differs between the components");
  }
  auto num = [&](const std::string& k, const std::string& v) { return parse_number(file.string() + ": " + k, v); };
  for (const auto& [k, v] : mapper->second) {
    if (k == "ratio") o.ratio = static_cast<float>(num(k, v));
    else if (k == "track_landmarks") o.track_landmarks = parse_bool(k, v);
  }
  for (const auto& [k, v] : navigator->second) {
    if (k == "detector") o.pipeline.detector = v;
    else if (k == "extractor") o.pipeline.extractors.front() = v;
    else if (k == "extractor2") set_extractor2(o, v);
    else if (k == "max_features") o.pipeline.max_features = static_cast<int>(num(k, v));
    else if (k == "clahe_clip") o.pipeline.clahe_clip = num(k, v);
    else if (k == "clahe_tiles") o.pipeline.clahe_tiles = static_cast<int>(num(k, v));
    else if (k == "ratio") o.replay.ratio = static_cast<float>(num(k, v));
    else if (k == "histogram_bins") o.replay.histogram_bins = static_cast<int>(num(k, v));
    else if (k == "bin_width_px") o.replay.bin_width_px = static_cast<float>(num(k, v));
    else if (k == "mode_window_px") o.replay.mode_window_px = static_cast<float>(num(k, v));
    else if (k == "min_votes") o.replay.min_votes = static_cast<int>(num(k, v));
    else if (k == "min_landmark_count") o.replay.min_landmark_count = static_cast<unsigned>(num(k, v));
    else if (k == "vertical_bin_width_px") o.replay.vertical_bin_width_px = static_cast<float>(num(k, v));
    else if (k == "vertical_bins") o.replay.vertical_bins = static_cast<int>(num(k, v));
    else if (k == "peak_by_window") o.replay.peak_by_window = parse_bool(k, v);
    else if (k == "mutual_check") o.replay.mutual_check = parse_bool(k, v);
    else if (k == "vote_weight") o.vote_weight = v;
    else if (k == "weight_exponent") o.replay.weight_exponent = static_cast<float>(num(k, v));
    else if (k == "visibility_margin_m") o.replay.visibility_margin_m = num(k, v);
  }
}

fs::path profile_file(const std::string& name) {
  if (name.size() > 5 && name.ends_with(".yaml")) return name;
  return fs::path(EXABOT_PROFILE_DIR) / (name + ".yaml");
}

Options parse(int argc, char** argv) {
  Options o;
  // The profile first (flags override it, wherever they stand).
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--profile") o.profile = argv[i + 1];
  }
  apply_profile(o, profile_file(o.profile));
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kHelp;
      std::exit(0);
    }
    if (a == "--peak-by-window") {
      o.replay.peak_by_window = true;
      continue;
    }
    if (a == "--no-tracking" || a == "--tracking") {
      o.track_landmarks = a == "--tracking";
      continue;
    }
    if (a == "--mutual-check") {
      o.replay.mutual_check = true;
      continue;
    }
    if (i + 1 >= argc) throw replay_eval::UsageError(a + ": missing value (see --help)");
    const std::string v = argv[++i];
    if (a == "--teach") o.teach = v;
    else if (a == "--repeat") o.repeat = v;
    else if (a == "--profile") continue;  // read above
    else if (a == "--json") o.json = v;
    else if (a == "--save-map") o.save_map = v;
    else if (a == "--debug-dir") o.debug_dir = v;
    else if (a == "--detector") o.pipeline.detector = v;
    else if (a == "--extractor") o.pipeline.extractors.front() = v;
    else if (a == "--extractor2") set_extractor2(o, v);
    else if (a == "--distance-per-frame") o.distance_per_frame_m = parse_number(a, v);
    else if (a == "--max-features") o.pipeline.max_features = static_cast<int>(parse_number(a, v));
    else if (a == "--tolerance-px") o.tolerance_px = parse_number(a, v);
    else if (a == "--ratio") o.ratio = static_cast<float>(parse_number(a, v));
    else if (a == "--replay-ratio") o.replay.ratio = static_cast<float>(parse_number(a, v));
    else if (a == "--min-landmark-count") o.replay.min_landmark_count = static_cast<unsigned>(parse_number(a, v));
    else if (a == "--visibility-margin") o.replay.visibility_margin_m = parse_number(a, v);
    else if (a == "--vertical-bin-px") o.replay.vertical_bin_width_px = static_cast<float>(parse_number(a, v));
    else if (a == "--vertical-bins") o.replay.vertical_bins = static_cast<int>(parse_number(a, v));
    else if (a == "--stromovka") o.stromovka = v;
    else if (a == "--max-vertical-px") o.replay.max_vertical_difference_px = static_cast<float>(parse_number(a, v));
    else if (a == "--vote-weight") o.vote_weight = v;
    else if (a == "--weight-exponent") o.replay.weight_exponent = static_cast<float>(parse_number(a, v));
    else if (a == "--grief-pairs") o.pipeline.extractor_config.grief_pairs_file = v;
    else if (a == "--clahe") o.pipeline.clahe_clip = parse_number(a, v);
    else if (a == "--clahe-tiles") o.pipeline.clahe_tiles = static_cast<int>(parse_number(a, v));
    else throw replay_eval::UsageError("unknown option '" + a + "' (see --help)");
  }
  if (!teach_replay::parse_vote_weight(o.vote_weight, &o.replay.vote_weight)) {
    throw replay_eval::UsageError("--vote-weight must be none or ratio");
  }
  try {
    o.replay.validate();
    o.pipeline.validate();
    teach_replay::TeachConfig t;
    t.ratio = o.ratio;
    t.validate();
  } catch (const std::exception& e) {
    throw replay_eval::UsageError(e.what());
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

features::FramePipeline make_pipeline(const Options& o) {
  try {
    features::FramePipeline p(o.pipeline);
    if (!p.binary32()) throw replay_eval::UsageError("--extractor: every channel must be a 32-byte binary descriptor");
    return p;
  } catch (const features::ConfigError& e) {
    throw replay_eval::UsageError(std::string("features: ") + e.what());
  }
}

std::string channels_name(const features::FramePipeline& p) {
  std::string name;
  for (std::size_t c = 0; c < p.channel_count(); ++c) {
    if (!name.empty()) name += '+';
    name += p.channel_name(c);
  }
  return name;
}

teach_replay::TeachConfig teach_config_of(const Options& o) {
  teach_replay::TeachConfig t;
  t.ratio = o.ratio;
  t.track_landmarks = o.track_landmarks;
  return t;
}

// Thesis Ch. 6 protocol with the replay core: for each location and ordered month pair (i, j)
// a one-frame segment taught from month i is replayed on month j at d = 0; the truth is
// location_L.txt entry (i, j) (a point at x in month i is at x + M[i][j] in month j).
int run_stromovka(const Options& o) {
  features::FramePipeline pipeline = make_pipeline(o);
  const teach_replay::TeachConfig teach_config = teach_config_of(o);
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
    std::vector<std::vector<features::ChannelFeatures>> months;  // [month][channel]
    for (int m = 1; m <= 12; ++m) {
      char name[32];
      std::snprintf(name, sizeof name, "%02d%02d.png", m, location);
      pipeline.process(read_image(o.stromovka / "images" / name));
      months.push_back(pipeline.channels());
    }
    int location_within = 0;
    for (int i = 0; i < 12; ++i) {
      teach_replay::ChannelTeachers teacher(teach_config, pipeline.channel_count());
      teacher.start(0.0);
      teacher.process(teach_replay::FrameChannels(months[static_cast<std::size_t>(i)]).span(), 0.0);
      teach_replay::SegmentReplayer replayer(o.replay);
      replayer.set_segment(teacher.finish(0.0));
      for (int j = 0; j < 12; ++j) {
        if (i == j) continue;
        const teach_replay::ModeEstimate mode = replayer.process(months[static_cast<std::size_t>(j)], 0.0).mode;
        // Diagnostic: share of the (weighted) votes within 30 px of the truth.
        double agreeing = 0.0, all = 0.0;
        for (const auto& corr : replayer.correspondences()) {
          all += corr.weight;
          if (std::abs(-corr.difference_px - truth[i][j]) < 30.0) agreeing += corr.weight;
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
              total, o.tolerance_px, static_cast<double>(within) / total, failures, channels_name(pipeline).c_str(),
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
  features::FramePipeline pipeline = make_pipeline(o);
  const std::size_t channels = pipeline.channel_count();
  const std::string name = channels_name(pipeline);

  // Teach: frame i at d_i = i * distance_per_frame, every channel into one segment (the
  // landmark_mapper's core path: teach_replay::Mapper over ChannelTeachers).
  std::vector<std::string> types;
  for (std::size_t c = 0; c < channels; ++c) types.push_back(pipeline.channel_name(c));
  teach_replay::Mapper mapper(teach_config_of(o), types);
  mapper.command(teach_replay::TeachCommand::kStartSegment, 0.0, 0.0);
  double teach_ms = 0.0;
  for (std::size_t i = 0; i < frames; ++i) {
    pipeline.process(read_image(teach_frames[i]));
    const auto t0 = teach_replay::Clock::now();
    const auto r = mapper.process(pipeline.channels(), static_cast<double>(i) * o.distance_per_frame_m);
    teach_ms += std::chrono::duration<double, std::milli>(teach_replay::Clock::now() - t0).count();
    if ((i + 1) % 20 == 0 || i + 1 == frames) {
      std::cerr << "teach " << i + 1 << "/" << frames << " (" << name << "): " << pipeline.channels().front().keypoints.size()
                << " features, " << r.tracked << " tracked, " << r.map_landmarks << " finished\n";
    }
  }
  mapper.command(teach_replay::TeachCommand::kEndSegment, static_cast<double>(frames - 1) * o.distance_per_frame_m, 0.0);
  maps::TopologicalMap map = mapper.map();
  if (!o.save_map.empty()) {
    maps::save_map(map, o.save_map);
    map = maps::load_map(o.save_map);
    std::cerr << "map saved to and reloaded from " << o.save_map << "\n";
  }
  const auto segments = teach_replay::landmark_segments(map);
  std::size_t segment_landmarks = segments.front().landmarks.size();
  for (const auto& extra : segments.front().extra_channels) segment_landmarks += extra.size();
  std::cerr << "segment: s = " << segments.front().length_m << " m, " << segment_landmarks << " landmarks\n";
  if (!o.debug_dir.empty()) fs::create_directories(o.debug_dir);

  teach_replay::SegmentReplayer replayer(o.replay);
  replayer.set_segment(segments.front());
  std::ostringstream per_frame;
  int within = 0;
  int failures = 0;
  std::vector<double> abs_errors;
  std::vector<double> replay_ms;
  for (std::size_t i = 0; i < frames; ++i) {
    const cv::Mat image = read_image(repeat_frames[i]);
    const double d = static_cast<double>(i) * o.distance_per_frame_m;
    pipeline.process(image);
    const teach_replay::ReplayResult r = replayer.process(pipeline.channels(), d);
    const teach_replay::ModeEstimate& mode = r.mode;
    std::size_t feature_count = 0;
    for (const auto& c : pipeline.channels()) feature_count += c.keypoints.size();
    replay_ms.push_back(r.elapsed_ms);
    const double truth_dx = truth[i].x;
    const bool ok = mode.valid;
    const double estimate = ok ? -static_cast<double>(mode.mode_px) : NAN;
    const double error = ok ? estimate - truth_dx : NAN;
    // Diagnostic: how many votes agree with the truth (a mode is possible only if enough do).
    int truth_votes = 0;
    for (const auto& c : replayer.correspondences()) {
      if (std::abs(-c.difference_px - truth_dx) < 30.0) ++truth_votes;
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
              << ", \"status\": \"" << teach_replay::to_string(r.status) << "\", \"features\": " << feature_count
              << ", \"active_landmarks\": " << r.active_landmarks << ", \"matched\": " << r.matched_landmarks
              << ", \"peak_votes\": " << mode.peak_votes << ", \"truth_window_votes\": " << truth_votes
              << ", \"confidence\": " << json_number(mode.confidence)
              << ", \"window_weight\": " << json_number(mode.window_weight)
              << ", \"total_weight\": " << json_number(mode.total_weight)
              << ", \"second_weight\": " << json_number(mode.second_weight)
              << ", \"replay_ms\": " << json_number(r.elapsed_ms) << "}";
    if (!o.debug_dir.empty()) {
      cv::imwrite((o.debug_dir / (repeat_frames[i].stem().string() + ".png")).string(),
                  teach_replay::draw_debug(image, pipeline.channels().front().keypoints, replayer, r));
    }
  }
  std::sort(abs_errors.begin(), abs_errors.end());
  const double median = abs_errors.empty() ? NAN
                        : abs_errors.size() % 2 == 1
                            ? abs_errors[abs_errors.size() / 2]
                            : 0.5 * (abs_errors[abs_errors.size() / 2 - 1] + abs_errors[abs_errors.size() / 2]);
  std::sort(replay_ms.begin(), replay_ms.end());
  const double within_fraction = static_cast<double>(within) / static_cast<double>(frames);

  const teach_replay::ReplayConfig& rc = o.replay;
  std::ostringstream json;
  json << "{\n  \"tool\": \"exabot_replay_eval\",\n  \"profile\": \"" << o.profile << "\",\n  \"features\": \"" << name
       << "\",\n  \"teach\": \"" << o.teach.string() << "\",\n  \"repeat\": \"" << o.repeat.string()
       << "\",\n  \"distance_per_frame_m\": " << json_number(o.distance_per_frame_m)
       << ",\n  \"max_features\": " << o.pipeline.max_features << ",\n  \"ratio\": " << json_number(o.ratio)
       << ",\n  \"replay_ratio\": " << json_number(rc.ratio)
       << ",\n  \"min_landmark_count\": " << rc.min_landmark_count
       << ",\n  \"max_vertical_px\": " << json_number(rc.max_vertical_difference_px)
       << ",\n  \"mutual_check\": " << (rc.mutual_check ? "true" : "false")
       << ",\n  \"visibility_margin_m\": " << json_number(rc.visibility_margin_m)
       << ",\n  \"vertical_bin_px\": " << json_number(rc.vertical_bin_width_px)
       << ",\n  \"vertical_bins\": " << rc.vertical_bins
       << ",\n  \"peak_by_window\": " << (rc.peak_by_window ? "true" : "false")
       << ",\n  \"track_landmarks\": " << (o.track_landmarks ? "true" : "false")
       << ",\n  \"grief_pairs\": \""
       << (o.pipeline.extractor_config.grief_pairs_file.empty() ? "builtin" : o.pipeline.extractor_config.grief_pairs_file) << "\""
       << ",\n  \"vote_weight\": \"" << o.vote_weight << "\""
       << ",\n  \"weight_exponent\": " << json_number(rc.weight_exponent)
       << ",\n  \"clahe_clip\": " << json_number(o.pipeline.clahe_clip)
       << ",\n  \"clahe_tiles\": " << o.pipeline.clahe_tiles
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
