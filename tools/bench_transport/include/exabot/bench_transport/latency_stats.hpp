#pragma once
// Latency and loss statistics of a stream of numbered frames (middleware-free).
// A receiver records one FrameRecord per delivered frame; summarize() turns them into the
// numbers exabot_bench_transport prints.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace exabot::bench_transport {

struct FrameRecord {
  uint64_t seq = 0;         // publisher's frame number, from 0
  int64_t latency_ns = 0;   // receive system time - header.stamp, ns
  int same_pointer = -1;    // 1: the very object the publisher published; 0: another one; -1: unknown
  bool intact = true;       // the sequence number written into the pixels matches header.frame_id
};

struct LatencySummary {
  uint64_t expected = 0;        // frames published
  uint64_t received = 0;        // distinct sequence numbers in [0, expected)
  uint64_t lost = 0;            // expected - received
  uint64_t duplicates = 0;      // records of a sequence number seen before
  uint64_t corrupt = 0;         // records whose pixels disagree with their header
  uint64_t copied = 0;          // records with same_pointer == 0
  uint64_t pointer_known = 0;   // records with same_pointer != -1
  double p50_ms = 0, p99_ms = 0, max_ms = 0, mean_ms = 0;  // over all records, ms
};

class StatsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Nearest-rank percentile (q in [0, 1]) of `values`; throws StatsError when empty or q is out
// of range. Copies and partially sorts its argument.
double percentile(std::vector<double> values, double q);

// Summary of `records` for a stream of `expected` frames numbered 0..expected-1. No records:
// all latencies 0 and everything lost.
LatencySummary summarize(const std::vector<FrameRecord>& records, uint64_t expected);

// Text form, one record per line "seq latency_ns same_pointer intact" (what FrameReceiver writes).
std::string format_records(const std::vector<FrameRecord>& records);
// Parses format_records' text; throws StatsError naming the line on malformed input.
std::vector<FrameRecord> parse_records(const std::string& text);

}  // namespace exabot::bench_transport
