#pragma once
// Binary landmark file (little-endian, fixed size records):
//   header (24 bytes): magic "EXLM" | u32 format version (1) | u32 descriptor bytes (32)
//                      | u32 record count | u32 record bytes (72) | u32 CRC32 of the 20 bytes before
//   record (72 bytes): 32 descriptor | u32 k | f32 u.x u.y v.x v.y | f64 f g | u32 CRC32 of
//                      the 68 bytes before
//   trailer (4 bytes): u32 CRC32 of every byte before it (as every byte before it ends in its own
//                      CRC, this value depends on the record count only: it checks the size, not
//                      the content; the index's landmark_payload_crc32 covers the content)
// Size = 24 + 72 n + 4; the loader checks it before reading any record.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "exabot/maps/topological_map.hpp"

namespace exabot::maps {

inline constexpr std::uint32_t kLandmarkFileVersion = 1;
inline constexpr std::size_t kLandmarkHeaderBytes = 24;
inline constexpr std::size_t kLandmarkRecordBytes = 72;
inline constexpr std::size_t kLandmarkTrailerBytes = 4;

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), as zlib's crc32(). `seed` chains calls.
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t seed = 0);

// CRC-32 of a landmark file's payload, the index's file_crc32 (issue 15): the header's first 20
// bytes and each record's first 68, chained in file order; the header, record and trailer
// checksums are left out. Why not over the file's bytes: a CRC-32 over a block followed by its
// own CRC-32 leaves the register in a state that does not depend on the block, so over the whole
// file (or all but the trailer) it depends on the record count only: every file of n records has
// the same value, and the trailer too. `file` is laid out as decode_landmarks requires; of a file
// of another size, the whole records that fit are covered.
std::uint32_t landmark_payload_crc32(std::span<const std::uint8_t> file);

std::vector<std::uint8_t> encode_landmarks(const std::vector<Landmark>& landmarks);
// Throws MapFormatError naming `file_for_errors` and the record index.
std::vector<Landmark> decode_landmarks(std::span<const std::uint8_t> bytes,
                                       const std::filesystem::path& file_for_errors);

}  // namespace exabot::maps
