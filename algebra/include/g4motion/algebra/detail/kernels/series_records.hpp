// The bulk conversions between 16 series of doubles, as Laurent<double> stores them, and the plain
// arrays of the all-monomial product kernels (monomial_product.hpp), with AVX-512 and AVX2. They
// read and write the series as raw 32-byte records whose layout SeriesRecord states; Laurent
// checks at compile time that it is laid out so (Laurent::has_series_record_layout) and passes its
// series here as bytes — nothing else of Laurent is known here. The portable conversions, and the
// choice among them, are Laurent's (gather_exact_monomials, assign_exact_monomial_pairs).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include "g4motion/algebra/detail/kernels/target.hpp"

namespace g4motion::detail::kernels {

/// The record of one series of doubles read and written here: bytes 0–15 the two inline
/// coefficients (or the heap pointer), then the 32-bit size, capacity, valuation and precision.
/// A series is inline when its capacity is kInlineTerms and exact when its precision is
/// kExactPrecision (Laurent<double>::kExact).
struct SeriesRecord {
  static constexpr std::size_t kBytes = 32;
  static constexpr std::size_t kSizeOffset = 16, kCapacityOffset = 20;
  static constexpr std::size_t kValuationOffset = 24, kPrecisionOffset = 28;
  static constexpr std::size_t kInlineTerms = 2;
};
inline constexpr int kExactPrecision = std::numeric_limits<int>::max();

#if G4MOTION_HAVE_VECTOR_EXTENSIONS
inline constexpr long long kExactPrecisionQword = static_cast<long long>(kExactPrecision) << 32;
inline constexpr long long kInlineCapacityQword = static_cast<long long>(SeriesRecord::kInlineTerms)
                                                  << 32;

// The least and the greatest of the 16 int32 lanes of `valuation` selected by `has`
// (kExactPrecision and -kExactPrecision if none is), in one butterfly: the candidates for the least
// in lanes 0–7 and the complements of the candidates for the greatest in lanes 8–15 (~v = −1 − v
// reverses the order of all ints, without overflow), then minima only. In the vector extensions
// that GCC 12 and clang 14 share (GCC 12's _mm512_reduce_* and _mm512_min_epi32 read an undefined
// vector and trip -Wmaybe-uninitialized).
__attribute__((target("avx512f"), always_inline)) inline void least_and_greatest_avx512(
    __m512i valuation, __mmask16 has, int& least, int& greatest) {
  typedef int v16si __attribute__((vector_size(64)));
  const v16si low = reinterpret_cast<v16si>(
      _mm512_mask_mov_epi32(_mm512_set1_epi32(kExactPrecision), has, valuation));
  const v16si high = reinterpret_cast<v16si>(_mm512_mask_xor_epi32(
      _mm512_set1_epi32(~-kExactPrecision), has, valuation, _mm512_set1_epi32(-1)));
  // lane i < 8: min(low[i], low[i + 8]); lane i >= 8: min(high[i], high[i − 8])
  const v16si x = reinterpret_cast<v16si>(_mm512_mask_blend_epi32(
      0xff00, reinterpret_cast<__m512i>(low), reinterpret_cast<__m512i>(high)));
  const v16si y = __builtin_shufflevector(low, high, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19,
                                          20, 21, 22, 23);
  v16si v = x < y ? x : y, w;
  w = __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3, 12, 13, 14, 15, 8, 9, 10, 11);
  v = v < w ? v : w;
  w = __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13);
  v = v < w ? v : w;
  w = __builtin_shufflevector(v, v, 1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14);
  v = v < w ? v : w;
  least = v[0];
  greatest = ~v[8];
}

// The low 256-bit halves of x and y, or the high ones (block shuffles, in the vector extensions:
// GCC 12's _mm512_shuffle_i64x2 reads an undefined vector).
__attribute__((target("avx512f"), always_inline)) inline __m512i low_halves(__m512i x, __m512i y) {
  typedef long long v8di __attribute__((vector_size(64)));
  return reinterpret_cast<__m512i>(__builtin_shufflevector(
      reinterpret_cast<v8di>(x), reinterpret_cast<v8di>(y), 0, 1, 2, 3, 8, 9, 10, 11));
}
__attribute__((target("avx512f"), always_inline)) inline __m512i high_halves(__m512i x, __m512i y) {
  typedef long long v8di __attribute__((vector_size(64)));
  return reinterpret_cast<__m512i>(__builtin_shufflevector(
      reinterpret_cast<v8di>(x), reinterpret_cast<v8di>(y), 4, 5, 6, 7, 12, 13, 14, 15));
}

