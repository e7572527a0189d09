// The geometric algebra G4 of Mullineux, Cripps & Cross (CAGD 2018), Section 2, over Laurent-series
// scalars (eq. (2)): 16 blades e_σ, σ an ordered subset of {0,1,2,3}, with
// e_i e_j = e_ij = −e_j e_i (i ≠ j), e0² = ε⁻¹, e1² = e2² = e3² = 1, ω = e0123 (so εω² = 1).
//
// A blade is addressed by its bitmask: bit i set ⇔ e_i present (mask 1 = e0, 2 = e1, 3 = e01, ...,
// 15 = e0123 = ω); its canonical form lists the indices in ascending order. Note e13 (mask 10) is
// the stored blade, so e31 = −e13.
//
// Conventions (papers/mullineux2018/conventions.md, checked against the paper's printed poses):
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
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "g4motion/algebra/blades.hpp"
#include "g4motion/algebra/detail/kernels/monomial_product.hpp"
#include "g4motion/algebra/instruction_set.hpp"
#include "g4motion/algebra/laurent.hpp"

namespace g4motion {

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

  // ---- geometric product (Section 2): e_A e_B = sign(A,B) · ε^{shift(A,B)} e_{A xor B} ----------
  friend Multivector operator*(const Multivector& a, const Multivector& b) { return product(a, b); }
  static Multivector product(const Multivector& a, const Multivector& b) {
    return product(a, b, best_instruction_set());
  }
  /// The product with the all-monomial product of doubles done by `kernel` (which must be
  /// supported; see instruction_set_supported): generic is the scalar dense table; avx2_fma
  /// covers even operands only (poses) and takes the scalar path for the rest; avx512 covers both.
  /// Other coefficient types ignore it.
  G4MOTION_DETAIL_INLINE_DISPATCH static Multivector product(
      const Multivector& a, const Multivector& b, [[maybe_unused]] InstructionSet kernel) {
#if G4MOTION_HAVE_VECTOR_EXTENSIONS
    if constexpr (std::is_same_v<T, double>) {
      if (kernel == InstructionSet::avx512) return product_avx512(a, b);
      if (kernel == InstructionSet::avx2_fma) return product_avx2(a, b);
    }
#endif
    return product_portable(a, b);
  }

