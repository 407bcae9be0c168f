#pragma once
// On-disk map directory (issue 5):
//   <dir>/map.yaml                 human-readable index: format version, descriptor type,
//                                  nodes, edges (kind, alpha, s, landmark count, file, crc32);
//                                  last line "# crc32: XXXXXXXX" covers every byte above it.
//   <dir>/edge_<id>.g<gen>.lmk     compact binary landmarks of one landmark segment
//                                  (layout in landmark_file.hpp), CRC32 per record and per file.
//   <dir>/edge_<id>_c<k>.g<gen>.lmk  the same for descriptor channel k >= 1 (format version 2).
// A one-channel map is written as format version 1, as before channels existed; a map with
// several descriptor channels is version 2 (index adds `descriptor_types` and per segment
// `channels`); a map with any path edge holding an appearance model or an end azimuth (hybrid
// navigation, issue 13) is version 3 (version 2's fields, `descriptor_types` always, plus per
// path edge `appearance` and `end_azimuth_rad`). Versions 1 to 3 are read; the keys of a newer
// version are refused in an older one.
// `file_crc32` in the index is landmark_payload_crc32() of the file (landmark_file.hpp: the CRC
// of every byte but the checksums). Maps written before issue 15 hold the CRC residue 2144df1c
// there (the CRC of the whole file, the same for every intact file): still read, with that old
// meaning (the file is then only checked on its own).
// Saving is atomic: landmark files get names with a new generation number, each is written
// to a temporary file, fsync'ed and renamed; the index is written last the same way and the
// directory fsync'ed; only then are files of older generations removed. A crash at any point
// leaves either the old or the new map complete.

#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "exabot/maps/topological_map.hpp"

namespace exabot::maps {

inline constexpr std::uint32_t kIndexFormatVersionOneChannel = 1;  // written for one-channel maps
inline constexpr std::uint32_t kIndexFormatVersionChannels = 2;    // written for several channels
inline constexpr std::uint32_t kIndexFormatVersionHybrid = 3;      // written with path appearance / end azimuth
inline constexpr std::uint32_t kIndexFormatVersion = kIndexFormatVersionHybrid;  // the newest this build reads
// The CRC-32 residue: crc32() of any data followed by its own CRC (little-endian). Pre-issue-15
// indexes store it as every file's file_crc32.
inline constexpr std::uint32_t kCrc32Residue = 0x2144DF1CU;
inline constexpr const char* kIndexFileName = "map.yaml";

// Any failure to load or save a map. file() is the file concerned; record() the landmark
// record index inside it (-1 when the error is not about one record).
class MapStorageError : public std::runtime_error {
 public:
  MapStorageError(std::filesystem::path file, long record, const std::string& reason);
  const std::filesystem::path& file() const { return file_; }
  long record() const { return record_; }
  const std::string& reason() const { return reason_; }

 private:
  std::filesystem::path file_;
  long record_;
  std::string reason_;
};

// The file exists but its content is wrong (bad magic, version, size, checksum, field).
class MapFormatError : public MapStorageError {
 public:
  using MapStorageError::MapStorageError;
};

// The operating system refused (open, write, fsync, rename...).
class MapIoError : public MapStorageError {
 public:
  using MapStorageError::MapStorageError;
};

// Saves `map` (validated first; MapError if invalid) into `dir` (created if missing).
void save_map(const TopologicalMap& map, const std::filesystem::path& dir);

// Loads and checks a map directory: index checksum and version, every landmark file's size,
// checksum, header and records, and the graph invariants.
TopologicalMap load_map(const std::filesystem::path& dir);

// What the index says beyond the map itself (for tools such as exabot_map info): its format
// version, generation and the landmark files of each landmark segment (names inside the
// directory, channel 0 first). Checks the index checksum and these fields only; load_map checks
// the rest.
struct MapIndexSummary {
  std::uint32_t format_version = 0;
  std::uint64_t generation = 0;
  std::map<EdgeId, std::vector<std::string>> landmark_files;
};
MapIndexSummary read_index_summary(const std::filesystem::path& dir);

}  // namespace exabot::maps
