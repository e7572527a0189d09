// Laurent series in ε over a coefficient field T: the scalars of G4.
//
// Mullineux, Cripps & Cross (CAGD 2018), Section 2, eq. (2): the coefficients of an element of G4
// are Laurent power series  Σ_{i=m}^{∞} α_i ε^i  with m finite (possibly negative) and ε a
// (vanishingly) small positive real number. This type represents such a series by its finitely many
// known terms plus a precision N: the series is known modulo O(ε^N). An exact finite Laurent
// polynomial has N = kExact. Arithmetic on exact operands is exact (no term is ever dropped);
// inverse, division and square root are computed to a requested absolute precision N.
//
// Storage is dense from the valuation in an inline small buffer (detail/kernels/small_vector.hpp;
// no heap allocation for series of up to 2 terms over double — a Laurent<double> is 32 bytes — or
// 4 terms over other coefficient types), and leading/trailing zero terms are always trimmed, so
// valuation() is the true valuation of the known part. The storage is private: other types read
// series through dense_coefficients() and build them with monomial() and assign_exact(); the vector
// kernels of the multivector product go through the bulk members gather_exact_monomials() and
// assign_exact_monomial_pairs(), whose vector versions (detail/kernels/series_records.hpp) see a
// series only as a 32-byte record.
//
// Works for T = double, boost::multiprecision::cpp_bin_float_50 and cpp_rational (and any field type
// with the usual arithmetic, comparisons with 0, and sqrt found by ADL for floating types).
#pragma once

#include <algorithm>
#include <charconv>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <new>
#include <cstddef>
#include <limits>
#include <ostream>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <initializer_list>
#include <type_traits>
#include <utility>
#include <vector>

#include <boost/multiprecision/number.hpp>

#include "g4motion/algebra/detail/kernels/series_records.hpp"
#include "g4motion/algebra/detail/kernels/small_vector.hpp"
#include "g4motion/algebra/instruction_set.hpp"

namespace g4motion {

namespace laurent_detail {

// An exact rational coefficient type: numerator()/denominator() found by argument-dependent lookup
// (boost::multiprecision::cpp_rational, mpq_rational, ...).
template <class T>
concept Rational = !std::is_floating_point_v<T> && requires(const T& x) {
  numerator(x);
  denominator(x);
};

template <class T>
bool is_zero(const T& x) {
  return x == T(0);
}

template <class T>
bool is_negative(const T& x) {
  return x < T(0);
}

// The square root of a positive leading coefficient. For rationals it must be exact: both the
// numerator and the denominator of the reduced fraction must be perfect squares.
template <class T>
T coefficient_sqrt(const T& x) {
  if constexpr (Rational<T>) {
    const auto num = numerator(x);
    const auto den = denominator(x);
    using Int = std::remove_cvref_t<decltype(num)>;
    const Int rn = boost::multiprecision::sqrt(num);
    const Int rd = boost::multiprecision::sqrt(den);
    if (Int(rn * rn) != num || Int(rd * rd) != den) {
      std::ostringstream os;
      os << "Laurent::sqrt: the leading coefficient " << x
         << " is not the square of a rational number";
      throw std::domain_error(os.str());
    }
    return T(rn) / T(rd);
  } else {
    using std::sqrt;
    return T(sqrt(x));
  }
}

// Coefficient text: shortest round-trip for double, all significant digits for multiprecision
// floats, num/den for rationals.
template <class T>
std::string format_coefficient(const T& x) {
  if constexpr (std::is_same_v<T, double> || std::is_same_v<T, float>) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, x);
    return std::string(buf, res.ptr);
  } else if constexpr (boost::multiprecision::is_number<T>::value) {
    if constexpr (Rational<T>) {
      return x.str();
    } else {
      return x.str(std::numeric_limits<T>::digits10);
    }
  } else {
    std::ostringstream os;
    os << x;
    return os.str();
  }
}

// Concatenation by appending (GCC 12 reports false -Wrestrict positives for chains of
// std::string operator+ at -O3).
inline std::string cat(std::initializer_list<std::string_view> parts) {
  std::size_t n = 0;
  for (std::string_view v : parts) n += v.size();
  std::string out;
  out.reserve(n);
  for (std::string_view v : parts) out.append(v.data(), v.size());
  return out;
}

