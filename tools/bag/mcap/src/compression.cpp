#include "exabot/bag/mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <cstring>
#include <string>

namespace exabot::bag::mcap {

const char* compression_name(Compression c) {
  switch (c) {
    case Compression::zstd: return "zstd";
    case Compression::lz4: return "lz4";
    case Compression::none: break;
  }
  return "";
}

Compression parse_compression(const std::string& name) {
  if (name.empty() || name == "none") return Compression::none;
  if (name == "zstd") return Compression::zstd;
  if (name == "lz4") return Compression::lz4;
  throw std::invalid_argument("compression '" + name + "' is not one of none, zstd, lz4");
}

void compress(Compression c, int level, const uint8_t* src, size_t size, std::vector<uint8_t>& dst) {
  if (c == Compression::none) {
    dst.assign(src, src + size);
    return;
  }
  if (c == Compression::zstd) {
    dst.resize(ZSTD_compressBound(size));
    const size_t n = ZSTD_compress(dst.data(), dst.size(), src, size, level == 0 ? 3 : level);
    if (ZSTD_isError(n)) throw FormatError(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
    dst.resize(n);
    return;
  }
  LZ4F_preferences_t prefs;
  std::memset(&prefs, 0, sizeof(prefs));
  prefs.compressionLevel = level;
  prefs.frameInfo.contentSize = size;
  dst.resize(LZ4F_compressFrameBound(size, &prefs));
  const size_t n = LZ4F_compressFrame(dst.data(), dst.size(), src, size, &prefs);
  if (LZ4F_isError(n)) throw FormatError(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
  dst.resize(n);
}

void decompress(Compression c, const uint8_t* src, size_t size, uint64_t uncompressed_size,
                std::vector<uint8_t>& dst) {
  dst.resize(uncompressed_size);
  if (c == Compression::none) {
    if (size != uncompressed_size) throw FormatError("uncompressed chunk size mismatch");
    std::memcpy(dst.data(), src, size);
    return;
  }
  if (c == Compression::zstd) {
    const size_t n = ZSTD_decompress(dst.data(), dst.size(), src, size);
    if (ZSTD_isError(n)) throw FormatError(std::string("zstd: ") + ZSTD_getErrorName(n));
    if (n != uncompressed_size) throw FormatError("zstd chunk decompressed to the wrong size");
    return;
  }
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw FormatError("lz4: no context");
  size_t out_pos = 0;
  size_t in_pos = 0;
  size_t ret = 1;
  while (in_pos < size && ret != 0) {
    size_t out_n = dst.size() - out_pos;
    size_t in_n = size - in_pos;
    ret = LZ4F_decompress(ctx, dst.data() + out_pos, &out_n, src + in_pos, &in_n, nullptr);
    if (LZ4F_isError(ret)) {
      LZ4F_freeDecompressionContext(ctx);
      throw FormatError(std::string("lz4: ") + LZ4F_getErrorName(ret));
    }
    out_pos += out_n;
    in_pos += in_n;
    if (out_n == 0 && in_n == 0) break;
  }
  LZ4F_freeDecompressionContext(ctx);
  if (out_pos != uncompressed_size) throw FormatError("lz4 chunk decompressed to the wrong size");
}

}  // namespace exabot::bag::mcap