// Laurent::gather_exact_monomials for 16 series of doubles: the 16 records in eight vectors (two
// records each), their fields sorted out by permutations — per four records one of the first
// coefficients and one of the 16 dwords of size, capacity, valuation and precision, then the
// sizes and valuations of all 16 series (the capacities and precisions are checked where they
// are, in the four-record vectors).
__attribute__((target("avx512f"))) inline bool gather_monomial_records_avx512(
    const unsigned char* bytes, int* valuations, double* coefficients, std::uint32_t& present,
    int& lowest, int& highest) {
  // Within the records of series 4q .. 4q + 3 (vectors z0, z1), series 4q + k starts at dword 8k:
  // first coefficient at qword 4k, then the dwords size (8k + 4), capacity, valuation, precision.
  const __m512i firsts = _mm512_setr_epi64(0, 4, 8, 12, 0, 4, 8, 12);
  const __m512i fields =
      _mm512_setr_epi32(4, 12, 20, 28, 5, 13, 21, 29, 6, 14, 22, 30, 7, 15, 23, 31);
  // expected in `fields` order: (any size), capacity 2, (any valuation), precision kExactPrecision
  const __m512i inline_exact =
      _mm512_setr_epi32(0, 0, 0, 0, 2, 2, 2, 2, 0, 0, 0, 0, kExactPrecision, kExactPrecision,
                        kExactPrecision, kExactPrecision);
  __m512i first[4], meta[4];  // series 4q .. 4q + 3
  __mmask16 bad = 0;
  // (each pair loaded where it is used: an array of the eight vectors made GCC 12 also store
  // them all to the stack, for nothing)
  for (int q = 0; q < 4; ++q) {
    const __m512i z0 = _mm512_loadu_si512(bytes + 128 * q),
                  z1 = _mm512_loadu_si512(bytes + 128 * q + 64);
    first[q] = _mm512_permutex2var_epi64(z0, firsts, z1);
    meta[q] = _mm512_permutex2var_epi32(z0, fields, z1);
    bad |= _mm512_mask_cmpneq_epi32_mask(0xf0f0, meta[q], inline_exact);
  }
  const __m512i first_lo = low_halves(first[0], first[1]);
  const __m512i first_hi = low_halves(first[2], first[3]);
  // sizes, then valuations, of series 8h .. 8h + 7
  const __m512i sizes_valuations =
      _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 8, 9, 10, 11, 24, 25, 26, 27);
  const __m512i sv_lo = _mm512_permutex2var_epi32(meta[0], sizes_valuations, meta[1]);
  const __m512i sv_hi = _mm512_permutex2var_epi32(meta[2], sizes_valuations, meta[3]);
  const __m512i size = low_halves(sv_lo, sv_hi);
  const __m512i valuation = high_halves(sv_lo, sv_hi);
  bad |= _mm512_cmpgt_epu32_mask(size, _mm512_set1_epi32(1));
  const __mmask16 has = _mm512_test_epi32_mask(size, size);
  _mm512_storeu_pd(coefficients,
                   _mm512_maskz_mov_pd(static_cast<__mmask8>(has), _mm512_castsi512_pd(first_lo)));
  _mm512_storeu_pd(coefficients + 8, _mm512_maskz_mov_pd(static_cast<__mmask8>(has >> 8),
                                                         _mm512_castsi512_pd(first_hi)));
  _mm512_storeu_si512(valuations, _mm512_maskz_mov_epi32(has, valuation));
  present = has;
  least_and_greatest_avx512(valuation, has, lowest, highest);
  return bad == 0;
}