inline std::string superscript(int n) {
  static constexpr const char* kDigits[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string out;
  long long v = n;
  if (v < 0) {
    out += "⁻";
    v = -v;
  }
  const std::string digits = std::to_string(v);
  for (char d : digits) out += kDigits[d - '0'];
  return out;
}

// "ε^p" in the paper's style: "" for p = 0, "ε" for p = 1, "ε²", "ε⁻¹", ...
inline std::string epsilon_power(int p) {
  if (p == 0) return "";
  if (p == 1) return "ε";
  return cat({"ε", superscript(p)});
}

}  // namespace laurent_detail

template <class T>
class Laurent {
 public:
  using value_type = T;
  static constexpr int kExact = std::numeric_limits<int>::max();

  // ---- construction ----------------------------------------------------------------------------
  Laurent() noexcept {}  // the exact zero (user-provided so that `const Laurent z;` is valid)
  Laurent(const T& c) {  // NOLINT(google-explicit-constructor): a constant is a series
    if (!laurent_detail::is_zero(c)) {
      c_.push_back(c);
      val_ = 0;
    }
  }
  // Anything implicitly convertible to T (integers, boost expression templates, ...).
  template <class U>
    requires(!std::is_same_v<std::remove_cvref_t<U>, Laurent> &&
             !std::is_same_v<std::remove_cvref_t<U>, T> && std::is_convertible_v<const U&, T>)
  Laurent(const U& c)  // NOLINT(google-explicit-constructor)
      : Laurent(T(c)) {}

  static Laurent monomial(const T& c, int power) {
    Laurent r;
    if (!laurent_detail::is_zero(c)) {
      r.c_.push_back(c);
      r.val_ = power;
    }
    return r;
  }
  static Laurent epsilon() { return monomial(T(1), 1); }
  // Become the exact Laurent polynomial Σ_i c[i]·ε^(valuation + i), trimmed of its zero ends (no
  // allocation for up to the inline capacity of terms).
  Laurent& assign_exact(int valuation, std::span<const T> c) {
    std::size_t first = 0, last = c.size();
    while (first < last && laurent_detail::is_zero(c[first])) ++first;
    while (last > first && laurent_detail::is_zero(c[last - 1])) --last;
    prec_ = kExact;
    if (first == last) {
      c_.clear();
      return *this;
    }
    val_ = valuation + static_cast<int>(first);
    c_.assign(c.data() + first, c.data() + last);
    return *this;
  }
  // The zero series known only modulo O(ε^precision).
  static Laurent big_o(int precision) {
    Laurent r;
    r.prec_ = precision;
    return r;
  }

