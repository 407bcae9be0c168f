#pragma once
// Nearest and second-nearest BRIEF-32 descriptor by Hamming distance (thesis Ch. 6: the
// ratio test of Algorithms 4 and 5). The hot path of replay: a 64-bit popcount loop, with a
// POPCNT-instruction clone picked at load time on x86-64 (no -march flags needed).

#include <cstddef>
#include <cstdint>

namespace exabot::teach_replay {

inline constexpr std::size_t kDescriptorBytes = 32;

struct BestTwo {
  int best_index = -1;         // row of the nearest descriptor, -1 when there is no row
  int best_distance = 257;     // bits; 257 = none
  int second_distance = 257;   // bits, second nearest among the other rows; 257 = none
};

// Exact Hamming distance of two 32-byte descriptors.
int hamming32(const std::uint8_t* a, const std::uint8_t* b);

// Searches `rows` (n rows of 32 bytes, contiguous) for the two nearest to `query`. Rows with
// excluded[i] != 0 are skipped (excluded may be null). Ties keep the lowest row index.
BestTwo best_two(const std::uint8_t* query, const std::uint8_t* rows, std::size_t n,
                 const std::uint8_t* excluded = nullptr);

// As best_two (no exclusion), and also keeps, per row, the nearest query seen so far:
// row_best_distance[i] / row_best_query[i] are lowered when this query is nearer (ties keep
// the earlier query). Used for the mutual (cross) check of replay.
BestTwo best_two_tracking(const std::uint8_t* query, const std::uint8_t* rows, std::size_t n,
                          std::uint16_t* row_best_distance, std::uint32_t* row_best_query,
                          std::uint32_t query_id);

// The ratio test of the thesis: accept when best < ratio * second (strict; with no second
// row the match is rejected, as a lone candidate cannot be told apart from noise).
inline bool passes_ratio(const BestTwo& m, float ratio) {
  return m.best_index >= 0 && m.second_distance <= 256 &&
         static_cast<float>(m.best_distance) < ratio * static_cast<float>(m.second_distance);
}

}  // namespace exabot::teach_replay
