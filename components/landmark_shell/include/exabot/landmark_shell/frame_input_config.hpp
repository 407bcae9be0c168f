#pragma once
// The feature-input parameters both landmark shells share (landmark_mapper teaches,
// landmark_navigator replays) and their one table, middleware-free (target
// exabot_landmark_input_config: exabot_config + exabot_features, no DDS), so that tools load the
// same keys from a profile (frame_input_table().set_text) and build the same pipeline.
#include <string>
#include <vector>

#include "exabot/config/param_table.hpp"
#include "exabot/features/frame_pipeline.hpp"

namespace exabot::landmark_shell {

struct FrameInputConfig {
  std::string detector = "star";    // features::make_detector() name (thesis: STAR)
  std::string extractor = "brief";  // 32-byte binary descriptor of channel 0 (thesis: BRIEF)
  std::string extractor2 = "none";  // a second channel at the same keypoints; none = one (thesis)
  int max_features = 1000;          // strongest keypoints kept per frame; [1, 100000]
  double clahe_clip = 0.0;          // CLAHE clip limit before detection; 0 = off (thesis); [0, 100]
  int clahe_tiles = 8;              // CLAHE grid: tiles x tiles; [1, 64]
  double odom_wait_ms = 100.0;      // shells: wait of a frame for the odometry covering its stamp
  void validate() const;            // frame_input_table().validate(*this)

  // The channels' extractor names: {extractor} or {extractor, extractor2}.
  std::vector<std::string> extractors() const;
  // The features::FramePipeline configuration of these settings.
  features::FramePipelineConfig pipeline_config() const;
};

// Keys: the field names ("detector", "extractor", "extractor2", "max_features", "clahe_clip",
// "clahe_tiles", "odom_wait_ms"); rule: extractor2 differs from extractor.
const config::ParamTable<FrameInputConfig>& frame_input_table();

}  // namespace exabot::landmark_shell