 private:
#if G4MOTION_HAVE_VECTOR_EXTENSIONS
  // The vectorized all-monomial products (detail/kernels/monomial_product.hpp) on the operands'
  // terms, which Laurent converts in bulk to and from the kernels' plain arrays; the portable paths
  // when the operands do not qualify. Compiled for the kernel's instruction set, so that the bulk
  // conversions and the kernel are inlined into one function and the arrays between them need not
  // round-trip through memory.
  __attribute__((target("avx512f"), flatten)) static Multivector product_avx512(
      const Multivector& a, const Multivector& b)
    requires std::is_same_v<T, double>
  {
    using detail::kernels::monomial_product_avx512;
    return product_vectorized<monomial_product_avx512, InstructionSet::avx512>(a, b);
  }
  __attribute__((target("avx2,fma"), flatten)) static Multivector product_avx2(
      const Multivector& a, const Multivector& b)
    requires std::is_same_v<T, double>
  {
    using detail::kernels::monomial_product_avx2;
    return product_vectorized<monomial_product_avx2, InstructionSet::avx2_fma>(a, b);
  }
  // (Out of line: the fallback stays compiled for the baseline.)
  __attribute__((noinline)) static Multivector product_fallback(const Multivector& a,
                                                                const Multivector& b) {
    return product_portable(a, b);
  }
  template <bool (*Kernel)(const detail::kernels::MonomialOperand&,
                           const detail::kernels::MonomialOperand&,
                           detail::kernels::MonomialProduct&),
            InstructionSet isa>
  __attribute__((always_inline)) static Multivector product_vectorized(
      const Multivector& a, const Multivector& b)
    requires std::is_same_v<T, double>
  {
    detail::kernels::MonomialOperand da, db;
    detail::kernels::MonomialProduct out;
    const bool done = gather_monomial_operand(a, da, isa) && gather_monomial_operand(b, db, isa) &&
                      Kernel(da, db, out);
    // Either prvalue initializes the returned object itself (no copy of 16 series on return); the
    // result is built only once the operands have been read, so that its fresh series, which the
    // assignment overwrites whole, need not be stored first.
    return done ? assigned_product<isa>(out) : product_fallback(a, b);
  }
  template <InstructionSet isa>
  __attribute__((always_inline)) static Multivector assigned_product(
      const detail::kernels::MonomialProduct& out)
    requires std::is_same_v<T, double>
  {
    Multivector r;
    Scalar::assign_exact_monomial_pairs(std::span<Scalar, kBladeCount>(r.c_), out.valuation.data(),
                                        out.terms.data(), out.present, out.two, isa);
    return r;
  }
  // An all-monomial operand in the kernels' form: false if some coefficient is inexact or has
  // more than one term.
  static bool gather_monomial_operand(const Multivector& x, detail::kernels::MonomialOperand& d,
                                      InstructionSet isa)
    requires std::is_same_v<T, double>
  {
    return Scalar::gather_exact_monomials(std::span<const Scalar, kBladeCount>(x.c_),
                                          d.power.data(), d.coef.data(), d.present, d.lo, d.hi,
                                          isa);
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
        exact = exact && x.is_exact();
        if (!x.is_zero()) {
          alo = std::min(alo, x.valuation());
          ahi = std::max(ahi, x.max_power());
        }
      }
      const Scalar& y = b.c_[static_cast<std::size_t>(m)];
      if (!y.is_exact_zero()) {
        ib[static_cast<std::size_t>(nb++)] = m;
        exact = exact && y.is_exact();
        if (!y.is_zero()) {
          blo = std::min(blo, y.valuation());
          bhi = std::max(bhi, y.max_power());
        }
      }
    }
    if constexpr (std::is_trivially_copyable_v<T>) {
      // Fast path for exact floating coefficients: accumulate every blade's series in a dense
      // stack table over the (short) range of powers, then trim into the result. No term dropped.
      if (exact && na > 0 && nb > 0) {
        const long long lo = static_cast<long long>(alo) + blo - 1;
        const long long hi = static_cast<long long>(ahi) + bhi;
        const long long span = hi - lo + 1;
        // (only powers strictly between ±kExact: the table's offsets are ints relative to lo)
        if (span <= kFastSpan && lo > -static_cast<long long>(Scalar::kExact) &&
            hi < Scalar::kExact) {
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

  // ---- involutions and projections --------------------------------------------------------------
  // The reverse ā (Section 2): reverse the index order of every blade, sign (−1)^{k(k−1)/2}.
  Multivector reverse() const {
    Multivector r = *this;
    for (int m = 0; m < kBladeCount; ++m) {
      const int k = blade_grade(m);
      if ((k * (k - 1) / 2) % 2 != 0)
        r.c_[static_cast<std::size_t>(m)] = -r.c_[static_cast<std::size_t>(m)];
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
        throw std::domain_error(
            laurent_detail::cat({"Multivector::limit: negative powers of ε in the ", blade_name(m),
                                 " coefficient ", c.to_string()}));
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
    if (mask < 0 || mask >= kBladeCount)
      throw std::out_of_range("Multivector: blade mask out of range");
  }
  Multivector parity_part(int parity) const {
    Multivector r;
    for (int m = 0; m < kBladeCount; ++m) {
      if (blade_grade(m) % 2 == parity)
        r.c_[static_cast<std::size_t>(m)] = c_[static_cast<std::size_t>(m)];
    }
    return r;
  }
  static constexpr std::array<int, kBladeCount * kBladeCount> make_sign_table() {
    std::array<int, kBladeCount * kBladeCount> t{};
    for (int i = 0; i < kBladeCount; ++i) {
      for (int j = 0; j < kBladeCount; ++j)
        t[static_cast<std::size_t>(i * kBladeCount + j)] = blade_product_sign(i, j);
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
  static bool gather_monomials(const Multivector& x, MonoTerms& t,
                               std::integer_sequence<int, M...>) {
    int n = 0, lo = Scalar::kExact, hi = -Scalar::kExact;
    unsigned blades = 0;
    std::size_t bad = 0;
    auto one = [&](const Scalar& c, int m) {
      const std::span<const T> terms = c.dense_coefficients();
      const std::size_t sz = terms.size();
      bad |= static_cast<std::size_t>(c.precision() ^ Scalar::kExact);
      if (sz == 0) return;
      bad |= sz ^ 1;
      const std::size_t q = static_cast<std::size_t>(n++);
      const int v = c.valuation();
      blades |= 1u << m;
      t.mask[q] = m;
      t.power[q] = v;
      t.coef[q] = terms[0];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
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
    constexpr unsigned kEven = detail::kernels::kEvenBladeSet,
                       kOdd = ~detail::kernels::kEvenBladeSet & 0xffffu;
    const bool ae = (ta.blades & kEven) != 0, ao = (ta.blades & kOdd) != 0;
    const bool be = (tb.blades & kEven) != 0, bo = (tb.blades & kOdd) != 0;
    const unsigned rows =
        (((ae && be) || (ao && bo)) ? kEven : 0u) | (((ae && bo) || (ao && be)) ? kOdd : 0u);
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
      r.c_[static_cast<std::size_t>(k)].assign_exact(
          lo + first, std::span<const T>(row + first, static_cast<std::size_t>(last - first + 1)));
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
      const std::span<const T> yt = y.dense_coefficients();
      if (yt.empty()) continue;
      const std::size_t q = static_cast<std::size_t>(nbt++);
      bmask[q] = j;
      boff[q] = y.valuation() - lo;
      boff_e0[q] = y.valuation() - lo + blade_product_shift(1, j);
      bsize[q] = static_cast<int>(yt.size());
      bdata[q] = yt.data();
      mono = mono && bsize[q] == 1;
    }
    static constexpr std::array<T, kBladeCount * kBladeCount> kSignT = make_sign_table_t();
    std::array<T, kBladeCount * kFastSpan> acc{};
    unsigned touched = 0;
    for (int u = 0; u < na; ++u) {
      const int i = ia[static_cast<std::size_t>(u)];
      const Scalar& ai = a.c_[static_cast<std::size_t>(i)];
      const std::span<const T> at = ai.dense_coefficients();
      const int asz = static_cast<int>(at.size());
      if (asz == 0) continue;
      const T* ad = at.data();
      const T* sign_row = kSignT.data() + i * kBladeCount;
      const int* off = (i & 1) ? boff_e0.data() : boff.data();
      T* base = acc.data() + ai.valuation();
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
      r.c_[static_cast<std::size_t>(k)].assign_exact(
          lo + first, std::span<const T>(row + first, static_cast<std::size_t>(last - first + 1)));
    }
    return r;
  }

  std::array<Scalar, kBladeCount> c_{};
};

// ---- the paper's products (Section 2): x·y = ½(xy + yx), x∧y = ½(xy − yx) -----------------------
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

// Translation through d: T = 1 + ½ ε e0 d (eq. (4) with d = 2u; conventions.md).
template <class T>
Multivector<T> translator(const Laurent<T>& d1, const Laurent<T>& d2, const Laurent<T>& d3) {
  const Laurent<T> half_eps = Laurent<T>::monomial(T(1) / T(2), 1);
  Multivector<T> t = Multivector<T>::scalar(Laurent<T>(T(1)));
  t[3] = half_eps * d1;
  t[5] = half_eps * d2;
  t[9] = half_eps * d3;
  return t;
}

// R = c + s(a1 e23 + a2 e31 + a3 e12) (eq. (3)) from the half-angle cosine c and sine s and the
// unit axis a; no trigonometry, so exact rotors (c = 3/5, s = 4/5, rational unit axes) are
// available.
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
Multivector<T> rotor_angle(const std::type_identity_t<std::array<T, 3>>& axis, const T& angle) {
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
// point at r (conventions.md). Closed form: S = c + s b + ε e0 (c u − s a×u) + ε s (a·u) ω with
// u = r/2.
template <class T>
Multivector<T> pose(const std::type_identity_t<std::array<T, 3>>& r,
                    const std::type_identity_t<std::array<T, 3>>& axis, const T& angle) {
  return rotor_angle<T>(axis, angle) * translator<T>(r[0], r[1], r[2]);
}

// The rigid-body action F_S : P ↦ S̄ P S (Section 2).
template <class T>
Multivector<T> act(const Multivector<T>& S, const Multivector<T>& P) {
  return S.reverse() * P * S;
}

// The Cartesian point of P: the ε⁰ coefficients of e1, e2, e3 over that of e0 (conventions.md).
template <class T>
std::array<T, 3> cartesian(const Multivector<T>& P) {
  for (int m : {1, 2, 4, 8}) {
    if (P[m].valuation() < 0) {
      throw std::domain_error(
          laurent_detail::cat({"cartesian: negative powers of ε in the ", blade_name(m),
                               " coefficient ", P[m].to_string()}));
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
      throw std::domain_error(
          laurent_detail::cat({who, ": not an even element (the ", blade_name(m),
                               " coefficient is ", o[m].to_string(), ")"}));
    }
  }
}
}  // namespace multivector_detail

// S divided by the pseudoscalar square root λ of S̄S, so that S̄S = 1 + O(ε^precision). S̄S of an
// even S is self-reverse and even, hence of the form α + βω; λ commutes with even elements and
// generates the identity transform (Section 2), so the transform of S is unchanged.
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
