// The one best-two Hamming kernel (features/hamming.hpp): every code path (the AVX-512 block
// kernel where the CPU has it, the POPCNT clone, any row length, exclusion masks) against a
// bit-by-bit brute force, including the block edges and ties.
#include <gtest/gtest.h>

#include <bitset>
#include <random>
#include <vector>

#include "exabot/features/hamming.hpp"

namespace exabot::features {
namespace {

int reference(const std::uint8_t* a, const std::uint8_t* b, std::size_t bytes) {
  int bits = 0;
  for (std::size_t i = 0; i < bytes; ++i) bits += static_cast<int>(std::bitset<8>(a[i] ^ b[i]).count());
  return bits;
}

BestTwo brute_force(const std::uint8_t* q, const std::vector<std::uint8_t>& rows, std::size_t n, std::size_t bytes,
                    const std::uint8_t* excluded) {
  BestTwo m{-1, no_distance(bytes), no_distance(bytes)};
  for (std::size_t i = 0; i < n; ++i) {
    if (excluded != nullptr && excluded[i] != 0) continue;
    const int d = reference(q, rows.data() + i * bytes, bytes);
    if (d < m.best_distance) {
      m.second_distance = m.best_distance;
      m.best_distance = d;
      m.best_index = static_cast<int>(i);
    } else if (d < m.second_distance) {
      m.second_distance = d;
    }
  }
  return m;
}

TEST(BestTwo, GivenEveryRowCountAroundTheBlockEdgesThenTheKernelEqualsBruteForce) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  for (const std::size_t bytes : {std::size_t{32}, std::size_t{16}, std::size_t{64}, std::size_t{61}}) {
    for (std::size_t n : {0, 1, 2, 7, 8, 9, 15, 16, 17, 63, 255, 256, 257, 263, 520, 1000}) {
      std::vector<std::uint8_t> rows(n * bytes);
      for (auto& b : rows) b = static_cast<std::uint8_t>(byte(rng));
      // Duplicates and near-duplicates of an early row: ties that must keep the lowest index.
      for (std::size_t i = 5; i < n; i += 37) std::copy_n(rows.begin(), bytes, rows.begin() + static_cast<long>(i * bytes));
      std::vector<std::uint8_t> excluded(n, 0);
      for (std::size_t i = 0; i < n; i += 3) excluded[i] = 1;
      for (int trial = 0; trial < 8; ++trial) {
        std::vector<std::uint8_t> q(bytes);
        for (auto& b : q) b = static_cast<std::uint8_t>(byte(rng));
        if (trial == 0 && n > 0) std::copy_n(rows.begin(), bytes, q.begin());  // exact hits, distance 0
        if (trial == 1 && n > 0) {
          std::copy_n(rows.begin(), bytes, q.begin());
          q[3] ^= 0x11;
        }
        for (const std::uint8_t* mask : {static_cast<const std::uint8_t*>(nullptr), static_cast<const std::uint8_t*>(excluded.data())}) {
          const BestTwo want = brute_force(q.data(), rows, n, bytes, mask);
          const BestTwo got = best_two(q.data(), rows.data(), n, mask, bytes);
          EXPECT_EQ(got.best_index, want.best_index) << "bytes " << bytes << " n " << n << " trial " << trial;
          EXPECT_EQ(got.best_distance, want.best_distance) << "bytes " << bytes << " n " << n;
          EXPECT_EQ(got.second_distance, want.second_distance) << "bytes " << bytes << " n " << n;
        }
      }
      for (std::size_t i = 0; i + 1 < n && i < 20; ++i) {
        EXPECT_EQ(hamming_distance(rows.data(), rows.data() + (i + 1) * bytes, bytes),
                  reference(rows.data(), rows.data() + (i + 1) * bytes, bytes));
      }
    }
  }
}

}  // namespace
}  // namespace exabot::features
