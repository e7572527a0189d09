// The geometric algebra G4 of Mullineux, Cripps & Cross (CAGD 2018), Section 2, over Laurent-series
// scalars (eq. (2)): 16 blades e_σ, σ an ordered subset of {0,1,2,3}, with e_i e_j = e_ij = −e_j e_i
// (i ≠ j), e0² = ε⁻¹, e1² = e2² = e3² = 1, ω = e0123 (so εω² = 1).
//
// A blade is addressed by its bitmask: bit i set ⇔ e_i present (mask 1 = e0, 2 = e1, 3 = e01, ...,
// 15 = e0123 = ω); its canonical form lists the indices in ascending order. Note e13 (mask 10) is the
// stored blade, so e31 = −e13 (errata.md).
//
// Conventions (errata.md, checked against the paper's printed poses):
//   point P = W e0 + X e1 + Y e2 + Z e3 ↔ (X/W, Y/W, Z/W);   action P ↦ S̄ P S;
//   rotation R = cos(γ/2) + sin(γ/2)(a1 e23 + a2 e31 + a3 e12)     (eq. (3), 2θ = γ);
//   translation through d: T = 1 + ½ ε e0 d                          (eq. (4) with d = 2u);
//   pose (r, a, γ): S = R(a, γ) T(r);  in S = S_A S_B, S_A acts first.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "g4motion/algebra/laurent.hpp"
#include "g4motion/algebra/simd.hpp"

