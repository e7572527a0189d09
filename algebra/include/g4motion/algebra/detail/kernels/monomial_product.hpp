// Vector kernels of the all-monomial product of multivectors of doubles (multivector.hpp), on plain
// arrays that the caller fills: per blade of each operand one term coef·ε^power or nothing, and per
// power and blade the coefficients of the result. They know nothing of Laurent or Multivector.
//
// Products of poses (and of most elements met in the paper) have operands whose every coefficient
// is an exact zero or a single exact term. For doubles such a product is formed with vectors over
// the blades: for each left blade e_i, the lane of result blade k receives sign(i, i^k) a_i b_(i^k)
// at the power p_i + p_(i^k) + shift(i, i^k) — the right operand permuted by k ↦ i^k (the blade
// product of Mullineux, Cripps & Cross 2018, Section 2: e_A e_B = ±ε^shift e_(A xor B)). When both
// operands are even (poses) the product stays even and 8 lanes suffice; otherwise 16. AVX-512
// covers both cases; AVX2/FMA only the even one. The terms of each result coefficient are summed
// in the same order (ascending left blade) as the scalar twin (Multivector's dense all-monomial
// table), so every kernel gives the same doubles, bit for bit (tests/algebra/multivector_test.cpp).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "g4motion/algebra/blades.hpp"
#include "g4motion/algebra/detail/kernels/target.hpp"

namespace g4motion::detail::kernels {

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

/// One operand: blade m holds the single term coef[m]·ε^power[m] if bit m of `present` is set,
/// and is zero otherwise (then coef[m] must be 0; power[m] is ignored). lo and hi are the lowest
/// and highest power[m] over the present blades (any values when none is present).
struct MonomialOperand {
  alignas(64) std::array<double, kBladeCount> coef;
  alignas(64) std::array<int, kBladeCount> power;
  unsigned present;
  int lo, hi;
};

/// The number of powers of ε a kernel's result may span.
inline constexpr int kMonomialProductSpan = 4;

/// The product, one or two terms per blade: blade k of the result is zero unless bit k of
/// `present` is set; then it is terms[2k]·ε^valuation[k], plus terms[2k + 1]·ε^(valuation[k] + 1)
/// if bit k of `two` is set. The terms are non-zero (a −0 counts as zero). Every entry is written:
/// the terms not reported are +0, the valuations of absent blades some int.
struct MonomialProduct {
  alignas(64) std::array<double, 2 * kBladeCount> terms;
  alignas(64) std::array<int, kBladeCount> valuation;
  unsigned present, two;
};

/// The power of row 0 of the product of `a` and `b`, both with present blades: lo(a) + lo(b) − 1
/// (the metric shift of e0² = ε⁻¹ is at most one power). False when the result's powers do not fit
/// in kMonomialProductSpan rows, or overflow an int.
inline bool monomial_product_rows(const MonomialOperand& a, const MonomialOperand& b, int& lo) {
  const long long l = static_cast<long long>(a.lo) + b.lo - 1, h = static_cast<long long>(a.hi) + b.hi;
  if (l <= -static_cast<long long>(std::numeric_limits<int>::max()) || h >= std::numeric_limits<int>::max() ||
      h - l >= kMonomialProductSpan) {
    return false;
  }
  lo = static_cast<int>(l);
  return true;
}

/// The zero product (every entry written).
inline void zero_product(MonomialProduct& out) {
  out.terms.fill(0.0);
  out.valuation.fill(0);
  out.present = out.two = 0;
}

#if G4MOTION_HAVE_VECTOR_EXTENSIONS
inline constexpr int kAbsentPower = 1 << 20;  // never within the four powers of a product

/// Bit l of an 8-lane mask of the even kernels moved to bit kEvenBlades[l].
inline constexpr std::array<std::uint16_t, 256> kEvenLaneMaskToBlades = [] {
  std::array<std::uint16_t, 256> t{};
  for (unsigned bits = 0; bits < 256; ++bits) {
    unsigned blades = 0;
    for (std::size_t l = 0; l < 8; ++l) {
      if ((bits >> l) & 1u) blades |= 1u << kEvenBlades[l];
    }
    t[bits] = static_cast<std::uint16_t>(blades);
  }
  return t;
}();

/// The series of eight result lanes whose coefficients of ε^(lo + p) are acc[p]: each lane trimmed
/// of its zero ends (a −0 counts as zero). first and second receive each lane's lowest and next
/// term (+0 where there is none), valuation (64-bit lanes) the power of the lowest, present and two
/// the lanes with one or more and with two terms. False if a lane would need more than two terms.
__attribute__((target("avx512f"), always_inline)) inline bool lane_series_avx512(const __m512d (&acc)[4], int lo,
                                                                             __m512i& first, __m512i& second,
                                                                             __m512i& valuation, __mmask8& present,
                                                                             __mmask8& two) {
  __mmask8 nz[4];
  for (int p = 0; p < 4; ++p) nz[p] = _mm512_cmp_pd_mask(acc[p], _mm512_setzero_pd(), _CMP_NEQ_UQ);
  // first[p]: lanes whose lowest non-zero power is lo + p.
  const __mmask8 first0 = nz[0], first1 = nz[1] & ~nz[0], first2 = nz[2] & ~(nz[0] | nz[1]);
  const __mmask8 first3 = nz[3] & ~(nz[0] | nz[1] | nz[2]);
  if (((first0 & (nz[2] | nz[3])) | (first1 & nz[3])) != 0) return false;
  two = (first0 & nz[1]) | (first1 & nz[2]) | (first2 & nz[3]);
  present = nz[0] | nz[1] | nz[2] | nz[3];
  __m512d c0 = _mm512_maskz_mov_pd(first0, acc[0]);
  c0 = _mm512_mask_mov_pd(c0, first1, acc[1]);
  c0 = _mm512_mask_mov_pd(c0, first2, acc[2]);
  c0 = _mm512_mask_mov_pd(c0, first3, acc[3]);
  __m512d c1 = _mm512_maskz_mov_pd(two & first0, acc[1]);
  c1 = _mm512_mask_mov_pd(c1, two & first1, acc[2]);
  c1 = _mm512_mask_mov_pd(c1, two & first2, acc[3]);
  __m512i v = _mm512_set1_epi64(lo);
  v = _mm512_mask_add_epi64(v, first1, v, _mm512_set1_epi64(1));
  v = _mm512_mask_add_epi64(v, first2, v, _mm512_set1_epi64(2));
  v = _mm512_mask_add_epi64(v, first3, v, _mm512_set1_epi64(3));
  valuation = v;
  first = _mm512_castpd_si512(c0);
  second = _mm512_castpd_si512(c1);
  return true;
}

/// The terms of lanes 0–3 (half 0) or 4–7 (half 1) of first and second interleaved: lane l's at
/// qwords 2l, 2l + 1 mod 8 (the MonomialProduct order when lane l is blade l).
template <int kHalf>
__attribute__((target("avx512f"), always_inline)) inline __m512i interleaved_terms_avx512(__m512i first, __m512i second) {
  return _mm512_permutex2var_epi64(first,
                                   kHalf == 0 ? _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11)
                                              : _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15),
                                   second);
}

