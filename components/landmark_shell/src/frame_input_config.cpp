#include "exabot/landmark_shell/frame_input_config.hpp"

#include "exabot/features/features.hpp"

namespace exabot::landmark_shell {

const config::ParamTable<FrameInputConfig>& frame_input_table() {
  // The 32-byte binary descriptors the landmark cores match (Hamming, 256 bits).
  static const std::vector<std::string> kBinary32 = {"brief", "grief", "grief_vote", "orb"};
  static const auto table =
      config::ParamTable<FrameInputConfig>()
          .add("detector", [](auto& c) -> auto& { return c.detector; },
               ParamInfo("", "keypoint detector (thesis: STAR); replay: must match the map's")
                   .one_of(features::detector_names()))
          .add("extractor", [](auto& c) -> auto& { return c.extractor; },
               ParamInfo("", "32-byte binary descriptor of channel 0 (thesis: BRIEF); replay: must match the map's")
                   .one_of(kBinary32))
          .add("extractor2", [](auto& c) -> auto& { return c.extractor2; },
               ParamInfo("", "second descriptor channel at the same keypoints, its votes in the same histogram "
                             "(none: one channel, thesis; seasonal profile: grief_vote); replay: must match the map's")
                   .one_of([] {
                     std::vector<std::string> v{"none"};
                     v.insert(v.end(), kBinary32.begin(), kBinary32.end());
                     return v;
                   }()))
          .add("max_features", [](auto& c) -> auto& { return c.max_features; },
               {"", "strongest keypoints kept per frame", 1, 100000})
          .add("clahe_clip", [](auto& c) -> auto& { return c.clahe_clip; },
               {"", "OpenCV CLAHE clip limit applied before detection (0: off, thesis; seasonal profile: 4)", 0.0,
                100.0})
          .add("clahe_tiles", [](auto& c) -> auto& { return c.clahe_tiles; }, {"", "CLAHE grid: tiles x tiles", 1, 64})
          .add("odom_wait_ms", [](auto& c) -> auto& { return c.odom_wait_ms; },
               {"ms", "how long a frame newer than the latest odometry waits for it (shells only)", 0.0, 2000.0})
          .check([](const FrameInputConfig& c) {
            if (c.extractor2 == c.extractor) {
              throw config::ConfigError("extractor2", "'" + c.extractor2 + "' is already the first channel");
            }
          });
  return table;
}

void FrameInputConfig::validate() const { frame_input_table().validate(*this); }

std::vector<std::string> FrameInputConfig::extractors() const {
  std::vector<std::string> out{extractor};
  if (extractor2 != "none") out.push_back(extractor2);
  return out;
}

features::FramePipelineConfig FrameInputConfig::pipeline_config() const {
  features::FramePipelineConfig pc;
  pc.detector = detector;
  pc.extractors = extractors();
  pc.max_features = max_features;
  pc.clahe_clip = clahe_clip;
  pc.clahe_tiles = clahe_tiles;
  return pc;
}

}  // namespace exabot::landmark_shell