namespace g4motion {

inline constexpr int kBladeCount = 16;
inline constexpr int kOmegaMask = 15;

constexpr int blade_grade(int mask) { return std::popcount(static_cast<unsigned>(mask)); }

// Sign of e_A e_B relative to the canonical blade e_{A xor B} times the metric factor: the parity
// of the number of transpositions needed to sort the concatenated ascending index lists.
constexpr int blade_product_sign(int a, int b) {
  int swaps = 0;
  for (unsigned x = static_cast<unsigned>(a) >> 1; x != 0; x >>= 1) {
    swaps += std::popcount(x & static_cast<unsigned>(b));
  }
  return (swaps & 1) ? -1 : 1;
}

// Power of ε contributed by the metric in e_A e_B: e0² = ε⁻¹, the other squares are 1.
constexpr int blade_product_shift(int a, int b) { return (a & b & 1) ? -1 : 0; }

// Canonical name: "1", "e0", "e1", "e01", ..., "e0123".
inline std::string blade_name(int mask) {
  if (mask < 0 || mask >= kBladeCount) throw std::out_of_range("blade_name: mask out of range");
  if (mask == 0) return "1";
  std::string s = "e";
  for (int i = 0; i < 4; ++i) {
    if (mask & (1 << i)) s += static_cast<char>('0' + i);
  }
  return s;
}

// Printing order: by grade, then lexicographically by index list (1, e0, e1, e2, e3, e01, e02,
// e03, e12, e13, e23, e012, e013, e023, e123, e0123) — the order in which the paper prints poses.
inline constexpr std::array<int, kBladeCount> kBladePrintOrder = {
    0, 1, 2, 4, 8, 3, 5, 9, 6, 10, 12, 7, 11, 13, 14, 15};

// ---- the all-monomial product of doubles, vectorized over the blades --------------------------
// Products of poses (and of most elements met in the paper) have operands whose every coefficient
// is an exact zero or a single exact term. For doubles such a product is formed with vectors over
// the blades: for each left blade e_i, the lane of result blade k receives sign(i, i^k) a_i b_(i^k)
// at the power p_i + p_(i^k) + shift(i, i^k) — the right operand permuted by k ↦ i^k. When both
// operands are even (poses) the product stays even and 8 lanes suffice; otherwise 16. AVX-512
// covers both cases; AVX2/FMA only the even one (other operands take the scalar path). The terms
// of each result coefficient are summed in the same order (ascending left blade) as the scalar
// paths, so every kernel gives the same doubles, bit for bit (tests/algebra/multivector_test.cpp).
namespace detail {

/// The implementations of the all-monomial multivector product of doubles, one per instruction
/// set (simd.hpp): generic is the scalar dense table; avx2_fma covers even operands only (poses)
/// and takes the scalar path for the rest; avx512 covers both.
using MultivectorProductKernel = InstructionSet;

/// The blades of even grade (the even subalgebra, where poses live), ascending, the odd ones, and
/// the set of the even ones. Lane l of the even kernels holds blade kEvenBlades[l] = 2l + parity(l),
/// so kEvenBlades[e] ^ kEvenBlades[l] = kEvenBlades[e ^ l]: left lane e meets right lane e ^ l on
/// result lane l, in both even kernels.
inline constexpr std::array<int, 8> kEvenBlades = {0, 3, 5, 6, 9, 10, 12, 15};
inline constexpr std::array<int, 8> kOddBlades = {1, 2, 4, 7, 8, 11, 13, 14};
inline constexpr unsigned kEvenBladeSet = [] {
  unsigned set = 0;
  for (const int m : kEvenBlades) set |= 1u << m;
  return set;
}();
static_assert([] {
  unsigned odd = 0;
  for (const int m : kOddBlades) odd |= 1u << m;
  for (int e = 0; e < 8; ++e) {
    if (blade_grade(kEvenBlades[static_cast<std::size_t>(e)]) % 2 != 0) return false;
    for (int l = 0; l < 8; ++l) {
      if ((kEvenBlades[static_cast<std::size_t>(e)] ^ kEvenBlades[static_cast<std::size_t>(l)]) !=
          kEvenBlades[static_cast<std::size_t>(e ^ l)]) {
        return false;
      }
    }
  }
  return (odd | kEvenBladeSet) == 0xffffu && (odd & kEvenBladeSet) == 0;
}(), "even lanes: kEvenBlades[e] ^ kEvenBlades[l] must be kEvenBlades[e ^ l]");

/// sign(i, i^k) at [16 i + k]: the sign of the term e_i e_(i^k) that lands on blade k.
inline constexpr std::array<double, kBladeCount * kBladeCount> kXorProductSign = [] {
  std::array<double, kBladeCount * kBladeCount> t{};
  for (int i = 0; i < kBladeCount; ++i) {
    for (int k = 0; k < kBladeCount; ++k) t[static_cast<std::size_t>(16 * i + k)] = blade_product_sign(i, i ^ k);
  }
  return t;
}();
/// The same over the even lanes, contiguous for vector loads: at [8 e + l] the sign of the term
/// that left lane e sends to result lane l.
inline constexpr std::array<double, 64> kEvenXorSign = [] {
  std::array<double, 64> t{};
  for (std::size_t e = 0; e < 8; ++e) {
    for (std::size_t l = 0; l < 8; ++l) {
      t[8 * e + l] = kXorProductSign[static_cast<std::size_t>(16 * kEvenBlades[e] + kEvenBlades[l])];
    }
  }
  return t;
}();

#if G4MOTION_HAVE_VECTOR_EXTENSIONS
// The kernel reads and writes the 16 series of a Multivector<double> in place, in the layout of
// Laurent::has_vector_layout: 32 bytes per series — qword 0 and 1 the inline coefficients (or the
// heap pointer), qword 2 = size | capacity << 32, qword 3 = valuation | precision << 32.
inline constexpr int kAbsentPower = 1 << 20;  // never within the four powers of a product
inline constexpr long long kExactPrecisionQword = static_cast<long long>(std::numeric_limits<int>::max()) << 32;
inline constexpr long long kInlineCapacityQword = 2LL << 32;

/// An all-monomial operand, dense over the 16 blades: coefficient (0 if absent) and power relative
/// to the operand's lowest, `lo` (kAbsentPower if absent).
struct DenseMonomialsAvx512 {
  __m512d coef_lo, coef_hi;  // blades 0–7, 8–15
  __m512i power;
  __mmask16 present;
  int lo, hi;
};
// (Every field is assigned on every path that returns true; GCC 12 cannot see that.)

/// The minimum (or maximum) of 16 int32 lanes, by butterfly shuffles (in GCC's vector extensions:
/// GCC 12's _mm512_reduce_* and _mm512_min_epi32 read an undefined vector and trip
/// -Wmaybe-uninitialized).
template <bool kMax>
__attribute__((target("avx512f"), always_inline)) inline int reduce_epi32_avx512(__m512i x) {
  typedef int v16si __attribute__((vector_size(64)));
  v16si v = reinterpret_cast<v16si>(x);
  const auto step = [&v](const v16si& other) __attribute__((always_inline)) {
    v = kMax ? (v > other ? v : other) : (v < other ? v : other);
  };
  step(__builtin_shuffle(v, v16si{8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7}));
  step(__builtin_shuffle(v, v16si{4, 5, 6, 7, 0, 1, 2, 3, 12, 13, 14, 15, 8, 9, 10, 11}));
  step(__builtin_shuffle(v, v16si{2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13}));
  step(__builtin_shuffle(v, v16si{1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14}));
  return v[0];
}

/// Reads the 16 series of a multivector into dense form. False unless every coefficient is an
/// exact zero or one exact inline term and the powers are within lo .. lo + 3.
__attribute__((target("avx512f"), always_inline)) inline bool load_dense_monomials_avx512(
    const unsigned char* series, DenseMonomialsAvx512& d) {
  __m512i z[8];
  for (int j = 0; j < 8; ++j) z[j] = _mm512_loadu_si512(series + 64 * j);  // series 2j, 2j + 1
  // Qwords of series s within z[2q], z[2q + 1]: 4(s − 4q) + field.
  const __m512i first_and_sizes = _mm512_setr_epi64(0, 4, 8, 12, 2, 6, 10, 14);
  const __m512i powers = _mm512_setr_epi64(3, 7, 11, 15, 3, 7, 11, 15);
  __m512i fs[4], vp[4];  // series 4q .. 4q + 3
  for (int q = 0; q < 4; ++q) {
    fs[q] = _mm512_permutex2var_epi64(z[2 * q], first_and_sizes, z[2 * q + 1]);
    vp[q] = _mm512_permutex2var_epi64(z[2 * q], powers, z[2 * q + 1]);
  }
  const __m512i low_halves = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11);
  const __m512i high_halves = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  const __m512i first_lo = _mm512_permutex2var_epi64(fs[0], low_halves, fs[1]);
  const __m512i first_hi = _mm512_permutex2var_epi64(fs[2], low_halves, fs[3]);
  const __m512i sc_lo = _mm512_permutex2var_epi64(fs[0], high_halves, fs[1]);
  const __m512i sc_hi = _mm512_permutex2var_epi64(fs[2], high_halves, fs[3]);
  const __m512i vp_lo = _mm512_permutex2var_epi64(vp[0], low_halves, vp[1]);
  const __m512i vp_hi = _mm512_permutex2var_epi64(vp[2], low_halves, vp[3]);
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
  const __m512i size = _mm512_permutex2var_epi32(sc_lo, even, sc_hi);
  const __m512i capacity = _mm512_permutex2var_epi32(sc_lo, odd, sc_hi);
  const __m512i valuation = _mm512_permutex2var_epi32(vp_lo, even, vp_hi);
  const __m512i precision = _mm512_permutex2var_epi32(vp_lo, odd, vp_hi);
  const __mmask16 bad = _mm512_cmpneq_epi32_mask(precision, _mm512_set1_epi32(std::numeric_limits<int>::max())) |
                        _mm512_cmpgt_epu32_mask(size, _mm512_set1_epi32(1)) |
                        _mm512_cmpneq_epi32_mask(capacity, _mm512_set1_epi32(2));
  if (bad != 0) return false;
  const __mmask16 present = _mm512_test_epi32_mask(size, size);
  d.present = present;
  if (present == 0) return true;
  d.lo = reduce_epi32_avx512<false>(_mm512_mask_mov_epi32(_mm512_set1_epi32(std::numeric_limits<int>::max()), present, valuation));
  d.hi = reduce_epi32_avx512<true>(_mm512_mask_mov_epi32(_mm512_set1_epi32(std::numeric_limits<int>::min()), present, valuation));
  if (static_cast<long long>(d.hi) - d.lo > 3) return false;
  d.power = _mm512_mask_sub_epi32(_mm512_set1_epi32(kAbsentPower), present, valuation, _mm512_set1_epi32(d.lo));
  d.coef_lo = _mm512_maskz_mov_pd(static_cast<__mmask8>(present), _mm512_castsi512_pd(first_lo));
  d.coef_hi = _mm512_maskz_mov_pd(static_cast<__mmask8>(present >> 8), _mm512_castsi512_pd(first_hi));
  return true;
}

/// The series records (coefficients, size | capacity, valuation | precision) of eight result
/// lanes whose coefficients of ε^(lo + p) are acc[p]: each lane trimmed of its zero ends (a −0
/// counts as zero). False if a lane would need more than two terms (then nothing is written).
/// rec[r] receives the records of lanes 2r and 2r + 1.
__attribute__((target("avx512f"), always_inline)) inline bool series_records_avx512(const __m512d (&acc)[4], int lo,
                                                                                 __m512i (&rec)[4]) {
  __mmask8 nz[4];
  for (int p = 0; p < 4; ++p) nz[p] = _mm512_cmp_pd_mask(acc[p], _mm512_setzero_pd(), _CMP_NEQ_UQ);
  // first[p]: lanes whose lowest non-zero power is lo + p; two: lanes with exactly two terms.
  const __mmask8 first0 = nz[0], first1 = nz[1] & ~nz[0], first2 = nz[2] & ~(nz[0] | nz[1]);
  const __mmask8 first3 = nz[3] & ~(nz[0] | nz[1] | nz[2]);
  if (((first0 & (nz[2] | nz[3])) | (first1 & nz[3])) != 0) return false;
  const __mmask8 two = (first0 & nz[1]) | (first1 & nz[2]) | (first2 & nz[3]);
  const __mmask8 present = nz[0] | nz[1] | nz[2] | nz[3];
  __m512d c0 = _mm512_maskz_mov_pd(first0, acc[0]);
  c0 = _mm512_mask_mov_pd(c0, first1, acc[1]);
  c0 = _mm512_mask_mov_pd(c0, first2, acc[2]);
  c0 = _mm512_mask_mov_pd(c0, first3, acc[3]);
  __m512d c1 = _mm512_maskz_mov_pd(two & first0, acc[1]);
  c1 = _mm512_mask_mov_pd(c1, two & first1, acc[2]);
  c1 = _mm512_mask_mov_pd(c1, two & first2, acc[3]);
  const __m512i one = _mm512_set1_epi64(1);
  __m512i sc = _mm512_set1_epi64(kInlineCapacityQword);
  sc = _mm512_mask_add_epi64(sc, present, sc, one);
  sc = _mm512_mask_add_epi64(sc, two, sc, one);
  __m512i valuation = _mm512_set1_epi64(lo);
  valuation = _mm512_mask_add_epi64(valuation, first1, valuation, one);
  valuation = _mm512_mask_add_epi64(valuation, first2, valuation, _mm512_set1_epi64(2));
  valuation = _mm512_mask_add_epi64(valuation, first3, valuation, _mm512_set1_epi64(3));
  const __m512i vp = _mm512_or_si512(_mm512_maskz_and_epi64(present, valuation, _mm512_set1_epi64(0xffffffffLL)),
                                     _mm512_set1_epi64(kExactPrecisionQword));
  // Interleave the four fields lane by lane: rec[r] = [c0 c1 sc vp] of lane 2r, then of 2r + 1.
  const __m512i coef_a = _mm512_permutex2var_epi64(_mm512_castpd_si512(c0), _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11), _mm512_castpd_si512(c1));
  const __m512i coef_b = _mm512_permutex2var_epi64(_mm512_castpd_si512(c0), _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15), _mm512_castpd_si512(c1));
  const __m512i meta_a = _mm512_permutex2var_epi64(sc, _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11), vp);
  const __m512i meta_b = _mm512_permutex2var_epi64(sc, _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15), vp);
  const __m512i first_pair = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
  const __m512i second_pair = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
  rec[0] = _mm512_permutex2var_epi64(coef_a, first_pair, meta_a);
  rec[1] = _mm512_permutex2var_epi64(coef_a, second_pair, meta_a);
  rec[2] = _mm512_permutex2var_epi64(coef_b, first_pair, meta_b);
  rec[3] = _mm512_permutex2var_epi64(coef_b, second_pair, meta_b);
  return true;
}