  // ---- bulk conversion, the interface of the vector kernels -------------------------------------
  // The all-monomial multivector products (multivector.hpp, detail/kernels/monomial_product.hpp)
  // read and write the series of their operands and result through these two members only, in the
  // kernels' plain arrays; how a series is stored stays this class's business. For trivially
  // copyable coefficients (double): one tight loop over the series, without branches.
  //
  // Gathers series that are all exact zeros or exact monomials: for series s, coefficients[s] and
  // valuations[s] are its term (0 and 0 for a zero series), bit s of `present` is set iff it is
  // non-zero, and lowest/highest are the least and greatest valuation of the non-zero series
  // (kExact and -kExact if there is none). Returns false, with the outputs unspecified, if some
  // series is inexact or has more than one term (or keeps its term on the heap).
  // `isa` is the widest instruction set the conversion may use (it must be supported here, see
  // instruction_set_supported); the outputs do not depend on it. With AVX-512 the 16 series of
  // doubles are read as vectors and the arrays written as whole vectors (coefficients 0–7, 8–15,
  // valuations 0–15), as the AVX-512 kernel then loads them; with AVX2 one 32-byte vector per
  // series is read and the arrays are written as 32-byte vectors, as the AVX2 kernel loads them.
  template <std::size_t N>
  static bool gather_exact_monomials(
      std::span<const Laurent, N> series, int* valuations, T* coefficients, std::uint32_t& present,
      int& lowest, int& highest, [[maybe_unused]] InstructionSet isa = InstructionSet::generic)
    requires(std::is_trivially_copyable_v<T> && N <= 32)
  {
#if G4MOTION_HAVE_VECTOR_EXTENSIONS
    if constexpr (std::is_same_v<T, double> && N == 16) {
      if (isa == InstructionSet::avx512) {
        return detail::kernels::gather_monomial_records_avx512(
            record_bytes(series.data()), valuations, coefficients, present, lowest, highest);
      }
      if (isa == InstructionSet::avx2_fma) {
        return detail::kernels::gather_monomial_records_avx2(
            record_bytes(series.data()), valuations, coefficients, present, lowest, highest);
      }
    }
#endif
    std::uint32_t mask = 0, bad = 0;
    int lo = kExact, hi = -kExact;
#pragma GCC unroll 32
    for (std::size_t s = 0; s < N; ++s) {
      const Laurent& x = series[s];
      const std::uint32_t size = static_cast<std::uint32_t>(x.c_.size());
      const std::uint32_t capacity = static_cast<std::uint32_t>(x.c_.capacity());
      bad |= static_cast<std::uint32_t>(x.prec_ ^ kExact) | (size >> 1) |
             (capacity ^ static_cast<std::uint32_t>(decltype(x.c_)::kInlineCapacity));
      const bool has = size != 0;
      const int v = has ? x.val_ : 0;
      coefficients[s] = x.c_.inline_front_or_zero();
      valuations[s] = v;
      mask |= static_cast<std::uint32_t>(has) << s;
      lo = has && v < lo ? v : lo;
      hi = has && v > hi ? v : hi;
    }
    present = mask;
    lowest = lo;
    highest = hi;
    return bad == 0;
  }
  // Series s of `out` becomes the exact terms[2s]·ε^valuations[s] + terms[2s + 1]·ε^(valuations[s]
  // + 1) if bits s of `present` and of `two` are set, terms[2s]·ε^valuations[s] if only the first
  // is, and the exact zero otherwise. The terms reported present must be non-zero (the series are
  // stored as given, not trimmed); every entry of both arrays is read.
  // `isa` as for gather_exact_monomials; with AVX-512 or AVX2 the arrays are read as whole vectors.
  template <std::size_t N>
  G4MOTION_DETAIL_INLINE_DISPATCH static void assign_exact_monomial_pairs(
      std::span<Laurent, N> out, const int* valuations, const T* terms, std::uint32_t present,
      std::uint32_t two, [[maybe_unused]] InstructionSet isa = InstructionSet::generic)
    requires(std::is_trivially_copyable_v<T> && N <= 32)
  {
#if G4MOTION_HAVE_VECTOR_EXTENSIONS
    if constexpr (std::is_same_v<T, double> && N == 16) {
      if (isa == InstructionSet::avx512) {
        bool heap = false;
        for (const Laurent& x : out) heap |= x.c_.on_heap();
        if (!heap) [[likely]] {
          detail::kernels::assign_monomial_records_avx512(record_bytes(out.data()), valuations,
                                                          terms, present, two);
          return;
        }
      }
      if (isa == InstructionSet::avx2_fma) {
        bool heap = false;
        for (const Laurent& x : out) heap |= x.c_.on_heap();
        if (!heap) [[likely]] {
          detail::kernels::assign_monomial_records_avx2(record_bytes(out.data()), valuations, terms,
                                                        present, two);
          return;
        }
      }
    }
#endif
#pragma GCC unroll 32
    for (std::size_t s = 0; s < N; ++s) {
      Laurent& x = out[s];
      const std::uint32_t n = ((present >> s) & 1u) + ((two >> s) & 1u);
      if (x.c_.on_heap()) [[unlikely]] {
        x.c_.assign(terms + 2 * s, terms + 2 * s + n);
      } else {
        x.c_.assign_inline_pair(terms[2 * s], terms[2 * s + 1], n);
      }
      x.val_ = n != 0 ? valuations[s] : 0;
      x.prec_ = kExact;
    }
  }

  // ---- inspection ------------------------------------------------------------------------------
  // Lowest power with a non-zero known coefficient; kExact when there is none.
  int valuation() const { return c_.empty() ? kExact : val_; }
  // Highest power with a non-zero known coefficient; -kExact when there is none.
  int max_power() const { return c_.empty() ? -kExact : val_ + static_cast<int>(c_.size()) - 1; }
  // The series is known modulo O(ε^precision()); kExact for an exact finite Laurent polynomial.
  int precision() const { return prec_; }
  bool is_exact() const { return prec_ == kExact; }
  // No non-zero known term (an exact zero, or a series that is O(ε^precision()) ).
  bool is_zero() const { return c_.empty(); }
  bool is_exact_zero() const { return c_.empty() && prec_ == kExact; }
  // Number of stored (dense) coefficients, zero for a zero series.
  std::size_t size() const { return c_.size(); }
  // Exactly one term c·ε^p (c ≠ 0, exact): the operands of the all-monomial multivector products.
  bool is_exact_monomial() const { return prec_ == kExact && c_.size() == 1; }
  // The known coefficients of ε^valuation() .. ε^max_power(), dense (inner zeros included; none
  // for a zero series). Valid until *this changes.
  std::span<const T> dense_coefficients() const { return {c_.data(), c_.size()}; }
  // The coefficient of ε^valuation(); 0 for a zero series.
  T lowest_coefficient() const { return c_.empty() ? T(0) : c_.front(); }

