#pragma once
// CRC-32 (ISO-HDLC / zlib polynomial 0xEDB88320, reflected), as MCAP requires for chunk,
// data-section and summary checksums.
#include <cstddef>
#include <cstdint>

namespace exabot::bag::mcap {

// Continues a running CRC: crc32_update(0, a) then crc32_update(that, b) equals the CRC of a||b.
uint32_t crc32_update(uint32_t crc, const void* data, size_t size);

}  // namespace exabot::bag::mcap
