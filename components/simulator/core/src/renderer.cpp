#include "exabot/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace exabot::sim {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// floor() for the inner loops: without SSE4.1 std::floor is a slow sequence or a call.
inline std::int64_t fast_floor(float x) {
  const auto i = static_cast<std::int64_t>(x);
  return i - (x < static_cast<float>(i) ? 1 : 0);
}

int clamp_level(double level, const Texture& t) {
  const int last = static_cast<int>(t.levels.size()) - 1;
  return std::clamp(static_cast<int>(std::lround(level)), 0, last);
}

// Bilinear lookup with wrap-around in both axes (power-of-two sides). u, v in texels of the
// given level; texel centres at integer + 0.5. Writes B, G, R as 0..255.
inline void sample_wrap(const cv::Mat& img, float u, float v, int out[3]) {
  u -= 0.5f;
  v -= 0.5f;
  const std::int64_t iu = fast_floor(u);
  const std::int64_t iv = fast_floor(v);
  const int wu = static_cast<int>((u - static_cast<float>(iu)) * 256.0f);
  const int wv = static_cast<int>((v - static_cast<float>(iv)) * 256.0f);
  const int mask_x = img.cols - 1;
  const int mask_y = img.rows - 1;
  // Large world coordinates stay exact in int64 before masking.
  const int x0 = static_cast<int>(iu & mask_x);
  const int y0 = static_cast<int>(iv & mask_y);
  const int x1 = (x0 + 1) & mask_x;
  const int y1 = (y0 + 1) & mask_y;
  const uchar* r0 = img.ptr<uchar>(y0);
  const uchar* r1 = img.ptr<uchar>(y1);
  const uchar* a = r0 + 3 * x0;
  const uchar* b = r0 + 3 * x1;
  const uchar* c = r1 + 3 * x0;
  const uchar* d = r1 + 3 * x1;
  for (int ch = 0; ch < 3; ++ch) {
    const int top = a[ch] * (256 - wu) + b[ch] * wu;
    const int bottom = c[ch] * (256 - wu) + d[ch] * wu;
    out[ch] = (top * (256 - wv) + bottom * wv) >> 16;
  }
}

// Same, wrapping horizontally and clamping vertically (objects and backdrop: the texture
// spans bottom..top exactly once).
inline void sample_wrap_x_clamp_y(const cv::Mat& img, float u, float v, int out[3]) {
  v = std::clamp(v, 0.5f, static_cast<float>(img.rows) - 0.5f);
  u -= 0.5f;
  v -= 0.5f;
  const std::int64_t iu = fast_floor(u);
  const int y0 = static_cast<int>(v);  // v >= 0 here
  const int wu = static_cast<int>((u - static_cast<float>(iu)) * 256.0f);
  const int wv = static_cast<int>((v - static_cast<float>(y0)) * 256.0f);
  const int mask_x = img.cols - 1;
  const int x0 = static_cast<int>(iu & mask_x);
  const int x1 = (x0 + 1) & mask_x;
  const int y1 = std::min(y0 + 1, img.rows - 1);
  const uchar* r0 = img.ptr<uchar>(y0);
  const uchar* r1 = img.ptr<uchar>(y1);
  const uchar* a = r0 + 3 * x0;
  const uchar* b = r0 + 3 * x1;
  const uchar* c = r1 + 3 * x0;
  const uchar* d = r1 + 3 * x1;
  for (int ch = 0; ch < 3; ++ch) {
    const int top = a[ch] * (256 - wu) + b[ch] * wu;
    const int bottom = c[ch] * (256 - wu) + d[ch] * wu;
    out[ch] = (top * (256 - wv) + bottom * wv) >> 16;
  }
}

bool inside_quad(const cv::Point2d q[4], const cv::Point2d& p) {
  bool inside = false;
  for (int i = 0, j = 3; i < 4; j = i++) {
    if ((q[i].y > p.y) != (q[j].y > p.y)) {
      const double x = q[i].x + (p.y - q[i].y) * (q[j].x - q[i].x) / (q[j].y - q[i].y);
      if (p.x < x) {
        inside = !inside;
      }
    }
  }
  return inside;
}

