# Landmark confidence threshold of the hybrid mission (issue 13), written by exabot_feature_eval
# --calibrate-threshold (tools/feature_eval/README.md). The landmark_navigator's status confidence
# (teach_replay::status_confidence: window votes / all votes, 0 without a mode) below `value` makes
# the mission slow down, then give up; its parameter landmark_min_confidence defaults to `value`.
# Valid for the navigator configuration below only.
value: 0.189
accept: confidence >= value
rule: largest threshold accepting (confidence >= threshold) at least 95 % of the correct estimates, rounded down to 0.001
dataset: stromovka
dataset_dir: ../shared/data/stromovka
tolerance_px: 35
counts:
  comparisons: 660
  correct: 544
  incorrect: 116
  no_mode: 0
  accepted: {comparisons: 551, correct: 517, incorrect: 34, no_mode: 0}
  rejected: {comparisons: 109, correct: 27, incorrect: 82, no_mode: 0}
date: 2026-12-18
command: "build/bin/exabot_feature_eval --dataset ../shared/data/stromovka --detector star --extractor brief --method vote --features 1000 --set vote_weight=none --set weight_exponent=1 --set vertical_bin_width_px=0 --set peak_by_window=false --threads 2 --calibrate-threshold params/calibration/landmark_confidence.yaml --json tools/feature_eval/results/stromovka_landmark_confidence_calibration.json"
configuration:
  detector: star
  extractor: brief
  extractor2: none
  max_features: 1000
  clahe_clip: 0
  clahe_tiles: 8
  ratio: 0.8
  histogram_bins: 31
  bin_width_px: 20
  mode_window_px: 30
  vertical_bin_width_px: 0
  vertical_bins: 15
  peak_by_window: false
  min_votes: 1
  min_landmark_count: 1
  max_vertical_difference_px: -1
  visibility_margin_m: 0
  vote_weight: none
  weight_exponent: 1
  second_peak_separation_px: 60
  frame_budget_ms: 0
  deadline_check_interval: 16
