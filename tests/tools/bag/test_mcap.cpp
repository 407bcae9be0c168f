// MCAP writer/reader: round trip, compression variants, chunk bounds, crash recovery.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "exabot/bag/mcap/crc32.hpp"
#include "exabot/bag/mcap/reader.hpp"
#include "exabot/bag/mcap/writer.hpp"

using namespace exabot::bag::mcap;
namespace fs = std::filesystem;

namespace {

fs::path temp_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("exabot_bag_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

// Payload of message i: size varies with i, bytes depend on i and position (so swaps show).
std::vector<uint8_t> payload(uint32_t i) {
  std::vector<uint8_t> b(16 + (i * 37) % 3000);
  for (size_t k = 0; k < b.size(); ++k) b[k] = static_cast<uint8_t>((i * 131 + k * 7) & 0xFF);
  return b;
}

struct Written {
  uint16_t image, text;
};

Written write_file(const fs::path& path, const WriterOptions& opt, uint32_t n) {
  Writer w(path.string(), opt);
  const uint16_t s1 = w.add_schema("sensor_msgs/msg/Image", "ros2msg", {'u', 'i', 'n', 't', '8'});
  const uint16_t s2 = w.add_schema("std_msgs/msg/String", "ros2msg", {'s'});
  const uint16_t c1 = w.add_channel(s1, "/camera/image_raw", "cdr", {{"offered_qos_profiles", "- history: 3\n"}});
  const uint16_t c2 = w.add_channel(s2, "/chatter", "cdr", {});
  for (uint32_t i = 0; i < n; ++i) {
    const auto p = payload(i);
    EXPECT_EQ(w.write(i % 3 == 0 ? c2 : c1, i, 1'000'000'000ULL + i * 1000ULL, 500 + i, p.data(), p.size()),
              WriteStatus::ok);
  }
  w.close();
  return {c1, c2};
}

std::vector<Message> read_all(const Reader& r) {
  std::vector<Message> v;
  r.read_messages([&](const Message& m) {
    v.push_back(m);
    return true;
  });
  return v;
}

}  // namespace

TEST(Crc32, GivenTheStandardCheckStringThenMatchesTheKnownValue) {
  // CRC-32/ISO-HDLC check value of "123456789".
  EXPECT_EQ(crc32_update(0, "123456789", 9), 0xCBF43926U);
  // WHEN split in two THEN the running CRC is the same.
  EXPECT_EQ(crc32_update(crc32_update(0, "12345", 5), "6789", 4), 0xCBF43926U);
}

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, GivenMessagesWrittenWhenReadBackThenEverythingMatches) {
  // GIVEN 500 messages on two channels, 16 KiB chunks, each compression
  WriterOptions opt;
  opt.compression = GetParam();
  opt.chunk_size_bytes = 16 * 1024;
  const auto path = temp_file(std::string("rt_") + compression_name(GetParam()) + ".mcap");
  const auto ids = write_file(path, opt, 500);
  // WHEN read
  Reader r(path.string());
  // THEN the summary is used, counts and metadata match, and every byte is back in order
  EXPECT_FALSE(r.info().recovered);
  EXPECT_EQ(r.info().profile, "ros2");
  EXPECT_EQ(r.info().statistics.message_count, 500U);
  EXPECT_GT(r.info().chunks.size(), 10U);
  for (const auto& c : r.info().chunks) EXPECT_EQ(c.compression, compression_name(GetParam()));
  ASSERT_EQ(r.channels().size(), 2U);
  EXPECT_EQ(r.channels().at(ids.image).topic, "/camera/image_raw");
  EXPECT_EQ(r.channels().at(ids.image).metadata.at("offered_qos_profiles"), "- history: 3\n");
  EXPECT_EQ(r.schemas().at(r.channels().at(ids.text).schema_id).name, "std_msgs/msg/String");
  EXPECT_EQ(r.info().statistics.channel_message_counts.at(ids.text), 167U);
  const auto msgs = read_all(r);
  ASSERT_EQ(msgs.size(), 500U);
  for (uint32_t i = 0; i < msgs.size(); ++i) {
    EXPECT_EQ(msgs[i].sequence, i);
    EXPECT_EQ(msgs[i].log_time_ns, 1'000'000'000ULL + i * 1000ULL);
    EXPECT_EQ(msgs[i].publish_time_ns, 500U + i);
    EXPECT_EQ(msgs[i].channel_id, i % 3 == 0 ? ids.text : ids.image);
    EXPECT_EQ(msgs[i].data, payload(i)) << "message " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip, ::testing::Values(Compression::none, Compression::zstd, Compression::lz4));

TEST(Writer, GivenCompressibleDataWhenZstdOrLz4ThenTheFileIsSmaller) {
  WriterOptions opt;
  const auto plain = temp_file("size_none.mcap");
  write_file(plain, opt, 300);
  for (auto c : {Compression::zstd, Compression::lz4}) {
    opt.compression = c;
    const auto p = temp_file(std::string("size_") + compression_name(c) + ".mcap");
    write_file(p, opt, 300);
    EXPECT_LT(fs::file_size(p), fs::file_size(plain) / 2) << compression_name(c);
  }
}

TEST(Writer, GivenAnOpenChunkWhenItsDurationPassesThenFlushIfDueWritesIt) {
  // GIVEN a writer with a 20 ms chunk duration and one message
  WriterOptions opt;
  opt.chunk_duration_ms = 20;
  const auto path = temp_file("time.mcap");
  Writer w(path.string(), opt);
  const auto ch = w.add_channel(0, "/t", "cdr", {});
  const uint8_t b[4] = {0, 1, 0, 0};
  w.write(ch, 1, 10, 10, b, 4);
  w.flush_if_due();
  // THEN not yet on disk (chunk still young)
  EXPECT_EQ(w.stats().chunks, 0U);
  // WHEN the duration passes
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  w.flush_if_due();
  // THEN the chunk has been written and a reader of the unfinished file finds the message
  EXPECT_EQ(w.stats().chunks, 1U);
  Reader r(path.string());
  EXPECT_TRUE(r.info().recovered);
  EXPECT_EQ(read_all(r).size(), 1U);
  w.close();
}

TEST(Reader, GivenAFileCutAtAnyByteThenExactlyTheWholeChunksAreRecovered) {
  // GIVEN a finished file with many small chunks
  WriterOptions opt;
  opt.compression = Compression::zstd;
  opt.chunk_size_bytes = 8192;
  const auto path = temp_file("cut_src.mcap");
  write_file(path, opt, 200);
  Reader full(path.string());
  const auto chunks = full.info().chunks;
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Messages contained in the first k chunks, from the summary's own chunk list.
  std::vector<uint64_t> msgs_before(chunks.size() + 1, 0);
  {
    uint64_t count = 0;
    size_t k = 0;
    full.read_messages([&](const Message& m) {
      while (k < chunks.size() && m.log_time_ns > chunks[k].message_end_time_ns) msgs_before[++k] = count;
      ++count;
      return true;
    });
    for (; k < chunks.size(); ++k) msgs_before[k + 1] = count;
  }
  // WHEN cut at 60 positions spread over the file (and just around chunk ends)
  std::vector<size_t> cuts;
  for (int i = 1; i <= 60; ++i) cuts.push_back(bytes.size() * static_cast<size_t>(i) / 61);
  for (const auto& c : chunks) {
    cuts.push_back(c.chunk_start_offset + c.chunk_length - 1);
    cuts.push_back(c.chunk_start_offset + c.chunk_length);
  }
  const auto cut_path = temp_file("cut.mcap");
  for (size_t cut : cuts) {
    {
      std::ofstream o(cut_path, std::ios::binary | std::ios::trunc);
      o.write(bytes.data(), static_cast<std::streamsize>(cut));
    }
    // THEN the reader never throws, says recovered, and returns the messages of every chunk
    // that ends before the cut
    Reader r(cut_path.string());
    EXPECT_TRUE(r.info().recovered) << cut;
    size_t whole = 0;
    while (whole < chunks.size() && chunks[whole].chunk_start_offset + chunks[whole].chunk_length <= cut) ++whole;
    EXPECT_EQ(r.info().chunks.size(), whole) << "cut at " << cut;
    const auto msgs = read_all(r);
    EXPECT_EQ(msgs.size(), msgs_before[whole]) << "cut at " << cut;
    for (uint32_t i = 0; i < msgs.size(); ++i) ASSERT_EQ(msgs[i].data, payload(i));
  }
}

TEST(Reader, GivenACorruptChunkThenReadingStopsBeforeIt) {
  WriterOptions opt;
  opt.chunk_size_bytes = 8192;
  const auto path = temp_file("corrupt.mcap");
  write_file(path, opt, 100);
  const auto chunks = Reader(path.string()).info().chunks;
  ASSERT_GT(chunks.size(), 3U);
  // GIVEN one flipped byte inside the third chunk's records, and no summary (as after a crash)
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(chunks[2].chunk_start_offset + chunks[2].chunk_length - 10));
  f.put('\x5a');
  f.close();
  fs::resize_file(path, chunks.back().chunk_start_offset + chunks.back().chunk_length);
  // THEN the CRC check stops the scan after two chunks
  Reader r(path.string());
  EXPECT_TRUE(r.info().recovered);
  EXPECT_EQ(r.info().chunks.size(), 2U);
  EXPECT_NE(r.info().recovery_note.find("CRC"), std::string::npos) << r.info().recovery_note;
}

TEST(Reader, GivenAFinishedFileWithAFlippedByteInAChunkThenVerifyNamesThatChunk) {
  // Issue 15: `info` read only the summary and called such a file fine while `play` stopped in it.
  WriterOptions opt;
  opt.chunk_size_bytes = 8192;
  const auto path = temp_file("flipped.mcap");
  write_file(path, opt, 100);
  const auto chunks = Reader(path.string()).info().chunks;
  ASSERT_GT(chunks.size(), 3U);
  EXPECT_TRUE(Reader(path.string()).verify().empty());
  EXPECT_EQ(Reader(path.string()).chunks_without_crc(), 0U);
  // GIVEN one flipped byte inside the third chunk; the summary is intact
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(chunks[2].chunk_start_offset + chunks[2].chunk_length - 10));
  f.put('\x5a');
  f.close();
  Reader r(path.string());
  EXPECT_FALSE(r.info().recovered);  // the summary still reads
  // THEN verify reports exactly that chunk, with its offset and the reason
  const auto problems = r.verify();
  ASSERT_EQ(problems.size(), 1U);
  EXPECT_EQ(problems[0].index, 2U);
  EXPECT_EQ(problems[0].offset, chunks[2].chunk_start_offset);
  EXPECT_NE(problems[0].reason.find("CRC"), std::string::npos) << problems[0].reason;
}

TEST(Reader, GivenADamagedHeaderRecordThenIoErrorNamesIt) {
  const auto path = temp_file("badheader.mcap");
  write_file(path, WriterOptions{}, 5);
  // The Header record's length field (after the 8-byte magic and its opcode) set far too large.
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(9 + 7);
  f.put('\x7f');
  f.close();
  try {
    Reader r(path.string());
    FAIL() << "a damaged header was read";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("Header record is damaged"), std::string::npos) << e.what();
  }
}