double segment_distance(const cv::Point2d& p, const cv::Point2d& a, const cv::Point2d& b) {
  const cv::Point2d ab = b - a;
  const double len2 = ab.dot(ab);
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return cv::norm(p - (a + t * ab));
}

}  // namespace

Renderer::Renderer(World world, const CameraConfig& camera, std::uint64_t seed)
    : world_(std::move(world)), camera_(camera), seed_(seed) {
  ground_materials_.push_back({&world_.textures.at(static_cast<std::size_t>(world_.ground_texture)),
                               0.0f, 0.0f, world_.ground_label == GroundLabel::kPath});
  ground_materials_.back().texels_per_m =
      static_cast<float>(ground_materials_.back().texture->levels[0].cols /
                         world_.ground_texture_size_m);
  for (const GroundRegion& r : world_.regions) {
    const Texture* t = &world_.textures.at(static_cast<std::size_t>(r.texture));
    ground_materials_.push_back({t, static_cast<float>(t->levels[0].cols / r.texture_size_m), 0.0f,
                                 r.label == GroundLabel::kPath});
  }
  for (GroundMaterial& m : ground_materials_) {
    m.log2_texel_m = -std::log2(m.texels_per_m);
  }
  for (const VerticalObject& o : world_.objects) {
    const Texture* t = &world_.textures.at(static_cast<std::size_t>(o.texture));
    const double width_m = o.shape == ObjectShape::kWall ? cv::norm(o.to_m - o.from_m)
                                                         : 2.0 * M_PI * o.radius_m;
    const double tile_m = o.texture_width_m > 0 ? o.texture_width_m : width_m;
    const double texel_x = tile_m / t->levels[0].cols;
    const double texel_y = (o.top_m - o.bottom_m) / t->levels[0].rows;
    object_materials_.push_back({t, tile_m, 0.5 * std::log2(texel_x * texel_y)});
  }
  precompute_rays();
  rasterise_ground();
  // Camera noise table: 65536 samples of N(0, sigma) rounded to grey levels, by the
  // Box-Muller transform on a SplitMix64 stream (deterministic given the seed).
  noise_table_.resize(65536);
  std::uint64_t noise_seed = seed_ ^ 0x5EED0F0153ULL;
  for (std::size_t i = 0; i < noise_table_.size(); i += 2) {
    const double u1 = (static_cast<double>(splitmix64(noise_seed) >> 11) + 1.0) * (1.0 / 9007199254740993.0);
    const double u2 = static_cast<double>(splitmix64(noise_seed) >> 11) * (1.0 / 9007199254740992.0);
    const double radius = world_.noise.sigma * std::sqrt(-2.0 * std::log(u1));
    noise_table_[i] = static_cast<std::int8_t>(std::clamp(std::lround(radius * std::cos(2.0 * M_PI * u2)), -127L, 127L));
    noise_table_[i + 1] = static_cast<std::int8_t>(std::clamp(std::lround(radius * std::sin(2.0 * M_PI * u2)), -127L, 127L));
  }
  // Cloud pattern: an 8x8 lattice of random values, smoothly interpolated to 64x64, periodic.
  std::uint64_t state = seed_ ^ 0xC10D5ULL;
  constexpr int kLattice = 8;
  double lattice[kLattice][kLattice];
  for (auto& row : lattice) {
    for (double& v : row) {
      v = static_cast<double>(splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
    }
  }
  clouds_.resize(kCloudSize * kCloudSize);
  const int step = kCloudSize / kLattice;
  for (int y = 0; y < kCloudSize; ++y) {
    for (int x = 0; x < kCloudSize; ++x) {
      const int lx = x / step, ly = y / step;
      double tx = static_cast<double>(x % step) / step, ty = static_cast<double>(y % step) / step;
      tx = tx * tx * (3 - 2 * tx);
      ty = ty * ty * (3 - 2 * ty);
      const double a = lattice[ly][lx], b = lattice[ly][(lx + 1) % kLattice];
      const double c = lattice[(ly + 1) % kLattice][lx];
      const double d = lattice[(ly + 1) % kLattice][(lx + 1) % kLattice];
      const double v = (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty;
      // Sharpen into distinct clouds: 0 (clear) .. 1 (full cloud shadow).
      const double s = std::clamp((v - 0.45) / 0.25, 0.0, 1.0);
      clouds_[static_cast<std::size_t>(y * kCloudSize + x)] = static_cast<float>(s * s * (3 - 2 * s));
    }
  }
}

void Renderer::precompute_rays() {
  const CameraConfig& c = camera_.config();
  const int w = c.width_px, h = c.height_px;
  rays_.assign(static_cast<std::size_t>(w * h), PixelRay{});
  sky_bgr_.assign(static_cast<std::size_t>(w * h), cv::Vec3b());
  const double height = c.height_m;
  auto ground_point = [&](double u, double v, cv::Point2d& g) {
    const cv::Vec3d d = camera_.ray_robot(u, v);
    if (d[2] >= -1e-9) {
      return false;
    }
    const double t = height / -d[2];
    g = {t * d[0], t * d[1]};
    return true;
  };
  double az_min = 1e9, az_max = -1e9;
  std::vector<float> azimuth(rays_.size());
  const double bd_bottom = world_.sky.backdrop_bottom_rad;
  const double bd_top = world_.sky.backdrop_top_rad;
  const double cx = camera_.cx_px(), cy = camera_.cy_px();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v * w + u);
      PixelRay& r = rays_[i];
      const double uc = u + 0.5, vc = v + 0.5;
      const cv::Vec3d d = camera_.ray_robot(uc, vc);
      const double dh = std::hypot(d[0], d[1]);
      r.slope = static_cast<float>(d[2] / dh);
      azimuth[i] = static_cast<float>(std::atan2(d[1], d[0]));
      az_min = std::min(az_min, static_cast<double>(azimuth[i]));
      az_max = std::max(az_max, static_cast<double>(azimuth[i]));
      cv::Point2d g, gu, gv;
      r.ground_range_m = kInf;
      if (ground_point(uc, vc, g)) {
        const double range = std::hypot(g.x, g.y);
        if (range <= world_.max_ground_distance_m) {
          r.ground_x_m = static_cast<float>(g.x);
          r.ground_y_m = static_cast<float>(g.y);
          r.ground_range_m = static_cast<float>(range);
          // Footprint: geometric mean of the ground distances to the neighbours right and
          // below (anisotropic far away: the mean keeps texture detail but limits aliasing).
          double across = 1.0, along = 1.0;
          if (ground_point(uc + 1.0, vc, gu)) {
            across = cv::norm(gu - g);
          }
          if (ground_point(uc, vc + 1.0, gv)) {
            along = cv::norm(gv - g);
          }
          r.log2_footprint = static_cast<float>(0.5 * std::log2(std::max(1e-9, across * along)));
        }
      }
      const double elevation = std::atan2(d[2], dh);
      r.backdrop_v = -1.0f;
      if (!world_.sky.backdrop_textures.empty() && elevation >= bd_bottom && elevation <= bd_top) {
        r.backdrop_v = static_cast<float>((bd_top - elevation) / (bd_top - bd_bottom));
      }
      const double sky_t = std::clamp(elevation / 0.8, 0.0, 1.0);
      for (int ch = 0; ch < 3; ++ch) {
        sky_bgr_[i][ch] = static_cast<uchar>(std::lround(
            world_.sky.horizon_bgr[ch] * (1.0 - sky_t) + world_.sky.zenith_bgr[ch] * sky_t));
      }
      const double rr = ((uc - cx) * (uc - cx) + (vc - cy) * (vc - cy)) / (cx * cx + cy * cy);
      r.vignette = static_cast<std::uint16_t>(std::lround(256.0 * (1.0 - world_.noise.vignetting * rr)));
    }
  }
  // Azimuth bins of half a pixel: the per-bin hits stand for every pixel in the bin.
  const double step = 0.5 * (c.hfov_deg * M_PI / 180.0) / w;
  const int bins = static_cast<int>(std::ceil((az_max - az_min) / step)) + 1;
  bin_azimuth_rad_.resize(static_cast<std::size_t>(bins));
  for (int b = 0; b < bins; ++b) {
    bin_azimuth_rad_[static_cast<std::size_t>(b)] = static_cast<float>(az_min + b * step);
  }
  for (std::size_t i = 0; i < rays_.size(); ++i) {
    rays_[i].bin = static_cast<std::uint16_t>(std::lround((azimuth[i] - az_min) / step));
  }
  hits_.assign(static_cast<std::size_t>(bins * kMaxHitsPerBin), Hit{});
  hit_count_.assign(static_cast<std::size_t>(bins), 0);
  if (!world_.sky.backdrop_textures.empty()) {
    const Texture& t = world_.textures[static_cast<std::size_t>(world_.sky.backdrop_textures[0])];
    const double texel_rad =
        2.0 * M_PI / (t.levels[0].cols * static_cast<double>(world_.sky.backdrop_textures.size()));
    const double pixel_rad = (c.hfov_deg * M_PI / 180.0) / w;
    backdrop_level_ = clamp_level(std::log2(std::max(1.0, pixel_rad / texel_rad)), t);
  }
}