/// result = a b for multivectors of doubles whose coefficients are all exact zeros or single exact
/// inline terms (see load_dense_monomials_avx512), with the result powers within four: writes the
/// 16 series records of `result` (which must hold 16 fresh, inline series) and returns true.
/// Returns false, writing nothing, when the operands do not qualify; the caller then takes a
/// scalar path.
__attribute__((target("avx512f"))) inline bool monomial_product_avx512(const unsigned char* a_series,
                                                                      const unsigned char* b_series,
                                                                      unsigned char* result) {
  DenseMonomialsAvx512 a{_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_si512(), 0, 0, 0};
  DenseMonomialsAvx512 b = a;
  if (!load_dense_monomials_avx512(a_series, a) || !load_dense_monomials_avx512(b_series, b)) return false;
  if (a.present == 0 || b.present == 0) return true;  // the fresh result is the zero it should be
  const long long lo = static_cast<long long>(a.lo) + b.lo - 1, hi = static_cast<long long>(a.hi) + b.hi;
  if (lo <= -static_cast<long long>(std::numeric_limits<int>::max()) ||
      hi >= std::numeric_limits<int>::max() || hi - lo >= 4) {
    return false;
  }
  // The record of an exact zero series, in both halves of a vector.
  const __m512i zero_records = _mm512_setr_epi64(0, 0, kInlineCapacityQword, kExactPrecisionQword, 0, 0,
                                                 kInlineCapacityQword, kExactPrecisionQword);
  if (((a.present | b.present) & ~kEvenBladeSet) == 0) {
    // Both operands even: 8 lanes, lane l for blade kEvenBlades[l] (see there).
    const __m512i even_of_16 = _mm512_setr_epi64(0, 3, 5, 6, 9, 10, 12, 15);
    const __m512d b_coef = _mm512_permutex2var_pd(b.coef_lo, even_of_16, b.coef_hi);
    // (relative powers are non-negative, so widening to 64 bits is interleaving with zeros)
    const __m512i b_power = _mm512_permutex2var_epi32(
        b.power, _mm512_setr_epi32(0, 16, 3, 16, 5, 16, 6, 16, 9, 16, 10, 16, 12, 16, 15, 16), _mm512_setzero_si512());
    const __m512i lanes = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7);
    __m512d acc[4];
    for (auto& row : acc) row = _mm512_setzero_pd();
    for (int e = 0; e < 8; ++e) {
      const int i = kEvenBlades[static_cast<std::size_t>(e)];
      if (((a.present >> i) & 1u) == 0) continue;
      const __m512i lane = _mm512_xor_si512(lanes, _mm512_set1_epi64(e));  // right lane e ^ l
      const __m512d bj = _mm512_maskz_permutexvar_pd(0xff, lane, b_coef);
      // a's coefficient and valuation of blade i straight from its series record
      double ai;
      int ai_valuation;
      std::memcpy(&ai, a_series + 32 * i, sizeof ai);
      std::memcpy(&ai_valuation, a_series + 32 * i + 24, sizeof ai_valuation);
      __m512i power = _mm512_add_epi64(_mm512_maskz_permutexvar_epi64(0xff, lane, b_power),
                                       _mm512_set1_epi64(static_cast<long long>(ai_valuation) - a.lo + 1));
      if (i & 1) {  // e0 in e_i and in e_j for the lanes whose blade has no e0: e0² = ε⁻¹
        power = _mm512_mask_sub_epi64(power, 0x69, power, _mm512_set1_epi64(1));
      }
      const __m512d t = _mm512_mul_pd(_mm512_mul_pd(_mm512_loadu_pd(kEvenXorSign.data() + 8 * e), _mm512_set1_pd(ai)), bj);
      for (int p = 0; p < 4; ++p) {
        acc[p] = _mm512_mask_add_pd(acc[p], _mm512_cmpeq_epi64_mask(power, _mm512_set1_epi64(p)), acc[p], t);
      }
    }
    __m512i rec[4];
    if (!series_records_avx512(acc, static_cast<int>(lo), rec)) return false;
    // Output vector q holds blades 2q, 2q + 1: the record of kEvenBlades[q] (lane q, in rec[q / 2]
    // half q % 2) goes to half kEvenBlades[q] % 2; the other half is a zero series.
    const __m512i keep_low_in_low = _mm512_setr_epi64(0, 1, 2, 3, 12, 13, 14, 15);
    const __m512i low_to_high = _mm512_setr_epi64(8, 9, 10, 11, 0, 1, 2, 3);
    const __m512i high_to_low = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
    const __m512i keep_high_in_high = _mm512_setr_epi64(8, 9, 10, 11, 4, 5, 6, 7);
    for (int q = 0; q < 8; ++q) {
      const bool from_high = q % 2 != 0, to_high = kEvenBlades[static_cast<std::size_t>(q)] % 2 != 0;
      const __m512i idx = from_high ? (to_high ? keep_high_in_high : high_to_low)
                                    : (to_high ? low_to_high : keep_low_in_low);
      _mm512_storeu_si512(result + 64 * q, _mm512_permutex2var_epi64(rec[q / 2], idx, zero_records));
    }
    return true;
  }
  // General operands: 16 lanes, two vectors per power.
  const __m512i a_power_plus_one = _mm512_add_epi32(a.power, _mm512_set1_epi32(1));
  const __m512i lanes_lo = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7);
  const __m512i lanes_hi = _mm512_setr_epi64(8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  __m512d acc_lo[4], acc_hi[4];
  for (int p = 0; p < 4; ++p) acc_lo[p] = acc_hi[p] = _mm512_setzero_pd();
  for (unsigned z = a.present; z != 0; z &= z - 1) {
    const int i = std::countr_zero(z);
    // b_(i^k) in lane k, and the power of the term: a's + b's + 1 (lo's offset) + the metric shift.
    const __m512i i64 = _mm512_set1_epi64(i);
    const __m512d bj_lo = _mm512_permutex2var_pd(b.coef_lo, _mm512_xor_si512(lanes_lo, i64), b.coef_hi);
    const __m512d bj_hi = _mm512_permutex2var_pd(b.coef_lo, _mm512_xor_si512(lanes_hi, i64), b.coef_hi);
    // (zero-masked permutations: GCC 12 warns on the undefined source of the plain ones)
    const __m512i i32 = _mm512_set1_epi32(i);
    __m512i power = _mm512_add_epi32(_mm512_maskz_permutexvar_epi32(0xffff, _mm512_xor_si512(lanes, i32), b.power),
                                     _mm512_maskz_permutexvar_epi32(0xffff, i32, a_power_plus_one));
    if (i & 1) {  // e_i and e_(i^k) both contain e0 for even k: e0² = ε⁻¹
      power = _mm512_mask_sub_epi32(power, 0x5555, power, _mm512_set1_epi32(1));
    }
    const __m512d av = _mm512_permutex2var_pd(a.coef_lo, i64, a.coef_hi);
    const double* sign = kXorProductSign.data() + 16 * i;
    const __m512d t_lo = _mm512_mul_pd(_mm512_mul_pd(_mm512_loadu_pd(sign), av), bj_lo);
    const __m512d t_hi = _mm512_mul_pd(_mm512_mul_pd(_mm512_loadu_pd(sign + 8), av), bj_hi);
    for (int p = 0; p < 4; ++p) {
      const __mmask16 m = _mm512_cmpeq_epi32_mask(power, _mm512_set1_epi32(p));
      acc_lo[p] = _mm512_mask_add_pd(acc_lo[p], static_cast<__mmask8>(m), acc_lo[p], t_lo);
      acc_hi[p] = _mm512_mask_add_pd(acc_hi[p], static_cast<__mmask8>(m >> 8), acc_hi[p], t_hi);
    }
  }
  __m512i rec_lo[4], rec_hi[4];
  if (!series_records_avx512(acc_lo, static_cast<int>(lo), rec_lo) ||
      !series_records_avx512(acc_hi, static_cast<int>(lo), rec_hi)) {
    return false;
  }
  for (int q = 0; q < 4; ++q) {
    _mm512_storeu_si512(result + 64 * q, rec_lo[q]);
    _mm512_storeu_si512(result + 64 * (q + 4), rec_hi[q]);
  }
  return true;
}

