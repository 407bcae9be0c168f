// exabot_bench_replay: per-frame cost of the replay core (thesis Algorithm 5 + histogram
// voting) on real 1024x384 frames with ~1000 STAR+BRIEF features, one thread.
// Scenarios:
//   realistic:   a segment taught from all teach frames at 0.2 m per frame, each repeat frame
//                replayed at its distance (the active set is what the map says).
//   all_active:  a segment of about --landmarks landmarks (the first teach frames) with every
//                landmark made visible over the whole segment, so each frame matches all of
//                them: the worst case for "a segment of a few thousand landmarks".
// Prints one JSON object on stdout (and to --json FILE); timings exclude feature extraction,
// which is reported separately.

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "exabot/cli/cli.hpp"
#include "exabot/features/frame_pipeline.hpp"
#include "exabot/teach_replay/replayer.hpp"
#include "exabot/teach_replay/teacher.hpp"
#include "replay_common.hpp"

namespace fs = std::filesystem;
namespace cli = exabot::cli;
using namespace exabot;

namespace {

struct Options {
  std::string data = (fs::path(EXABOT_SHARED_DIR) / "data" / "season_pair").string();
  std::string json;
  int landmarks = 3000, passes = 3, frames = 101, features = 1000;
  std::string extractor = "brief", extractor2 = "none";
  double clahe_clip = 0.0;
  int clahe_tiles = 8;
  double replay_ratio = 0.8;
  std::string vote_weight = "none";
  double weight_exponent = 1.0;
  bool no_tracking = false;
};

void add_flags(cli::App& app, Options& o) {
  auto& r = app.root();
  const std::vector<std::string> extractors{"brief", "grief", "grief_vote", "orb"};
  r.add_option("--data", o.data, "season_pair folder (default: EXABOT_SHARED_DIR/data/season_pair)")->type_name("DIR");
  cli::add_number(r, "--landmarks", o.landmarks, "N", "size of the all-active segment (default 3000)")
      ->check(cli::in_range(1, 10000000));
  cli::add_passes_flag(r, o.passes, "passes over the repeat frames (default 3)");
  cli::add_number(r, "--frames", o.frames, "N", "frames used per run (default 101)")->check(cli::in_range(1, 1000000));
  cli::add_features_flag(r, o.features, "strongest keypoints per frame (default 1000)");
  cli::add_extractor_flag(r, o.extractor, extractors, "descriptor of channel 0 (default brief)");
  std::vector<std::string> second{"none"};
  second.insert(second.end(), extractors.begin(), extractors.end());
  cli::add_choice(r, "--extractor2", o.extractor2, "NAME",
                  "a second channel at the same keypoints (one segment of both channels, one SegmentReplayer, one "
                  "histogram: the navigator's path); default none",
                  second);
  cli::add_number(r, "--clahe", o.clahe_clip, "CLIP", "CLAHE before detection (default 0 = off)");
  cli::add_number(r, "--clahe-tiles", o.clahe_tiles, "N", "CLAHE grid (default 8)");
  cli::add_number(r, "--replay-ratio", o.replay_ratio, "R", "ratio test of the \"extended\" runs (default 0.8; teach "
                                                           "stays 0.8)");
  cli::add_choice(r, "--vote-weight", o.vote_weight, "W", "vote weights of the \"extended\" runs (default none)",
                  teach_replay::vote_weight_names());
  cli::add_number(r, "--weight-exponent", o.weight_exponent, "G", "w^G of the \"extended\" runs (default 1)");
  r.add_flag("--no-tracking", o.no_tracking,
             "teach the full segment as a keyframe map (TeachConfig::track_landmarks false; the all-active segment "
             "stays tracked)");
  cli::add_json_flag(r, o.json, "also write the JSON there (atomically)");
  app.footer(
      "Prints one JSON object on stdout (and to --json FILE); timings exclude feature extraction, which is reported\n"
      "separately (extract_cpu).\n"
      "Exit status: 0 ok, 1 the run failed (a frame unreadable, a bad configuration, --json not written), 2 bad "
      "usage.");
}

struct Stats {
  double mean = 0, median = 0, p95 = 0, max = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  s.median = v[v.size() / 2];
  s.p95 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(v.size())))];
  s.max = v.back();
  return s;
}

cli::OrderedJson json_stats(const Stats& s) {
  return {{"mean_ms", s.mean}, {"median_ms", s.median}, {"p95_ms", s.p95}, {"max_ms", s.max}};
}

