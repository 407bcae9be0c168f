// Per-pixel steps of the CUDA Quick shift, written once for the device and the host.
// The kernels in quick_shift_cuda.cu call these functions for one pixel each; the tests call
// the same functions in a plain host loop, so the kernel's definitions are checked against the
// CPU oracle (segment_quick_shift) on machines without a GPU. Plain C++ (no OpenCV, no CUDA
// headers): under nvcc the functions become __host__ __device__.
//
// Definitions match core/src/quick_shift.cpp term by term (thesis 4.5.2, Algorithm 3):
//   d2(p, q) = float(dx^2 + dy^2) + ratio2 * float(|colour_p - colour_q|^2)   (0..255 units)
//   density(p) = sum over the (2 * density_radius + 1)^2 window, in row-major order, of
//                exp(-d2 * inv_two_sigma2) for d2 < cutoff2
//   parent(p) = the q within the (2 * link_radius + 1)^2 window that is "higher" (greater
//               density, or equal density and q > p) with the smallest d2 < tau2, the first
//               one in row-major order on equal d2; p itself if there is none (a mode).
// Products are rounded before the sum (no fused multiply-add) so that d2 is bit-identical to
// the CPU's; only exp() may differ by an ulp or two between the device and glibc.
#pragma once

#include <cmath>
#include <cstdint>

#if defined(__CUDACC__)
#define EXABOT_QS_HD __host__ __device__
#else
#define EXABOT_QS_HD
#endif

namespace exabot::path_follower::detail {

// Constants of one run, computed on the host exactly as the CPU implementation computes them.
struct QuickShiftParams {
  int width = 0, height = 0;   // grid size in cells (after graph_grid_step subsampling)
  int density_radius = 0;      // ceil(3 sigma), cells
  int link_radius = 0;         // ceil(tau), cells
  float ratio2 = 0.0f;         // quickshift_ratio^2 (colour weight, squared)
  float inv_two_sigma2 = 0.0f; // 1 / (2 sigma^2)
  float cutoff2 = 0.0f;        // 9 sigma^2: kernel truncated at 3 sigma in the joint space
  float tau2 = 0.0f;           // tau^2
};

EXABOT_QS_HD inline float qs_mul(float a, float b) {
#if defined(__CUDA_ARCH__)
  return __fmul_rn(a, b);  // never contracted into an FMA
#else
  return a * b;
#endif
}

EXABOT_QS_HD inline float qs_add(float a, float b) {
#if defined(__CUDA_ARCH__)
  return __fadd_rn(a, b);
#else
  return a + b;
#endif
}

// Squared joint distance between cells (x0, y0) and (x1, y1); `bgr` is packed 3 bytes per cell,
// row-major, `width` cells per row.
EXABOT_QS_HD inline float qs_distance2(const std::uint8_t* bgr, const QuickShiftParams& p, int x0, int y0,
                                       int x1, int y1) {
  const std::uint8_t* a = bgr + 3 * (y0 * p.width + x0);
  const std::uint8_t* b = bgr + 3 * (y1 * p.width + x1);
  const float d0 = float(a[0]) - float(b[0]), d1 = float(a[1]) - float(b[1]), d2 = float(a[2]) - float(b[2]);
  // The colour sum is an integer below 2^18, exact in float whatever the evaluation order.
  const float colour = qs_mul(p.ratio2, qs_add(qs_add(qs_mul(d0, d0), qs_mul(d1, d1)), qs_mul(d2, d2)));
  return qs_add(float((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0)), colour);
}

// Parzen density of cell (x, y) (Algorithm 3, COMPUTEDENSITY).
EXABOT_QS_HD inline float qs_density(const std::uint8_t* bgr, const QuickShiftParams& p, int x, int y) {
  const int r = p.density_radius;
  const int y0 = y - r < 0 ? 0 : y - r, y1 = y + r > p.height - 1 ? p.height - 1 : y + r;
  const int x0 = x - r < 0 ? 0 : x - r, x1 = x + r > p.width - 1 ? p.width - 1 : x + r;
  float e = 0.0f;
  for (int v = y0; v <= y1; ++v) {
    for (int u = x0; u <= x1; ++u) {
      const float d2 = qs_distance2(bgr, p, x, y, u, v);
      if (d2 < p.cutoff2) e = qs_add(e, expf(-qs_mul(d2, p.inv_two_sigma2)));
    }
  }
  return e;
}

// Parent of cell (x, y) (Algorithm 3, LINKNEIGHBORS): a cell index, or its own index for a mode.
EXABOT_QS_HD inline std::int32_t qs_parent(const std::uint8_t* bgr, const float* density, const QuickShiftParams& p,
                                           int x, int y) {
  const int r = p.link_radius;
  const int self = y * p.width + x;
  const float own = density[self];
  const int y0 = y - r < 0 ? 0 : y - r, y1 = y + r > p.height - 1 ? p.height - 1 : y + r;
  const int x0 = x - r < 0 ? 0 : x - r, x1 = x + r > p.width - 1 ? p.width - 1 : x + r;
  float best = 3.402823466e+38f;  // FLT_MAX, as the CPU's numeric_limits<float>::max()
  std::int32_t best_q = self;
  for (int v = y0; v <= y1; ++v) {
    for (int u = x0; u <= x1; ++u) {
      const int q = v * p.width + u;
      const float dq = density[q];
      const bool higher = dq > own || (dq == own && q > self);
      if (!higher) continue;
      const float d2 = qs_distance2(bgr, p, x, y, u, v);
      if (d2 < p.tau2 && d2 < best) {
        best = d2;
        best_q = q;
      }
    }
  }
  return best_q;
}

// One pointer-jumping step: the ancestor two links up. Parents strictly increase in the
// (density, index) order, so there are no cycles and repeated jumping ends at the mode after
// O(log depth) steps. Safe to run in place (a racing read still returns an ancestor).
EXABOT_QS_HD inline std::int32_t qs_jump(const std::int32_t* parent, std::int32_t q) { return parent[parent[q]]; }

}  // namespace exabot::path_follower::detail