  T coefficient(int power) const {
    if (c_.empty() || power < val_ || power > max_power()) return T(0);
    return c_[static_cast<std::size_t>(power - val_)];
  }
  T leading_coefficient() const {
    if (c_.empty()) throw std::domain_error("Laurent::leading_coefficient: the series is zero");
    return c_.front();
  }
  std::vector<std::pair<int, T>> terms() const {
    std::vector<std::pair<int, T>> out;
    for (std::size_t i = 0; i < c_.size(); ++i) {
      if (!laurent_detail::is_zero(c_[i])) out.emplace_back(val_ + static_cast<int>(i), c_[i]);
    }
    return out;
  }

  // The value at ε → 0. Throws if negative powers are present or the ε⁰ term is not known.
  T standard_part() const {
    if (!c_.empty() && val_ < 0) {
      throw std::domain_error(
          laurent_detail::cat({"Laurent::standard_part: negative powers of ε in ", to_string()}));
    }
    if (prec_ <= 0) {
      throw std::domain_error(laurent_detail::cat(
          {"Laurent::standard_part: the ε⁰ term of ", to_string(), " is not known"}));
    }
    return coefficient(0);
  }

  // Drop the terms of power >= precision; the result is known modulo O(ε^min(precision, own)).
  Laurent truncated(int precision) const {
    Laurent r = *this;
    r.truncate_to(std::min(precision, prec_));
    return r;
  }

  template <class U>
  Laurent<U> cast() const {
    Laurent<U> r;
    r.c_.reserve(c_.size());
    for (const T& c : c_) r.c_.push_back(static_cast<U>(c));
    r.val_ = val_;
    r.prec_ = prec_;
    r.trim();
    return r;
  }

  // ---- arithmetic ------------------------------------------------------------------------------
  Laurent operator-() const {
    Laurent r = *this;
    for (T& c : r.c_) c = -c;
    return r;
  }

  Laurent& operator+=(const Laurent& b) { return accumulate<false>(b); }
  Laurent& operator-=(const Laurent& b) { return accumulate<true>(b); }
  Laurent& operator*=(const Laurent& b) {
    Laurent r;
    r.add_product(*this, b, 0);
    return *this = std::move(r);
  }
  // Multiplication by a constant (exact scaling of every coefficient).
  Laurent& operator*=(const T& k) {
    if (laurent_detail::is_zero(k)) return *this = Laurent();  // 0·x = 0 exactly
    for (T& c : c_) c *= k;
    return *this;
  }
  // Division by a non-zero constant (exact for rationals).
  Laurent& operator/=(const T& k) {
    if (laurent_detail::is_zero(k)) throw std::domain_error("Laurent: division by a zero constant");
    for (T& c : c_) c /= k;
    trim();  // a floating quotient can underflow to 0
    return *this;
  }

  // The accumulate primitive: *this += a·b·ε^shift (resp. -=), with no temporaries.
  // Precision: min(own, pa + va' + shift, pb + va' + shift) with v' = min(valuation, precision).
  Laurent& add_product(const Laurent& a, const Laurent& b, int shift = 0) {
    return accumulate_product<false>(a, b, shift);
  }
  Laurent& sub_product(const Laurent& a, const Laurent& b, int shift = 0) {
    return accumulate_product<true>(a, b, shift);
  }
  // *this += v·ε^power (one term; exact if *this is).
  Laurent& add_monomial(const T& v, int power) {
    if (laurent_detail::is_zero(v)) return *this;
    if (prec_ != kExact && power >= prec_) return *this;
    if (c_.empty()) {
      c_.push_back(v);
      val_ = power;
      return *this;
    }
    const long long idx = static_cast<long long>(power) - val_;
    const long long n = static_cast<long long>(c_.size());
    if (idx >= 0 && idx < n) {
      T& slot = c_[static_cast<std::size_t>(idx)];
      slot += v;
      if (laurent_detail::is_zero(slot)) trim();
    } else if (idx == n) {
      c_.push_back(v);
    } else if (idx == -1) {
      c_.insert(c_.begin(), v);
      val_ = power;
    } else {
      ensure_range(std::min(power, val_), std::max(power, max_power()));
      c_[static_cast<std::size_t>(power - val_)] += v;
    }
    return *this;
  }