// ---- the even all-monomial product with AVX2/FMA (processors without AVX-512) ----------------
// Left lane e meets right lane e ^ l on result lane l (kEvenBlades); with e a constant (the eight
// left lanes are unrolled) that is a fixed swap of the two 4-lane halves (bit 2 of e) and a fixed
// in-register permutation (bits 0–1).

/// Even all-monomial operand in lanes: coefficient and power relative to lo (as doubles, exact),
/// 0 and kAbsentPowerLane for absent blades.
struct EvenMonomialLanes {
  alignas(32) std::array<double, 8> coef;
  alignas(32) std::array<double, 8> power;
  unsigned present = 0;
  int lo = 0, hi = 0;
};
inline constexpr double kAbsentPowerLane = 64.0;

typedef double v4d_even __attribute__((vector_size(32)));
typedef long long v4i_even __attribute__((vector_size(32)));

/// The terms of left lane E: acc[p][h] (result lanes 4h .. 4h + 3) += the terms at power lo + p.
template <int E>
__attribute__((target("avx2,fma"), always_inline)) inline void even_row_avx2(const EvenMonomialLanes& a,
                                                                           const v4d_even (&b)[2],
                                                                           const v4d_even (&bp)[2],
                                                                           v4d_even (&acc)[4][2]) {
  if (((a.present >> E) & 1u) == 0) return;
  constexpr int x = E & 3, swap = E >> 2;
  constexpr bool e0 = (kEvenBlades[E] & 1) != 0;  // then lanes 0, 3, 5, 6 (no e0) take ε⁻¹
  const double av = a.coef[E];
  const double base = a.power[E] + 1.0;
  for (int h = 0; h < 2; ++h) {
    const v4d_even bj = __builtin_shuffle(b[h ^ swap], v4i_even{0 ^ x, 1 ^ x, 2 ^ x, 3 ^ x});
    const v4d_even pj = __builtin_shuffle(bp[h ^ swap], v4i_even{0 ^ x, 1 ^ x, 2 ^ x, 3 ^ x});
    const double* sg = kEvenXorSign.data() + 8 * E + 4 * h;
    const v4d_even sign = {sg[0], sg[1], sg[2], sg[3]};
    const v4d_even shift = !e0 ? v4d_even{0, 0, 0, 0} : h == 0 ? v4d_even{-1, 0, 0, -1} : v4d_even{0, -1, -1, 0};
    const v4d_even power = pj + (base + shift);
    const v4d_even term = (sign * av) * bj;
    for (int p = 0; p < 4; ++p) {
      const v4i_even here = power == static_cast<double>(p);
      acc[p][h] += reinterpret_cast<v4d_even>(reinterpret_cast<v4i_even>(term) & here);
    }
  }
}

/// The product of even all-monomial operands whose result powers lie in lo .. lo + 3:
/// out.terms[l][p] is the coefficient of ε^(lo + p) of result lane l, bit p of out.nonzero[l]
/// set iff it is non-zero (a −0 counts as zero). Sums in ascending left lane, as the other paths
/// (an absent term adds +0, which changes at most the sign of a zero, and zeros are trimmed).
struct EvenProductLanes {
  alignas(32) std::array<std::array<double, 4>, 8> terms;
  std::array<unsigned, 8> nonzero;
};
__attribute__((target("avx2,fma"))) inline void even_monomial_product_avx2(const EvenMonomialLanes& a,
                                                                         const EvenMonomialLanes& b,
                                                                         EvenProductLanes& out) {
  v4d_even bv[2], bp[2];
  std::memcpy(&bv[0], b.coef.data(), sizeof bv[0]);
  std::memcpy(&bv[1], b.coef.data() + 4, sizeof bv[1]);
  std::memcpy(&bp[0], b.power.data(), sizeof bp[0]);
  std::memcpy(&bp[1], b.power.data() + 4, sizeof bp[1]);
  v4d_even acc[4][2];
  for (auto& row : acc) row[0] = row[1] = v4d_even{0, 0, 0, 0};
  even_row_avx2<0>(a, bv, bp, acc);
  even_row_avx2<1>(a, bv, bp, acc);
  even_row_avx2<2>(a, bv, bp, acc);
  even_row_avx2<3>(a, bv, bp, acc);
  even_row_avx2<4>(a, bv, bp, acc);
  even_row_avx2<5>(a, bv, bp, acc);
  even_row_avx2<6>(a, bv, bp, acc);
  even_row_avx2<7>(a, bv, bp, acc);
  // 4×4 transposes to lane-major order, then each lane's non-zero flags (NEQ is false for ±0).
  for (int h = 0; h < 2; ++h) {
    const __m256d r0 = reinterpret_cast<__m256d>(acc[0][h]), r1 = reinterpret_cast<__m256d>(acc[1][h]);
    const __m256d r2 = reinterpret_cast<__m256d>(acc[2][h]), r3 = reinterpret_cast<__m256d>(acc[3][h]);
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);  // lanes 0,2 / 1,3
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    const __m256d lane[4] = {_mm256_permute2f128_pd(t0, t2, 0x20), _mm256_permute2f128_pd(t1, t3, 0x20),
                             _mm256_permute2f128_pd(t0, t2, 0x31), _mm256_permute2f128_pd(t1, t3, 0x31)};
    for (int m = 0; m < 4; ++m) {
      const std::size_t l = static_cast<std::size_t>(4 * h + m);
      _mm256_store_pd(out.terms[l].data(), lane[m]);
      out.nonzero[l] = static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(lane[m], _mm256_setzero_pd(), _CMP_NEQ_UQ)));
    }
  }
}
#endif

}  // namespace detail

template <class T>
class Multivector {
 public:
  using Scalar = Laurent<T>;

  Multivector() noexcept {}  // zero

  static Multivector blade(int mask, const Scalar& c = Scalar(T(1))) {
    check_mask(mask);
    Multivector m;
    m.c_[static_cast<std::size_t>(mask)] = c;
    return m;
  }
  static Multivector scalar(const Scalar& c) { return blade(0, c); }

  const Scalar& operator[](int mask) const {
    check_mask(mask);
    return c_[static_cast<std::size_t>(mask)];
  }
  Scalar& operator[](int mask) {
    check_mask(mask);
    return c_[static_cast<std::size_t>(mask)];
  }

  bool is_zero() const {
    for (const Scalar& c : c_) {
      if (!c.is_zero()) return false;
    }
    return true;
  }
  // The lowest precision among the coefficients (kExact if all are exact).
  int precision() const {
    int p = Scalar::kExact;
    for (const Scalar& c : c_) p = std::min(p, c.precision());
    return p;
  }

  // ---- linear structure -------------------------------------------------------------------------
  Multivector operator-() const {
    Multivector r = *this;
    for (Scalar& c : r.c_) c = -c;
    return r;
  }
  Multivector& operator+=(const Multivector& b) {
    for (std::size_t i = 0; i < c_.size(); ++i) c_[i] += b.c_[i];
    return *this;
  }
  Multivector& operator-=(const Multivector& b) {
    for (std::size_t i = 0; i < c_.size(); ++i) c_[i] -= b.c_[i];
    return *this;
  }
  Multivector& operator*=(const Scalar& k) {
    for (Scalar& c : c_) {
      if (!c.is_exact_zero()) c *= k;
    }
    return *this;
  }
  friend Multivector operator+(Multivector a, const Multivector& b) { return a += b; }
  friend Multivector operator-(Multivector a, const Multivector& b) { return a -= b; }
  friend Multivector operator+(Multivector a, const Scalar& k) {
    a.c_[0] += k;
    return a;
  }
  friend Multivector operator+(const Scalar& k, Multivector a) {
    a.c_[0] += k;
    return a;
  }
  friend Multivector operator-(Multivector a, const Scalar& k) {
    a.c_[0] -= k;
    return a;
  }
  friend Multivector operator-(const Scalar& k, const Multivector& a) { return (-a) + k; }
  friend Multivector operator*(Multivector a, const Scalar& k) { return a *= k; }
  friend Multivector operator*(const Scalar& k, Multivector a) { return a *= k; }