void Renderer::rasterise_ground() {
  const double res = world_.ground_resolution_m;
  const cv::Rect2d& b = world_.bounds_m;
  map_cols_ = static_cast<int>(std::ceil(b.width / res));
  map_rows_ = static_cast<int>(std::ceil(b.height / res));
  const std::size_t cells = static_cast<std::size_t>(map_cols_) * static_cast<std::size_t>(map_rows_);
  map_.assign(cells, MapCell{0, 255});
  // Visits the cells whose centres lie in the world box [x0, x1] x [y0, y1].
  auto for_cells = [&](double x0, double y0, double x1, double y1, auto&& fn) {
    const int c0 = std::max(0, static_cast<int>(std::floor((x0 - b.x) / res)));
    const int r0 = std::max(0, static_cast<int>(std::floor((y0 - b.y) / res)));
    const int c1 = std::min(map_cols_ - 1, static_cast<int>(std::ceil((x1 - b.x) / res)));
    const int r1 = std::min(map_rows_ - 1, static_cast<int>(std::ceil((y1 - b.y) / res)));
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        fn(static_cast<std::size_t>(r) * static_cast<std::size_t>(map_cols_) + static_cast<std::size_t>(c),
           cv::Point2d(b.x + (c + 0.5) * res, b.y + (r + 0.5) * res));
      }
    }
  };
  for (std::size_t ri = 0; ri < world_.regions.size(); ++ri) {
    const GroundRegion& g = world_.regions[ri];
    const auto id = static_cast<std::uint8_t>(ri + 1);
    if (g.shape == RegionShape::kPolyline) {
      // Per segment: the union of the segments' bands is the polyline's band.
      const double reach = 0.5 * g.width_m + g.edge_noise_m;
      const std::size_t n = g.points_m.size();
      const std::size_t segments = g.closed ? n : n - 1;
      for (std::size_t s = 0; s < segments; ++s) {
        const cv::Point2d a = g.points_m[s];
        const cv::Point2d e = g.points_m[(s + 1) % n];
        for_cells(std::min(a.x, e.x) - reach, std::min(a.y, e.y) - reach,
                  std::max(a.x, e.x) + reach, std::max(a.y, e.y) + reach,
                  [&](std::size_t idx, const cv::Point2d& p) {
                    if (segment_distance(p, a, e) <=
                        0.5 * g.width_m + edge_noise(p.x, p.y, g.edge_noise_m)) {
                      map_[idx].region = id;
                    }
                  });
      }
    } else {
      double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
      for (const cv::Point2d& p : g.points_m) {
        x0 = std::min(x0, p.x);
        y0 = std::min(y0, p.y);
        x1 = std::max(x1, p.x);
        y1 = std::max(y1, p.y);
      }
      const double m = g.edge_noise_m;
      for_cells(x0 - m, y0 - m, x1 + m, y1 + m, [&](std::size_t idx, const cv::Point2d& p) {
        if (region_contains(g, p.x, p.y)) {
          map_[idx].region = id;
        }
      });
    }
  }
  // Sun shadows of the vertical objects: each casts its base shape swept away from the sun
  // between bottom/tan(elevation) and top/tan(elevation).
  const Lighting& l = world_.light;
  has_shadows_ = l.sun_elevation_rad > 0.0 && l.shadow_darkness > 0.0;
  if (has_shadows_) {
    const auto shade = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - l.shadow_darkness)));
    const cv::Point2d away(-std::cos(l.sun_azimuth_rad), -std::sin(l.sun_azimuth_rad));
    const double inv_tan = 1.0 / std::tan(l.sun_elevation_rad);
    for (const VerticalObject& o : world_.objects) {
      const cv::Point2d near = away * (o.bottom_m * inv_tan);
      const cv::Point2d far = away * (o.top_m * inv_tan);
      if (o.shape == ObjectShape::kWall) {
        const cv::Point2d q[4] = {o.from_m + near, o.to_m + near, o.to_m + far, o.from_m + far};
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (const cv::Point2d& p : q) {
          x0 = std::min(x0, p.x);
          y0 = std::min(y0, p.y);
          x1 = std::max(x1, p.x);
          y1 = std::max(y1, p.y);
        }
        for_cells(x0, y0, x1, y1, [&](std::size_t idx, const cv::Point2d& p) {
          if (inside_quad(q, p)) {
            map_[idx].shade = shade;
          }
        });
      } else {
        const cv::Point2d a = o.center_m + near;
        const cv::Point2d e = o.center_m + far;
        const double rr = o.radius_m;
        for_cells(std::min(a.x, e.x) - rr, std::min(a.y, e.y) - rr, std::max(a.x, e.x) + rr,
                  std::max(a.y, e.y) + rr, [&](std::size_t idx, const cv::Point2d& p) {
                    if (segment_distance(p, a, e) <= rr) {
                      map_[idx].shade = shade;
                    }
                  });
      }
    }
  }
}

