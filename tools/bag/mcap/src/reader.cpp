#include "exabot/bag/mcap/reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "exabot/bag/mcap/compression.hpp"
#include "exabot/bag/mcap/crc32.hpp"
#include "serialize.hpp"

namespace exabot::bag::mcap {
using namespace detail;

namespace {

constexpr size_t kRecordPrefix = 9;        // opcode + uint64 length
constexpr size_t kFooterRecord = 9 + 20;   // summary_start, summary_offset_start, summary_crc

Schema decode_schema(Cursor& c) {
  Schema s;
  s.id = c.u16();
  s.name = c.str();
  s.encoding = c.str();
  const uint32_t n = c.u32();
  const uint8_t* p = c.skip(n);
  s.data.assign(p, p + n);
  return s;
}

Channel decode_channel(Cursor& c) {
  Channel ch;
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.str();
  ch.message_encoding = c.str();
  ch.metadata = c.string_map();
  return ch;
}

ChunkIndex decode_chunk_index(Cursor& c) {
  ChunkIndex i;
  i.message_start_time_ns = c.u64();
  i.message_end_time_ns = c.u64();
  i.chunk_start_offset = c.u64();
  i.chunk_length = c.u64();
  i.message_index_offsets = c.u16_u64_map();
  i.message_index_length = c.u64();
  i.compression = c.str();
  i.compressed_size = c.u64();
  i.uncompressed_size = c.u64();
  return i;
}

}  // namespace

void parse_chunk_records(const uint8_t* data, size_t size, std::map<uint16_t, Schema>& schemas,
                         std::map<uint16_t, Channel>& channels, std::vector<Message>* messages) {
  Cursor c(data, size);
  while (c.remaining() > 0) {
    const auto op = static_cast<Opcode>(c.u8());
    const uint64_t len = c.u64();
    c.need(len);
    Cursor rec(c.skip(len), len);
    if (op == Opcode::schema) {
      Schema s = decode_schema(rec);
      schemas[s.id] = std::move(s);
    } else if (op == Opcode::channel) {
      Channel ch = decode_channel(rec);
      channels[ch.id] = std::move(ch);
    } else if (op == Opcode::message && messages != nullptr) {
      Message m;
      m.channel_id = rec.u16();
      m.sequence = rec.u32();
      m.log_time_ns = rec.u64();
      m.publish_time_ns = rec.u64();
      m.data.assign(rec.here(), rec.here() + rec.remaining());
      messages->push_back(std::move(m));
    }
  }
}

Reader::Reader(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw IoError("cannot open '" + path + "': " + std::strerror(errno));
  struct stat st {};
  ::fstat(fd_, &st);
  info_.file_size_bytes = static_cast<uint64_t>(st.st_size);
  std::vector<uint8_t> head;
  if (info_.file_size_bytes < sizeof(kMagic) + kRecordPrefix) {
    ::close(fd_);
    throw IoError("'" + path + "' is too short to be an MCAP file");
  }
  read_at(0, sizeof(kMagic) + kRecordPrefix, head);
  if (std::memcmp(head.data(), kMagic, sizeof(kMagic)) != 0 || head[8] != static_cast<uint8_t>(Opcode::header)) {
    ::close(fd_);
    throw IoError("'" + path + "' is not an MCAP file (bad magic or no Header record)");
  }
  if (!read_summary()) scan();
}

Reader::~Reader() {
  if (fd_ >= 0) ::close(fd_);
}

void Reader::read_at(uint64_t offset, size_t size, std::vector<uint8_t>& out) const {
  out.resize(size);
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::pread(fd_, out.data() + done, size - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw IoError("read of '" + path_ + "' failed at offset " + std::to_string(offset + done));
    done += static_cast<size_t>(n);
  }
}

bool Reader::read_summary() {
  const uint64_t size = info_.file_size_bytes;
  std::vector<uint8_t> buf;
  // Header record (profile, library).
  read_at(sizeof(kMagic), kRecordPrefix, buf);
  Cursor hc(buf.data() + 1, 8);
  const uint64_t header_len = hc.u64();
  // A damaged Header record is an error, not a reason to scan: nothing after it can be trusted
  // to start where the header says.
  if (header_len > size - sizeof(kMagic) - kRecordPrefix) {
    throw IoError("'" + path_ + "': the Header record is damaged (length " + std::to_string(header_len) +
                  " runs past the end of the file)");
  }
  read_at(sizeof(kMagic) + kRecordPrefix, header_len, buf);
  try {
    Cursor h(buf.data(), buf.size());
    info_.profile = h.str();
    info_.library = h.str();
  } catch (const FormatError& e) {
    throw IoError("'" + path_ + "': the Header record is damaged (" + e.what() + ")");
  }
  if (size < 2 * sizeof(kMagic) + kRecordPrefix + header_len + kFooterRecord) {
    info_.recovery_note = "file ends before a footer";
    return false;
  }
  read_at(size - sizeof(kMagic) - kFooterRecord, kFooterRecord + sizeof(kMagic), buf);
  if (std::memcmp(buf.data() + kFooterRecord, kMagic, sizeof(kMagic)) != 0 ||
      buf[0] != static_cast<uint8_t>(Opcode::footer)) {
    info_.recovery_note = "no footer and closing magic (recording was not finished)";
    return false;
  }
  Cursor f(buf.data() + kRecordPrefix, 20);
  const uint64_t summary_start = f.u64();
  const uint64_t summary_offset_start = f.u64();
  const uint32_t summary_crc = f.u32();
  const uint64_t footer_at = size - sizeof(kMagic) - kFooterRecord;
  if (summary_start == 0 || summary_start > footer_at) {
    info_.recovery_note = "footer has no summary section";
    return false;
  }
  std::vector<uint8_t> summary;
  read_at(summary_start, static_cast<size_t>(footer_at + kRecordPrefix + 16 - summary_start), summary);
  if (summary_crc != 0 && crc32_update(0, summary.data(), summary.size()) != summary_crc) {
    info_.recovery_note = "summary CRC mismatch";
    return false;
  }
  const uint64_t summary_end = summary_offset_start != 0 ? summary_offset_start : footer_at;
  try {
    Cursor c(summary.data(), static_cast<size_t>(summary_end - summary_start));
    while (c.remaining() > 0) {
      const auto op = static_cast<Opcode>(c.u8());
      const uint64_t len = c.u64();
      c.need(len);
      Cursor rec(c.skip(len), len);
      if (op == Opcode::schema) {
        Schema s = decode_schema(rec);
        schemas_[s.id] = std::move(s);
      } else if (op == Opcode::channel) {
        Channel ch = decode_channel(rec);
        channels_[ch.id] = std::move(ch);
      } else if (op == Opcode::chunk_index) {
        info_.chunks.push_back(decode_chunk_index(rec));
      } else if (op == Opcode::statistics) {
        Statistics& s = info_.statistics;
        s.message_count = rec.u64();
        s.schema_count = rec.u16();
        s.channel_count = rec.u32();
        s.attachment_count = rec.u32();
        s.metadata_count = rec.u32();
        s.chunk_count = rec.u32();
        s.message_start_time_ns = rec.u64();
        s.message_end_time_ns = rec.u64();
        s.channel_message_counts = rec.u16_u64_map();
      }
    }
  } catch (const FormatError& e) {
    info_.recovery_note = std::string("summary malformed: ") + e.what();
    schemas_.clear();
    channels_.clear();
    info_.chunks.clear();
    return false;
  }
  info_.valid_end_offset = size;
  return true;
}

void Reader::scan() {
  info_.recovered = true;
  info_.chunks.clear();
  info_.statistics = Statistics{};
  const uint64_t size = info_.file_size_bytes;
  uint64_t off = sizeof(kMagic);
  std::vector<uint8_t> buf;
  std::vector<uint8_t> records;
  std::vector<Message> messages;
  std::string stop = "end of file";
  bool first = true;
  while (true) {
    if (off + kRecordPrefix > size) {
      if (off < size) stop = "partial record header at offset " + std::to_string(off);
      break;
    }
    read_at(off, kRecordPrefix, buf);
    const auto op = static_cast<Opcode>(buf[0]);
    Cursor lc(buf.data() + 1, 8);
    const uint64_t len = lc.u64();
    if (len > size - off - kRecordPrefix) {
      stop = "record at offset " + std::to_string(off) + " is cut off (" + std::to_string(size - off - kRecordPrefix) +
             " of " + std::to_string(len) + " bytes)";
      break;
    }
    if (op == Opcode::data_end || op == Opcode::footer) {
      stop = "data end reached";
      off += kRecordPrefix + len;
      break;
    }
    try {
      if (op == Opcode::header && first) {
        read_at(off + kRecordPrefix, len, buf);
        Cursor h(buf.data(), buf.size());
        info_.profile = h.str();
        info_.library = h.str();
      } else if (op == Opcode::schema || op == Opcode::channel) {
        read_at(off + kRecordPrefix, len, buf);
        Cursor rec(buf.data(), buf.size());
        if (op == Opcode::schema) {
          Schema s = decode_schema(rec);
          schemas_[s.id] = std::move(s);
        } else {
          Channel ch = decode_channel(rec);
          channels_[ch.id] = std::move(ch);
        }
      } else if (op == Opcode::chunk) {
        ChunkIndex idx;
        idx.chunk_start_offset = off;
        idx.chunk_length = kRecordPrefix + len;
        load_chunk(idx, records);  // validates the CRC; fills idx fields below
        read_at(off + kRecordPrefix, std::min<uint64_t>(len, 64 * 1024), buf);
        Cursor ch(buf.data(), buf.size());
        idx.message_start_time_ns = ch.u64();
        idx.message_end_time_ns = ch.u64();
        idx.uncompressed_size = ch.u64();
        ch.u32();
        idx.compression = ch.str();
        idx.compressed_size = ch.u64();
        messages.clear();
        parse_chunk_records(records.data(), records.size(), schemas_, channels_, &messages);
        Statistics& s = info_.statistics;
        for (const auto& m : messages) {
          if (s.message_count == 0) s.message_start_time_ns = s.message_end_time_ns = m.log_time_ns;
          ++s.message_count;
          s.message_start_time_ns = std::min(s.message_start_time_ns, m.log_time_ns);
          s.message_end_time_ns = std::max(s.message_end_time_ns, m.log_time_ns);
          ++s.channel_message_counts[m.channel_id];
        }
        info_.chunks.push_back(std::move(idx));
      }
    } catch (const std::exception& e) {
      stop = "record at offset " + std::to_string(off) + " is corrupt (" + e.what() + ")";
      break;
    }
    first = false;
    off += kRecordPrefix + len;
  }
  info_.valid_end_offset = std::min(off, size);
  info_.statistics.chunk_count = static_cast<uint32_t>(info_.chunks.size());
  info_.statistics.schema_count = static_cast<uint16_t>(schemas_.size());
  info_.statistics.channel_count = static_cast<uint32_t>(channels_.size());
  if (info_.recovery_note.empty()) info_.recovery_note = "no valid summary";
  info_.recovery_note += "; scanned " + std::to_string(info_.chunks.size()) + " whole chunks, stopped: " + stop;
}

void Reader::load_chunk(const ChunkIndex& idx, std::vector<uint8_t>& records) const {
  std::vector<uint8_t> raw;
  read_at(idx.chunk_start_offset, static_cast<size_t>(idx.chunk_length), raw);
  if (raw[0] != static_cast<uint8_t>(Opcode::chunk)) throw FormatError("no Chunk record at the indexed offset");
  Cursor c(raw.data() + kRecordPrefix, raw.size() - kRecordPrefix);
  c.u64();
  c.u64();
  const uint64_t uncompressed_size = c.u64();
  const uint32_t crc = c.u32();
  const Compression comp = parse_compression(c.str());
  const uint64_t n = c.u64();
  const uint8_t* payload = c.skip(n);
  decompress(comp, payload, n, uncompressed_size, records);
  if (crc != 0 && crc32_update(0, records.data(), records.size()) != crc) throw FormatError("chunk CRC mismatch");
}

void Reader::read_messages(const std::function<bool(const Message&)>& fn) const {
  std::vector<uint8_t> records;
  std::vector<Message> messages;
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  for (const auto& idx : info_.chunks) {
    load_chunk(idx, records);
    messages.clear();
    parse_chunk_records(records.data(), records.size(), schemas, channels, &messages);
    std::stable_sort(messages.begin(), messages.end(),
                     [](const Message& a, const Message& b) { return a.log_time_ns < b.log_time_ns; });
    for (const auto& m : messages) {
      if (!fn(m)) return;
    }
  }
}

std::vector<Reader::ChunkProblem> Reader::verify() const {
  std::vector<ChunkProblem> problems;
  std::vector<uint8_t> records;
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  std::vector<Message> messages;
  for (size_t i = 0; i < info_.chunks.size(); ++i) {
    const auto& idx = info_.chunks[i];
    try {
      load_chunk(idx, records);
      messages.clear();
      parse_chunk_records(records.data(), records.size(), schemas, channels, &messages);
    } catch (const std::exception& e) {
      problems.push_back({i, idx.chunk_start_offset, e.what()});
    }
  }
  return problems;
}

size_t Reader::chunks_without_crc() const {
  size_t n = 0;
  std::vector<uint8_t> raw;
  for (const auto& idx : info_.chunks) {
    // The chunk record's prefix: opcode, length, start/end time, uncompressed size, then the CRC.
    constexpr size_t kCrcAt = kRecordPrefix + 3 * sizeof(uint64_t);
    if (idx.chunk_length < kCrcAt + sizeof(uint32_t)) continue;
    read_at(idx.chunk_start_offset, kCrcAt + sizeof(uint32_t), raw);
    uint32_t crc = 0;
    std::memcpy(&crc, raw.data() + kCrcAt, sizeof(crc));
    if (crc == 0) ++n;
  }
  return n;
}

}  // namespace exabot::bag::mcap