  // ---- geometric product (Section 2): e_A e_B = sign(A,B) · ε^{shift(A,B)} e_{A xor B} -----------
  friend Multivector operator*(const Multivector& a, const Multivector& b) { return product(a, b); }
  static Multivector product(const Multivector& a, const Multivector& b) {
    return product(a, b, detail::best_instruction_set());
  }
  /// The product with the all-monomial product of doubles done by `kernel` (which must be
  /// supported; see detail::instruction_set_supported). Other cases ignore it.
  static Multivector product(const Multivector& a, const Multivector& b,
                             [[maybe_unused]] detail::MultivectorProductKernel kernel) {
#if G4MOTION_HAVE_VECTOR_EXTENSIONS
    if constexpr (std::is_same_v<T, double>) {
      if (kernel == detail::MultivectorProductKernel::avx512) return product_avx512(a, b);
      if (kernel == detail::MultivectorProductKernel::avx2_fma) return product_avx2(a, b);
    }
#endif
    return product_portable(a, b);
  }

 private:
#if G4MOTION_HAVE_VECTOR_EXTENSIONS
  // The vectorized all-monomial product, written straight into the series of a fresh result (one
  // named result, so that it is returned in place); the portable paths otherwise.
  static Multivector product_avx512(const Multivector& a, const Multivector& b)
    requires std::is_same_v<T, double>
  {
    static_assert(Scalar::has_vector_layout());
    Multivector r;
    if (!detail::monomial_product_avx512(reinterpret_cast<const unsigned char*>(a.c_.data()),
                                         reinterpret_cast<const unsigned char*>(b.c_.data()),
                                         reinterpret_cast<unsigned char*>(r.c_.data()))) [[unlikely]] {
      r = product_portable(a, b);
    }
    return r;
  }
  // The AVX2 even all-monomial product (see even_monomial_product_avx2); the portable paths for
  // other operands.
  static Multivector product_avx2(const Multivector& a, const Multivector& b)
    requires std::is_same_v<T, double>
  {
    Multivector r;
    if (!even_monomial_product_avx2(a, b, r)) r = product_portable(a, b);
    return r;
  }
  static bool gather_even_monomials(const Multivector& x, detail::EvenMonomialLanes& d)
    requires std::is_same_v<T, double>
  {
    std::size_t odd_terms = 0, many_terms = 0;
    unsigned inexact = 0;
    for (const int m : detail::kOddBlades) {  // the odd blades: exact zeros
      const Scalar& c = x.c_[static_cast<std::size_t>(m)];
      odd_terms |= c.c_.size();
      inexact |= static_cast<unsigned>(c.prec_ ^ Scalar::kExact);
    }
    std::array<int, 8> raw{};
    int lo = Scalar::kExact, hi = -Scalar::kExact;
    for (std::size_t l = 0; l < 8; ++l) {
      const Scalar& c = x.c_[static_cast<std::size_t>(detail::kEvenBlades[l])];
      const std::size_t size = c.c_.size();
      many_terms |= size >> 1;
      inexact |= static_cast<unsigned>(c.prec_ ^ Scalar::kExact);
      const bool has = size != 0;
      d.coef[l] = has ? c.c_.front() : 0.0;
      raw[l] = c.val_;
      d.present |= static_cast<unsigned>(has) << l;
      lo = has && c.val_ < lo ? c.val_ : lo;
      hi = has && c.val_ > hi ? c.val_ : hi;
    }
    if ((odd_terms | many_terms | inexact) != 0) return false;
    if (d.present != 0 && static_cast<long long>(hi) - lo > 3) return false;
    for (std::size_t l = 0; l < 8; ++l) {
      d.power[l] = (d.present >> l) & 1u ? static_cast<double>(raw[l] - lo) : detail::kAbsentPowerLane;
    }
    d.lo = lo;
    d.hi = hi;
    return true;
  }
  static bool even_monomial_product_avx2(const Multivector& a, const Multivector& b, Multivector& r)
    requires std::is_same_v<T, double>
  {
    detail::EvenMonomialLanes ea, eb;
    if (!gather_even_monomials(a, ea) || !gather_even_monomials(b, eb)) return false;
    if (ea.present == 0 || eb.present == 0) return true;
    const long long lo = static_cast<long long>(ea.lo) + eb.lo - 1, hi = static_cast<long long>(ea.hi) + eb.hi;
    if (lo <= -static_cast<long long>(Scalar::kExact) || hi >= Scalar::kExact || hi - lo >= 4) return false;
    detail::EvenProductLanes lanes;
    detail::even_monomial_product_avx2(ea, eb, lanes);
    for (std::size_t l = 0; l < 8; ++l) {
      const unsigned nonzero = lanes.nonzero[l];
      if (nonzero == 0) continue;
      const int first = std::countr_zero(nonzero), last = std::bit_width(nonzero) - 1;
      Scalar& out = r.c_[static_cast<std::size_t>(detail::kEvenBlades[l])];
      out.val_ = static_cast<int>(lo) + first;
      out.c_.assign(lanes.terms[l].data() + first, lanes.terms[l].data() + last + 1);
    }
    return true;
  }
#endif
  static Multivector product_portable(const Multivector& a, const Multivector& b) {
    if constexpr (std::is_trivially_copyable_v<T>) {
      // Common case (e.g. products of poses): every coefficient of both operands is an exact zero
      // or a single exact term. Accumulate in a dense stack table with no per-blade series logic.
      MonoTerms ta, tb;
      if (gather_monomials(a, ta) && gather_monomials(b, tb)) [[likely]] {
        if (ta.n == 0 || tb.n == 0) return Multivector();
        const long long lo = static_cast<long long>(ta.lo) + tb.lo - 1;
        const long long hi = static_cast<long long>(ta.hi) + tb.hi;
        if (lo > -static_cast<long long>(Scalar::kExact) && hi < Scalar::kExact) [[likely]] {
          const long long span = hi - lo + 1;
          if (span <= 4) [[likely]] return product_monomial<4>(ta, tb, static_cast<int>(lo));
          if (span <= kFastSpan) return product_monomial<kFastSpan>(ta, tb, static_cast<int>(lo));
        }
      }
    }
    // Gather the non-zero blades of each side (exact zeros are skipped) and the range of powers.
    std::array<int, kBladeCount> ia{}, ib{};
    int na = 0, nb = 0;
    bool exact = true;
    int alo = Scalar::kExact, ahi = -Scalar::kExact, blo = Scalar::kExact, bhi = -Scalar::kExact;
    for (int m = 0; m < kBladeCount; ++m) {
      const Scalar& x = a.c_[static_cast<std::size_t>(m)];
      if (!x.is_exact_zero()) {
        ia[static_cast<std::size_t>(na++)] = m;
        exact = exact && x.prec_ == Scalar::kExact;
        if (!x.c_.empty()) {
          alo = std::min(alo, x.val_);
          ahi = std::max(ahi, x.max_power());
        }
      }
      const Scalar& y = b.c_[static_cast<std::size_t>(m)];
      if (!y.is_exact_zero()) {
        ib[static_cast<std::size_t>(nb++)] = m;
        exact = exact && y.prec_ == Scalar::kExact;
        if (!y.c_.empty()) {
          blo = std::min(blo, y.val_);
          bhi = std::max(bhi, y.max_power());
        }
      }
    }
    if constexpr (std::is_trivially_copyable_v<T>) {
      // Fast path for exact floating coefficients: accumulate every blade's series in a dense
      // stack table over the (short) range of powers, then trim into the result. No term dropped.
      if (exact && na > 0 && nb > 0) {
        const long long lo = static_cast<long long>(alo) + blo - 1;
        const long long span = static_cast<long long>(ahi) + bhi - lo + 1;
        if (span <= kFastSpan) {
          return product_dense(a, b, ia, na, ib, nb, static_cast<int>(lo), static_cast<int>(span));
        }
      }
    }
    Multivector r;
    for (int u = 0; u < na; ++u) {
      const int i = ia[static_cast<std::size_t>(u)];
      const Scalar& ai = a.c_[static_cast<std::size_t>(i)];
      for (int w = 0; w < nb; ++w) {
        const int j = ib[static_cast<std::size_t>(w)];
        const Scalar& bj = b.c_[static_cast<std::size_t>(j)];
        Scalar& out = r.c_[static_cast<std::size_t>(i ^ j)];
        if (kSign[static_cast<std::size_t>(i * kBladeCount + j)] > 0) {
          out.add_product(ai, bj, blade_product_shift(i, j));
        } else {
          out.sub_product(ai, bj, blade_product_shift(i, j));
        }
      }
    }
    return r;
  }

