#include "exabot/maps/landmark_file.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "exabot/maps/map_storage.hpp"

namespace exabot::maps {
namespace {

constexpr std::array<std::uint8_t, 4> kMagic = {'E', 'X', 'L', 'M'};

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr auto kCrcTable = make_crc_table();

// Little-endian writers/readers: the file layout does not depend on the host.
void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_bytes(std::vector<std::uint8_t>& out, const std::uint8_t* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out.push_back(p[i]);
}
void put_f32(std::vector<std::uint8_t>& out, float v) { put_u32(out, std::bit_cast<std::uint32_t>(v)); }
void put_f64(std::vector<std::uint8_t>& out, double v) { put_u64(out, std::bit_cast<std::uint64_t>(v)); }

std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint64_t get_u64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(get_u32(p)) | (static_cast<std::uint64_t>(get_u32(p + 4)) << 32);
}
float get_f32(const std::uint8_t* p) { return std::bit_cast<float>(get_u32(p)); }
double get_f64(const std::uint8_t* p) { return std::bit_cast<double>(get_u64(p)); }

}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t seed) {
  std::uint32_t c = ~seed;
  for (std::uint8_t b : bytes) c = kCrcTable[(c ^ b) & 0xFFU] ^ (c >> 8);
  return ~c;
}

std::uint32_t landmark_payload_crc32(std::span<const std::uint8_t> file) {
  constexpr std::size_t kCrcBytes = 4;
  std::uint32_t c = crc32(file.first(std::min(file.size(), kLandmarkHeaderBytes - kCrcBytes)));
  for (std::size_t at = kLandmarkHeaderBytes; at + kLandmarkRecordBytes <= file.size(); at += kLandmarkRecordBytes) {
    c = crc32(file.subspan(at, kLandmarkRecordBytes - kCrcBytes), c);
  }
  return c;
}

std::vector<std::uint8_t> encode_landmarks(const std::vector<Landmark>& landmarks) {
  std::vector<std::uint8_t> out;
  out.reserve(kLandmarkHeaderBytes + kLandmarkRecordBytes * landmarks.size() + kLandmarkTrailerBytes);
  put_bytes(out, kMagic.data(), kMagic.size());
  put_u32(out, kLandmarkFileVersion);
  put_u32(out, static_cast<std::uint32_t>(kDescriptorBytes));
  put_u32(out, static_cast<std::uint32_t>(landmarks.size()));
  put_u32(out, static_cast<std::uint32_t>(kLandmarkRecordBytes));
  put_u32(out, crc32(std::span(out.data(), out.size())));
  for (const Landmark& l : landmarks) {
    const std::size_t start = out.size();
    put_bytes(out, l.descriptor.data(), l.descriptor.size());
    put_u32(out, l.count);
    put_f32(out, l.first_position.x_px);
    put_f32(out, l.first_position.y_px);
    put_f32(out, l.last_position.x_px);
    put_f32(out, l.last_position.y_px);
    put_f64(out, l.first_distance_m);
    put_f64(out, l.last_distance_m);
    put_u32(out, crc32(std::span(out.data() + start, out.size() - start)));
  }
  put_u32(out, crc32(std::span(out.data(), out.size())));
  return out;
}

std::vector<Landmark> decode_landmarks(std::span<const std::uint8_t> bytes,
                                       const std::filesystem::path& file) {
  if (bytes.size() < kLandmarkHeaderBytes + kLandmarkTrailerBytes) {
    throw MapFormatError(file, -1, "file is " + std::to_string(bytes.size()) +
                                       " bytes, shorter than header and trailer");
  }
  const std::uint8_t* p = bytes.data();
  if (std::memcmp(p, kMagic.data(), kMagic.size()) != 0) {
    throw MapFormatError(file, -1, "bad magic (not an exabot landmark file)");
  }
  if (get_u32(p + 20) != crc32(bytes.first(20))) {
    throw MapFormatError(file, -1, "header checksum mismatch");
  }
  const std::uint32_t version = get_u32(p + 4);
  if (version != kLandmarkFileVersion) {
    throw MapFormatError(file, -1, "unsupported landmark file version " + std::to_string(version) +
                                       " (this build reads " + std::to_string(kLandmarkFileVersion) + ")");
  }
  if (get_u32(p + 8) != kDescriptorBytes) {
    throw MapFormatError(file, -1, "descriptor size " + std::to_string(get_u32(p + 8)) +
                                       " bytes, expected " + std::to_string(kDescriptorBytes));
  }
  if (get_u32(p + 16) != kLandmarkRecordBytes) {
    throw MapFormatError(file, -1, "record size " + std::to_string(get_u32(p + 16)) + " bytes, expected " +
                                       std::to_string(kLandmarkRecordBytes));
  }
  const std::uint64_t count = get_u32(p + 12);
  const std::uint64_t expected = kLandmarkHeaderBytes + kLandmarkRecordBytes * count + kLandmarkTrailerBytes;
  if (bytes.size() != expected) {
    throw MapFormatError(file, -1, "file is " + std::to_string(bytes.size()) + " bytes but its header announces " +
                                       std::to_string(count) + " records (" + std::to_string(expected) + " bytes)");
  }
  std::vector<Landmark> landmarks;
  landmarks.reserve(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::uint8_t* r = p + kLandmarkHeaderBytes + kLandmarkRecordBytes * i;
    const long record = static_cast<long>(i);
    if (get_u32(r + 68) != crc32(std::span(r, 68))) {
      throw MapFormatError(file, record, "record checksum mismatch");
    }
    Landmark l;
    std::memcpy(l.descriptor.data(), r, kDescriptorBytes);
    l.count = get_u32(r + 32);
    l.first_position = {get_f32(r + 36), get_f32(r + 40)};
    l.last_position = {get_f32(r + 44), get_f32(r + 48)};
    l.first_distance_m = get_f64(r + 52);
    l.last_distance_m = get_f64(r + 60);
    landmarks.push_back(l);
  }
  const std::size_t body = bytes.size() - kLandmarkTrailerBytes;
  if (get_u32(p + body) != crc32(bytes.first(body))) {
    throw MapFormatError(file, -1, "file checksum mismatch");
  }
  return landmarks;
}

}  // namespace exabot::maps