GroundLabel Renderer::ground_label_at(double x_m, double y_m) const {
  const double res = world_.ground_resolution_m;
  const int c = static_cast<int>(std::floor((x_m - world_.bounds_m.x) / res));
  const int r = static_cast<int>(std::floor((y_m - world_.bounds_m.y) / res));
  if (c < 0 || r < 0 || c >= map_cols_ || r >= map_rows_) {
    return world_.ground_label;
  }
  const std::uint8_t id = map_[static_cast<std::size_t>(r * map_cols_ + c)].region;
  return id == 0 ? world_.ground_label : world_.regions[id - 1u].label;
}

void Renderer::cast_bins(const cv::Point3d& centre, double yaw_rad) {
  const cv::Point2d o(centre.x, centre.y);
  const double f = camera_.focal_px();
  const std::size_t bins = bin_azimuth_rad_.size();
  for (std::size_t b = 0; b < bins; ++b) {
    const double a = yaw_rad + bin_azimuth_rad_[b];
    const cv::Point2d d(std::cos(a), std::sin(a));
    Hit* hits = &hits_[b * kMaxHitsPerBin];
    int count = 0;
    auto insert = [&](double range, double s_m, int object) {
      if (count == kMaxHitsPerBin && range >= hits[kMaxHitsPerBin - 1].range_m) {
        return;
      }
      int pos = std::min(count, kMaxHitsPerBin - 1);
      while (pos > 0 && hits[pos - 1].range_m > range) {
        hits[pos] = hits[pos - 1];
        --pos;
      }
      const ObjectMaterial& m = object_materials_[static_cast<std::size_t>(object)];
      // Pixel footprint at this range (m) against the texel size picks the mip level.
      const double level = std::log2(std::max(1e-6, range / f)) - m.log2_texel_m;
      hits[pos] = {static_cast<float>(range), static_cast<float>(s_m), object,
                   clamp_level(level, *m.texture)};
      count = std::min(count + 1, kMaxHitsPerBin);
    };
    for (std::size_t i = 0; i < world_.objects.size(); ++i) {
      const VerticalObject& obj = world_.objects[i];
      if (obj.shape == ObjectShape::kWall) {
        const cv::Point2d e = obj.to_m - obj.from_m;
        const double denom = d.x * e.y - d.y * e.x;
        if (std::abs(denom) < 1e-12) {
          continue;
        }
        const cv::Point2d w = obj.from_m - o;
        const double range = (w.x * e.y - w.y * e.x) / denom;
        const double s = (w.x * d.y - w.y * d.x) / denom;
        if (range > 1e-3 && s >= 0.0 && s <= 1.0) {
          insert(range, s * std::hypot(e.x, e.y), static_cast<int>(i));
        }
      } else {
        const cv::Point2d oc = o - obj.center_m;
        const double bq = d.dot(oc);
        const double c = oc.dot(oc) - obj.radius_m * obj.radius_m;
        const double disc = bq * bq - c;
        if (disc < 0.0) {
          continue;
        }
        const double sq = std::sqrt(disc);
        double range = -bq - sq;
        if (range < 1e-3) {
          range = -bq + sq;  // camera inside the cylinder: its far wall
        }
        if (range < 1e-3) {
          continue;
        }
        const cv::Point2d p = o + d * range - obj.center_m;
        const double s = obj.radius_m * (std::atan2(p.y, p.x) + M_PI);
        insert(range, s, static_cast<int>(i));
      }
    }
    hit_count_[b] = static_cast<std::uint8_t>(count);
  }
}

