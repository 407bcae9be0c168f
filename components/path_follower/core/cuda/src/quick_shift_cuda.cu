// Kernels of the CUDA Quick shift: one thread per grid cell for the density and the links,
// then in-place pointer jumping until every cell points at its mode. The per-cell code is
// detail/quick_shift_device.hpp, shared with the host tests.
#include <cuda_runtime.h>

#include <cstddef>
#include <new>
#include <string>

#include "quick_shift_runtime.hpp"

namespace exabot::path_follower::detail {

struct DeviceBuffers {
  std::size_t capacity_cells = 0;
  std::uint8_t* bgr = nullptr;
  float* density = nullptr;
  std::int32_t* parent = nullptr;
  int* changed = nullptr;  // device flag set by a jump that moved some pointer
};

namespace {

constexpr int kBlockX = 32, kBlockY = 8;
// Depth bound: a tree of n cells needs at most ceil(log2 n) + 1 jumps; 64 covers any int32 grid.
constexpr int kMaxJumps = 64;

__global__ void density_kernel(const std::uint8_t* bgr, QuickShiftParams p, float* density) {
  const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
  if (x >= p.width || y >= p.height) return;
  density[y * p.width + x] = qs_density(bgr, p, x, y);
}

__global__ void link_kernel(const std::uint8_t* bgr, const float* density, QuickShiftParams p,
                            std::int32_t* parent) {
  const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
  if (x >= p.width || y >= p.height) return;
  parent[y * p.width + x] = qs_parent(bgr, density, p, x, y);
}

__global__ void jump_kernel(std::int32_t* parent, int n, int* changed) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const std::int32_t up = parent[i];
  const std::int32_t next = qs_jump(parent, i);
  if (next != up) {
    parent[i] = next;
    *changed = 1;
  }
}

bool ok(cudaError_t status, const char* what, std::string* error) {
  if (status == cudaSuccess) return true;
  if (error) *error = std::string(what) + ": " + cudaGetErrorString(status);
  return false;
}

void release(DeviceBuffers& b) noexcept {
  cudaFree(b.bgr);
  cudaFree(b.density);
  cudaFree(b.parent);
  b.bgr = nullptr;
  b.density = nullptr;
  b.parent = nullptr;
  b.capacity_cells = 0;
}

}  // namespace

bool device_available(std::string* reason) {
  int count = 0;
  const cudaError_t status = cudaGetDeviceCount(&count);
  if (status != cudaSuccess) {
    cudaGetLastError();  // reset the runtime's last-error state so later checks start clean
    if (reason) *reason = std::string("cudaGetDeviceCount: ") + cudaGetErrorString(status);
    return false;
  }
  if (count < 1) {
    if (reason) *reason = "no CUDA device";
    return false;
  }
  // A device too old for the architectures we built (e.g. sm_75 with the default 80;90) has
  // no image of our kernels: say so here rather than failing at the first launch.
  cudaFuncAttributes attributes{};
  const cudaError_t image = cudaFuncGetAttributes(&attributes, density_kernel);
  if (image != cudaSuccess) {
    cudaGetLastError();
    if (reason) {
      *reason = std::string("no kernel image for this GPU (built for architectures " EXABOT_CUDA_ARCHS
                            ", see EXABOT_CUDA_ARCHITECTURES): ") + cudaGetErrorString(image);
    }
    return false;
  }
  return true;
}

DeviceBuffers* create_device_buffers(std::string* error) {
  auto* b = new (std::nothrow) DeviceBuffers{};
  if (b == nullptr) {
    if (error) *error = "out of host memory";
    return nullptr;
  }
  if (!ok(cudaMalloc(&b->changed, sizeof(int)), "cudaMalloc", error)) {
    delete b;
    return nullptr;
  }
  return b;
}

void destroy_device_buffers(DeviceBuffers* buffers) noexcept {
  if (buffers == nullptr) return;
  release(*buffers);
  cudaFree(buffers->changed);
  delete buffers;
}

bool run_quick_shift_device(DeviceBuffers& b, const std::uint8_t* bgr, const QuickShiftParams& p,
                            std::int32_t* roots, std::string* error) {
  const int n = p.width * p.height;
  if (n <= 0) return true;
  const std::size_t cells = static_cast<std::size_t>(n);
  if (cells > b.capacity_cells) {
    release(b);
    if (!ok(cudaMalloc(&b.bgr, 3 * cells), "cudaMalloc", error) ||
        !ok(cudaMalloc(&b.density, cells * sizeof(float)), "cudaMalloc", error) ||
        !ok(cudaMalloc(&b.parent, cells * sizeof(std::int32_t)), "cudaMalloc", error)) {
      release(b);
      return false;
    }
    b.capacity_cells = cells;
  }
  if (!ok(cudaMemcpy(b.bgr, bgr, 3 * cells, cudaMemcpyHostToDevice), "cudaMemcpy (frame)", error)) return false;

  const dim3 block(kBlockX, kBlockY);
  const dim3 grid((p.width + kBlockX - 1) / kBlockX, (p.height + kBlockY - 1) / kBlockY);
  density_kernel<<<grid, block>>>(b.bgr, p, b.density);
  if (!ok(cudaGetLastError(), "density kernel", error)) return false;
  link_kernel<<<grid, block>>>(b.bgr, b.density, p, b.parent);
  if (!ok(cudaGetLastError(), "link kernel", error)) return false;

  const int threads = 256, blocks = (n + threads - 1) / threads;
  for (int jump = 0; jump < kMaxJumps; ++jump) {
    int changed = 0;
    if (!ok(cudaMemsetAsync(b.changed, 0, sizeof(int)), "cudaMemset", error)) return false;
    jump_kernel<<<blocks, threads>>>(b.parent, n, b.changed);
    if (!ok(cudaGetLastError(), "jump kernel", error)) return false;
    if (!ok(cudaMemcpy(&changed, b.changed, sizeof(int), cudaMemcpyDeviceToHost), "cudaMemcpy (flag)", error)) {
      return false;
    }
    if (changed == 0) {
      return ok(cudaMemcpy(roots, b.parent, cells * sizeof(std::int32_t), cudaMemcpyDeviceToHost),
                "cudaMemcpy (roots)", error);
    }
  }
  if (error) *error = "pointer jumping did not converge (a cycle in the links)";
  return false;
}

}  // namespace exabot::path_follower::detail
