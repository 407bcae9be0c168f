#pragma once
// Chunk compression through Debian's libzstd and liblz4 (LZ4 *frame* format, as MCAP uses).
#include <cstdint>
#include <vector>

#include "exabot/bag/mcap/records.hpp"

namespace exabot::bag::mcap {

// Compresses src into dst (resized to the compressed size). level 0 = the library default
// (zstd 3, lz4 fast). Throws FormatError if the library reports an error.
void compress(Compression c, int level, const uint8_t* src, size_t size, std::vector<uint8_t>& dst);

// Decompresses exactly uncompressed_size bytes; throws FormatError on corrupt input or a size
// mismatch.
void decompress(Compression c, const uint8_t* src, size_t size, uint64_t uncompressed_size,
                std::vector<uint8_t>& dst);

}  // namespace exabot::bag::mcap