// Laurent::assign_exact_monomial_pairs for 16 series of doubles, none on the heap: the 16 records
// built in eight vectors.
__attribute__((target("avx512f"))) inline void assign_monomial_records_avx512(unsigned char* bytes,
                                                                              const int* valuations,
                                                                              const double* terms,
                                                                              std::uint32_t present,
                                                                              std::uint32_t two) {
  const __mmask16 p = static_cast<__mmask16>(present), t = static_cast<__mmask16>(two);
  const __m512i one = _mm512_set1_epi32(1);
  const __m512i size =
      _mm512_add_epi32(_mm512_maskz_mov_epi32(p, one), _mm512_maskz_mov_epi32(t, one));
  // (a plain load, masked after: a masked load would not be forwarded the store that has just
  // written the array)
  const __m512i valuation =
      _mm512_and_si512(_mm512_loadu_si512(valuations), _mm512_maskz_set1_epi32(p, -1));
  // The metadata of series 4r .. 4r + 3, size | capacity << 32 and valuation | precision << 32 for
  // each: the sizes and valuations by one permutation (the other dwords zeroed), the constant
  // capacity and precision or-ed in.
  const __m512i fields = _mm512_setr_epi32(0, 0, 16, 0, 1, 0, 17, 0, 2, 0, 18, 0, 3, 0, 19, 0);
  const __m512i inline_exact =
      _mm512_setr_epi32(0, 2, 0, kExactPrecision, 0, 2, 0, kExactPrecision, 0, 2, 0,
                        kExactPrecision, 0, 2, 0, kExactPrecision);
  const __m512i first_pair = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
  const __m512i second_pair = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
#pragma GCC unroll 4
  for (int r = 0; r < 4; ++r) {  // series 4r .. 4r + 3
    const __m512i meta = _mm512_or_si512(
        _mm512_maskz_permutex2var_epi32(
            0x5555, size, _mm512_add_epi32(fields, _mm512_set1_epi32(4 * r)), valuation),
        inline_exact);
    const __m512i c = _mm512_loadu_si512(terms + 8 * r);
    _mm512_storeu_si512(bytes + 128 * r, _mm512_permutex2var_epi64(c, first_pair, meta));
    _mm512_storeu_si512(bytes + 128 * r + 64, _mm512_permutex2var_epi64(c, second_pair, meta));
  }
}

// The low dwords of the four qwords of a, then of b (valuations or masks of eight series).
__attribute__((target("avx2"), always_inline)) inline __m256i low_dwords_avx2(__m256i a,
                                                                              __m256i b) {
  return _mm256_permute4x64_epi64(
      _mm256_castps_si256(_mm256_shuffle_ps(_mm256_castsi256_ps(a), _mm256_castsi256_ps(b), 0x88)),
      0xd8);
}
// Laurent::gather_exact_monomials for 16 series of doubles with AVX2: one 32-byte vector per
// record, four records transposed at a time into their first coefficients, size | capacity and
// valuation | precision; the arrays written as whole 32-byte vectors (coefficients in fours,
// valuations in eights), the width at which the AVX2 kernel loads them.
__attribute__((target("avx2"))) inline bool gather_monomial_records_avx2(
    const unsigned char* bytes, int* valuations, double* coefficients, std::uint32_t& present,
    int& lowest, int& highest) {
  const __m256i not_one = _mm256_set1_epi64x(~1LL),
                sc_ok = _mm256_set1_epi64x(kInlineCapacityQword);
  const __m256i low_word = _mm256_set1_epi64x(0xffffffffLL);
  const __m256i vp_ok = _mm256_set1_epi64x(kExactPrecisionQword | 0xffffffffLL);
  const __m256i one = _mm256_set1_epi64x(1);
  __m256i ok = _mm256_set1_epi64x(-1);
  __m256i val[4], has[4];
  unsigned mask = 0;
  for (int g = 0; g < 4; ++g) {  // series 4g .. 4g + 3
    __m256i r[4];
    for (int k = 0; k < 4; ++k) {
      r[k] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(bytes + 32 * (4 * g + k)));
    }
    const __m256i lo01 = _mm256_unpacklo_epi64(r[0], r[1]),
                  hi01 = _mm256_unpackhi_epi64(r[0], r[1]);
    const __m256i lo23 = _mm256_unpacklo_epi64(r[2], r[3]),
                  hi23 = _mm256_unpackhi_epi64(r[2], r[3]);
    const __m256i first = _mm256_permute2x128_si256(lo01, lo23, 0x20);
    const __m256i sc = _mm256_permute2x128_si256(lo01, lo23, 0x31);
    const __m256i vp = _mm256_permute2x128_si256(hi01, hi23, 0x31);
    // exact (precision kExactPrecision), inline (capacity 2), at most one term
    ok = _mm256_and_si256(
        ok, _mm256_and_si256(_mm256_cmpeq_epi64(_mm256_and_si256(sc, not_one), sc_ok),
                             _mm256_cmpeq_epi64(_mm256_or_si256(vp, low_word), vp_ok)));
    has[g] = _mm256_cmpeq_epi64(_mm256_and_si256(sc, one), one);
    _mm256_storeu_pd(coefficients + 4 * g, _mm256_castsi256_pd(_mm256_and_si256(first, has[g])));
    val[g] = _mm256_and_si256(vp, has[g]);
    mask |= static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(has[g]))) << (4 * g);
  }
  const __m256i v0 = low_dwords_avx2(val[0], val[1]), v1 = low_dwords_avx2(val[2], val[3]);
  const __m256i h0 = low_dwords_avx2(has[0], has[1]), h1 = low_dwords_avx2(has[2], has[3]);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(valuations), v0);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(valuations + 8), v1);
  const __m256i exact = _mm256_set1_epi32(kExactPrecision),
                minus_exact = _mm256_set1_epi32(-kExactPrecision);
  __m256i lo =
      _mm256_min_epi32(_mm256_blendv_epi8(exact, v0, h0), _mm256_blendv_epi8(exact, v1, h1));
  __m256i hi = _mm256_max_epi32(_mm256_blendv_epi8(minus_exact, v0, h0),
                                _mm256_blendv_epi8(minus_exact, v1, h1));
  lo = _mm256_min_epi32(lo, _mm256_permute2x128_si256(lo, lo, 0x01));
  hi = _mm256_max_epi32(hi, _mm256_permute2x128_si256(hi, hi, 0x01));
  lo = _mm256_min_epi32(lo, _mm256_shuffle_epi32(lo, 0x4e));
  hi = _mm256_max_epi32(hi, _mm256_shuffle_epi32(hi, 0x4e));
  lo = _mm256_min_epi32(lo, _mm256_shuffle_epi32(lo, 0xb1));
  hi = _mm256_max_epi32(hi, _mm256_shuffle_epi32(hi, 0xb1));
  present = mask;
  lowest = _mm256_cvtsi256_si32(lo);
  highest = _mm256_cvtsi256_si32(hi);
  return _mm256_movemask_pd(_mm256_castsi256_pd(ok)) == 0xf;
}