 public:
  Multivector& operator*=(const Multivector& b) { return *this = *this * b; }

  friend bool operator==(const Multivector& a, const Multivector& b) { return a.c_ == b.c_; }

  // ---- involutions and projections ----------------------------------------------------------------
  // The reverse ā (Section 2): reverse the index order of every blade, sign (−1)^{k(k−1)/2}.
  Multivector reverse() const {
    Multivector r = *this;
    for (int m = 0; m < kBladeCount; ++m) {
      const int k = blade_grade(m);
      if ((k * (k - 1) / 2) % 2 != 0) r.c_[static_cast<std::size_t>(m)] = -r.c_[static_cast<std::size_t>(m)];
    }
    return r;
  }
  Multivector grade(int k) const {
    Multivector r;
    for (int m = 0; m < kBladeCount; ++m) {
      if (blade_grade(m) == k) r.c_[static_cast<std::size_t>(m)] = c_[static_cast<std::size_t>(m)];
    }
    return r;
  }
  Multivector even() const { return parity_part(0); }
  Multivector odd() const { return parity_part(1); }
  bool is_even() const { return odd().is_zero(); }

  // ε → 0 of every coefficient (each becomes a constant). Throws if negative powers are present.
  Multivector limit() const {
    Multivector r;
    for (int m = 0; m < kBladeCount; ++m) {
      const Scalar& c = c_[static_cast<std::size_t>(m)];
      if (c.valuation() < 0) {
        throw std::domain_error(laurent_detail::cat({"Multivector::limit: negative powers of ε in the ",
                                                     blade_name(m), " coefficient ", c.to_string()}));
      }
      r.c_[static_cast<std::size_t>(m)] = Scalar(c.standard_part());
    }
    return r;
  }
  // Every coefficient truncated to O(ε^precision); exact-zero (structurally absent) blades stay
  // exact zeros.
  Multivector truncated(int precision) const {
    Multivector r;
    for (std::size_t i = 0; i < c_.size(); ++i) {
      if (!c_[i].is_exact_zero()) r.c_[i] = c_[i].truncated(precision);
    }
    return r;
  }
  template <class U>
  Multivector<U> cast() const {
    Multivector<U> r;
    for (int m = 0; m < kBladeCount; ++m) r[m] = c_[static_cast<std::size_t>(m)].template cast<U>();
    return r;
  }

  // "2ε⁻¹ e0 + (1 - ε) e1": scalars first, then by grade; "0" for zero.
  std::string to_string() const {
    std::string out;
    bool first = true;
    for (int m : kBladePrintOrder) {
      const Scalar& c = c_[static_cast<std::size_t>(m)];
      if (c.is_zero()) continue;  // no known term (a zero known modulo O(ε^N) is not printed)
      std::string piece;
      bool neg = false;
      const auto terms = c.terms();
      if (m == 0) {
        piece = c.to_string();  // the scalar part is printed first, as a series
      } else if (terms.size() == 1 && c.is_exact()) {
        const auto& [p, v] = terms.front();
        neg = v < T(0);
        const T a = neg ? T(-v) : v;
        piece = (p == 0 && a == T(1))
                    ? blade_name(m)
                    : laurent_detail::cat({Scalar::term_text(a, p), " ", blade_name(m)});
      } else {
        piece = laurent_detail::cat({"(", c.to_string(), ") ", blade_name(m)});
      }
      if (first) {
        if (neg) out += '-';
        out += piece;
      } else {
        out += neg ? " - " : " + ";
        out += piece;
      }
      first = false;
    }
    if (first) {
      const int p = precision();
      if (p == Scalar::kExact) return "0";
      return Scalar::big_o(p).to_string();
    }
    return out;
  }
  friend std::ostream& operator<<(std::ostream& os, const Multivector& x) {
    return os << x.to_string();
  }

 private:
  static void check_mask(int mask) {
    if (mask < 0 || mask >= kBladeCount) throw std::out_of_range("Multivector: blade mask out of range");
  }
  Multivector parity_part(int parity) const {
    Multivector r;
    for (int m = 0; m < kBladeCount; ++m) {
      if (blade_grade(m) % 2 == parity) r.c_[static_cast<std::size_t>(m)] = c_[static_cast<std::size_t>(m)];
    }
    return r;
  }
  static constexpr std::array<int, kBladeCount * kBladeCount> make_sign_table() {
    std::array<int, kBladeCount * kBladeCount> t{};
    for (int i = 0; i < kBladeCount; ++i) {
      for (int j = 0; j < kBladeCount; ++j) t[static_cast<std::size_t>(i * kBladeCount + j)] = blade_product_sign(i, j);
    }
    return t;
  }
  static constexpr std::array<int, kBladeCount * kBladeCount> kSign = make_sign_table();
  static constexpr std::array<T, kBladeCount * kBladeCount> make_sign_table_t() {
    std::array<T, kBladeCount * kBladeCount> t{};
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = T(kSign[i]);
    return t;
  }
  static constexpr int kFastSpan = 8;

  // The non-zero blades of an operand whose coefficients are all exact zeros or exact monomials:
  // mask, power and coefficient of each, the set of blades (bit m ⇔ blade m) and the power range.
  struct MonoTerms {
    int n = 0;
    unsigned blades = 0;
    int lo = Scalar::kExact, hi = -Scalar::kExact;
    std::array<int, kBladeCount> mask;
    std::array<int, kBladeCount> power;
    std::array<T, kBladeCount> coef;
  };
  // False if some coefficient is inexact or has more than one term. (Unrolled over the blades.)
  static bool gather_monomials(const Multivector& x, MonoTerms& t) {
    return gather_monomials(x, t, std::make_integer_sequence<int, kBladeCount>{});
  }
  template <int... M>
  static bool gather_monomials(const Multivector& x, MonoTerms& t, std::integer_sequence<int, M...>) {
    int n = 0, lo = Scalar::kExact, hi = -Scalar::kExact;
    unsigned blades = 0;
    std::size_t bad = 0;
    auto one = [&](const Scalar& c, int m) {
      const std::size_t sz = c.c_.size();
      bad |= static_cast<std::size_t>(c.prec_ ^ Scalar::kExact);
      if (sz == 0) return;
      bad |= sz ^ 1;
      const std::size_t q = static_cast<std::size_t>(n++);
      blades |= 1u << m;
      t.mask[q] = m;
      t.power[q] = c.val_;
      t.coef[q] = c.c_.front();
      lo = std::min(lo, c.val_);
      hi = std::max(hi, c.val_);
    };
    (one(x.c_[static_cast<std::size_t>(M)], M), ...);
    t.n = n;
    t.blades = blades;
    t.lo = lo;
    t.hi = hi;
    return bad == 0;
  }