TEST(Reader, GivenACorruptSummaryThenTheFileIsScanned) {
  const auto path = temp_file("badsummary.mcap");
  write_file(path, WriterOptions{}, 50);
  const auto size = fs::file_size(path);
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(size - 60));  // inside the summary section
  f.put('\x01');
  f.close();
  Reader r(path.string());
  EXPECT_TRUE(r.info().recovered);
  EXPECT_EQ(read_all(r).size(), 50U);
}

TEST(Reader, GivenAFileThatIsNotMcapThenIoError) {
  const auto path = temp_file("not.mcap");
  std::ofstream(path) << "this is not an mcap file at all, just text";
  EXPECT_THROW(Reader r(path.string()), IoError);
  EXPECT_THROW(Reader r((temp_file("missing") / "x.mcap").string()), IoError);
}

TEST(WriterOptions, GivenOutOfRangeValuesThenValidateThrows) {
  WriterOptions o;
  o.chunk_size_bytes = 100;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = WriterOptions{};
  o.chunk_duration_ms = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = WriterOptions{};
  o.compression = Compression::zstd;
  o.compression_level = 40;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_THROW(parse_compression("gzip"), std::invalid_argument);
  EXPECT_THROW(Writer w((temp_file("nodir") / "a" / "b.mcap").string(), WriterOptions{}), IoError);
}

