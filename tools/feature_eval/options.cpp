#include "options.hpp"

#include "exabot/features/features.hpp"
#include "voting.hpp"

namespace exabot::feature_eval {

void add_flags(cli::App& app, Options& o) {
  auto& r = app.root();
  r.add_option("--dataset", o.dataset,
               "folder laid out like shared/data/stromovka (images/MMLL.png, ground_truth/location_L.txt): all "
               "ordered month pairs per location")
      ->type_name("DIR");
  r.add_option("--pairs-dataset", o.pairs_dataset,
               "folder laid out like shared/data/season_pair: frame i of season_00 against frame i of season_01 "
               "(truth: season_01/displacements.txt)")
      ->type_name("DIR");
  cli::add_choice(r, "--detector", o.detector, "NAME", "keypoint detector (default star)", features::detector_names());
  cli::add_extractor_flag(r, o.extractor, features::extractor_names(), "descriptor (default brief)");
  cli::add_choice(r, "--method", o.method, "M",
                  "histogram (default, thesis 6.10.3), epipolar (6.10.2) or vote (the teach_replay core's 2-D windowed "
                  "voting with soft ratio weights and a confidence score; with --cross-validate a failure threshold on "
                  "the confidence is calibrated per fold on the training locations only)",
                  {"histogram", "epipolar", "vote"});
  cli::add_features_flag(r, o.features, "strongest detections per image (default 1000)");
  cli::add_number(r, "--tolerance-px", o.tolerance_px, "PX", "an estimate within PX of the truth is correct (default 35)")
      ->check(cli::in_range(0.0f, 10000.0f));
  cli::add_set_flag(r, o.sets,
                    "set a voting parameter (the landmark_navigator's key, e.g. vote_weight=none; --describe lists "
                    "them) after the flags; repeatable, in order");
  cli::add_describe_flag(r, o.describe,
                         "print every voting parameter (flags and --set applied) with its default, range, unit and "
                         "description, then exit");
  // Short names for replay_table() keys (--set reaches every key).
  o.aliases.add(r, "--ratio", "R", "ratio", "ratio test, (0, 1] (default 0.8; also histogram/epipolar)");
  cli::add_number(r, "--e", o.e, "E", "histogram voting margin: failure when h_max <= h_sec + E (default 2)")
      ->check(cli::in_range(0, 1000));
  o.aliases.add(r, "--bin-width", "PX", "bin_width_px",
            "histogram bin width (default 20; histogram/epipolar: a whole number 1..512)");
  r.add_flag("--cross-check", o.cross_check, "keep only mutual nearest neighbours");
  o.aliases.add(r, "--max-dy", "PX", "max_vertical_difference_px",
            "vertical-difference limit for matches (default: none)");
  r.add_option("--grief-pairs", o.grief_pairs, "pair set for --extractor grief (default: the shipped set)")
      ->type_name("FILE");
  r.add_flag("--cross-validate", o.cross_validate,
             "leave-one-location-out: with --extractor grief each location is scored with a pair set evolved "
             "without it; with --method vote also --extractor brief (a failure threshold per fold, nothing evolved)");
  cli::add_number(r, "--generations", o.generations, "G", "GRIEF generations per fold (default 250)")
      ->check(cli::in_range(1, 100000));
  cli::add_number(r, "--calibrate-e", o.calibrate_pct, "PCT",
                  "with --cross-validate: choose e per fold on the training locations so that at most PCT/2 % of "
                  "their comparisons are incorrect")
      ->check(cli::in_range(0.0f, 100.0f));
  o.aliases.add(r, "--weight-exponent", "W",
            "weight_exponent", "vote: soft ratio weight (1-d1/d2)^W (default 0.5; unit weights: --set vote_weight=none)");
  o.aliases.add(r, "--vertical-bin-px", "PX", "vertical_bin_width_px", "vote: vertical bin (default 20, 0 = 1-D voting)");
  o.aliases.add(r, "--separation-px", "PX", "second_peak_separation_px", "vote: second peak distance (default 60)");
  std::vector<std::string> confidences;
  for (const Confidence c : all_confidences()) confidences.push_back(confidence_name(c));
  confidences.push_back("auto");
  cli::add_choice(r, "--confidence", o.confidence, "KIND",
                  "vote: confidence score (default auto: per fold, the score keeping most training comparisons)",
                  confidences);
  cli::add_number(r, "--max-train-incorrect", o.max_train_incorrect_pct, "PCT",
                  "vote: the threshold keeps training incorrect <= PCT % (default 0.5)")
      ->check(cli::in_range(0.0f, 100.0f));
  r.add_flag("--with-brief", o.with_brief, "vote, grief: also BRIEF votes in the same histogram");
  r.add_flag("--config-grid", o.config_grid,
             "vote --cross-validate: each fold also picks the voting configuration from a fixed grid (CLAHE 0/4, "
             "1000/3000 features, ratio 0.8/1.0, 1-D/2-D, exponent 0/0.5) on its training locations (grief: chosen "
             "with BRIEF votes, then the pairs are evolved and voted in that configuration)");
  cli::add_number(r, "--clahe", o.clahe, "CLIP", "OpenCV CLAHE on every grey image first (0 = off, default)")
      ->check(cli::in_range(0.0, 1000.0));
  cli::add_number(r, "--clahe-tiles", o.clahe_tiles, "N", "CLAHE grid N x N, 1..64 (default 8)")
      ->check(cli::in_range(1, 64));
  r.add_flag("--all", o.all, "every detector/descriptor pair of the thesis' table");
  r.add_flag("--no-sweep", o.no_sweep, "skip by_features (success rate for 100..1600 features)");
  cli::add_threads_flag(r, o.threads, "worker threads for matching (default 2)");
  cli::add_json_flag(r, o.json);
  cli::add_number(r, "--two-way", o.two_way_px, "PX",
                  "vote: accept a comparison only when the reverse comparison (same two images, swapped) estimates "
                  "the opposite shift within PX (e.g. the tolerance, 35); with --cross-validate also in training")
      ->check(cli::in_range(0.0f, 10000.0f));
  r.add_option("--dump", o.dump,
               "vote --cross-validate: one line per held-out comparison (query, train, truth, estimate, confidence, "
               "accepted), written atomically")
      ->type_name("FILE");
  r.add_option("--calibrate-threshold", o.calibrate_threshold,
               "vote: choose the landmark confidence threshold on this data set (the largest one accepting at least "
               "95 % of the correct estimates, confidence = the navigator's status confidence) and write it, with "
               "its counts, the configuration and the command, as YAML to FILE (atomically)")
      ->type_name("FILE");
  r.add_option("--threshold-file", o.threshold_file,
               "vote: apply the threshold of FILE (written by --calibrate-threshold with the same configuration): "
               "accepted / rejected counts and the rates among each")
      ->type_name("FILE");
  app.footer(
      "Results (Markdown table) on stdout, progress on stderr.\n"
      "Exit status: 0 done, 1 failed (data set or file error), 2 usage error.");
}

void resolve(Options& o) {
  const auto& table = teach_replay::replay_table();
  o.vote = vote_defaults();
  try {
    o.aliases.apply([&](const cli::ParamAliases::Alias& a, const std::string& value) {
      try {
        table.set_text(o.vote, a.key, value);
      } catch (const config::ConfigError& e) {
        throw cli::UsageError(a.option->get_name() + ": " + e.reason() + " (parameter " + a.key + ")");
      }
    });
    for (const std::string& s : o.sets) table.set_assignment(o.vote, s);
    table.validate(o.vote);
  } catch (const config::ConfigError& e) {
    throw cli::UsageError("--set " + e.field() + ": " + e.reason());
  }
}

void check(const Options& o) {
  const float bin = o.vote.bin_width_px;
  if (o.method != "vote" && (bin != static_cast<float>(static_cast<int>(bin)) || bin < 1.0f || bin > 512.0f)) {
    throw cli::UsageError("--bin-width: histogram/epipolar need a whole number 1..512");
  }
  if (o.dataset.empty() == o.pairs_dataset.empty()) {
    throw cli::UsageError("give exactly one of --dataset DIR or --pairs-dataset DIR");
  }
  if (o.cross_validate && o.extractor != "grief" && !(o.method == "vote" && o.extractor == "brief")) {
    throw cli::UsageError("--cross-validate needs --extractor grief (or brief with --method vote)");
  }
  if (o.config_grid && (o.method != "vote" || !o.cross_validate || o.clahe > 0.0 || o.with_brief)) {
    throw cli::UsageError("--config-grid needs --method vote --cross-validate and no --clahe or --with-brief");
  }
  if (!o.dump.empty() && (o.method != "vote" || !o.cross_validate)) {
    throw cli::UsageError("--dump needs --method vote --cross-validate");
  }
  if (o.two_way_px >= 0.0f && o.method != "vote") throw cli::UsageError("--two-way needs --method vote");
  if (o.method == "vote" && !o.cross_validate && o.all) throw cli::UsageError("--method vote does not combine with --all");
  if (!o.calibrate_threshold.empty() || !o.threshold_file.empty()) {
    if (!o.calibrate_threshold.empty() && !o.threshold_file.empty()) {
      throw cli::UsageError("--calibrate-threshold and --threshold-file do not combine");
    }
    const char* flag = o.calibrate_threshold.empty() ? "--threshold-file" : "--calibrate-threshold";
    if (o.method != "vote" || o.cross_validate || o.two_way_px >= 0.0f || o.all) {
      throw cli::UsageError(std::string(flag) + " needs --method vote without --cross-validate, --two-way or --all");
    }
  }
  if (o.cross_validate && !o.pairs_dataset.empty()) {
    throw cli::UsageError("--cross-validate needs a --dataset with several locations");
  }
}

}  // namespace exabot::feature_eval

namespace exabot::feature_eval {

std::vector<std::pair<std::string, std::string>> navigator_configuration(const Options& o) {
  std::vector<std::pair<std::string, std::string>> c = {
      {"detector", o.detector},
      {"extractor", o.extractor},
      {"extractor2", "none"},  // one descriptor channel
      {"max_features", std::to_string(o.features)},
      {"clahe_clip", param_to_string(ParamValue(o.clahe))},
      {"clahe_tiles", std::to_string(o.clahe_tiles)}};
  for (const auto& d : teach_replay::replay_table().describe(o.vote)) c.emplace_back(d.name, param_to_string(d.value));
  return c;
}

}  // namespace exabot::feature_eval
