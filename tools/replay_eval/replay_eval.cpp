// exabot_replay_eval: teaches a one-segment landmark map (thesis Algorithm 4) from the frames of
// a teach run at a fixed nominal distance per frame, replays the frames of a repeat run at the
// same distances through the navigator's core (Algorithm 5, histogram voting 5.3.5) and scores
// each frame's mode against the repeat run's displacements.txt.
//
// Sign: the navigator's mode is p_x - u_x (map prediction minus current position). The data
// README defines dx by "a point at column x in the teach frame appears at x + dx in the repeat
// frame", so p_x ~ x and u_x ~ x + dx: estimated dx = -mode.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "exabot/cli/cli.hpp"
#include "exabot/features/frame_pipeline.hpp"
#include "exabot/maps/map_storage.hpp"
#include "exabot/report/html_report.hpp"
#include "exabot/teach_replay/debug_view.hpp"
#include "exabot/teach_replay/navigator.hpp"
#include "exabot/teach_replay/replayer.hpp"
#include "exabot/teach_replay/teacher.hpp"
#include "replay_common.hpp"
#include "replay_report.hpp"

namespace fs = std::filesystem;
namespace cli = exabot::cli;
using namespace exabot;

namespace {

// Groups of the parameter aliases (cli::ParamAliases): a flag that is a short name for one
// component parameter is set by key after the profile and before --set, through the same setter
// (replay_eval::set_*_parameter), so its type and range are the parameter's.
constexpr int kNavigatorKey = 0;
constexpr int kMapperKey = 1;

struct Options {
  std::string teach, repeat, json, save_map, debug_dir, stromovka, grief_pairs, report;
  std::string command_line;  // as typed (the report's subtitle)
  std::string profile = "seasonal";
  double distance_per_frame_m = 0.2;
  double tolerance_px = 35.0;
  int features = 0;
  CLI::Option* features_option = nullptr;
  bool tracking = true;
  CLI::Option* tracking_option = nullptr;
  std::vector<std::string> sets;
  bool describe = false;
  cli::ParamAliases aliases;
  replay_eval::Settings settings;  // resolve(): profile, aliases, --set
};

const std::vector<std::string> kExtractors{"brief", "grief", "grief_vote", "orb"};

void add_flags(cli::App& app, Options& o) {
  auto& r = app.root();
  r.add_option("--teach", o.teach, "teach-run frames (*.jpg/*.png, sorted by name); required")->type_name("DIR");
  cli::add_repeat_dir_flag(r, o.repeat, "repeat-run frames and displacements.txt; required");
  cli::add_profile_flag(r, o.profile,
                        "parameter profile (default seasonal: the shipped result; thesis: the thesis settings): "
                        "params/profiles/NAME.yaml, or a path ending in .yaml");
  cli::add_set_flag(r, o.sets,
                    "override a landmark_navigator parameter after the profile and the flags (same key as the "
                    "component's; --describe lists them); repeatable, in order");
  cli::add_describe_flag(r, o.describe,
                         "print every parameter (profile, flags and --set applied) with its default, range, unit and "
                         "description, then exit");
  cli::add_json_flag(r, o.json, "write the results as JSON (atomically)");
  cli::add_number(r, "--distance-per-frame", o.distance_per_frame_m, "M",
                  "nominal odometric distance between frames, m (default 0.2)")
      ->check(cli::in_range(1e-6, 1000.0));
  cli::add_number(r, "--tolerance-px", o.tolerance_px, "PX", "correctness threshold, px (default 35, GRIEF benchmark)")
      ->check(cli::in_range(1e-6, 10000.0));
  r.add_option("--stromovka", o.stromovka,
               "instead of --teach/--repeat: the 660 ordered month pairs of DIR/images and DIR/ground_truth "
               "(one-frame map per image), to choose parameters on data that is not scored here")
      ->type_name("DIR");
  r.add_option("--grief-pairs", o.grief_pairs, "pair set for the grief extractor (default: the shipped set)")
      ->type_name("FILE");
  r.add_option("--save-map", o.save_map, "save the taught map there and replay the reloaded copy")->type_name("DIR");
  r.add_option("--debug-dir", o.debug_dir, "write the Fig. 5.2 overlay of every repeat frame as PNG")->type_name("DIR");
  cli::add_report_flag(r, o.report,
               "write the evaluation as one self-contained HTML page DIR/report.html: offsets along the route, error "
               "and confidence per frame, the overlays of the worst frames, every parameter (not with --stromovka)");
  // Short names for parameters (the profile's keys); --set KEY=VALUE reaches every key.
  o.features_option = cli::add_features_flag(r, o.features, "strongest keypoints per frame (parameter max_features)");
  o.aliases.add(r, "--detector", "NAME", "detector", "exabot_features detector");
  auto& extractor = o.aliases.add_custom("extractor");
  extractor.option = cli::add_extractor_flag(r, extractor.text, kExtractors,
                                             "32-byte binary extractor of channel 0 (parameter extractor)");
  auto& extractor2 = o.aliases.add_custom("extractor2");
  std::vector<std::string> second{"none"};
  second.insert(second.end(), kExtractors.begin(), kExtractors.end());
  extractor2.option = cli::add_choice(r, "--extractor2", extractor2.text, "NAME",
                                      "a second descriptor channel at the same keypoints, its landmarks in the same "
                                      "map, all votes in one histogram; none = one channel (parameter extractor2)",
                                      second);
  o.aliases.add(r, "--clahe", "CLIP", "clahe_clip", "CLAHE with this clip limit before detection (0 = off)");
  o.aliases.add(r, "--clahe-tiles", "N", "clahe_tiles", "CLAHE grid");
  o.aliases.add(r, "--ratio", "R", "ratio", "ratio test of teach", kMapperKey, "landmark_mapper");
  o.tracking_option = r.add_flag("--tracking,!--no-tracking", o.tracking,
                                 "thesis landmark tracking, or a keyframe map (every feature of every teach frame its "
                                 "own landmark; landmark_mapper parameter track_landmarks)");
  o.aliases.add(r, "--replay-ratio", "R", "ratio", "ratio test of replay");
  o.aliases.add(r, "--min-landmark-count", "N", "min_landmark_count", "replay ignores landmarks seen in fewer frames");
  o.aliases.add(r, "--max-vertical-px", "PX", "max_vertical_difference_px",
            "replay rejects pairs further apart vertically (< 0 = off)");
  o.aliases.add(r, "--visibility-margin", "M", "visibility_margin_m", "replay uses landmarks seen within M of d");
  o.aliases.add(r, "--vertical-bin-px", "PX", "vertical_bin_width_px", "2-D (dx, dy) voting cell height (0 = 1-D)");
  o.aliases.add(r, "--vertical-bins", "N", "vertical_bins", "2-D voting: vertical cells");
  o.aliases.add_switch(r, "--peak-by-window", "peak_by_window", "true", "choose the histogram peak by its +-window votes");
  auto& weight = o.aliases.add_custom("vote_weight");
  weight.option = cli::add_choice(r, "--vote-weight", weight.text, "W",
                                  "none (thesis) | ratio (w = 1 - best/second Hamming distance) (parameter vote_weight)",
                                  teach_replay::vote_weight_names());
  o.aliases.add(r, "--weight-exponent", "G", "weight_exponent", "vote weight w^G");
  app.footer(
      "Teaches a one-segment landmark map from the teach frames (thesis Algorithm 4), replays the repeat frames at\n"
      "the same distances (Algorithm 5) and scores each frame's mode against DIR/displacements.txt of the repeat\n"
      "run (estimated dx = -mode; see the tool's README). The settings come from the profile (its landmark_mapper\n"
      "and landmark_navigator sections, the parameters a composition loads), then the flags, then --set.\n"
      "Results go to stdout (a summary line) and --json; progress to stderr.\n"
      "Exit status: 0 ok, 1 the run failed (an image unreadable, --json not written), 2 bad usage (flags, profile,\n"
      "--set, the input folders).");
}

// The profile, then the flags that name a parameter, then --set (in order); validated.
void resolve(Options& o) {
  replay_eval::Settings& s = o.settings;
  s = replay_eval::load_settings(replay_eval::profile_file(o.profile));
  auto set = [&](const std::string& flag, const std::string& key, const std::string& value, bool mapper) {
    try {
      if (mapper) {
        replay_eval::set_mapper_parameter(s, key, value);
      } else {
        replay_eval::set_navigator_parameter(s, key, value);
      }
    } catch (const config::ConfigError& e) {
      throw replay_eval::UsageError(flag + ": " + e.reason());
    }
  };
  if (o.features_option->count() > 0) set("--features", "max_features", std::to_string(o.features), false);
  o.aliases.apply([&](const cli::ParamAliases::Alias& a, const std::string& value) {
    set(a.option->get_name(), a.key, value, a.group == kMapperKey);
  });
  if (o.tracking_option->count() > 0) {
    set(o.tracking ? "--tracking" : "--no-tracking", "track_landmarks", o.tracking ? "true" : "false", true);
  }
  replay_eval::apply_assignments(s, o.sets);
  s.grief_pairs_file = o.grief_pairs;
  replay_eval::validate_settings(s);
  if (!o.report.empty() && !o.stromovka.empty()) throw replay_eval::UsageError("--report: not with --stromovka");
  if (o.describe || !o.stromovka.empty()) return;
  if (o.teach.empty()) throw replay_eval::UsageError("--teach DIR is required");
  if (o.repeat.empty()) throw replay_eval::UsageError("--repeat DIR is required");
}

cv::Mat read_image(const fs::path& p) {
  cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
  if (img.empty()) throw replay_eval::UsageError("cannot read image '" + p.string() + "'");
  return img;
}

// A float parameter as the double it was written as (0.8F -> 0.8, not 0.800000011920929).
double tidy(float v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return cli::parse_number<double>(std::string_view(buf, static_cast<std::size_t>(end - buf))).value_or(NAN);
}

features::FramePipeline make_pipeline(const Options& o) {
  try {
    features::FramePipeline p(replay_eval::pipeline_config(o.settings));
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

// Thesis Ch. 6 protocol with the replay core: for each location and ordered month pair (i, j)
// a one-frame segment taught from month i is replayed on month j at d = 0; the truth is
// location_L.txt entry (i, j) (a point at x in month i is at x + M[i][j] in month j).
int run_stromovka(const Options& o) {
  features::FramePipeline pipeline = make_pipeline(o);
  const teach_replay::TeachConfig& teach_config = o.settings.teach;
  int within = 0, failures = 0, total = 0;
  std::vector<double> abs_errors;
  std::string per_location;
  double inlier_share_sum = 0.0;
  for (int location = 1; location <= 5; ++location) {
    const fs::path truth_file = fs::path(o.stromovka) / "ground_truth" / ("location_" + std::to_string(location) + ".txt");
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
      pipeline.process(read_image(fs::path(o.stromovka) / "images" / name));
      months.push_back(pipeline.channels());
    }
    int location_within = 0;
    for (int i = 0; i < 12; ++i) {
      teach_replay::ChannelTeachers teacher(teach_config, pipeline.channel_count());
      teacher.start(0.0);
      teacher.process(teach_replay::FrameChannels(months[static_cast<std::size_t>(i)]).span(), 0.0);
      teach_replay::SegmentReplayer replayer(o.settings.navigator.replay);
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

int run(Options& o) {
  resolve(o);
  if (o.describe) {
    std::cout << replay_eval::describe_settings(o.settings);
    return cli::kExitOk;
  }
  if (!o.stromovka.empty()) return run_stromovka(o);
  const auto teach_frames = replay_eval::list_frames(o.teach);
  const auto repeat_frames = replay_eval::list_frames(o.repeat);
  const auto truth = replay_eval::read_displacements(fs::path(o.repeat) / "displacements.txt");
  const std::size_t frames = std::min(teach_frames.size(), repeat_frames.size());
  if (truth.size() < repeat_frames.size()) {
    throw replay_eval::UsageError((fs::path(o.repeat) / "displacements.txt").string() + ": " + std::to_string(truth.size()) +
                                  " lines for " + std::to_string(repeat_frames.size()) + " frames");
  }
  features::FramePipeline pipeline = make_pipeline(o);
  const std::size_t channels = pipeline.channel_count();
  const std::string name = channels_name(pipeline);

  // Teach: frame i at d_i = i * distance_per_frame, every channel into one segment (the
  // landmark_mapper's core path: teach_replay::Mapper over ChannelTeachers).
  std::vector<std::string> types;
  for (std::size_t c = 0; c < channels; ++c) types.push_back(pipeline.channel_name(c));
  teach_replay::Mapper mapper(o.settings.teach, types);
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

  teach_replay::SegmentReplayer replayer(o.settings.navigator.replay);
  replayer.set_segment(segments.front());
  cli::OrderedJson per_frame = cli::OrderedJson::array();
  int within = 0;
  int failures = 0;
  std::vector<double> abs_errors;
  std::vector<double> replay_ms;
  std::vector<replay_eval::FrameRecord> records;  // --report
  replay_eval::WorstFrames worst;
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
    per_frame.push_back({{"frame", repeat_frames[i].filename().string()},
                         {"distance_m", d},
                         {"truth_dx_px", truth_dx},
                         {"estimated_dx_px", estimate},
                         {"error_px", error},
                         {"status", teach_replay::to_string(r.status)},
                         {"features", feature_count},
                         {"active_landmarks", r.active_landmarks},
                         {"matched", r.matched_landmarks},
                         {"peak_votes", mode.peak_votes},
                         {"truth_window_votes", truth_votes},
                         {"confidence", mode.confidence},
                         {"window_weight", mode.window_weight},
                         {"total_weight", mode.total_weight},
                         {"second_weight", mode.second_weight},
                         {"replay_ms", r.elapsed_ms}});
    if (!o.report.empty()) {
      records.push_back({repeat_frames[i].filename().string(), d, truth_dx, estimate, error, mode.confidence,
                         teach_replay::to_string(r.status)});
      worst.offer(i, ok ? std::abs(error) : std::numeric_limits<double>::infinity(), [&] {
        cv::Mat overlay = teach_replay::draw_debug(image, pipeline.channels().front().keypoints, replayer, r);
        if (overlay.cols > 800) cv::resize(overlay, overlay, cv::Size(), 800.0 / overlay.cols, 800.0 / overlay.cols, cv::INTER_AREA);
        return report::annotate_frame(
            overlay,
            {repeat_frames[i].filename().string() + "  d " + report::fixed(d, 1) + " m  " + teach_replay::to_string(r.status),
             "true dx " + report::fixed(truth_dx, 0) + " px  estimated " + report::fixed(estimate, 0) + " px  error " +
                 report::fixed(error, 0) + " px  confidence " + report::fixed(mode.confidence, 2)});
      });
    }
    if (!o.debug_dir.empty()) {
      cv::imwrite((fs::path(o.debug_dir) / (repeat_frames[i].stem().string() + ".png")).string(),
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

  const teach_replay::ReplayConfig& rc = o.settings.navigator.replay;
  const features::FramePipelineConfig pc = replay_eval::pipeline_config(o.settings);
  cli::OrderedJson json;
  json["tool"] = "exabot_replay_eval";
  json["profile"] = o.profile;
  json["set"] = o.sets;
  json["features"] = name;
  json["teach"] = o.teach;
  json["repeat"] = o.repeat;
  json["distance_per_frame_m"] = o.distance_per_frame_m;
  json["max_features"] = pc.max_features;
  json["ratio"] = tidy(o.settings.teach.ratio);
  json["replay_ratio"] = tidy(rc.ratio);
  json["min_landmark_count"] = rc.min_landmark_count;
  json["max_vertical_px"] = tidy(rc.max_vertical_difference_px);
  json["visibility_margin_m"] = rc.visibility_margin_m;
  json["vertical_bin_px"] = tidy(rc.vertical_bin_width_px);
  json["vertical_bins"] = rc.vertical_bins;
  json["peak_by_window"] = rc.peak_by_window;
  json["track_landmarks"] = o.settings.teach.track_landmarks;
  json["grief_pairs"] = pc.extractor_config.grief_pairs_file.empty() ? "builtin" : pc.extractor_config.grief_pairs_file;
  json["vote_weight"] = teach_replay::vote_weight_names().at(static_cast<std::size_t>(rc.vote_weight));
  json["weight_exponent"] = tidy(rc.weight_exponent);
  json["clahe_clip"] = pc.clahe_clip;
  json["clahe_tiles"] = pc.clahe_tiles;
  json["tolerance_px"] = o.tolerance_px;
  json["segment_landmarks"] = segment_landmarks;
  json["frames"] = frames;
  json["within_35px"] = within_fraction;
  json["within_tolerance"] = within;
  json["median_abs_error_px"] = median;
  json["failures"] = failures;
  json["teach_ms_per_frame"] = teach_ms / static_cast<double>(frames);
  json["replay_ms_median"] = replay_ms[replay_ms.size() / 2];
  json["replay_ms_max"] = replay_ms.back();
  if (!o.report.empty()) {
    replay_eval::ReplayReportInput in;
    in.command_line = o.command_line;
    in.settings = &o.settings;
    in.json = &json;
    in.frames = std::move(records);
    in.worst = &worst;
    in.tolerance_px = o.tolerance_px;
    const fs::path page = fs::absolute(replay_eval::write_replay_report(o.report, in));
    std::cerr << "exabot_replay_eval: report " << page.string() << "\n";
    json["report"] = page.string();
  }
  json["per_frame"] = std::move(per_frame);
  if (!o.json.empty()) cli::write_json(o.json, json);
  std::printf("frames %zu  within_%.0fpx %.3f  median_abs_error_px %.1f  failures %d  landmarks %zu  (%s)\n", frames,
              o.tolerance_px, within_fraction, median, failures, segment_landmarks, name.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_replay_eval",
               "Teach/repeat evaluation on real images with the landmark components' core code and a parameter "
               "profile\n(--teach DIR --repeat DIR, or --stromovka DIR).");
  Options o;
  for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(argv[i]);
  add_flags(app, o);
  return app.run(argc, argv, [&] { return run(o); });
}
