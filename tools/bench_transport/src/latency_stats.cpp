#include "exabot/bench_transport/latency_stats.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_set>

namespace exabot::bench_transport {

double percentile(std::vector<double> values, double q) {
  if (values.empty()) throw StatsError("percentile: no values");
  if (!(q >= 0.0 && q <= 1.0)) throw StatsError("percentile: q must be in [0, 1], got " + std::to_string(q));
  // Nearest rank: the smallest value with at least q of the values at or below it.
  std::size_t rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  std::size_t k = rank == 0 ? 0 : rank - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

LatencySummary summarize(const std::vector<FrameRecord>& records, uint64_t expected) {
  LatencySummary s;
  s.expected = expected;
  std::unordered_set<uint64_t> seen;
  std::vector<double> ms;
  ms.reserve(records.size());
  double sum = 0;
  for (const auto& r : records) {
    if (!seen.insert(r.seq).second) ++s.duplicates;
    else if (r.seq < expected) ++s.received;
    if (!r.intact) ++s.corrupt;
    if (r.same_pointer != -1) ++s.pointer_known;
    if (r.same_pointer == 0) ++s.copied;
    double v = static_cast<double>(r.latency_ns) * 1e-6;
    ms.push_back(v);
    sum += v;
  }
  s.lost = expected - std::min(expected, s.received);
  if (!ms.empty()) {
    s.p50_ms = percentile(ms, 0.50);
    s.p99_ms = percentile(ms, 0.99);
    s.max_ms = *std::max_element(ms.begin(), ms.end());
    s.mean_ms = sum / static_cast<double>(ms.size());
  }
  return s;
}

std::string format_records(const std::vector<FrameRecord>& records) {
  std::ostringstream os;
  for (const auto& r : records) os << r.seq << ' ' << r.latency_ns << ' ' << r.same_pointer << ' ' << (r.intact ? 1 : 0) << '\n';
  return os.str();
}

std::vector<FrameRecord> parse_records(const std::string& text) {
  std::vector<FrameRecord> out;
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::istringstream ls(line);
    FrameRecord r;
    int intact = 0;
    std::string rest;
    if (!(ls >> r.seq >> r.latency_ns >> r.same_pointer >> intact) || (ls >> rest) ||
        r.same_pointer < -1 || r.same_pointer > 1 || (intact != 0 && intact != 1)) {
      throw StatsError("records line " + std::to_string(line_no) + ": expected 'seq latency_ns same_pointer(-1|0|1) intact(0|1)', got '" + line + "'");
    }
    r.intact = intact == 1;
    out.push_back(r);
  }
  return out;
}

}  // namespace exabot::bench_transport
