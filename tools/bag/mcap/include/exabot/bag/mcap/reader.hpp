#pragma once
// MCAP reader. Opens a closed file through its summary; a file without a valid summary (the
// writer was killed) is scanned record by record and read up to the last chunk that is whole
// and passes its CRC: info().recovered is then true and says why.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "exabot/bag/mcap/records.hpp"

namespace exabot::bag::mcap {

struct FileInfo {
  uint64_t file_size_bytes = 0;
  std::string profile;
  std::string library;
  bool recovered = false;       // true: no usable summary, file scanned
  std::string recovery_note;    // why it was scanned and where reading stopped
  uint64_t valid_end_offset = 0;  // bytes of the file that hold usable records
  Statistics statistics;        // from the summary, or recomputed by the scan
  std::vector<ChunkIndex> chunks;
};

class Reader {
 public:
  // Throws IoError if the file cannot be opened or does not start with the MCAP magic and a
  // Header record.
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const FileInfo& info() const { return info_; }
  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }

  // Calls fn for every message: chunks in file order, messages of a chunk sorted by log time.
  // fn returns false to stop early. Throws FormatError if a chunk listed in the summary is
  // corrupt.
  void read_messages(const std::function<bool(const Message&)>& fn) const;

  // One chunk that cannot be read: its position among info().chunks, its file offset and why
  // (CRC mismatch, bad compression, malformed records).
  struct ChunkProblem {
    size_t index = 0;
    uint64_t offset = 0;
    std::string reason;
  };
  // Reads every chunk as read_messages() would (decompression, CRC, record parsing) and returns
  // the chunks that fail; empty when the whole file reads. `exabot_bag info` calls it so that it
  // never calls a file fine that `play` would stop in.
  std::vector<ChunkProblem> verify() const;
  // Chunks whose CRC field is 0 (the writer did not compute one): verify() cannot check them.
  size_t chunks_without_crc() const;

 private:
  bool read_summary();
  void scan();
  void read_at(uint64_t offset, size_t size, std::vector<uint8_t>& out) const;
  // Decompresses and CRC-checks the chunk record content at chunk_start_offset.
  void load_chunk(const ChunkIndex& idx, std::vector<uint8_t>& records) const;

  std::string path_;
  int fd_ = -1;
  FileInfo info_;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
};

// Parses the records of one uncompressed chunk; schema/channel records are merged into the
// maps, messages appended. Throws FormatError on malformed records.
void parse_chunk_records(const uint8_t* data, size_t size, std::map<uint16_t, Schema>& schemas,
                         std::map<uint16_t, Channel>& channels, std::vector<Message>* messages);

}  // namespace exabot::bag::mcap
