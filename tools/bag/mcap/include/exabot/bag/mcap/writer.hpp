#pragma once
// MCAP writer with bounded, crash-safe chunks.
//
// Contract: messages go into an in-memory chunk; a chunk is closed when it holds
// chunk_size_bytes, or when its first message is chunk_duration_ms old (checked on every
// write and by flush_if_due()), and is then written with its Message Index records in one
// write(2) call. After SIGKILL the file therefore ends with whole chunks plus at most one
// partial record, which Reader skips (it reports the file as recovered). close() writes
// DataEnd, the summary (schemas, channels, statistics, chunk indexes, summary offsets), the
// footer and the closing magic.
// Not thread-safe: one thread owns a Writer.
#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "exabot/bag/mcap/records.hpp"

namespace exabot::bag::mcap {

struct WriterOptions {
  std::string profile = "ros2";                  // Header.profile
  std::string library = "exabot_bag 0.1";        // Header.library
  Compression compression = Compression::none;   // chunk compression
  int compression_level = 0;                     // 0 = library default; zstd 1..19, lz4 0..12
  uint64_t chunk_size_bytes = 4U << 20;          // bytes of uncompressed records, [4 KiB, 1 GiB]
  uint64_t chunk_duration_ms = 1000;             // max age of an open chunk, [1, 60000] ms
  bool fsync_chunks = false;                     // fdatasync after every chunk (power-loss safety)
  // Throws std::invalid_argument naming the field and the reason.
  void validate() const;
};

enum class WriteStatus { ok, unknown_channel, closed };

struct WriterStats {
  uint64_t messages = 0;
  uint64_t chunks = 0;
  uint64_t bytes_written = 0;       // file bytes so far
  uint64_t uncompressed_bytes = 0;  // chunk payload before compression
};

class Writer {
 public:
  // Creates (truncates) path and writes magic + Header. Throws IoError.
  Writer(const std::string& path, WriterOptions options);
  ~Writer();  // close()s if still open; errors are swallowed (call close() to see them)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Registers a schema; returns its id (>= 1). Written into each chunk that first uses it.
  uint16_t add_schema(const std::string& name, const std::string& encoding, std::vector<uint8_t> data);
  // schema_id 0 means "no schema". Returns the channel id.
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata);

  // Appends one message. Per-message path: no allocation once the chunk buffer has grown.
  // IoError is thrown only when a completed chunk cannot be written to disk.
  WriteStatus write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
                    const uint8_t* data, size_t size);

  // Closes the open chunk if it is older than chunk_duration_ms; call from a periodic timer so
  // that a quiet topic does not leave data only in memory.
  void flush_if_due();
  // Closes the open chunk now.
  void flush();
  // Finishes the file (see header comment). Idempotent.
  void close();

  bool is_open() const { return fd_ >= 0; }
  const WriterStats& stats() const { return stats_; }
  const std::string& path() const { return path_; }

 private:
  struct MessageIndexEntry {
    uint64_t log_time_ns;
    uint64_t offset;
  };
  void write_raw(const uint8_t* data, size_t size);
  void close_chunk();

  std::string path_;
  WriterOptions options_;
  int fd_ = -1;
  uint64_t file_offset_ = 0;
  uint32_t data_crc_ = 0;

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;

  // Open chunk.
  std::vector<uint8_t> chunk_records_;
  std::map<uint16_t, std::vector<MessageIndexEntry>> chunk_index_entries_;
  std::set<uint16_t> chunk_schemas_;
  std::set<uint16_t> chunk_channels_;
  uint64_t chunk_start_ns_ = 0;
  uint64_t chunk_end_ns_ = 0;
  uint64_t chunk_messages_ = 0;
  std::chrono::steady_clock::time_point chunk_opened_;

  std::vector<uint8_t> compressed_;
  std::vector<uint8_t> out_;
  std::vector<ChunkIndex> chunk_indexes_;
  Statistics statistics_;
  WriterStats stats_;
};

}  // namespace exabot::bag::mcap
