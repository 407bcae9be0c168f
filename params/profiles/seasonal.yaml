# The validated seasonal configuration (issue 5 / 12): two descriptor channels (BRIEF and the
# grief_vote GRIEF set) at the same 3000 STAR keypoints of CLAHE images, a keyframe map, 2-D
# soft-ratio voting with the ratio test off in replay. season_pair within 35 px: 0.901
# (development-set number: season_pair was used to choose the keyframe map; see
# tools/replay_eval/README.md). exabot_replay_eval reads this file by default.
# Teach with keyframe_spacing_m = 2 x the navigator's visibility_margin_m.
landmark_mapper:
  detector: star
  extractor: brief
  extractor2: grief_vote
  max_features: 3000
  clahe_clip: 4.0
  clahe_tiles: 8
  ratio: 0.8
  track_landmarks: false
  keyframe_spacing_m: 0.2
landmark_navigator:
  detector: star
  extractor: brief
  extractor2: grief_vote
  max_features: 3000
  clahe_clip: 4.0
  clahe_tiles: 8
  ratio: 1.0
  vertical_bin_width_px: 20.0
  peak_by_window: true
  vote_weight: ratio
  weight_exponent: 0.5
  visibility_margin_m: 0.1