TEST(Writer, GivenAnUnknownChannelThenWriteReportsIt) {
  const auto path = temp_file("unknown.mcap");
  Writer w(path.string(), WriterOptions{});
  const uint8_t b[4] = {0, 1, 0, 0};
  EXPECT_EQ(w.write(7, 0, 0, 0, b, 4), WriteStatus::unknown_channel);
  w.close();
  EXPECT_EQ(w.write(0, 0, 0, 0, b, 4), WriteStatus::closed);
}

TEST(CrashSafety, GivenAWriterProcessKilledWithSigkillThenTheFileIsReadableUpToTheLastChunk) {
  const auto path = temp_file("killed.mcap");
  // GIVEN a child process writing continuously with 10 ms chunks
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    WriterOptions opt;
    opt.compression = Compression::lz4;
    opt.chunk_duration_ms = 10;
    Writer w(path.string(), opt);
    const auto ch = w.add_channel(w.add_schema("t", "ros2msg", {}), "/t", "cdr", {});
    for (uint32_t i = 0;; ++i) {
      const auto p = payload(i);
      w.write(ch, i, i, i, p.data(), p.size());
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  // WHEN it is killed after some chunks are on disk
  for (int i = 0; i < 500 && (!fs::exists(path) || fs::file_size(path) < 200000); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  // THEN the reader recovers a gap-free prefix of what was written
  Reader r(path.string());
  EXPECT_TRUE(r.info().recovered);
  const auto msgs = read_all(r);
  EXPECT_GT(msgs.size(), 50U);
  EXPECT_EQ(r.info().statistics.message_count, msgs.size());
  for (uint32_t i = 0; i < msgs.size(); ++i) {
    ASSERT_EQ(msgs[i].sequence, i);
    ASSERT_EQ(msgs[i].data, payload(i));
  }
}
