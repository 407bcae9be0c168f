#pragma once
// MCAP record types and constants (MCAP format specification, major version 0).
// Everything is little-endian; strings are uint32-length-prefixed UTF-8; maps are a
// uint32 byte length followed by key/value pairs.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace exabot::bag::mcap {

// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n': at the start and at the end of every file.
inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum class Opcode : uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  attachment = 0x09,
  attachment_index = 0x0A,
  statistics = 0x0B,
  metadata = 0x0C,
  metadata_index = 0x0D,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

// Thrown for file-system failures (open, write, rename) and for files that are not MCAP at all.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown when a record is malformed in a way that cannot be recovered from.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Compression { none, zstd, lz4 };

// "", "zstd" or "lz4" as written in Chunk.compression.
const char* compression_name(Compression c);
// Parses "none"/""/"zstd"/"lz4"; throws std::invalid_argument naming the value otherwise.
Compression parse_compression(const std::string& name);

struct Schema {
  uint16_t id = 0;  // 0 is reserved for "no schema"
  std::string name;
  std::string encoding;
  std::vector<uint8_t> data;
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;
};

// A message as read back; data is the payload exactly as written.
struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;      // when the recorder received it (ns since the Unix epoch)
  uint64_t publish_time_ns = 0;  // when the writer sent it (source timestamp, ns since epoch)
  std::vector<uint8_t> data;
};

struct ChunkIndex {
  uint64_t message_start_time_ns = 0;
  uint64_t message_end_time_ns = 0;
  uint64_t chunk_start_offset = 0;  // file offset of the Chunk record's opcode
  uint64_t chunk_length = 0;        // opcode + length + content
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time_ns = 0;
  uint64_t message_end_time_ns = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

}  // namespace exabot::bag::mcap
