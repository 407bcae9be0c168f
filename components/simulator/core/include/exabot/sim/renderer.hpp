#pragma once
// Software renderer of a World for a PinholeCamera: per-pixel ray casting against the ground
// plane (rays precomputed per camera; texture lookup in world coordinates, bilinear on a mip
// level chosen by the pixel's ground footprint) and, per azimuth bin, 2.5D ray casting against
// the vertical objects; sky with a photographic backdrop; then light (brightness, contrast,
// colour temperature, baked sun shadows, moving cloud shadows), vignetting and Gaussian noise.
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
  // 40 m x 40 m park at 2 cm). Throws ConfigError for an invalid camera.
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
    float backdrop_v;              // 0..1 row of the backdrop (top = 0); < 0: sky gradient
    std::uint16_t bin;             // azimuth bin
    std::uint16_t vignette;        // brightness factor, 256 = unchanged
  };
  struct GroundMaterial {
    const Texture* texture;
    float texels_per_m;   // at level 0
    float log2_texel_m;   // log2 of one level-0 texel in metres
    bool is_path;
  };
  struct ObjectMaterial {
    const Texture* texture;
    double tile_width_m;   // metres per texture repetition horizontally
    double log2_texel_m;   // log2 of one level-0 texel (geometric mean of both axes)
  };
  struct Hit {
    float range_m;      // horizontal distance from the optical centre
    float s_m;          // horizontal texture coordinate along the object
    std::int32_t object;
    std::int32_t level;  // mip level
  };
  static constexpr int kMaxHitsPerBin = 6;  // nearest objects kept per azimuth bin

  void precompute_rays();
  void rasterise_ground();
  void cast_bins(const cv::Point3d& centre, double yaw_rad);
  void make_light_lut(double time_s);
  float cloud_factor(float x_m, float y_m, float time_s) const;

  World world_;
  PinholeCamera camera_;
  std::uint64_t seed_;

  std::vector<PixelRay> rays_;
  std::vector<cv::Vec3b> sky_bgr_;      // sky gradient colour per pixel
  std::vector<GroundMaterial> ground_materials_;  // [0] base ground, [i+1] region i
  std::vector<ObjectMaterial> object_materials_;
  int backdrop_level_ = 0;
  std::vector<float> bin_azimuth_rad_;  // robot-frame azimuth of each bin
  std::vector<Hit> hits_;               // kMaxHitsPerBin per bin, sorted by range
  std::vector<std::uint8_t> hit_count_;

  int map_cols_ = 0, map_rows_ = 0;
  struct MapCell {
    std::uint8_t region;  // region index + 1 (0 = base ground)
    std::uint8_t shade;   // baked sun shadow, 255 = full light
  };
  std::vector<MapCell> map_;  // row-major, map_rows_ x map_cols_, one lookup per pixel
  bool has_shadows_ = false;
  std::vector<float> clouds_;             // periodic smooth noise, kCloudSize^2
  static constexpr int kCloudSize = 64;

  std::uint8_t lut_[3][256]{};
  std::vector<std::int8_t> noise_table_;  // 65536 samples of N(0, noise.sigma), grey levels
};

}  // namespace exabot::sim