/// out = a b with AVX-512F. Returns false, with `out` unspecified, when the result's powers do not
/// fit (monomial_product_rows) or a blade of the result has more than two terms; the caller then
/// takes the scalar path.
G4MOTION_DETAIL_INLINE_DISPATCH __attribute__((target("avx512f"))) inline bool monomial_product_avx512(const MonomialOperand& a,
                                                                      const MonomialOperand& b,
                                                                      MonomialProduct& out) {
  if (a.present == 0 || b.present == 0) {
    zero_product(out);
    return true;
  }
  int lo = 0;
  if (!monomial_product_rows(a, b, lo)) return false;
  const __mmask16 ap = static_cast<__mmask16>(a.present), bp = static_cast<__mmask16>(b.present);
  // Powers relative to each operand's lowest (kAbsentPower if absent), coefficients (0 if absent).
  const __m512i a_power = _mm512_mask_sub_epi32(_mm512_set1_epi32(kAbsentPower), ap,
                                                _mm512_load_si512(a.power.data()), _mm512_set1_epi32(a.lo));
  const __m512i b_power_16 = _mm512_mask_sub_epi32(_mm512_set1_epi32(kAbsentPower), bp,
                                                   _mm512_load_si512(b.power.data()), _mm512_set1_epi32(b.lo));
  // (absent blades have coefficient 0: plain loads, which forward from the stores that wrote them)
  const __m512d b_coef_lo = _mm512_load_pd(b.coef.data());
  const __m512d b_coef_hi = _mm512_load_pd(b.coef.data() + 8);
  if (((a.present | b.present) & ~kEvenBladeSet) == 0) {
    // Both operands even: 8 lanes, lane l for blade kEvenBlades[l] (see there).
    const __m512i even_of_16 = _mm512_setr_epi64(0, 3, 5, 6, 9, 10, 12, 15);
    const __m512d b_coef = _mm512_permutex2var_pd(b_coef_lo, even_of_16, b_coef_hi);
    // (relative powers are non-negative, so widening to 64 bits is interleaving with zeros)
    const __m512i b_power = _mm512_permutex2var_epi32(
        b_power_16, _mm512_setr_epi32(0, 16, 3, 16, 5, 16, 6, 16, 9, 16, 10, 16, 12, 16, 15, 16), _mm512_setzero_si512());
    // a's even lanes likewise, the power plus one (lo's offset): its lane e is broadcast to row e.
    const __m512d a_coef = _mm512_permutex2var_pd(_mm512_load_pd(a.coef.data()), even_of_16,
                                                  _mm512_load_pd(a.coef.data() + 8));
    const __m512i a_power_plus_one = _mm512_add_epi64(
        _mm512_permutex2var_epi32(a_power, _mm512_setr_epi32(0, 16, 3, 16, 5, 16, 6, 16, 9, 16, 10, 16, 12, 16, 15, 16),
                                  _mm512_setzero_si512()),
        _mm512_set1_epi64(1));
    const __m512i lanes = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7);
    __m512d acc0 = _mm512_setzero_pd(), acc1 = acc0, acc2 = acc0, acc3 = acc0;
    // Every left lane, present or not, without a branch: an absent lane's power (kAbsentPower) is
    // never one of the four rows, so it adds nothing (not even a +0), as if it were skipped. (With
    // a branch per lane and an array of accumulators, GCC 12 stored all four to the stack on every
    // lane; named accumulators without a branch stay in registers.)
#pragma GCC unroll 8
    for (int e = 0; e < 8; ++e) {
      const int i = kEvenBlades[static_cast<std::size_t>(e)];
      const __m512i lane = _mm512_xor_si512(lanes, _mm512_set1_epi64(e));  // right lane e ^ l
      const __m512i row = _mm512_set1_epi64(e);
      const __m512d bj = _mm512_maskz_permutexvar_pd(0xff, lane, b_coef);
      const __m512d ai = _mm512_maskz_permutexvar_pd(0xff, row, a_coef);
      __m512i power = _mm512_add_epi64(_mm512_maskz_permutexvar_epi64(0xff, lane, b_power),
                                       _mm512_maskz_permutexvar_epi64(0xff, row, a_power_plus_one));
      if (i & 1) {  // e0 in e_i and in e_j for the lanes whose blade has no e0: e0² = ε⁻¹
        power = _mm512_mask_sub_epi64(power, 0x69, power, _mm512_set1_epi64(1));
      }
      const __m512d t = _mm512_mul_pd(_mm512_mul_pd(_mm512_loadu_pd(kEvenXorSign.data() + 8 * e), ai), bj);
      acc0 = _mm512_mask_add_pd(acc0, _mm512_cmpeq_epi64_mask(power, _mm512_setzero_si512()), acc0, t);
      acc1 = _mm512_mask_add_pd(acc1, _mm512_cmpeq_epi64_mask(power, _mm512_set1_epi64(1)), acc1, t);
      acc2 = _mm512_mask_add_pd(acc2, _mm512_cmpeq_epi64_mask(power, _mm512_set1_epi64(2)), acc2, t);
      acc3 = _mm512_mask_add_pd(acc3, _mm512_cmpeq_epi64_mask(power, _mm512_set1_epi64(3)), acc3, t);
    }
    const __m512d acc[4] = {acc0, acc1, acc2, acc3};
    __m512i first, second;
    __m512i valuation;
    __mmask8 present, two;
    if (!lane_series_avx512(acc, lo, first, second, valuation, present, two)) return false;
    // Lanes to blades (two qwords per blade, four blades per vector, one permutation each): blades
    // 0, 3 | 5, 6 | 9, 10 | 12, 15 from lanes 0, 1 | 2, 3 | 4, 5 | 6, 7.
    double* t = out.terms.data();
    _mm512_store_si512(t, _mm512_maskz_permutex2var_epi64(0xc3, first, _mm512_setr_epi64(0, 8, 0, 0, 0, 0, 1, 9), second));
    _mm512_store_si512(t + 8,
                       _mm512_maskz_permutex2var_epi64(0x3c, first, _mm512_setr_epi64(0, 0, 2, 10, 3, 11, 0, 0), second));
    _mm512_store_si512(t + 16,
                       _mm512_maskz_permutex2var_epi64(0x3c, first, _mm512_setr_epi64(0, 0, 4, 12, 5, 13, 0, 0), second));
    _mm512_store_si512(t + 24,
                       _mm512_maskz_permutex2var_epi64(0xc3, first, _mm512_setr_epi64(6, 14, 0, 0, 0, 0, 7, 15), second));
    // blade k ← the low half of lane 0→0, 3→1, 5→2, 6→3, 9→4, 10→5, 12→6, 15→7
    _mm512_store_si512(out.valuation.data(),
                       _mm512_maskz_permutexvar_epi32(static_cast<__mmask16>(kEvenBladeSet),
                                                      _mm512_setr_epi32(0, 0, 0, 2, 0, 4, 6, 0, 0, 8, 10, 0, 12, 0, 0, 14),
                                                      valuation));
    out.present = kEvenLaneMaskToBlades[present];
    out.two = kEvenLaneMaskToBlades[two];
    return true;
  }
  // General operands: 16 lanes, two vectors per power.
  const __m512d a_coef_lo = _mm512_load_pd(a.coef.data());
  const __m512d a_coef_hi = _mm512_load_pd(a.coef.data() + 8);
  const __m512i a_power_plus_one = _mm512_add_epi32(a_power, _mm512_set1_epi32(1));
  const __m512i lanes_lo = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7);
  const __m512i lanes_hi = _mm512_setr_epi64(8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  __m512d acc_lo[4], acc_hi[4];
  for (int p = 0; p < 4; ++p) acc_lo[p] = acc_hi[p] = _mm512_setzero_pd();
  for (unsigned z = a.present; z != 0; z &= z - 1) {
    const int i = std::countr_zero(z);
    // b_(i^k) in lane k, and the power of the term: a's + b's + 1 (lo's offset) + the metric shift.
    const __m512i i64 = _mm512_set1_epi64(i);
    const __m512d bj_lo = _mm512_permutex2var_pd(b_coef_lo, _mm512_xor_si512(lanes_lo, i64), b_coef_hi);
    const __m512d bj_hi = _mm512_permutex2var_pd(b_coef_lo, _mm512_xor_si512(lanes_hi, i64), b_coef_hi);
    // (zero-masked permutations: GCC 12 warns on the undefined source of the plain ones)
    const __m512i i32 = _mm512_set1_epi32(i);
    __m512i power = _mm512_add_epi32(_mm512_maskz_permutexvar_epi32(0xffff, _mm512_xor_si512(lanes, i32), b_power_16),
                                     _mm512_maskz_permutexvar_epi32(0xffff, i32, a_power_plus_one));
    if (i & 1) {  // e_i and e_(i^k) both contain e0 for even k: e0² = ε⁻¹
      power = _mm512_mask_sub_epi32(power, 0x5555, power, _mm512_set1_epi32(1));
    }
    const __m512d av = _mm512_permutex2var_pd(a_coef_lo, i64, a_coef_hi);
    const double* sign = kXorProductSign.data() + 16 * i;
    const __m512d t_lo = _mm512_mul_pd(_mm512_mul_pd(_mm512_loadu_pd(sign), av), bj_lo);
    const __m512d t_hi = _mm512_mul_pd(_mm512_mul_pd(_mm512_loadu_pd(sign + 8), av), bj_hi);
    for (int p = 0; p < 4; ++p) {
      const __mmask16 m = _mm512_cmpeq_epi32_mask(power, _mm512_set1_epi32(p));
      acc_lo[p] = _mm512_mask_add_pd(acc_lo[p], static_cast<__mmask8>(m), acc_lo[p], t_lo);
      acc_hi[p] = _mm512_mask_add_pd(acc_hi[p], static_cast<__mmask8>(m >> 8), acc_hi[p], t_hi);
    }
  }
  __m512i first_lo, second_lo, first_hi, second_hi;
  __m512i valuation_lo, valuation_hi;
  __mmask8 present_lo, present_hi, two_lo, two_hi;
  if (!lane_series_avx512(acc_lo, lo, first_lo, second_lo, valuation_lo, present_lo, two_lo) ||
      !lane_series_avx512(acc_hi, lo, first_hi, second_hi, valuation_hi, present_hi, two_hi)) {
    return false;
  }
  double* t = out.terms.data();
  _mm512_store_si512(t, interleaved_terms_avx512<0>(first_lo, second_lo));
  _mm512_store_si512(t + 8, interleaved_terms_avx512<1>(first_lo, second_lo));
  _mm512_store_si512(t + 16, interleaved_terms_avx512<0>(first_hi, second_hi));
  _mm512_store_si512(t + 24, interleaved_terms_avx512<1>(first_hi, second_hi));
  const __m512i even_halves = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  _mm512_store_si512(out.valuation.data(), _mm512_permutex2var_epi32(valuation_lo, even_halves, valuation_hi));
  out.present = static_cast<unsigned>(present_lo) | static_cast<unsigned>(present_hi) << 8;
  out.two = static_cast<unsigned>(two_lo) | static_cast<unsigned>(two_hi) << 8;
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
    const v4d_even bj = __builtin_shufflevector(b[h ^ swap], b[h ^ swap], 0 ^ x, 1 ^ x, 2 ^ x, 3 ^ x);
    const v4d_even pj = __builtin_shufflevector(bp[h ^ swap], bp[h ^ swap], 0 ^ x, 1 ^ x, 2 ^ x, 3 ^ x);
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

/// Bit kEvenBlades[l] of a blade set moved to bit l.
inline unsigned even_lane_bits(unsigned blades) {
  unsigned lanes = 0;
  for (std::size_t l = 0; l < 8; ++l) lanes |= ((blades >> kEvenBlades[l]) & 1u) << l;
  return lanes;
}

/// The even lanes of an operand whose odd blades are absent, in vectors (lanes 0–3, 4–7):
/// coefficients, and powers relative to its lowest as (exact) doubles. From 32-byte loads of the
/// operand's arrays (the width at which Laurent's AVX2 gather writes them).
__attribute__((target("avx2,fma"), always_inline)) inline void even_lanes_avx2(const MonomialOperand& x,
                                                                             __m256d (&coef)[2],
                                                                             __m256d (&power)[2]) {
  const __m256d c0 = _mm256_load_pd(x.coef.data()), c1 = _mm256_load_pd(x.coef.data() + 4);
  const __m256d c2 = _mm256_load_pd(x.coef.data() + 8), c3 = _mm256_load_pd(x.coef.data() + 12);
  // blades 0, 3, 5, 6 and 9, 10, 12, 15
  coef[0] = _mm256_blend_pd(_mm256_permute4x64_pd(c0, 0x0c), _mm256_permute4x64_pd(c1, 0x90), 0xc);
  coef[1] = _mm256_blend_pd(_mm256_permute4x64_pd(c2, 0x09), _mm256_permute4x64_pd(c3, 0xc0), 0xc);
  const __m256i lo = _mm256_set1_epi32(x.lo);
  const __m256i p0 = _mm256_sub_epi32(_mm256_load_si256(reinterpret_cast<const __m256i*>(x.power.data())), lo);
  const __m256i p1 = _mm256_sub_epi32(_mm256_load_si256(reinterpret_cast<const __m256i*>(x.power.data() + 8)), lo);
  const __m256i even = _mm256_blend_epi32(_mm256_permutevar8x32_epi32(p0, _mm256_setr_epi32(0, 3, 5, 6, 0, 0, 0, 0)),
                                          _mm256_permutevar8x32_epi32(p1, _mm256_setr_epi32(0, 0, 0, 0, 1, 2, 4, 7)), 0xf0);
  const __m256i bits = _mm256_set1_epi64x(x.present);
  const __m256i blade_lo = _mm256_setr_epi64x(1 << 0, 1 << 3, 1 << 5, 1 << 6);
  const __m256i blade_hi = _mm256_setr_epi64x(1 << 9, 1 << 10, 1 << 12, 1 << 15);
  const __m256d has_lo = _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(bits, blade_lo), blade_lo));
  const __m256d has_hi = _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(bits, blade_hi), blade_hi));
  const __m256d absent = _mm256_set1_pd(kAbsentPowerLane);
  power[0] = _mm256_blendv_pd(absent, _mm256_cvtepi32_pd(_mm256_castsi256_si128(even)), has_lo);
  power[1] = _mm256_blendv_pd(absent, _mm256_cvtepi32_pd(_mm256_extracti128_si256(even, 1)), has_hi);
}

