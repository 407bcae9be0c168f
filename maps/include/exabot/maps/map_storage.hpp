#pragma once
// On-disk map directory (issue 5):
//   <dir>/map.yaml                 human-readable index: format version, descriptor type,
//                                  nodes, edges (kind, alpha, s, landmark count, file, crc32);
//                                  last line "# crc32: XXXXXXXX" covers every byte above it.
//   <dir>/edge_<id>.g<gen>.lmk     compact binary landmarks of one landmark segment
//                                  (layout in landmark_file.hpp), CRC32 per record and per file.
//   <dir>/edge_<id>_c<k>.g<gen>.lmk  the same for descriptor channel k >= 1 (format version 2).
// A one-channel map is written as format version 1, byte for byte as before channels existed,
// so older builds still read it; a map with several descriptor channels is version 2 (index
// adds `descriptor_types` and per segment `channels`); version 1 and 2 are read.
// Saving is atomic: landmark files get names with a new generation number, each is written
// to a temporary file, fsync'ed and renamed; the index is written last the same way and the
// directory fsync'ed; only then are files of older generations removed. A crash at any point
// leaves either the old or the new map complete.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "exabot/maps/topological_map.hpp"

namespace exabot::maps {

inline constexpr std::uint32_t kIndexFormatVersion = 2;        // the newest this build reads
inline constexpr std::uint32_t kIndexFormatVersionOneChannel = 1;  // written for one-channel maps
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

}  // namespace exabot::maps
