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
#include <sstream>
#include <string>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "exabot/features/frame_pipeline.hpp"
#include "exabot/teach_replay/replayer.hpp"
#include "exabot/teach_replay/teacher.hpp"
#include "replay_common.hpp"

namespace fs = std::filesystem;
using namespace exabot;

namespace {

constexpr const char* kHelp = R"(usage: exabot_bench_replay [options]

Per-frame cost of features::FramePipeline::process() (extract_cpu) and SegmentReplayer::process()
at 1024x384 with ~1000 STAR+BRIEF features, one thread, against (a) the full taught segment and
(b) ~N landmarks all active.

options:
  --data DIR        season_pair folder (default: EXABOT_SHARED_DIR/data/season_pair)
  --landmarks N     size of the all-active segment (default 3000)
  --repeats R       passes over the repeat frames (default 3)
  --frames F        frames used per run (default 101)
  --max-features N  strongest keypoints per frame (default 1000)
  --extractor NAME  descriptor (default brief); --extractor2 NAME adds a second channel at the
                    same keypoints (one segment of both channels, one SegmentReplayer, one
                    histogram: the navigator's path)
  --clahe CLIP      CLAHE before detection (default 0 = off); --clahe-tiles N (default 8)
  --replay-ratio R  ratio test of the "extended" runs (default 0.8; teach stays 0.8)
  --vote-weight W   vote weights of the "extended" runs: none (default) | ratio;
                    --weight-exponent G (default 1)
  --no-tracking     teach the full segment as a keyframe map (TeachConfig::track_landmarks
                    false; the all-active segment stays tracked)
  --json FILE       also write the JSON there (atomically)
  --help            this text
)";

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

std::string json_stats(const Stats& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "{\"mean_ms\": %.3f, \"median_ms\": %.3f, \"p95_ms\": %.3f, \"max_ms\": %.3f}", s.mean,
                s.median, s.p95, s.max);
  return buf;
}

// CPU time of this thread: on a loaded 2-core machine wall time includes waiting for the
// core; CPU time is what the frame costs.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

long parse_count(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || n <= 0) throw replay_eval::UsageError(flag + ": '" + v + "' is not a positive integer");
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    fs::path data = fs::path(EXABOT_SHARED_DIR) / "data" / "season_pair";
    fs::path json_file;
    long landmarks_target = 3000, repeats = 3, max_frames = 101, max_features = 1000;
    std::string extractor_name = "brief", extractor2_name;
    features::FramePipelineConfig pipeline_config;
    float extended_ratio = 0.8F;
    std::string vote_weight = "none";
    float weight_exponent = 1.0F;
    bool track_landmarks = true;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--help" || a == "-h") {
        std::cout << kHelp;
        return 0;
      }
      if (a == "--no-tracking") {
        track_landmarks = false;
        continue;
      }
      if (i + 1 >= argc) throw replay_eval::UsageError(a + ": missing value (see --help)");
      const std::string v = argv[++i];
      if (a == "--data") data = v;
      else if (a == "--json") json_file = v;
      else if (a == "--landmarks") landmarks_target = parse_count(a, v);
      else if (a == "--repeats") repeats = parse_count(a, v);
      else if (a == "--frames") max_frames = parse_count(a, v);
      else if (a == "--max-features") max_features = parse_count(a, v);
      else if (a == "--extractor") extractor_name = v;
      else if (a == "--extractor2") extractor2_name = v;
      else if (a == "--clahe") pipeline_config.clahe_clip = std::strtod(v.c_str(), nullptr);
      else if (a == "--clahe-tiles") pipeline_config.clahe_tiles = static_cast<int>(parse_count(a, v));
      else if (a == "--vote-weight") vote_weight = v;
      else if (a == "--weight-exponent") weight_exponent = static_cast<float>(std::strtod(v.c_str(), nullptr));
      else if (a == "--replay-ratio") extended_ratio = static_cast<float>(std::strtod(v.c_str(), nullptr));
      else throw replay_eval::UsageError("unknown option '" + a + "' (see --help)");
    }
    cv::setNumThreads(1);
    const auto teach_paths = replay_eval::list_frames(data / "season_00");
    const auto repeat_paths = replay_eval::list_frames(data / "season_01");
    const std::size_t n = std::min({teach_paths.size(), repeat_paths.size(), static_cast<std::size_t>(max_frames)});
    pipeline_config.extractors = {extractor_name};
    if (!extractor2_name.empty()) pipeline_config.extractors.push_back(extractor2_name);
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
    if (!teach_replay::parse_vote_weight(vote_weight, &extended.vote_weight)) {
      throw replay_eval::UsageError("--vote-weight must be none or ratio");
    }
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
    std::ostringstream json;
    json << "{\n  \"benchmark\": \"exabot_bench_replay\",\n  \"image\": \"" << size.width << "x" << size.height
         << "\",\n  \"threads\": 1,\n  \"frames\": " << n << ",\n  \"repeats\": " << repeats
         << ",\n  \"features\": \"" << pipeline.channel_name(0) << (channels > 1 ? "+" + pipeline.channel_name(1) : "")
         << "\",\n  \"max_features\": " << max_features << ",\n  \"clahe_clip\": " << pipeline_config.clahe_clip
         << ",\n  \"extended_replay_ratio\": " << extended_ratio << ",\n  \"extended_vote_weight\": \"" << vote_weight
         << "\", \"extended_weight_exponent\": " << weight_exponent
         << ",\n  \"features_per_frame_mean\": " << feature_count / static_cast<double>(n)
         << ",\n  \"full_segment_tracked\": " << (track_landmarks ? "true" : "false")
         << ",\n  \"full_segment_landmarks\": " << full_landmarks
         << ",\n  \"all_active_landmarks\": " << all_active_landmarks
         << ",\n  \"extract_cpu\": " << json_stats(stats(extract_ms))
         << ",\n  \"teach_per_frame\": " << json_stats(stats(teach_ms));
    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) > 0) json << ",\n  \"load_average_1min\": " << load[0];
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
      json << ",\n  \"" << run.name << "\": {\"active_landmarks_mean\": "
           << active / static_cast<double>(ms.size()) << ", \"replay_wall\": " << json_stats(stats(ms))
           << ", \"replay_cpu\": " << json_stats(stats(cpu)) << "}";
      std::cerr << run.name << " done\n";
    }
    json << "\n}\n";
    std::cout << json.str();
    if (!json_file.empty()) replay_eval::write_file_atomically(json_file, json.str());
    return 0;
  } catch (const replay_eval::UsageError& e) {
    std::cerr << "exabot_bench_replay: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "exabot_bench_replay: " << e.what() << "\n";
    return 1;
  }
}
