// Boundary between the OpenCV glue (quick_shift_cuda.cpp, g++) and the kernels
// (quick_shift_cuda.cu, nvcc): plain types only, so nvcc never compiles OpenCV headers.
#pragma once

#include <cstdint>
#include <string>

#include "exabot/path_follower/detail/quick_shift_device.hpp"

namespace exabot::path_follower::detail {

struct DeviceBuffers;

// Never throw; on failure they return false/nullptr with the CUDA runtime's message in `error`.
bool device_available(std::string* reason);
DeviceBuffers* create_device_buffers(std::string* error);
void destroy_device_buffers(DeviceBuffers* buffers) noexcept;

// Runs density, links and pointer jumping for the packed BGR grid `bgr` (3 * width * height
// bytes, row-major) and copies the mode of every cell into `roots` (width * height entries).
bool run_quick_shift_device(DeviceBuffers& buffers, const std::uint8_t* bgr, const QuickShiftParams& params,
                            std::int32_t* roots, std::string* error);

}  // namespace exabot::path_follower::detail
