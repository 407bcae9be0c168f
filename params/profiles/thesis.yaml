# The thesis' settings (De Cristóforis 2013, 5.3.3-5.3.5 and Ch. 6): 1000 STAR + BRIEF-32
# features, landmark tracking, ratio test 0.8 in teach and replay, 1-D histogram of 31 x 20 px,
# mode window 30 px, unit votes. season_pair within 35 px: 0.594 (tools/replay_eval/README.md).
landmark_mapper:
  detector: star
  extractor: brief
  extractor2: none
  max_features: 1000
  clahe_clip: 0.0
  clahe_tiles: 8
  ratio: 0.8
  track_landmarks: true
  keyframe_spacing_m: 0.0
landmark_navigator:
  detector: star
  extractor: brief
  extractor2: none
  max_features: 1000
  clahe_clip: 0.0
  clahe_tiles: 8
  ratio: 0.8
  histogram_bins: 31
  bin_width_px: 20.0
  mode_window_px: 30.0
  vertical_bin_width_px: 0.0
  peak_by_window: false
  vote_weight: none
  weight_exponent: 1.0
  visibility_margin_m: 0.0
