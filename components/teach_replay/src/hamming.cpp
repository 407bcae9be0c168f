#include "exabot/teach_replay/hamming.hpp"

#include <bit>
#include <cstring>

namespace exabot::teach_replay {
namespace {

inline std::uint64_t word(const std::uint8_t* p, int i) {
  std::uint64_t w;
  std::memcpy(&w, p + 8 * i, 8);  // one unaligned load
  return w;
}

// The query's four words live in registers for a whole scan.
struct Query {
  explicit Query(const std::uint8_t* q) : w0(word(q, 0)), w1(word(q, 1)), w2(word(q, 2)), w3(word(q, 3)) {}
  int distance(const std::uint8_t* r) const {
    return std::popcount(w0 ^ word(r, 0)) + std::popcount(w1 ^ word(r, 1)) + std::popcount(w2 ^ word(r, 2)) +
           std::popcount(w3 ^ word(r, 3));
  }
  std::uint64_t w0, w1, w2, w3;
};

inline int distance32(const std::uint8_t* a, const std::uint8_t* b) { return Query(a).distance(b); }

}  // namespace

int hamming32(const std::uint8_t* a, const std::uint8_t* b) { return distance32(a, b); }

// The POPCNT clone is 2-3x faster than the portable bit-trick popcount on x86-64 (measured by
// exabot_bench_replay); the loader picks it when the CPU has the instruction.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("popcnt", "default")))
#endif
BestTwo best_two(const std::uint8_t* query, const std::uint8_t* rows, std::size_t n,
                 const std::uint8_t* excluded) {
  int best = 257;
  int second = 257;
  int best_index = -1;
  const Query q(query);
  for (std::size_t i = 0; i < n; ++i) {
    if (excluded != nullptr && excluded[i] != 0) continue;
    const int d = q.distance(rows + i * kDescriptorBytes);
    if (d < second) {
      if (d < best) {
        second = best;
        best = d;
        best_index = static_cast<int>(i);
      } else {
        second = d;
      }
    }
  }
  return BestTwo{best_index, best, second};
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("popcnt", "default")))
#endif
BestTwo best_two_tracking(const std::uint8_t* query, const std::uint8_t* rows, std::size_t n,
                          std::uint16_t* row_best_distance, std::uint32_t* row_best_query,
                          std::uint32_t query_id) {
  int best = 257;
  int second = 257;
  int best_index = -1;
  const Query q(query);
  for (std::size_t i = 0; i < n; ++i) {
    const int d = q.distance(rows + i * kDescriptorBytes);
    if (d < row_best_distance[i]) {
      row_best_distance[i] = static_cast<std::uint16_t>(d);
      row_best_query[i] = query_id;
    }
    if (d < second) {
      if (d < best) {
        second = best;
        best = d;
        best_index = static_cast<int>(i);
      } else {
        second = d;
      }
    }
  }
  return BestTwo{best_index, best, second};
}

}  // namespace exabot::teach_replay