void Renderer::make_light_lut(double time_s) {
  const std::vector<LightKeyframe>& k = world_.light.keyframes;
  LightKeyframe now = k.front();
  if (time_s >= k.back().time_s) {
    now = k.back();
  } else {
    for (std::size_t i = 0; i + 1 < k.size(); ++i) {
      if (time_s >= k[i].time_s && time_s < k[i + 1].time_s) {
        const double t = (time_s - k[i].time_s) / (k[i + 1].time_s - k[i].time_s);
        now.brightness = k[i].brightness + t * (k[i + 1].brightness - k[i].brightness);
        now.contrast = k[i].contrast + t * (k[i + 1].contrast - k[i].contrast);
        now.temperature_k = k[i].temperature_k + t * (k[i + 1].temperature_k - k[i].temperature_k);
        break;
      }
    }
  }
  // Colour temperature as per-channel gains: warm light (low kelvin) raises red and lowers
  // blue, cold light the opposite; a linear approximation around 6500 K that is enough to
  // move hue and white balance the way a camera without auto white balance sees it.
  const double warm = (6500.0 - now.temperature_k) / 4500.0;
  const double gain[3] = {1.0 - 0.3 * warm, 1.0 + 0.05 * warm, 1.0 + 0.3 * warm};  // B, G, R
  for (int ch = 0; ch < 3; ++ch) {
    for (int v = 0; v < 256; ++v) {
      const double lit = v * gain[ch] * now.brightness;
      const double out = (lit - 128.0) * now.contrast + 128.0;
      lut_[ch][v] = static_cast<std::uint8_t>(std::clamp(std::lround(out), 0L, 255L));
    }
  }
}