  friend Laurent operator+(Laurent a, const Laurent& b) { return a += b; }
  friend Laurent operator-(Laurent a, const Laurent& b) { return a -= b; }
  friend Laurent operator*(const Laurent& a, const Laurent& b) {
    Laurent r;
    r.add_product(a, b, 0);
    return r;
  }
  // With T (or anything convertible to T) on either side.
  template <class U>
    requires std::is_convertible_v<const U&, T>
  friend Laurent operator+(Laurent a, const U& k) {
    return a += Laurent(T(k));
  }
  template <class U>
    requires std::is_convertible_v<const U&, T>
  friend Laurent operator+(const U& k, Laurent a) {
    return a += Laurent(T(k));
  }
  template <class U>
    requires std::is_convertible_v<const U&, T>
  friend Laurent operator-(Laurent a, const U& k) {
    return a -= Laurent(T(k));
  }
  template <class U>
    requires std::is_convertible_v<const U&, T>
  friend Laurent operator-(const U& k, const Laurent& a) {
    Laurent r{T(k)};
    return r -= a;
  }
  template <class U>
    requires std::is_convertible_v<const U&, T>
  friend Laurent operator*(Laurent a, const U& k) {
    return a *= T(k);
  }
  template <class U>
    requires std::is_convertible_v<const U&, T>
  friend Laurent operator*(const U& k, Laurent a) {
    return a *= T(k);
  }
  template <class U>
    requires std::is_convertible_v<const U&, T>
  friend Laurent operator/(Laurent a, const U& k) {
    return a /= T(k);
  }

  // 1/x correct modulo O(ε^precision) (absolute power), carrying that precision, or less if *this
  // is inexact (an input known to relative order r gives an inverse known to relative order r).
  // The inverse of an exact monomial is returned as exact.
  Laurent inverse(int precision) const {
    if (c_.empty()) {
      throw std::domain_error(
          laurent_detail::cat({"Laurent::inverse: division by zero (", to_string(), ")"}));
    }
    // A Laurent polynomial has a polynomial inverse only if it is a monomial: then it is exact.
    if (is_exact() && c_.size() == 1) return monomial(T(1) / c_[0], -val_);
    const int v = val_;
    int rp = precision;
    if (!is_exact()) rp = std::min(rp, sat_add(prec_, sat_add(-v, -v)));
    Laurent r;
    r.prec_ = rp;
    const long long n = static_cast<long long>(rp) + v;  // powers -v .. rp-1
    if (n <= 0) return r;
    r.val_ = -v;
    r.c_.resize(static_cast<std::size_t>(n), T(0));
    const T inv0 = T(1) / c_[0];
    r.c_[0] = inv0;
    for (std::size_t k = 1; k < r.c_.size(); ++k) {
      T acc(0);
      const std::size_t jmax = std::min(k, c_.size() - 1);
      for (std::size_t j = 1; j <= jmax; ++j) acc += c_[j] * r.c_[k - j];
      r.c_[k] = -(acc * inv0);
    }
    r.trim();
    return r;
  }

  // √x correct modulo O(ε^precision), carrying that precision (less if *this is inexact).
  // Requires an even valuation and a positive leading coefficient (for rationals: a perfect
  // square). √0 = 0. If the computed terms square back exactly the result is returned as exact.
  Laurent sqrt(int precision) const {
    if (c_.empty()) {
      if (is_exact()) return Laurent();
      // O(ε^p) has square root O(ε^⌈p/2⌉).
      const int p = prec_;
      return big_o(std::min(precision, p >= 0 ? (p + 1) / 2 : p / 2));
    }
    if (val_ % 2 != 0) {
      throw std::domain_error(laurent_detail::cat(
          {"Laurent::sqrt: odd valuation ", std::to_string(val_), " in ", to_string()}));
    }
    if (!(c_[0] > T(0))) {
      throw std::domain_error(laurent_detail::cat(
          {"Laurent::sqrt: the leading coefficient of ", to_string(), " is not positive"}));
    }
    const int half = val_ / 2;
    int rp = precision;
    if (!is_exact()) rp = std::min(rp, sat_add(prec_, -half));
    Laurent r;
    r.prec_ = rp;
    const long long n = static_cast<long long>(rp) - half;
    if (n <= 0) return r;
    r.val_ = half;
    r.c_.resize(static_cast<std::size_t>(n), T(0));
    const T r0 = laurent_detail::coefficient_sqrt(c_[0]);
    const T two_r0 = T(2) * r0;
    r.c_[0] = r0;
    for (std::size_t k = 1; k < r.c_.size(); ++k) {
      T acc = k < c_.size() ? c_[k] : T(0);
      for (std::size_t j = 1; j < k; ++j) acc -= r.c_[j] * r.c_[k - j];
      r.c_[k] = acc / two_r0;
    }
    r.trim();
    if (is_exact()) {
      Laurent check = r;
      check.prec_ = kExact;
      if (check * check == *this) return check;
    }
    return r;
  }