// CPU time of this thread: on a loaded 2-core machine wall time includes waiting for the
// core; CPU time is what the frame costs.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

int run(const Options& o) {
  {
    const fs::path data = o.data;
    const long landmarks_target = o.landmarks, repeats = o.passes, max_frames = o.frames, max_features = o.features;
    const std::string& extractor_name = o.extractor;
    features::FramePipelineConfig pipeline_config;
    pipeline_config.clahe_clip = o.clahe_clip;
    pipeline_config.clahe_tiles = o.clahe_tiles;
    const float extended_ratio = static_cast<float>(o.replay_ratio);
    const std::string& vote_weight = o.vote_weight;
    const float weight_exponent = static_cast<float>(o.weight_exponent);
    const bool track_landmarks = !o.no_tracking;
    cv::setNumThreads(1);
    const auto teach_paths = replay_eval::list_frames(data / "season_00");
    const auto repeat_paths = replay_eval::list_frames(data / "season_01");
    const std::size_t n = std::min({teach_paths.size(), repeat_paths.size(), static_cast<std::size_t>(max_frames)});
    pipeline_config.extractors = {extractor_name};
    if (o.extractor2 != "none") pipeline_config.extractors.push_back(o.extractor2);
    pipeline_config.max_features = static_cast<int>(max_features);
    features::FramePipeline pipeline(pipeline_config);  // throws ConfigError (exit 1)
    const std::size_t channels = pipeline.channel_count();
    // [frame][channel]; extraction = the whole pipeline (CLAHE, one detection, every channel).
    std::vector<std::vector<features::ChannelFeatures>> teach_frames, repeat_frames;
    std::vector<double> extract_ms;
    cv::Size size;
    double feature_count = 0;
    std::cerr << "extracting features of " << 2 * n << " frames\n";
    for (std::size_t i = 0; i < n; ++i) {
      const cv::Mat a = cv::imread(teach_paths[i].string());
      const cv::Mat b = cv::imread(repeat_paths[i].string());
      if (a.empty() || b.empty()) throw replay_eval::UsageError("cannot read frame " + std::to_string(i) + " under " + data.string());
      size = b.size();
      pipeline.process(a);
      teach_frames.push_back(pipeline.channels());
      const double c0 = thread_cpu_ms();
      pipeline.process(b);
      extract_ms.push_back(thread_cpu_ms() - c0);
      repeat_frames.push_back(pipeline.channels());
      for (const auto& c : repeat_frames.back()) feature_count += static_cast<double>(c.keypoints.size());
    }
    std::vector<std::vector<features::ChannelFeatures>> teach(channels);  // [channel][frame]
    for (std::size_t c = 0; c < channels; ++c) {
      for (std::size_t i = 0; i < n; ++i) teach[c].push_back(teach_frames[i][c]);
    }
    const double d_step = 0.2;
    std::vector<double> teach_ms(n, 0.0);
    std::vector<maps::LandmarkSegment> full(channels), all_active(channels);
    for (std::size_t c = 0; c < channels; ++c) {
      teach_replay::TeachConfig teach_config;
      teach_config.track_landmarks = track_landmarks;
      teach_replay::SegmentTeacher teacher(teach_config);
      teacher.start(0.0);
      for (std::size_t i = 0; i < n; ++i) {
        const auto t0 = teach_replay::Clock::now();
        teacher.process(teach[c][i].keypoints, teach[c][i].descriptors, static_cast<double>(i) * d_step);
        teach_ms[i] += std::chrono::duration<double, std::milli>(teach_replay::Clock::now() - t0).count();
      }
      full[c] = teacher.finish(static_cast<double>(n - 1) * d_step);

      // All-active segment: landmarks of the first teach frames until the target size.
      teach_replay::SegmentTeacher small_teacher;
      small_teacher.start(0.0);
      std::size_t used = 0;
      for (; used < n; ++used) {
        small_teacher.process(teach[c][used].keypoints, teach[c][used].descriptors, static_cast<double>(used) * d_step);
        if (small_teacher.tracked() + small_teacher.finished_landmarks() >= static_cast<std::size_t>(landmarks_target)) break;
      }
      all_active[c] = small_teacher.finish(static_cast<double>(used) * d_step);
      if (all_active[c].landmarks.size() > static_cast<std::size_t>(landmarks_target)) {
        all_active[c].landmarks.resize(static_cast<std::size_t>(landmarks_target));
      }
      for (auto& l : all_active[c].landmarks) {
        l.first_distance_m = 0.0;
        l.last_distance_m = all_active[c].length_m;
      }
    }
    std::size_t full_landmarks = 0, all_active_landmarks = 0;
    for (std::size_t c = 0; c < channels; ++c) {
      full_landmarks += full[c].landmarks.size();
      all_active_landmarks += all_active[c].landmarks.size();
    }

    teach_replay::ReplayConfig thesis;
    teach_replay::ReplayConfig extended;
    extended.vertical_bin_width_px = 20.0F;
    extended.peak_by_window = true;
    extended.ratio = extended_ratio;
    teach_replay::parse_vote_weight(vote_weight, &extended.vote_weight);  // a name of vote_weight_names()
    extended.weight_exponent = weight_exponent;
    try {
      extended.validate();
    } catch (const teach_replay::ConfigError& e) {
      throw replay_eval::UsageError(e.what());
    }
    struct Run {
      const char* name;
      const std::vector<maps::LandmarkSegment>* segment;
      const teach_replay::ReplayConfig* config;
      bool fixed_distance;
    };
    const Run runs[] = {{"realistic_thesis", &full, &thesis, false},
                        {"realistic_extended", &full, &extended, false},
                        {"all_active_thesis", &all_active, &thesis, true},
                        {"all_active_extended", &all_active, &extended, true}};
    cli::OrderedJson json;
    json["benchmark"] = "exabot_bench_replay";
    json["image"] = std::to_string(size.width) + "x" + std::to_string(size.height);
    json["threads"] = 1;
    json["frames"] = n;
    json["passes"] = repeats;
    json["features"] = pipeline.channel_name(0) + (channels > 1 ? "+" + pipeline.channel_name(1) : "");
    json["max_features"] = max_features;
    json["clahe_clip"] = pipeline_config.clahe_clip;
    json["extended_replay_ratio"] = o.replay_ratio;
    json["extended_vote_weight"] = vote_weight;
    json["extended_weight_exponent"] = o.weight_exponent;
    json["features_per_frame_mean"] = feature_count / static_cast<double>(n);
    json["full_segment_tracked"] = track_landmarks;
    json["full_segment_landmarks"] = full_landmarks;
    json["all_active_landmarks"] = all_active_landmarks;
    json["extract_cpu"] = json_stats(stats(extract_ms));
    json["teach_per_frame"] = json_stats(stats(teach_ms));
    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) > 0) json["load_average_1min"] = load[0];
    for (const Run& run : runs) {
      // One segment of every channel, one replayer (the navigator's core path).
      maps::LandmarkSegment segment = (*run.segment)[0];
      for (std::size_t c = 1; c < channels; ++c) segment.extra_channels.push_back((*run.segment)[c].landmarks);
      teach_replay::SegmentReplayer replayer(*run.config);
      replayer.set_segment(segment);
      std::vector<double> ms, cpu;
      double active = 0;
      for (long r = 0; r < repeats; ++r) {
        for (std::size_t i = 0; i < n; ++i) {
          const double d = run.fixed_distance ? 0.5 * (*run.segment)[0].length_m : static_cast<double>(i) * d_step;
          const auto w0 = teach_replay::Clock::now();
          const double c0 = thread_cpu_ms();
          const auto result = replayer.process(repeat_frames[i], d);
          active += result.active_landmarks;
          cpu.push_back(thread_cpu_ms() - c0);
          ms.push_back(std::chrono::duration<double, std::milli>(teach_replay::Clock::now() - w0).count());
          if (result.mode.total_votes < 0) std::cerr << "";  // keep the estimate from being optimised away
        }
      }
      json[run.name] = {{"active_landmarks_mean", active / static_cast<double>(ms.size())},
                        {"replay_wall", json_stats(stats(ms))},
                        {"replay_cpu", json_stats(stats(cpu))}};
      std::cerr << run.name << " done\n";
    }
    std::cout << cli::to_text(json);
    if (!o.json.empty()) cli::write_json(o.json, json);
    return cli::kExitOk;
  }
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_bench_replay",
               "Per-frame cost of features::FramePipeline::process() (extract_cpu) and SegmentReplayer::process() at\n"
               "1024x384 with ~1000 STAR+BRIEF features, one thread, against (a) the full taught segment and (b) ~N\n"
               "landmarks all active.");
  Options o;
  add_flags(app, o);
  return app.run(argc, argv, [&] { return run(o); });
}
