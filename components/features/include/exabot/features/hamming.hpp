// The one best-two Hamming kernel of the project: nearest and second-nearest binary descriptor
// by Hamming distance (the ratio test of thesis 6.9 and Algorithms 4-5). Used by match_ratio()
// here and by the teach_replay core (teach, replay, and through it replay_eval / feature_eval).
// A 64-bit popcount loop, with a POPCNT-instruction clone picked at load time on x86-64 (no
// -march flags needed); 32-byte rows (BRIEF-32, GRIEF) keep the query in four registers.
#pragma once

#include <cstddef>
#include <cstdint>

namespace exabot::features {

inline constexpr std::size_t kBinaryDescriptorBytes = 32;  // BRIEF-32 / GRIEF: 256 tests

struct BestTwo {
  int best_index = -1;         // row of the nearest descriptor, -1 when there is no row
  int best_distance = 257;     // bits; no_distance(bytes) when there is no row
  int second_distance = 257;   // bits, second nearest among the other rows; no_distance() = none
};

// The "no such row" distance of BestTwo for rows of `bytes` bytes: one more than any distance.
constexpr int no_distance(std::size_t bytes) { return static_cast<int>(8 * bytes) + 1; }

// Exact Hamming distance of two descriptors of `bytes` bytes (any length).
int hamming_distance(const std::uint8_t* a, const std::uint8_t* b, std::size_t bytes);
inline int hamming32(const std::uint8_t* a, const std::uint8_t* b) { return hamming_distance(a, b, kBinaryDescriptorBytes); }

// Searches `rows` (n rows of `bytes` bytes, contiguous) for the two nearest to `query`. Rows
// with excluded[i] != 0 are skipped (excluded may be null). Ties keep the lowest row index.
BestTwo best_two(const std::uint8_t* query, const std::uint8_t* rows, std::size_t n,
                 const std::uint8_t* excluded = nullptr, std::size_t bytes = kBinaryDescriptorBytes);

// The ratio test of the thesis: accept when best < ratio * second (strict; with no second row
// the match is rejected, as a lone candidate cannot be told apart from noise). 32-byte rows.
inline bool passes_ratio(const BestTwo& m, float ratio) {
  return m.best_index >= 0 && m.second_distance <= 256 &&
         static_cast<float>(m.best_distance) < ratio * static_cast<float>(m.second_distance);
}

}  // namespace exabot::features
