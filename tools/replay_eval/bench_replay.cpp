// exabot_bench_replay: per-frame cost of the replay core (thesis Algorithm 5 + histogram
// voting) on real 1024x384 frames with ~1000 STAR+BRIEF features, one thread.
// Scenarios:
//   realistic:   a segment taught from all teach frames at 0.2 m per frame, each repeat frame
//                replayed at its distance (the active set is what the map says).
//   all_active:  a segment of about --landmarks landmarks (the first teach frames) with every
//                landmark made visible over the whole segment, so each frame matches all of
//                them: the worst case for "a segment of a few thousand landmarks".
// The features, the teach configuration and the "profile" runs' replay configuration come from
// a parameter profile (default: the shipped params/profiles/seasonal.yaml, loaded through the
// components' parameter tables as exabot_replay_eval does; --set KEY=VALUE overrides a
// landmark_navigator parameter), so the measured cost is the shipped configuration's. The
// "thesis" runs replay the same segment with ReplayConfig{} (the thesis' voting).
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
  int landmarks = 3000, passes = 3, frames = 101;
  std::string profile = "seasonal";
  std::vector<std::string> sets;
};

void add_flags(cli::App& app, Options& o) {
  auto& r = app.root();
  r.add_option("--data", o.data, "season_pair folder (default: EXABOT_SHARED_DIR/data/season_pair)")->type_name("DIR");
  cli::add_number(r, "--landmarks", o.landmarks, "N", "size of the all-active segment (default 3000)")
      ->check(cli::in_range(1, 10000000));
  cli::add_passes_flag(r, o.passes, "passes over the repeat frames (default 3)");
  cli::add_number(r, "--frames", o.frames, "N", "frames used per run (default 101)")->check(cli::in_range(1, 1000000));
  cli::add_profile_flag(r, o.profile,
                        "parameter profile of the features, the teach map and the \"profile\" runs (default seasonal: "
                        "the shipped configuration): params/profiles/NAME.yaml, or a path ending in .yaml");
  cli::add_set_flag(r, o.sets,
                    "override a landmark_navigator parameter after the profile (same key as the component's); "
                    "repeatable, in order");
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
    const long landmarks_target = o.landmarks, repeats = o.passes, max_frames = o.frames;
    replay_eval::Settings settings = replay_eval::load_settings(replay_eval::profile_file(o.profile));
    replay_eval::apply_assignments(settings, o.sets);
    replay_eval::validate_settings(settings);
    const features::FramePipelineConfig pipeline_config = replay_eval::pipeline_config(settings);
    const bool track_landmarks = settings.teach.track_landmarks;
    cv::setNumThreads(1);
    const auto teach_paths = replay_eval::list_frames(data / "season_00");
    const auto repeat_paths = replay_eval::list_frames(data / "season_01");
    const std::size_t n = std::min({teach_paths.size(), repeat_paths.size(), static_cast<std::size_t>(max_frames)});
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
      teach_replay::SegmentTeacher teacher(settings.teach);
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

    const teach_replay::ReplayConfig thesis;
    const teach_replay::ReplayConfig& profile = settings.navigator.replay;
    struct Run {
      const char* name;
      const std::vector<maps::LandmarkSegment>* segment;
      const teach_replay::ReplayConfig* config;
      bool fixed_distance;
    };
    const Run runs[] = {{"realistic_thesis", &full, &thesis, false},
                        {"realistic_profile", &full, &profile, false},
                        {"all_active_thesis", &all_active, &thesis, true},
                        {"all_active_profile", &all_active, &profile, true}};
    cli::OrderedJson json;
    json["benchmark"] = "exabot_bench_replay";
    json["image"] = std::to_string(size.width) + "x" + std::to_string(size.height);
    json["threads"] = 1;
    json["frames"] = n;
    json["passes"] = repeats;
    json["features"] = pipeline.channel_name(0) + (channels > 1 ? "+" + pipeline.channel_name(1) : "");
    json["profile"] = o.profile;
    json["set"] = o.sets;
    json["max_features"] = pipeline_config.max_features;
    json["clahe_clip"] = pipeline_config.clahe_clip;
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
               "1024x384 with the features of a parameter profile (default seasonal), one thread, against (a) the full\n"
               "taught segment and (b) ~N landmarks all active; replay with the profile's and the thesis' voting.");
  Options o;
  add_flags(app, o);
  return app.run(argc, argv, [&] { return run(o); });
}