  // Product of two all-monomial operands (both non-zero), result powers within lo .. lo+S−1.
  // Row k of `acc` (stride S, a power of two) holds the coefficients of ε^lo .. ε^(lo+S−1) of
  // blade k. The terms are summed in the same order (left blade, then right blade, ascending) as
  // the generic paths; nothing is dropped, and each result row is trimmed of its zero ends.
  template <int S>
  static Multivector product_monomial(const MonoTerms& ta, const MonoTerms& tb, int lo) {
    static_assert(S > 0 && (S & (S - 1)) == 0);
    static constexpr std::array<T, kBladeCount * kBladeCount> kSignT = make_sign_table_t();
    // Rows that can receive a term: blade parities add under the product (even·even, odd·odd →
    // even; mixed → odd). Rows outside this set are never written and stay exact zeros.
    constexpr unsigned kEven = detail::kEvenBladeSet, kOdd = ~detail::kEvenBladeSet & 0xffffu;
    const bool ae = (ta.blades & kEven) != 0, ao = (ta.blades & kOdd) != 0;
    const bool be = (tb.blades & kEven) != 0, bo = (tb.blades & kOdd) != 0;
    const unsigned rows = (((ae && be) || (ao && bo)) ? kEven : 0u) | (((ae && bo) || (ao && be)) ? kOdd : 0u);
    // Right operand: row offset of blade j's term in the table, (i ^ j)·S + (position in the row)
    // = i·S ^ (j·S + position) since the position is < S; the position is (a power − ta.lo) +
    // (b power − tb.lo) + 1 + shift, with the metric shift −1 when both blades contain e0.
    std::array<std::ptrdiff_t, kBladeCount> bj, bcomb, bcomb_e0;
    std::array<T, kBladeCount> bv;
    const int nb = tb.n;
    for (int w = 0; w < nb; ++w) {
      const std::size_t q = static_cast<std::size_t>(w);
      const int j = tb.mask[q];
      const int pos = tb.power[q] - tb.lo + 1;
      bj[q] = j;
      bcomb[q] = j * S + pos;
      bcomb_e0[q] = j * S + pos + blade_product_shift(1, j);
      bv[q] = tb.coef[q];
    }
    std::array<T, kBladeCount * S> acc;
    for (unsigned z = rows; z != 0; z &= z - 1) {
      T* row = acc.data() + std::countr_zero(z) * S;
      for (int x = 0; x < S; ++x) row[x] = T(0);
    }
    for (int u = 0; u < ta.n; ++u) {
      const std::size_t p = static_cast<std::size_t>(u);
      const int i = ta.mask[p];
      const std::ptrdiff_t is = static_cast<std::ptrdiff_t>(i) * S;
      const T av = ta.coef[p];
      const T* sign_row = kSignT.data() + i * kBladeCount;
      const std::ptrdiff_t* comb = (i & 1) ? bcomb_e0.data() : bcomb.data();
      T* base = acc.data() + (ta.power[p] - ta.lo);
      int w = 0;
      for (; w + 1 < nb; w += 2) {  // unrolled by two; the order of the additions is unchanged
        const std::size_t q = static_cast<std::size_t>(w);
        base[is ^ comb[q]] += sign_row[bj[q]] * av * bv[q];
        base[is ^ comb[q + 1]] += sign_row[bj[q + 1]] * av * bv[q + 1];
      }
      if (w < nb) {
        const std::size_t q = static_cast<std::size_t>(w);
        base[is ^ comb[q]] += sign_row[bj[q]] * av * bv[q];
      }
    }
    Multivector r;
    for (unsigned z = rows; z != 0; z &= z - 1) {
      const int k = std::countr_zero(z);
      const T* row = acc.data() + k * S;
      unsigned nz = 0;  // bit x ⇔ row[x] != 0 (a −0 counts as zero)
      for (int x = 0; x < S; ++x) nz |= static_cast<unsigned>(row[x] != T(0)) << x;
      if (nz == 0) continue;
      const int first = std::countr_zero(nz);
      const int last = std::bit_width(nz) - 1;
      Scalar& out = r.c_[static_cast<std::size_t>(k)];
      out.val_ = lo + first;
      for (int x = first; x <= last; ++x) out.c_.push_back(row[x]);
    }
    return r;
  }

  // Dense accumulation for exact trivially-copyable coefficients: row k of `acc` (stride
  // kFastSpan) holds the coefficients of ε^lo .. ε^(lo+span−1) of blade k of the result.
  static Multivector product_dense(const Multivector& a, const Multivector& b,
                                   const std::array<int, kBladeCount>& ia, int na,
                                   const std::array<int, kBladeCount>& ib, int nb, int lo,
                                   int span) {
    // Structure of arrays for the right operand; offsets pre-shifted by −lo, and a second copy
    // including the metric shift (−1 when both blades contain e0).
    std::array<int, kBladeCount> bmask, boff, boff_e0, bsize;
    std::array<const T*, kBladeCount> bdata;
    int nbt = 0;
    bool mono = true;
    for (int w = 0; w < nb; ++w) {
      const int j = ib[static_cast<std::size_t>(w)];
      const Scalar& y = b.c_[static_cast<std::size_t>(j)];
      if (y.c_.empty()) continue;
      const std::size_t q = static_cast<std::size_t>(nbt++);
      bmask[q] = j;
      boff[q] = y.val_ - lo;
      boff_e0[q] = y.val_ - lo + blade_product_shift(1, j);
      bsize[q] = static_cast<int>(y.c_.size());
      bdata[q] = y.c_.data();
      mono = mono && bsize[q] == 1;
    }
    static constexpr std::array<T, kBladeCount * kBladeCount> kSignT = make_sign_table_t();
    std::array<T, kBladeCount * kFastSpan> acc{};
    unsigned touched = 0;
    for (int u = 0; u < na; ++u) {
      const int i = ia[static_cast<std::size_t>(u)];
      const Scalar& ai = a.c_[static_cast<std::size_t>(i)];
      const int asz = static_cast<int>(ai.c_.size());
      if (asz == 0) continue;
      const T* ad = ai.c_.data();
      const T* sign_row = kSignT.data() + i * kBladeCount;
      const int* off = (i & 1) ? boff_e0.data() : boff.data();
      T* base = acc.data() + ai.val_;
      if (mono && asz == 1) {
        const T av = ad[0];
        for (int w = 0; w < nbt; ++w) {
          const int j = bmask[static_cast<std::size_t>(w)];
          const int k = i ^ j;
          touched |= 1u << k;
          base[k * kFastSpan + off[w]] += sign_row[j] * av * bdata[static_cast<std::size_t>(w)][0];
        }
        continue;
      }
      for (int w = 0; w < nbt; ++w) {
        const int j = bmask[static_cast<std::size_t>(w)];
        const int k = i ^ j;
        touched |= 1u << k;
        T* row = base + k * kFastSpan + off[w];
        const T* bd = bdata[static_cast<std::size_t>(w)];
        const int bs = bsize[static_cast<std::size_t>(w)];
        for (int x = 0; x < asz; ++x) {
          const T sx = sign_row[j] * ad[x];
          for (int y = 0; y < bs; ++y) row[x + y] += sx * bd[y];
        }
      }
    }
    Multivector r;
    while (touched != 0) {
      const int k = std::countr_zero(touched);
      touched &= touched - 1;
      const T* row = acc.data() + k * kFastSpan;
      int first = 0, last = span - 1;
      while (first <= last && row[first] == T(0)) ++first;
      while (last >= first && row[last] == T(0)) --last;
      if (first > last) continue;
      Scalar& out = r.c_[static_cast<std::size_t>(k)];
      out.val_ = lo + first;
      out.c_.assign(row + first, row + last + 1);
    }
    return r;
  }

  // Cache-line aligned for doubles: the vectorized product reads and writes the 16 series (512
  // bytes) with 64-byte accesses, which must not straddle cache lines.
  alignas(std::is_same_v<T, double> ? 64 : alignof(Scalar)) std::array<Scalar, kBladeCount> c_{};
};

// ---- the paper's products (Section 2): x·y = ½(xy + yx), x∧y = ½(xy − yx) ---------------------------
template <class T>
Multivector<T> inner(const Multivector<T>& x, const Multivector<T>& y) {
  return (x * y + y * x) * Laurent<T>(T(1) / T(2));
}
template <class T>
Multivector<T> outer(const Multivector<T>& x, const Multivector<T>& y) {
  return (x * y - y * x) * Laurent<T>(T(1) / T(2));
}

// ω = e0123, the pseudoscalar.
template <class T>
Multivector<T> omega() {
  return Multivector<T>::blade(kOmegaMask);
}

// P = W e0 + X e1 + Y e2 + Z e3 (Section 2), the point (X/W, Y/W, Z/W).
template <class T>
Multivector<T> point(const Laurent<T>& W, const Laurent<T>& X, const Laurent<T>& Y,
                     const Laurent<T>& Z) {
  Multivector<T> p;
  p[1] = W;
  p[2] = X;
  p[4] = Y;
  p[8] = Z;
  return p;
}

// w(P) = W, the homogeneous coordinate (Section 2).
template <class T>
Laurent<T> weight(const Multivector<T>& P) {
  return P[1];
}

// Translation through d: T = 1 + ½ ε e0 d (eq. (4) with d = 2u; errata.md).
template <class T>
Multivector<T> translator(const Laurent<T>& d1, const Laurent<T>& d2, const Laurent<T>& d3) {
  const Laurent<T> half_eps = Laurent<T>::monomial(T(1) / T(2), 1);
  Multivector<T> t = Multivector<T>::scalar(Laurent<T>(T(1)));
  t[3] = half_eps * d1;
  t[5] = half_eps * d2;
  t[9] = half_eps * d3;
  return t;
}

