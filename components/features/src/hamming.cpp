#include "exabot/features/hamming.hpp"

#include <bit>
#include <algorithm>
#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h>
#define EXABOT_HAVE_AVX512_KERNEL 1
#endif

namespace exabot::features {
namespace {

inline std::uint64_t word(const std::uint8_t* p, std::size_t i) {
  std::uint64_t w;
  std::memcpy(&w, p + 8 * i, 8);  // one unaligned load
  return w;
}

// The query's four words live in registers for a whole scan (32-byte rows).
struct Query32 {
  explicit Query32(const std::uint8_t* q) : w0(word(q, 0)), w1(word(q, 1)), w2(word(q, 2)), w3(word(q, 3)) {}
  int distance(const std::uint8_t* r) const {
    return std::popcount(w0 ^ word(r, 0)) + std::popcount(w1 ^ word(r, 1)) + std::popcount(w2 ^ word(r, 2)) +
           std::popcount(w3 ^ word(r, 3));
  }
  std::uint64_t w0, w1, w2, w3;
};

// Any length: whole words, then the tail bytes.
struct QueryAny {
  QueryAny(const std::uint8_t* q, std::size_t bytes) : q_(q), bytes_(bytes) {}
  int distance(const std::uint8_t* r) const {
    int d = 0;
    std::size_t k = 0;
    for (; k + 8 <= bytes_; k += 8) {
      std::uint64_t x, y;
      std::memcpy(&x, q_ + k, 8);
      std::memcpy(&y, r + k, 8);
      d += std::popcount(x ^ y);
    }
    for (; k < bytes_; ++k) d += std::popcount(static_cast<unsigned>(q_[k] ^ r[k]));
    return d;
  }
  const std::uint8_t* q_;
  std::size_t bytes_;
};

// The one row-by-row best-two scan: every non-excluded row's distance is folded into the
// nearest / second pair (ties keep the first index).
template <typename Q>
inline BestTwo scan(const Q& q, const std::uint8_t* rows, std::size_t n, const std::uint8_t* excluded,
                    std::size_t bytes) {
  int best = no_distance(bytes);
  int second = best;
  int best_index = -1;
  for (std::size_t i = 0; i < n; ++i) {
    if (excluded != nullptr && excluded[i] != 0) continue;
    const int d = q.distance(rows + i * bytes);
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

#ifdef EXABOT_HAVE_AVX512_KERNEL
// GCC 12's AVX-512 headers start some intrinsics from an undefined register (_mm512_undefined_*)
// and then warn about it being uninitialized inside the header: silenced for the kernel only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Distances of a 32-byte query to rows [0, n), n a multiple of 8, into out[] (AVX-512 with
// VPOPCNTQ: two rows per register, eight rows per step). Exact, like Query32::distance().
// Two rows at p against q (the query twice): per 256-bit half (one row) the sum of its four
// qword counts, in every lane of the half.
__attribute__((target("avx512f,avx512vpopcntdq"))) inline __m512i row_sums(const std::uint8_t* p, __m512i q) {
  const __m512i c = _mm512_popcnt_epi64(_mm512_xor_si512(_mm512_loadu_si512(p), q));
  const __m512i pairs = _mm512_add_epi64(c, _mm512_permutex_epi64(c, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm512_add_epi64(pairs, _mm512_permutex_epi64(pairs, _MM_SHUFFLE(1, 0, 3, 2)));
}

__attribute__((target("avx512f,avx512vpopcntdq")))
void distances32_avx512(const std::uint8_t* query, const std::uint8_t* rows, std::size_t n, std::uint16_t* out) {
  const __m512i q = _mm512_broadcast_i64x4(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(query)));
  // Lanes 0 and 4 of a and b -> [a0 a4 b0 b4 ...].
  const __m512i pick2 = _mm512_set_epi64(0, 0, 0, 0, 12, 8, 4, 0);
  const __m512i pick4 = _mm512_set_epi64(11, 10, 9, 8, 3, 2, 1, 0);
  for (std::size_t i = 0; i < n; i += 8) {
    const std::uint8_t* p = rows + i * 32;
    const __m512i s01 = _mm512_permutex2var_epi64(row_sums(p, q), pick2, row_sums(p + 64, q));          // rows 0-3
    const __m512i s23 = _mm512_permutex2var_epi64(row_sums(p + 128, q), pick2, row_sums(p + 192, q));  // rows 4-7
    const __m512i all = _mm512_permutex2var_epi64(s01, pick4, s23);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), _mm512_cvtepi64_epi16(all));
  }
}

#pragma GCC diagnostic pop

// Both AVX-512 routines below must be usable: the distances need VPOPCNTDQ, the block minimum BW
// (Knights Mill has the first without the second).
bool have_avx512_popcount() {
  static const bool have = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vpopcntdq") &&
                           __builtin_cpu_supports("avx512bw");
  return have;
}

struct BlockTwo {
  int best, second, index;
};

BlockTwo block_best_two(const std::uint16_t* d, std::size_t m) {
  BlockTwo b{65536, 65536, -1};
  for (std::size_t k = 0; k < m; ++k) {
    const int v = d[k];
    if (v < b.second) {
      if (v < b.best) {
        b.second = b.best;
        b.best = v;
        b.index = static_cast<int>(k);
      } else {
        b.second = v;
      }
    }
  }
  return b;
}

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// 256 distances: minimum, its first index, and the minimum of the other 255 (AVX-512BW).
__attribute__((target("avx512f,avx512bw"))) BlockTwo block_best_two_avx512(const std::uint16_t* d) {
  __m512i v[8];
  __m512i lo = _mm512_set1_epi16(-1);
  for (int j = 0; j < 8; ++j) {
    v[j] = _mm512_loadu_si512(d + 32 * j);
    lo = _mm512_min_epu16(lo, v[j]);
  }
  // Horizontal minimum of 32 uint16 lanes.
  alignas(64) std::uint16_t lanes[32];
  _mm512_store_si512(lanes, lo);
  int best = 65535;
  for (const std::uint16_t x : lanes) best = std::min<int>(best, x);
  const __m512i bv = _mm512_set1_epi16(static_cast<short>(best));
  int index = -1;
  int count = 0;
  for (int j = 0; j < 8; ++j) {
    const __mmask32 eq = _mm512_cmpeq_epu16_mask(v[j], bv);
    if (eq != 0 && index < 0) index = 32 * j + __builtin_ctz(eq);
    count += __builtin_popcount(eq);
  }
  if (count > 1) return BlockTwo{best, best, index};  // a tie: the second equals the best
  // The second: the minimum with the best's lane excluded (it is the only lane equal to best).
  __m512i lo2 = _mm512_set1_epi16(-1);
  for (int j = 0; j < 8; ++j) {
    const __mmask32 eq = _mm512_cmpeq_epu16_mask(v[j], bv);
    lo2 = _mm512_mask_min_epu16(lo2, static_cast<__mmask32>(~eq), lo2, v[j]);
  }
  _mm512_store_si512(lanes, lo2);
  int second = 65535;
  for (const std::uint16_t x : lanes) second = std::min<int>(second, x);
  return BlockTwo{best, second, index};
}
#pragma GCC diagnostic pop

// best_two() for 32-byte rows without exclusion: distances in blocks (vector kernel), then the
// same scan as scan() over them, so ties and the second distance are exactly the same.
BestTwo best_two32_blocks(const std::uint8_t* query, const std::uint8_t* rows, std::size_t n) {
  constexpr std::size_t kBlock = 256;
  std::uint16_t d[kBlock];
  int best = no_distance(kBinaryDescriptorBytes);
  int second = best;
  int best_index = -1;
  const Query32 tail(query);
  for (std::size_t start = 0; start < n; start += kBlock) {
    const std::size_t m = std::min(kBlock, n - start);
    const std::size_t vec = m & ~static_cast<std::size_t>(7);
    distances32_avx512(query, rows + start * 32, vec, d);
    for (std::size_t k = vec; k < m; ++k) d[k] = static_cast<std::uint16_t>(tail.distance(rows + (start + k) * 32));
    // The block's nearest (first index of the minimum) and second (minimum of the others),
    // folded into the running pair exactly as the row-by-row scan would.
    const BlockTwo b = m == kBlock ? block_best_two_avx512(d) : block_best_two(d, m);
    if (b.best < best) {
      second = std::min(best, b.second);
      best = b.best;
      best_index = static_cast<int>(start) + b.index;
    } else {
      second = std::min(second, b.best);
    }
  }
  return BestTwo{best_index, best, second};
}
#endif

}  // namespace

// The POPCNT clone is 2-3x faster than the portable bit-trick popcount on x86-64 (measured by
// exabot_bench_replay); the loader picks it when the CPU has the instruction.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define EXABOT_POPCNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define EXABOT_POPCNT_CLONES
#endif

EXABOT_POPCNT_CLONES int hamming_distance(const std::uint8_t* a, const std::uint8_t* b, std::size_t bytes) {
  return bytes == kBinaryDescriptorBytes ? Query32(a).distance(b) : QueryAny(a, bytes).distance(b);
}

namespace {
EXABOT_POPCNT_CLONES BestTwo best_two_scalar(const std::uint8_t* query, const std::uint8_t* rows, std::size_t n,
                                             const std::uint8_t* excluded, std::size_t bytes) {
  if (bytes == kBinaryDescriptorBytes) return scan(Query32(query), rows, n, excluded, bytes);
  return scan(QueryAny(query, bytes), rows, n, excluded, bytes);
}
}  // namespace

// The replay's hot path (32-byte rows, no exclusion) takes the AVX-512 VPOPCNTQ kernel where
// the CPU has it (about 2x the POPCNT clone, measured by exabot_bench_replay); same results.
BestTwo best_two(const std::uint8_t* query, const std::uint8_t* rows, std::size_t n, const std::uint8_t* excluded,
                 std::size_t bytes) {
#ifdef EXABOT_HAVE_AVX512_KERNEL
  if (excluded == nullptr && bytes == kBinaryDescriptorBytes && n >= 8 && have_avx512_popcount()) {
    return best_two32_blocks(query, rows, n);
  }
#endif
  return best_two_scalar(query, rows, n, excluded, bytes);
}

}  // namespace exabot::features