// Laurent::assign_exact_monomial_pairs for 16 series of doubles, none on the heap, with AVX2: four
// records built at a time from two 32-byte vectors of terms and written as 32-byte vectors.
__attribute__((target("avx2"))) inline void assign_monomial_records_avx2(unsigned char* bytes,
                                                                         const int* valuations,
                                                                         const double* terms,
                                                                         std::uint32_t present,
                                                                         std::uint32_t two) {
  const __m256i p_all = _mm256_set1_epi64x(present), t_all = _mm256_set1_epi64x(two);
  const __m256i one = _mm256_set1_epi64x(1), capacity = _mm256_set1_epi64x(kInlineCapacityQword);
  const __m256i precision = _mm256_set1_epi64x(kExactPrecisionQword),
                low_word = _mm256_set1_epi64x(0xffffffffLL);
  for (int g = 0; g < 4; ++g) {  // series 4g .. 4g + 3
    const __m256i shift = _mm256_setr_epi64x(4 * g, 4 * g + 1, 4 * g + 2, 4 * g + 3);
    const __m256i p = _mm256_and_si256(_mm256_srlv_epi64(p_all, shift), one);
    const __m256i t = _mm256_and_si256(_mm256_srlv_epi64(t_all, shift), one);
    const __m256i sc = _mm256_add_epi64(_mm256_add_epi64(p, t), capacity);
    const __m256i v = _mm256_cvtepi32_epi64(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(valuations + 4 * g)));
    const __m256i vp = _mm256_or_si256(
        _mm256_and_si256(v,
                         _mm256_and_si256(_mm256_sub_epi64(_mm256_setzero_si256(), p), low_word)),
        precision);
    const __m256i l = _mm256_unpacklo_epi64(sc, vp),
                  h = _mm256_unpackhi_epi64(sc, vp);  // series 0, 2 / 1, 3
    const __m256i t0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(terms + 8 * g));
    const __m256i t1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(terms + 8 * g + 4));
    __m256i* rec = reinterpret_cast<__m256i*>(bytes + 128 * g);
    _mm256_storeu_si256(rec, _mm256_permute2x128_si256(t0, l, 0x20));
    _mm256_storeu_si256(rec + 1, _mm256_permute2x128_si256(t0, h, 0x21));
    _mm256_storeu_si256(rec + 2, _mm256_permute2x128_si256(t1, l, 0x30));
    _mm256_storeu_si256(rec + 3, _mm256_permute2x128_si256(t1, h, 0x31));
  }
}
#endif

}  // namespace g4motion::detail::kernels