// R = c + s(a1 e23 + a2 e31 + a3 e12) (eq. (3)) from the half-angle cosine c and sine s and the unit
// axis a; no trigonometry, so exact rotors (c = 3/5, s = 4/5, rational unit axes) are available.
template <class T>
Multivector<T> rotor(const Laurent<T>& c, const Laurent<T>& s, const Laurent<T>& a1,
                     const Laurent<T>& a2, const Laurent<T>& a3) {
  Multivector<T> r = Multivector<T>::scalar(c);
  r[12] = s * a1;   // e23
  r[10] = -(s * a2);  // e31 = −e13
  r[6] = s * a3;    // e12
  return r;
}

// Rotation through `angle` (right-handed) about the axis (normalized here) through the origin.
template <class T>
Multivector<T> rotor_angle(const std::array<T, 3>& axis, const T& angle) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T n2 = axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2];
  const T half = angle / T(2);
  const T c = T(cos(half));
  const T s = T(sin(half));
  if (!(n2 > T(0))) {
    if (s == T(0)) return Multivector<T>::scalar(Laurent<T>(c));
    throw std::domain_error("rotor_angle: zero rotation axis");
  }
  const T n = T(sqrt(n2));
  return rotor<T>(c, s, T(axis[0] / n), T(axis[1] / n), T(axis[2] / n));
}

// Pose (r, a, γ) of Section 6: S = R(a, γ) T(r), rotate about the origin, then place the reference
// point at r (errata.md). Closed form: S = c + s b + ε e0 (c u − s a×u) + ε s (a·u) ω, u = r/2.
template <class T>
Multivector<T> pose(const std::array<T, 3>& r, const std::array<T, 3>& axis, const T& angle) {
  return rotor_angle<T>(axis, angle) * translator<T>(r[0], r[1], r[2]);
}

// The rigid-body action F_S : P ↦ S̄ P S (Section 2).
template <class T>
Multivector<T> act(const Multivector<T>& S, const Multivector<T>& P) {
  return S.reverse() * P * S;
}

// The Cartesian point of P: the ε⁰ coefficients of e1, e2, e3 over that of e0 (errata.md).
template <class T>
std::array<T, 3> cartesian(const Multivector<T>& P) {
  for (int m : {1, 2, 4, 8}) {
    if (P[m].valuation() < 0) {
      throw std::domain_error(laurent_detail::cat({"cartesian: negative powers of ε in the ",
                                                   blade_name(m), " coefficient ", P[m].to_string()}));
    }
    if (P[m].precision() <= 0) {
      throw std::domain_error(laurent_detail::cat(
          {"cartesian: the ε⁰ term of the ", blade_name(m), " coefficient is not known"}));
    }
  }
  const T w = P[1].coefficient(0);
  if (w == T(0)) throw std::domain_error("cartesian: the point is at infinity (w has no ε⁰ term)");
  return {T(P[2].coefficient(0) / w), T(P[4].coefficient(0) / w), T(P[8].coefficient(0) / w)};
}

// A pseudoscalar λ = p + q ω (Section 2: a + εbω with a, b scalars) with λ² = α + β ω.
// From λ² = p² + q²ε⁻¹ + 2pq ω:  q = β/(2p) and p² = (α + √(α² − β²ε⁻¹))/2 (the other root has odd
// valuation and is not a Laurent series).
template <class T>
std::pair<Laurent<T>, Laurent<T>> pseudoscalar_sqrt(const Laurent<T>& alpha, const Laurent<T>& beta,
                                                    int precision) {
  const Laurent<T> half(T(1) / T(2));
  Laurent<T> disc = alpha * alpha;
  disc.sub_product(beta, beta, -1);
  const Laurent<T> p2 = (alpha + disc.sqrt(precision)) * half;
  const Laurent<T> p = p2.sqrt(precision);
  const Laurent<T> q = divide(beta * half, p, precision);
  return {p, q};
}

namespace multivector_detail {
// A working precision with a little guard for the intermediate steps.
template <class T>
int working_precision(const Multivector<T>& S, int precision) {
  int vmin = 0;
  for (int m = 0; m < kBladeCount; ++m) vmin = std::min(vmin, S[m].valuation());
  return precision + 2 - 2 * vmin;
}
template <class T>
void require_even(const Multivector<T>& S, const char* who) {
  const Multivector<T> o = S.odd();
  for (int m = 0; m < kBladeCount; ++m) {
    if (!o[m].is_zero()) {
      throw std::domain_error(laurent_detail::cat({who, ": not an even element (the ", blade_name(m),
                                                   " coefficient is ", o[m].to_string(), ")"}));
    }
  }
}
}  // namespace multivector_detail

// S divided by the pseudoscalar square root λ of S̄S, so that S̄S = 1 + O(ε^precision). S̄S of an even
// S is self-reverse and even, hence of the form α + βω; λ commutes with even elements and generates
// the identity transform (Section 2), so the transform of S is unchanged.
namespace multivector_detail {
// The pseudoscalar square root λ = p + qω of S̄S and its inverse λ⁻¹ = (p − qω)/(p² − q²ε⁻¹), to
// working precision wp.
template <class T>
struct WeightRoot {
  Laurent<T> p, q;
  Multivector<T> inverse;
};
template <class T>
WeightRoot<T> weight_root(const Multivector<T>& S, int wp) {
  const Multivector<T> n = S.reverse() * S;
  auto [p, q] = pseudoscalar_sqrt(n[0], n[kOmegaMask], wp);
  Laurent<T> den = p * p;
  den.sub_product(q, q, -1);
  const Laurent<T> inv = den.inverse(wp);
  Multivector<T> lam_inv = Multivector<T>::scalar(p * inv);
  lam_inv[kOmegaMask] = -(q * inv);
  return {std::move(p), std::move(q), std::move(lam_inv)};
}
}  // namespace multivector_detail

template <class T>
Multivector<T> normalized(const Multivector<T>& S, int precision) {
  multivector_detail::require_even(S, "normalized");
  const int wp = multivector_detail::working_precision(S, precision);
  return (S * multivector_detail::weight_root(S, wp).inverse).truncated(precision);
}

template <class T>
struct Decomposition {
  Multivector<T> lambda;      // pseudoscalar a + bω
  Multivector<T> rotor;       // c + s b with R̄R = 1
  Multivector<T> translator;  // 1 + ε e0 u
};

// S = λ R T (Section 2, before Lemma 2.3): λ pseudoscalar, R = c + sb with R̄R = 1, T = 1 + εe0u.
// First S₁ = S/μ with μ the pseudoscalar square root of S̄S; then S₁ = ν R T with ν² = 1/T̄T
// = 1/(1 + ε|u|²), a scalar, so R is the e0-free part of S₁ normalized, ν its norm, T = R̄ S₁/ν and
// λ = μν. R carries the sign (ν > 0). All parts are correct modulo O(ε^precision).
template <class T>
Decomposition<T> decompose(const Multivector<T>& S, int precision = 8) {
  multivector_detail::require_even(S, "decompose");
  const int wp = multivector_detail::working_precision(S, precision);
  const multivector_detail::WeightRoot<T> root = multivector_detail::weight_root(S, wp);
  const Laurent<T>& p = root.p;
  const Laurent<T>& q = root.q;
  const Multivector<T> s1 = S * root.inverse;
  Multivector<T> qpart;  // the quaternion (e0-free) part: 1, e12, e13, e23
  for (int m : {0, 6, 10, 12}) qpart[m] = s1[m];
  const Laurent<T> qn = (qpart.reverse() * qpart)[0];
  const Laurent<T> nu = qn.sqrt(wp);
  const Laurent<T> nu_inv = nu.inverse(wp);
  Decomposition<T> d;
  d.rotor = (qpart * nu_inv).truncated(precision);
  d.translator = (qpart.reverse() * s1 * nu_inv * nu_inv).truncated(precision);
  Multivector<T> lam = Multivector<T>::scalar(p * nu);
  lam[kOmegaMask] = q * nu;
  d.lambda = lam.truncated(precision);
  return d;
}

}  // namespace g4motion