/// out = a b with AVX2/FMA, for even operands only (no odd blade present). Returns false, with
/// `out` unspecified, for other operands, when the result's powers do not fit
/// (monomial_product_rows) or when a blade of the result has more than two terms; the caller then
/// takes the scalar path. Sums in ascending left lane,
/// as the other paths (an absent term adds +0, which changes at most the sign of a zero, and zeros
/// are not reported in `nonzero`).
G4MOTION_DETAIL_INLINE_DISPATCH __attribute__((target("avx2,fma"))) inline bool monomial_product_avx2(const MonomialOperand& a,
                                                                    const MonomialOperand& b,
                                                                    MonomialProduct& out) {
  if (((a.present | b.present) & ~kEvenBladeSet) != 0) return false;
  if (a.present == 0 || b.present == 0) {
    zero_product(out);
    return true;
  }
  int lo = 0;
  if (!monomial_product_rows(a, b, lo)) return false;
  EvenMonomialLanes ea;
  v4d_even bv[2], bp[2];
  {
    __m256d c[2], q[2];
    even_lanes_avx2(a, c, q);
    _mm256_store_pd(ea.coef.data(), c[0]);
    _mm256_store_pd(ea.coef.data() + 4, c[1]);
    _mm256_store_pd(ea.power.data(), q[0]);
    _mm256_store_pd(ea.power.data() + 4, q[1]);
    ea.present = even_lane_bits(a.present);
    even_lanes_avx2(b, c, q);
    for (int h = 0; h < 2; ++h) {
      bv[h] = reinterpret_cast<v4d_even>(c[h]);
      bp[h] = reinterpret_cast<v4d_even>(q[h]);
    }
  }
  v4d_even acc[4][2];
  for (auto& row : acc) row[0] = row[1] = v4d_even{0, 0, 0, 0};
  for (std::size_t q = 0; q < out.terms.size(); q += 4) _mm256_store_pd(out.terms.data() + q, _mm256_setzero_pd());
  for (std::size_t q = 0; q < out.valuation.size(); q += 8) {
    _mm256_store_si256(reinterpret_cast<__m256i*>(out.valuation.data() + q), _mm256_setzero_si256());
  }
  even_row_avx2<0>(ea, bv, bp, acc);
  even_row_avx2<1>(ea, bv, bp, acc);
  even_row_avx2<2>(ea, bv, bp, acc);
  even_row_avx2<3>(ea, bv, bp, acc);
  even_row_avx2<4>(ea, bv, bp, acc);
  even_row_avx2<5>(ea, bv, bp, acc);
  even_row_avx2<6>(ea, bv, bp, acc);
  even_row_avx2<7>(ea, bv, bp, acc);
  // 4×4 transposes to lane-major order, then each lane's non-zero flags (NEQ is false for ±0),
  // trimmed into its blade's one or two terms.
  unsigned present = 0, two = 0;
  for (int h = 0; h < 2; ++h) {
    const __m256d r0 = reinterpret_cast<__m256d>(acc[0][h]), r1 = reinterpret_cast<__m256d>(acc[1][h]);
    const __m256d r2 = reinterpret_cast<__m256d>(acc[2][h]), r3 = reinterpret_cast<__m256d>(acc[3][h]);
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);  // lanes 0,2 / 1,3
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    const __m256d lane[4] = {_mm256_permute2f128_pd(t0, t2, 0x20), _mm256_permute2f128_pd(t1, t3, 0x20),
                             _mm256_permute2f128_pd(t0, t2, 0x31), _mm256_permute2f128_pd(t1, t3, 0x31)};
    for (int m = 0; m < 4; ++m) {
      const unsigned nonzero =
          static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(lane[m], _mm256_setzero_pd(), _CMP_NEQ_UQ)));
      if (nonzero == 0) continue;
      const int first = std::countr_zero(nonzero), last = std::bit_width(nonzero) - 1;
      if (last - first > 1) return false;
      const std::size_t k = static_cast<std::size_t>(kEvenBlades[static_cast<std::size_t>(4 * h + m)]);
      alignas(32) double terms[4];
      _mm256_store_pd(terms, lane[m]);
      // one 16-byte store per blade, as its reader loads it
      _mm_storeu_pd(out.terms.data() + 2 * k, _mm_set_pd(last > first ? terms[last] : 0.0, terms[first]));
      out.valuation[k] = lo + first;
      present |= 1u << k;
      two |= static_cast<unsigned>(last > first) << k;
    }
  }
  out.present = present;
  out.two = two;
  return true;
}
#endif

}  // namespace g4motion::detail::kernels