  // ---- comparison ------------------------------------------------------------------------------
  // Identical known terms and identical precision.
  friend bool operator==(const Laurent& a, const Laurent& b) {
    if (a.prec_ != b.prec_ || a.c_.size() != b.c_.size()) return false;
    if (a.c_.empty()) return true;
    if (a.val_ != b.val_) return false;
    for (std::size_t i = 0; i < a.c_.size(); ++i) {
      if (!(a.c_[i] == b.c_[i])) return false;
    }
    return true;
  }
  // Equal modulo ε^power: every coefficient below `power` agrees. False if either series is not
  // known that far (its precision is below `power`).
  friend bool equal_up_to(const Laurent& a, const Laurent& b, int power) {
    if (a.prec_ < power || b.prec_ < power) return false;
    return (a - b).truncated(power).is_zero();
  }
  // Ordering by leading term, ε being a positive infinitesimal: a < b iff the leading coefficient
  // of b − a is positive. A difference with no known term compares as neither less nor greater.
  friend bool operator<(const Laurent& a, const Laurent& b) {
    const Laurent d = b - a;
    return !d.c_.empty() && d.c_.front() > T(0);
  }
  friend bool operator>(const Laurent& a, const Laurent& b) { return b < a; }
  friend bool operator<=(const Laurent& a, const Laurent& b) { return !(b < a); }
  friend bool operator>=(const Laurent& a, const Laurent& b) { return !(a < b); }

  // ---- printing --------------------------------------------------------------------------------
  // Paper style: "1 - 2ε + 3ε²", "2ε⁻¹ + 1", "-ε", "0", "1 + ε + O(ε²)".
  std::string to_string() const {
    std::string out;
    bool first = true;
    for (std::size_t i = 0; i < c_.size(); ++i) {
      const T& c = c_[i];
      if (laurent_detail::is_zero(c)) continue;
      const bool neg = laurent_detail::is_negative(c);
      if (first) {
        if (neg) out += "-";
      } else {
        out += neg ? " - " : " + ";
      }
      out += term_text(neg ? T(-c) : c, val_ + static_cast<int>(i));
      first = false;
    }
    if (!is_exact()) {
      if (!first) out += " + ";
      out += "O(";
      out += prec_ == 0 ? std::string("1") : laurent_detail::epsilon_power(prec_);
      out += ")";
      first = false;
    }
    if (first) return std::string(1, '0');
    return out;
  }
  // One term |c|·ε^p: "3", "ε", "2ε⁻¹", "(3/4)ε²".
  static std::string term_text(const T& abs_c, int p) {
    if (p == 0) return laurent_detail::format_coefficient(abs_c);
    if (abs_c == T(1)) return laurent_detail::epsilon_power(p);
    std::string s = laurent_detail::format_coefficient(abs_c);
    if (s.find_first_of("/eE") != std::string::npos) s = laurent_detail::cat({"(", s, ")"});
    return laurent_detail::cat({s, laurent_detail::epsilon_power(p)});
  }
  friend std::ostream& operator<<(std::ostream& os, const Laurent& x) {
    return os << x.to_string();
  }

