#include "exabot/bag/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>

#include "exabot/bag/mcap/compression.hpp"
#include "exabot/bag/mcap/crc32.hpp"
#include "serialize.hpp"

namespace exabot::bag::mcap {
using namespace detail;

void WriterOptions::validate() const {
  if (chunk_size_bytes < 4096 || chunk_size_bytes > (1ULL << 30)) {
    throw std::invalid_argument("WriterOptions.chunk_size_bytes must be in [4096, 2^30], got " +
                                std::to_string(chunk_size_bytes));
  }
  if (chunk_duration_ms < 1 || chunk_duration_ms > 60000) {
    throw std::invalid_argument("WriterOptions.chunk_duration_ms must be in [1, 60000], got " +
                                std::to_string(chunk_duration_ms));
  }
  const int max_level = compression == Compression::zstd ? 19 : 12;
  if (compression_level < 0 || compression_level > max_level) {
    throw std::invalid_argument("WriterOptions.compression_level must be in [0, " + std::to_string(max_level) +
                                "], got " + std::to_string(compression_level));
  }
}

Writer::Writer(const std::string& path, WriterOptions options) : path_(path), options_(std::move(options)) {
  options_.validate();
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError("cannot create '" + path + "': " + std::strerror(errno));
  out_.clear();
  put_bytes(out_, kMagic, sizeof(kMagic));
  const size_t at = begin_record(out_, Opcode::header);
  put_string(out_, options_.profile);
  put_string(out_, options_.library);
  end_record(out_, at);
  write_raw(out_.data(), out_.size());
  chunk_records_.reserve(options_.chunk_size_bytes + (1U << 20));
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {
    // Destructors must not throw; close() explicitly to see errors.
  }
}

void Writer::write_raw(const uint8_t* data, size_t size) {
  data_crc_ = crc32_update(data_crc_, data, size);
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError("write to '" + path_ + "' failed: " + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
  file_offset_ += size;
  stats_.bytes_written = file_offset_;
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, std::vector<uint8_t> data) {
  Schema s;
  s.id = static_cast<uint16_t>(schemas_.size() + 1);
  s.name = name;
  s.encoding = encoding;
  s.data = std::move(data);
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                             const std::map<std::string, std::string>& metadata) {
  if (schema_id > schemas_.size()) throw std::invalid_argument("add_channel: unknown schema id " + std::to_string(schema_id));
  Channel c;
  c.id = static_cast<uint16_t>(channels_.size() + 1);
  c.schema_id = schema_id;
  c.topic = topic;
  c.message_encoding = message_encoding;
  c.metadata = metadata;
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

namespace {
void encode_schema(std::vector<uint8_t>& b, const Schema& s) {
  const size_t at = begin_record(b, Opcode::schema);
  put_u16(b, s.id);
  put_string(b, s.name);
  put_string(b, s.encoding);
  put_u32(b, static_cast<uint32_t>(s.data.size()));
  put_bytes(b, s.data.data(), s.data.size());
  end_record(b, at);
}
void encode_channel(std::vector<uint8_t>& b, const Channel& c) {
  const size_t at = begin_record(b, Opcode::channel);
  put_u16(b, c.id);
  put_u16(b, c.schema_id);
  put_string(b, c.topic);
  put_string(b, c.message_encoding);
  const size_t map_at = b.size();
  put_u32(b, 0);
  for (const auto& [k, v] : c.metadata) {
    put_string(b, k);
    put_string(b, v);
  }
  set_u32(b, map_at, static_cast<uint32_t>(b.size() - map_at - 4));
  end_record(b, at);
}
}  // namespace

WriteStatus Writer::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
                          const uint8_t* data, size_t size) {
  if (fd_ < 0) return WriteStatus::closed;
  if (channel_id == 0 || channel_id > channels_.size()) return WriteStatus::unknown_channel;
  const auto now = std::chrono::steady_clock::now();
  if (chunk_messages_ > 0 &&
      now - chunk_opened_ > std::chrono::milliseconds(options_.chunk_duration_ms)) {
    close_chunk();
  }
  if (chunk_messages_ == 0) {
    chunk_opened_ = now;
    chunk_start_ns_ = log_time_ns;
    chunk_end_ns_ = log_time_ns;
  }
  const Channel& ch = channels_[channel_id - 1];
  // Each chunk carries the schema and channel records it uses, so that every chunk can be
  // decoded on its own after a crash.
  if (ch.schema_id != 0 && chunk_schemas_.insert(ch.schema_id).second) {
    encode_schema(chunk_records_, schemas_[ch.schema_id - 1]);
  }
  if (chunk_channels_.insert(channel_id).second) encode_channel(chunk_records_, ch);

  chunk_index_entries_[channel_id].push_back({log_time_ns, chunk_records_.size()});
  put_u8(chunk_records_, static_cast<uint8_t>(Opcode::message));
  put_u64(chunk_records_, 2 + 4 + 8 + 8 + size);
  put_u16(chunk_records_, channel_id);
  put_u32(chunk_records_, sequence);
  put_u64(chunk_records_, log_time_ns);
  put_u64(chunk_records_, publish_time_ns);
  put_bytes(chunk_records_, data, size);
  ++chunk_messages_;
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);

  if (statistics_.message_count == 0) {
    statistics_.message_start_time_ns = log_time_ns;
    statistics_.message_end_time_ns = log_time_ns;
  }
  ++statistics_.message_count;
  statistics_.message_start_time_ns = std::min(statistics_.message_start_time_ns, log_time_ns);
  statistics_.message_end_time_ns = std::max(statistics_.message_end_time_ns, log_time_ns);
  ++statistics_.channel_message_counts[channel_id];
  ++stats_.messages;

  if (chunk_records_.size() >= options_.chunk_size_bytes) close_chunk();
  return WriteStatus::ok;
}

void Writer::flush_if_due() {
  if (fd_ < 0 || chunk_messages_ == 0) return;
  if (std::chrono::steady_clock::now() - chunk_opened_ > std::chrono::milliseconds(options_.chunk_duration_ms)) {
    close_chunk();
  }
}

void Writer::flush() {
  if (fd_ >= 0 && chunk_messages_ > 0) close_chunk();
}

void Writer::close_chunk() {
  const uint32_t crc = crc32_update(0, chunk_records_.data(), chunk_records_.size());
  const char* comp = compression_name(options_.compression);
  const uint8_t* payload = chunk_records_.data();
  size_t payload_size = chunk_records_.size();
  if (options_.compression != Compression::none) {
    compress(options_.compression, options_.compression_level, chunk_records_.data(), chunk_records_.size(),
             compressed_);
    payload = compressed_.data();
    payload_size = compressed_.size();
  }
  ChunkIndex idx;
  idx.message_start_time_ns = chunk_start_ns_;
  idx.message_end_time_ns = chunk_end_ns_;
  idx.chunk_start_offset = file_offset_;
  idx.compression = comp;
  idx.compressed_size = payload_size;
  idx.uncompressed_size = chunk_records_.size();

  // Chunk header and the Message Index records go into out_; the (possibly large) payload is
  // written from its own buffer in between, all before anything else touches the file.
  out_.clear();
  const size_t at = begin_record(out_, Opcode::chunk);
  put_u64(out_, chunk_start_ns_);
  put_u64(out_, chunk_end_ns_);
  put_u64(out_, chunk_records_.size());
  put_u32(out_, crc);
  put_string(out_, comp);
  put_u64(out_, payload_size);
  set_u64(out_, at, out_.size() - at - 8 + payload_size);
  const size_t header_size = out_.size();
  idx.chunk_length = header_size + payload_size;

  std::vector<uint8_t> index_bytes;
  uint64_t index_offset = file_offset_ + idx.chunk_length;
  for (const auto& [channel_id, entries] : chunk_index_entries_) {
    idx.message_index_offsets[channel_id] = index_offset + index_bytes.size();
    const size_t rat = begin_record(index_bytes, Opcode::message_index);
    put_u16(index_bytes, channel_id);
    put_u32(index_bytes, static_cast<uint32_t>(entries.size() * 16));
    for (const auto& e : entries) {
      put_u64(index_bytes, e.log_time_ns);
      put_u64(index_bytes, e.offset);
    }
    end_record(index_bytes, rat);
  }
  idx.message_index_length = index_bytes.size();

  // One contiguous buffer so that a single write(2) puts the whole chunk in the page cache:
  // a SIGKILL then leaves either all of it or none of it beyond a partial tail.
  out_.insert(out_.end(), payload, payload + payload_size);
  out_.insert(out_.end(), index_bytes.begin(), index_bytes.end());
  write_raw(out_.data(), out_.size());
  if (options_.fsync_chunks) ::fdatasync(fd_);

  stats_.uncompressed_bytes += chunk_records_.size();
  ++stats_.chunks;
  chunk_indexes_.push_back(std::move(idx));
  chunk_records_.clear();
  chunk_index_entries_.clear();
  chunk_schemas_.clear();
  chunk_channels_.clear();
  chunk_messages_ = 0;
}

void Writer::close() {
  if (fd_ < 0) return;
  flush();
  out_.clear();
  {
    // DataEnd carries the CRC of everything before it.
    const uint32_t crc = data_crc_;
    const size_t at = begin_record(out_, Opcode::data_end);
    put_u32(out_, crc);
    end_record(out_, at);
  }
  const uint64_t summary_start = file_offset_ + out_.size();
  struct Group {
    Opcode op;
    uint64_t start;
    uint64_t length;
  };
  std::vector<Group> groups;
  auto group = [&](Opcode op, auto&& body) {
    const uint64_t start = file_offset_ + out_.size();
    body();
    const uint64_t end = file_offset_ + out_.size();
    if (end > start) groups.push_back({op, start, end - start});
  };
  group(Opcode::schema, [&] { for (const auto& s : schemas_) encode_schema(out_, s); });
  group(Opcode::channel, [&] { for (const auto& c : channels_) encode_channel(out_, c); });
  group(Opcode::statistics, [&] {
    const size_t at = begin_record(out_, Opcode::statistics);
    put_u64(out_, statistics_.message_count);
    put_u16(out_, static_cast<uint16_t>(schemas_.size()));
    put_u32(out_, static_cast<uint32_t>(channels_.size()));
    put_u32(out_, 0);
    put_u32(out_, 0);
    put_u32(out_, static_cast<uint32_t>(chunk_indexes_.size()));
    put_u64(out_, statistics_.message_start_time_ns);
    put_u64(out_, statistics_.message_end_time_ns);
    put_u32(out_, static_cast<uint32_t>(statistics_.channel_message_counts.size() * 10));
    for (const auto& [id, n] : statistics_.channel_message_counts) {
      put_u16(out_, id);
      put_u64(out_, n);
    }
    end_record(out_, at);
  });
  group(Opcode::chunk_index, [&] {
    for (const auto& c : chunk_indexes_) {
      const size_t at = begin_record(out_, Opcode::chunk_index);
      put_u64(out_, c.message_start_time_ns);
      put_u64(out_, c.message_end_time_ns);
      put_u64(out_, c.chunk_start_offset);
      put_u64(out_, c.chunk_length);
      put_u32(out_, static_cast<uint32_t>(c.message_index_offsets.size() * 10));
      for (const auto& [id, off] : c.message_index_offsets) {
        put_u16(out_, id);
        put_u64(out_, off);
      }
      put_u64(out_, c.message_index_length);
      put_string(out_, c.compression);
      put_u64(out_, c.compressed_size);
      put_u64(out_, c.uncompressed_size);
      end_record(out_, at);
    }
  });
  const uint64_t summary_offset_start = file_offset_ + out_.size();
  for (const auto& g : groups) {
    const size_t at = begin_record(out_, Opcode::summary_offset);
    put_u8(out_, static_cast<uint8_t>(g.op));
    put_u64(out_, g.start);
    put_u64(out_, g.length);
    end_record(out_, at);
  }
  // Footer; its CRC covers the summary section through the footer's summary_offset_start.
  const size_t summary_pos_in_out = static_cast<size_t>(summary_start - file_offset_);
  put_u8(out_, static_cast<uint8_t>(Opcode::footer));
  put_u64(out_, 8 + 8 + 4);
  put_u64(out_, summary_start);
  put_u64(out_, summary_offset_start);
  const uint32_t summary_crc =
      crc32_update(0, out_.data() + summary_pos_in_out, out_.size() - summary_pos_in_out);
  put_u32(out_, summary_crc);
  put_bytes(out_, kMagic, sizeof(kMagic));
  write_raw(out_.data(), out_.size());
  ::fdatasync(fd_);
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0) throw IoError("closing '" + path_ + "' failed: " + std::strerror(errno));
}

}  // namespace exabot::bag::mcap
