#pragma once
// Software renderer of a World for a PinholeCamera: per-pixel ray casting against the ground
// plane (rays precomputed per camera; texture lookup in world coordinates, bilinear on a mip
// level chosen by the pixel's ground footprint) and, per azimuth bin, 2.5D ray casting against
// the vertical objects; sky with a photographic backdrop; then light (brightness, contrast,
// colour temperature, baked sun shadows, moving cloud shadows), vignetting and noise.
//
// Deterministic: the output depends only on (world, camera, seed, pose, time_s, frame_index).
// render() allocates only when the output images change size. Middleware-free.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "exabot/sim/camera.hpp"
#include "exabot/sim/world.hpp"

namespace exabot::sim {

// What the rendered pixels saw, for tests and statistics.
struct RenderStats {
  int ground_px = 0;
  int path_px = 0;
  int object_px = 0;
  int sky_px = 0;
};

enum class RenderStatus {
  kOk,
  kBadPose,  // non-finite pose or time; outputs untouched
};

class Renderer {
 public:
  // Precomputes the camera rays and rasterises the world's ground (a few ms to ~100 ms for a
  // 40 m x 40 m park at 2 cm). Throws CameraConfigError for an invalid camera.
  Renderer(World world, const CameraConfig& camera, std::uint64_t seed = 1);

  // Renders the view from robot `pose` at simulated time `time_s` into `bgr` (CV_8UC3, camera
  // size) and, when `path_mask` is not null, the path mask (CV_8UC1: 255 where the pixel sees
  // ground labelled path, 0 elsewhere; noise-free, before lighting). `frame_index` seeds the
  // camera noise of this frame.
  RenderStatus render(const Pose2D& pose, double time_s, std::uint64_t frame_index, cv::Mat& bgr,
                      cv::Mat* path_mask = nullptr, RenderStats* stats = nullptr);

  const PinholeCamera& camera() const { return camera_; }
  const World& world() const { return world_; }

  // Rasterised ground label at a world point (the map the renderer samples; outside bounds the
  // base ground's label).
  GroundLabel ground_label_at(double x_m, double y_m) const;

 private:
  struct PixelRay {
    float ground_x_m, ground_y_m;  // ground hit relative to the optical centre, robot frame
    float ground_range_m;          // horizontal distance to the ground hit (inf: no hit)
    float log2_footprint;          // log2 of the ground footprint of the pixel (m)
    float slope;                   // dz / |horizontal direction|
    std::uint16_t bin;             // azimuth bin
    std::int16_t backdrop_row;     // row in backdrop texture space (-1: sky gradient)
    std::uint8_t vignette;         // 0..255 brightness factor /255
  };
  struct Hit {
    float range_m;      // horizontal distance from the optical centre
    float s_m;          // horizontal texture coordinate along the object
    std::int32_t object;
    std::int32_t level;  // mip level
  };
  static constexpr int kMaxHitsPerBin = 4;

  void precompute_rays();
  void rasterise_ground();
  void cast_bins(const cv::Point3d& centre, double yaw_rad);
  void make_light_lut(double time_s);
  float cloud_factor(double x_m, double y_m, double time_s) const;

  World world_;
  PinholeCamera camera_;
  std::uint64_t seed_;

  std::vector<PixelRay> rays_;
  std::vector<float> bin_azimuth_rad_;  // robot-frame azimuth of each bin
  std::vector<Hit> hits_;               // kMaxHitsPerBin per bin, sorted by range
  std::vector<std::uint8_t> hit_count_;

  int map_cols_ = 0, map_rows_ = 0;
  std::vector<std::uint8_t> map_region_;  // region index + 1 (0 = base ground)
  std::vector<std::uint8_t> map_shade_;   // baked sun shadow, 255 = full light
  std::vector<float> clouds_;             // periodic smooth noise, kCloudSize^2
  static constexpr int kCloudSize = 64;

  std::uint8_t lut_[3][256]{};
  std::vector<float> backdrop_width_px_;  // total width of the backdrop panorama (level 0)
  int backdrop_height_px_ = 0;
};

}  // namespace exabot::sim