 private:
  template <class>
  friend class Laurent;
#if G4MOTION_HAVE_VECTOR_EXTENSIONS
  // The narrow accessor of the vectorized bulk conversions (detail/kernels/series_records.hpp):
  // whether a Laurent<double> is the 32-byte record they read and write — coefficients (or the
  // heap pointer) in bytes 0–15, then the 32-bit size, capacity, valuation and precision.
  static constexpr bool has_series_record_layout() {
    using R = detail::kernels::SeriesRecord;
    if constexpr (std::is_same_v<T, double>) {
      return offsetof(Laurent, c_) == 0 && decltype(c_)::kInlineCapacity == R::kInlineTerms &&
             decltype(c_)::layout_is(R::kSizeOffset, R::kCapacityOffset) &&
             offsetof(Laurent, val_) == R::kValuationOffset &&
             offsetof(Laurent, prec_) == R::kPrecisionOffset && sizeof(Laurent) == R::kBytes &&
             sizeof(int) == 4 && kExact == detail::kernels::kExactPrecision;
    } else {
      return false;
    }
  }
  static const unsigned char* record_bytes(const Laurent* series) {
    static_assert(has_series_record_layout());
    return reinterpret_cast<const unsigned char*>(series);
  }
  static unsigned char* record_bytes(Laurent* series) {
    static_assert(has_series_record_layout());
    return reinterpret_cast<unsigned char*>(series);
  }
#endif
  // Saturating addition of powers/precisions: kExact absorbs everything.
  static int sat_add(int a, int b) {
    if (a == kExact || b == kExact) return kExact;
    const long long s = static_cast<long long>(a) + b;
    if (s >= kExact) return kExact - 1;
    if (s <= -kExact) return -kExact + 1;
    return static_cast<int>(s);
  }
  // Valuation to use in precision bookkeeping: a series O(ε^N) with no terms behaves as valuation N.
  int effective_valuation() const { return c_.empty() ? prec_ : std::min(val_, prec_); }

  // Drop leading and trailing zero coefficients.
  void trim() {
    std::size_t lead = 0;
    while (lead < c_.size() && laurent_detail::is_zero(c_[lead])) ++lead;
    if (lead == c_.size()) {
      c_.clear();
      return;
    }
    while (laurent_detail::is_zero(c_.back())) c_.pop_back();
    if (lead > 0) {
      c_.erase(c_.begin(), c_.begin() + static_cast<std::ptrdiff_t>(lead));
      val_ += static_cast<int>(lead);
    }
  }
  // Set the precision to p (<= current) and drop the terms at or beyond it.
  void truncate_to(int p) {
    prec_ = p;
    if (c_.empty() || p == kExact) return;
    const long long keep = static_cast<long long>(p) - val_;
    if (keep <= 0) {
      c_.clear();
    } else if (static_cast<std::size_t>(keep) < c_.size()) {
      c_.resize(static_cast<std::size_t>(keep));
      trim();
    }
  }
  // Make the dense storage cover powers lo..hi (inclusive), padding with zeros.
  void ensure_range(int lo, int hi) {
    if (c_.empty()) {
      val_ = lo;
      c_.assign(static_cast<std::size_t>(hi - lo + 1), T(0));
      return;
    }
    if (lo < val_) {
      c_.insert(c_.begin(), static_cast<std::size_t>(val_ - lo), T(0));
      val_ = lo;
    }
    const int top = val_ + static_cast<int>(c_.size()) - 1;
    if (hi > top) c_.resize(static_cast<std::size_t>(hi - val_ + 1), T(0));
  }

  template <bool Negate>
  Laurent& accumulate(const Laurent& b) {
    const int np = std::min(prec_, b.prec_);
    if (!b.c_.empty()) {
      const int lo = b.val_;
      const int hi = std::min(b.max_power(), np == kExact ? kExact : np - 1);
      if (hi >= lo) {
        ensure_range(lo, hi);
        const std::size_t off = static_cast<std::size_t>(lo - val_);
        const std::size_t cnt = static_cast<std::size_t>(hi - lo + 1);
        for (std::size_t i = 0; i < cnt; ++i) {
          if constexpr (Negate) {
            c_[off + i] -= b.c_[i];
          } else {
            c_[off + i] += b.c_[i];
          }
        }
      }
    }
    truncate_to(np);
    trim();
    return *this;
  }