float Renderer::cloud_factor(float x_m, float y_m, float time_s) const {
  const Lighting& l = world_.light;
  const float cells_per_m = static_cast<float>(8.0 / l.cloud_scale_m);
  const float u = (x_m - static_cast<float>(l.cloud_velocity_mps.x) * time_s) * cells_per_m;
  const float v = (y_m - static_cast<float>(l.cloud_velocity_mps.y) * time_s) * cells_per_m;
  const std::int64_t iu = fast_floor(u), iv = fast_floor(v);
  const int mask = kCloudSize - 1;
  const int x0 = static_cast<int>(iu & mask);
  const int y0 = static_cast<int>(iv & mask);
  const int x1 = (x0 + 1) & mask, y1 = (y0 + 1) & mask;
  const float tx = u - static_cast<float>(iu), ty = v - static_cast<float>(iv);
  const float a = clouds_[static_cast<std::size_t>(y0 * kCloudSize + x0)];
  const float b = clouds_[static_cast<std::size_t>(y0 * kCloudSize + x1)];
  const float c = clouds_[static_cast<std::size_t>(y1 * kCloudSize + x0)];
  const float d = clouds_[static_cast<std::size_t>(y1 * kCloudSize + x1)];
  const float n = (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty;
  return 1.0f - static_cast<float>(l.cloud_strength) * n;
}

RenderStatus Renderer::render(const Pose2D& pose, double time_s, std::uint64_t frame_index,
                              cv::Mat& bgr, cv::Mat* path_mask, RenderStats* stats) {
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.yaw_rad) ||
      !std::isfinite(time_s)) {
    return RenderStatus::kBadPose;
  }
  const CameraConfig& cc = camera_.config();
  const int w = cc.width_px, h = cc.height_px;
  bgr.create(h, w, CV_8UC3);
  if (path_mask != nullptr) {
    path_mask->create(h, w, CV_8UC1);
  }
  const cv::Point3d centre = camera_.optical_centre(pose);
  cast_bins(centre, pose.yaw_rad);
  make_light_lut(time_s);

  const double cs = std::cos(pose.yaw_rad), sn = std::sin(pose.yaw_rad);
  const float fcs = static_cast<float>(cs), fsn = static_cast<float>(sn);
  const float cxw = static_cast<float>(centre.x), cyw = static_cast<float>(centre.y);
  const double res = world_.ground_resolution_m;
  const float inv_res = static_cast<float>(1.0 / res);
  const float log2_cell = static_cast<float>(std::log2(res));
  const float map_x0 = static_cast<float>(world_.bounds_m.x);
  const float map_y0 = static_cast<float>(world_.bounds_m.y);
  const bool clouds = world_.light.cloud_strength > 0.0;
  const float cam_z = static_cast<float>(cc.height_m);

  // Backdrop: azimuth of the panorama's left edge and its total width in texels.
  const std::size_t n_backdrop = world_.sky.backdrop_textures.size();
  const float two_pi = static_cast<float>(2.0 * M_PI);

  // Noise: per channel a Gaussian sample from the table, indexed by 16 random bits.
  std::uint64_t noise_state = seed_ ^ (frame_index * 0xD1B54A32D192ED03ULL);
  const bool noisy = world_.noise.sigma > 0.0;

  RenderStats st;
  for (int v = 0; v < h; ++v) {
    uchar* out = bgr.ptr<uchar>(v);
    uchar* mask_row = path_mask != nullptr ? path_mask->ptr<uchar>(v) : nullptr;
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v * w + u);
      const PixelRay& r = rays_[i];
      int colour[3];
      int shade = r.vignette;
      bool path = false;
      bool done = false;
      // Vertical objects, nearest first; a ray that passes above or below one goes on.
      const Hit* hits = &hits_[static_cast<std::size_t>(r.bin) * kMaxHitsPerBin];
      const int n = hit_count_[r.bin];
      for (int k = 0; k < n && !done; ++k) {
        const Hit& hit = hits[k];
        if (hit.range_m >= r.ground_range_m) {
          break;
        }
        const float z = cam_z + r.slope * hit.range_m;
        const VerticalObject& obj = world_.objects[static_cast<std::size_t>(hit.object)];
        if (z < obj.bottom_m || z > obj.top_m) {
          continue;
        }
        const ObjectMaterial& m = object_materials_[static_cast<std::size_t>(hit.object)];
        const cv::Mat& img = m.texture->levels[static_cast<std::size_t>(hit.level)];
        const float tu = static_cast<float>(hit.s_m / m.tile_width_m) * static_cast<float>(img.cols);
        const float tv = static_cast<float>((obj.top_m - z) / (obj.top_m - obj.bottom_m)) *
                         static_cast<float>(img.rows);
        sample_wrap_x_clamp_y(img, tu, tv, colour);
        ++st.object_px;
        done = true;
      }
      if (!done && r.ground_range_m < kInf) {
        const float gx = cxw + fcs * r.ground_x_m - fsn * r.ground_y_m;
        const float gy = cyw + fsn * r.ground_x_m + fcs * r.ground_y_m;
        const float fc = (gx - map_x0) * inv_res;
        const float fr = (gy - map_y0) * inv_res;
        const int mc = static_cast<int>(fast_floor(fc));
        const int mr = static_cast<int>(fast_floor(fr));
        std::size_t material = 0;
        int cell_shade = 255;
        if (mc >= 0 && mr >= 0 && mc < map_cols_ && mr < map_rows_) {
          const std::size_t idx = static_cast<std::size_t>(mr) * static_cast<std::size_t>(map_cols_) +
                                  static_cast<std::size_t>(mc);
          material = map_[idx].region;
          cell_shade = map_[idx].shade;
          if (has_shadows_ && r.log2_footprint < log2_cell) {
            // Bilinear between cell centres where a pixel is smaller than a cell: shadow
            // borders stay smooth close to the camera (farther away nearest is as good).
            const float sc = fc - 0.5f, sr = fr - 0.5f;
            const int c0 = std::clamp(static_cast<int>(fast_floor(sc)), 0, map_cols_ - 1);
            const int r0 = std::clamp(static_cast<int>(fast_floor(sr)), 0, map_rows_ - 1);
            const int c1 = std::min(c0 + 1, map_cols_ - 1), r1 = std::min(r0 + 1, map_rows_ - 1);
            const float tx = std::clamp(sc - static_cast<float>(c0), 0.0f, 1.0f);
            const float ty = std::clamp(sr - static_cast<float>(r0), 0.0f, 1.0f);
            const std::size_t row0 = static_cast<std::size_t>(r0) * static_cast<std::size_t>(map_cols_);
            const std::size_t row1 = static_cast<std::size_t>(r1) * static_cast<std::size_t>(map_cols_);
            const float top = map_[row0 + static_cast<std::size_t>(c0)].shade * (1.0f - tx) +
                              map_[row0 + static_cast<std::size_t>(c1)].shade * tx;
            const float bottom = map_[row1 + static_cast<std::size_t>(c0)].shade * (1.0f - tx) +
                                 map_[row1 + static_cast<std::size_t>(c1)].shade * tx;
            cell_shade = static_cast<int>(top * (1.0f - ty) + bottom * ty + 0.5f);
          }
        }
        const GroundMaterial& m = ground_materials_[material];
        const int last = static_cast<int>(m.texture->levels.size()) - 1;
        const int level =
            std::clamp(static_cast<int>(r.log2_footprint - m.log2_texel_m + 0.5f), 0, last);
        const cv::Mat& img = m.texture->levels[static_cast<std::size_t>(level)];
        const float scale = m.texels_per_m / static_cast<float>(1 << level);
        sample_wrap(img, gx * scale, gy * scale, colour);
        if (clouds) {
          cell_shade = static_cast<int>(static_cast<float>(cell_shade) * cloud_factor(gx, gy, static_cast<float>(time_s)));
        }
        shade = (shade * (cell_shade + 1)) >> 8;
        path = m.is_path;
        st.path_px += path ? 1 : 0;
        ++st.ground_px;
        done = true;
      }
      if (!done) {
        ++st.sky_px;
        if (r.backdrop_v >= 0.0f) {
          const float az = static_cast<float>(pose.yaw_rad) + bin_azimuth_rad_[r.bin] -
                           static_cast<float>(world_.sky.backdrop_azimuth_rad);
          float turns = az / two_pi;
          turns -= static_cast<float>(fast_floor(turns));
          // Azimuth grows to the left; the panorama's columns grow to the right.
          const float pano = (1.0f - turns) * static_cast<float>(n_backdrop);
          const std::size_t which = std::min(n_backdrop - 1, static_cast<std::size_t>(pano));
          const Texture& t =
              world_.textures[static_cast<std::size_t>(world_.sky.backdrop_textures[which])];
          const cv::Mat& img =
              t.levels[static_cast<std::size_t>(std::min<int>(backdrop_level_, static_cast<int>(t.levels.size()) - 1))];
          sample_wrap_x_clamp_y(img, (pano - static_cast<float>(which)) * static_cast<float>(img.cols),
                                r.backdrop_v * static_cast<float>(img.rows), colour);
        } else {
          const cv::Vec3b& s = sky_bgr_[i];
          colour[0] = s[0];
          colour[1] = s[1];
          colour[2] = s[2];
        }
      }
      if (mask_row != nullptr) {
        mask_row[u] = path ? 255 : 0;
      }
      int noise[3] = {0, 0, 0};
      if (noisy) {
        const std::uint64_t bits = splitmix64(noise_state);
        noise[0] = noise_table_[bits & 0xFFFF];
        noise[1] = noise_table_[(bits >> 16) & 0xFFFF];
        noise[2] = noise_table_[(bits >> 32) & 0xFFFF];
      }
      for (int ch = 0; ch < 3; ++ch) {
        const int lit = std::min(255, (colour[ch] * shade) >> 8);
        out[3 * u + ch] = static_cast<uchar>(std::clamp(lut_[ch][lit] + noise[ch], 0, 255));
      }
    }
  }
  if (stats != nullptr) {
    *stats = st;
  }
  return RenderStatus::kOk;
}

}  // namespace exabot::sim