  template <bool Negate>
  Laurent& accumulate_product(const Laurent& a, const Laurent& b, int shift) {
    // Fast path: exact single terms into an exact accumulator (the common case in G4 products).
    if (a.c_.size() == 1 && b.c_.size() == 1 && a.prec_ == kExact && b.prec_ == kExact &&
        prec_ == kExact) {
      const int p = a.val_ + b.val_ + shift;
      if (c_.empty()) {
        val_ = p;
        if constexpr (Negate) {
          c_.push_back(-(a.c_[0] * b.c_[0]));
        } else {
          c_.push_back(a.c_[0] * b.c_[0]);
        }
        return *this;
      }
      const int n = static_cast<int>(c_.size());
      if (p >= val_ && p < val_ + n) {
        T& slot = c_[static_cast<std::size_t>(p - val_)];
        if constexpr (Negate) {
          slot -= a.c_[0] * b.c_[0];
        } else {
          slot += a.c_[0] * b.c_[0];
        }
        if (laurent_detail::is_zero(slot)) trim();
        return *this;
      }
      if (p == val_ + n) {  // append one term
        if constexpr (Negate) {
          c_.push_back(-(a.c_[0] * b.c_[0]));
        } else {
          c_.push_back(a.c_[0] * b.c_[0]);
        }
        if (laurent_detail::is_zero(c_.back())) c_.pop_back();
        return *this;
      }
      if (p == val_ - 1) {  // prepend one term
        T v = a.c_[0] * b.c_[0];
        if constexpr (Negate) v = -v;
        if (!laurent_detail::is_zero(v)) {
          c_.insert(c_.begin(), std::move(v));
          val_ = p;
        }
        return *this;
      }
    }
    return accumulate_product_general<Negate>(a, b, shift);
  }

  template <bool Negate>
  Laurent& accumulate_product_general(const Laurent& a, const Laurent& b, int shift) {
    const int pp = sat_add(std::min(sat_add(a.prec_, b.effective_valuation()),
                                    sat_add(b.prec_, a.effective_valuation())),
                           shift);
    const int np = std::min(prec_, pp);
    if (!a.c_.empty() && !b.c_.empty()) {
      const int lo = a.val_ + b.val_ + shift;
      const int full_hi = a.max_power() + b.max_power() + shift;
      const int hi = np == kExact ? full_hi : std::min(full_hi, np - 1);
      if (hi >= lo) {
        ensure_range(lo, hi);
        const int base = lo - val_;
        for (std::size_t i = 0; i < a.c_.size(); ++i) {
          const int pi = base + static_cast<int>(i);
          for (std::size_t j = 0; j < b.c_.size(); ++j) {
            const int idx = pi + static_cast<int>(j);
            if (idx + val_ > hi) break;
            if constexpr (Negate) {
              c_[static_cast<std::size_t>(idx)] -= a.c_[i] * b.c_[j];
            } else {
              c_[static_cast<std::size_t>(idx)] += a.c_[i] * b.c_[j];
            }
          }
        }
      }
    }
    truncate_to(np);
    trim();
    return *this;
  }

  // Two inline terms for trivially copyable coefficients (Laurent<double> is 32 bytes; products
  // of poses have at most two terms per blade), four otherwise.
  detail::kernels::SmallVector<T, std::is_trivially_copyable_v<T> ? 2 : 4> c_;
  int val_ = 0;  // power of c_[0] (meaningful only when c_ is non-empty)
  int prec_ = kExact;
};

// The same terms declared exact (used to promote a quotient/root that multiplies back exactly).
template <class T>
Laurent<T> exact_copy(const Laurent<T>& x) {
  Laurent<T> r;
  for (const auto& [p, c] : x.terms()) r += Laurent<T>::monomial(c, p);
  return r;
}

// a / b correct modulo O(ε^precision) (absolute), carrying that precision or less if the inputs
// are less precise. Exact when b is an exact monomial (or whenever the quotient is found to be an
// exact finite Laurent polynomial that multiplies back exactly).
template <class T>
Laurent<T> divide(const Laurent<T>& a, const Laurent<T>& b, int precision) {
  if (b.is_zero()) {
    throw std::domain_error(
        laurent_detail::cat({"Laurent divide: division by zero (", b.to_string(), ")"}));
  }
  if (a.is_exact_zero()) return Laurent<T>();
  const int va = a.is_zero() ? a.precision() : std::min(a.valuation(), a.precision());
  const long long m = static_cast<long long>(precision) - va;
  const int inv_prec = static_cast<int>(
      std::clamp<long long>(m, -Laurent<T>::kExact + 1, Laurent<T>::kExact - 1));
  const Laurent<T> binv = b.inverse(inv_prec);
  Laurent<T> q = (a * binv).truncated(precision);
  if (a.is_exact() && b.is_exact() && !q.is_exact()) {
    const Laurent<T> check = exact_copy(q);
    if (check * b == a) return check;
  }
  return q;
}

}  // namespace g4motion
