// Laurent series in ε over a coefficient field T: the scalars of G4.
//
// Mullineux, Cripps & Cross (CAGD 2018), Section 2, eq. (2): the coefficients of an element of G4
// are Laurent power series  Σ_{i=m}^{∞} α_i ε^i  with m finite (possibly negative) and ε a
// (vanishingly) small positive real number. This type represents such a series by its finitely many
// known terms plus a precision N: the series is known modulo O(ε^N). An exact finite Laurent
// polynomial has N = kExact. Arithmetic on exact operands is exact (no term is ever dropped);
// inverse, division and square root are computed to a requested absolute precision N.
//
// Storage is dense from the valuation in an inline small buffer (no heap allocation for series of up
// to 2 terms over double — a Laurent<double> is 32 bytes — or 4 terms over other coefficient types),
// and leading/trailing zero terms are always trimmed, so valuation() is the true valuation of the
// known part. The storage is private: other types read series through dense_coefficients() and
// build them with monomial() and assign_exact(); the vector kernels of the multivector product go
// through the bulk members gather_exact_monomials() and assign_exact_monomial_pairs().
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

#include <boost/container/small_vector.hpp>
#include <boost/multiprecision/number.hpp>

#include "g4motion/algebra/instruction_set.hpp"

#if G4MOTION_HAVE_VECTOR_EXTENSIONS
#include <immintrin.h>
#endif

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

// Inline small-buffer storage for trivially copyable coefficients (double, float): N elements in
// place, heap only beyond that. Implements the subset of the vector interface Laurent uses; other
// coefficient types use boost::container::small_vector. Compact: the inline elements share their
// storage with the heap pointer (the heap is in use exactly when capacity > N), and size and
// capacity are 32-bit, so that a Laurent<double> with N = 2 is 32 bytes.
template <class T, std::size_t N>
class TrivialSmallVector {
  static_assert(std::is_trivially_copyable_v<T>);
  static_assert(N >= 1 && N < (std::size_t{1} << 31));

 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;
  static constexpr std::size_t kInlineCapacity = N;

  TrivialSmallVector() noexcept {}
  TrivialSmallVector(const TrivialSmallVector& o) { copy_from(o); }
  TrivialSmallVector(TrivialSmallVector&& o) noexcept { move_from(o); }
  TrivialSmallVector& operator=(const TrivialSmallVector& o) {
    if (this != &o) {
      size_ = 0;
      reserve(o.size_);
      std::memcpy(data(), o.data(), o.size_ * sizeof(T));
      size_ = o.size_;
    }
    return *this;
  }
  TrivialSmallVector& operator=(TrivialSmallVector&& o) noexcept {
    if (this != &o) {
      release();
      move_from(o);
    }
    return *this;
  }
  ~TrivialSmallVector() {
    if (on_heap()) ::operator delete(store_.heap);
  }

  bool on_heap() const { return cap_ > N; }
  // Whether size and capacity sit at these byte offsets (Laurent's vectorized bulk conversions).
  static constexpr bool layout_is(std::size_t size_offset, std::size_t capacity_offset) {
    return offsetof(TrivialSmallVector, store_) == 0 && offsetof(TrivialSmallVector, size_) == size_offset &&
           offsetof(TrivialSmallVector, cap_) == capacity_offset;
  }
  T* data() { return on_heap() ? store_.heap : store_.inline_elements; }
  const T* data() const { return on_heap() ? store_.heap : store_.inline_elements; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return cap_; }
  bool empty() const { return size_ == 0; }
  T& operator[](std::size_t i) { return data()[i]; }
  const T& operator[](std::size_t i) const { return data()[i]; }
  T& front() { return data()[0]; }
  const T& front() const { return data()[0]; }
  T& back() { return data()[size_ - 1]; }
  const T& back() const { return data()[size_ - 1]; }
  T* begin() { return data(); }
  T* end() { return data() + size_; }
  const T* begin() const { return data(); }
  const T* end() const { return data() + size_; }

  void reserve(std::size_t n) {
    if (n <= cap_) return;
    if (n > kMaxSize) throw std::length_error("Laurent: too many coefficients");
    const std::size_t cap = std::min<std::size_t>(std::max<std::size_t>(n, 2 * std::size_t{cap_}), kMaxSize);
    T* p = static_cast<T*>(::operator new(cap * sizeof(T)));
    std::memcpy(p, data(), size_ * sizeof(T));
    if (on_heap()) ::operator delete(store_.heap);
    store_.heap = p;
    cap_ = static_cast<std::uint32_t>(cap);
  }
  void clear() { size_ = 0; }
  void push_back(const T& v) {
    if (size_ == cap_) {
      const T copy = v;
      reserve(std::size_t{size_} + 1);
      data()[size_++] = copy;
      return;
    }
    data()[size_++] = v;
  }
  void pop_back() { --size_; }
  // For Laurent's bulk conversions: the first inline element if the vector holds elements, else 0
  // (for a vector on the heap the value is meaningless; callers check on_heap()). No branch.
  T inline_front_or_zero() const noexcept {
    T x;
    std::memcpy(&x, &store_, sizeof x);  // the union's bytes: no inactive member is read
    return size_ != 0 ? x : T(0);
  }
  // Become the n <= 2 <= N inline elements first, second (second is stored even if n < 2).
  // Requires !on_heap().
  void assign_inline_pair(const T& first, const T& second, std::uint32_t n) noexcept
    requires(N >= 2)
  {
    store_.inline_elements[0] = first;
    store_.inline_elements[1] = second;
    size_ = n;
  }
  void resize(std::size_t n, const T& v = T()) {
    reserve(n);
    for (std::size_t i = size_; i < n; ++i) data()[i] = v;
    size_ = static_cast<std::uint32_t>(n);
  }
  void assign(std::size_t n, const T& v) {
    size_ = 0;
    resize(n, v);
  }
  void assign(const T* first, const T* last) {
    const std::size_t n = static_cast<std::size_t>(last - first);
    if (n <= N && !on_heap()) [[likely]] {  // inline: a fixed trip count, no call to memcpy
      for (std::size_t i = 0; i < N; ++i) {
        if (i < n) store_.inline_elements[i] = first[i];
      }
      size_ = static_cast<std::uint32_t>(n);
      return;
    }
    size_ = 0;
    reserve(n);
    std::memcpy(data(), first, n * sizeof(T));
    size_ = static_cast<std::uint32_t>(n);
  }
  // Insert n copies of v (or one v) at the front.
  void insert(T* pos, std::size_t n, const T& v) {
    const std::size_t at = static_cast<std::size_t>(pos - data());
    const T copy = v;
    reserve(std::size_t{size_} + n);
    T* d = data();
    std::memmove(d + at + n, d + at, (size_ - at) * sizeof(T));
    for (std::size_t i = 0; i < n; ++i) d[at + i] = copy;
    size_ += static_cast<std::uint32_t>(n);
  }
  void insert(T* pos, const T& v) { insert(pos, 1, v); }
  void erase(T* first, T* last) {
    T* d = data();
    std::memmove(first, last, static_cast<std::size_t>(d + size_ - last) * sizeof(T));
    size_ -= static_cast<std::uint32_t>(last - first);
  }

 private:
  static constexpr std::size_t kMaxSize = std::numeric_limits<std::uint32_t>::max() / 2;
  void release() {
    if (on_heap()) ::operator delete(store_.heap);
    store_.heap = nullptr;
    cap_ = N;
    size_ = 0;
  }
  void copy_from(const TrivialSmallVector& o) {
    reserve(o.size_);
    std::memcpy(data(), o.data(), o.size_ * sizeof(T));
    size_ = o.size_;
  }
  void move_from(TrivialSmallVector& o) {
    if (o.on_heap()) {
      store_.heap = o.store_.heap;
      cap_ = o.cap_;
      size_ = o.size_;
      o.store_.heap = nullptr;
      o.cap_ = N;
      o.size_ = 0;
    } else {
      std::memcpy(store_.inline_elements, o.store_.inline_elements, o.size_ * sizeof(T));
      size_ = o.size_;
    }
  }

  union Store {
    T inline_elements[N];
    T* heap;
  } store_{};  // zero-initialized, so that no byte of a fresh vector is indeterminate
  std::uint32_t size_ = 0;
  std::uint32_t cap_ = N;
};

template <class T, std::size_t N>
using SmallVector = std::conditional_t<std::is_trivially_copyable_v<T>, TrivialSmallVector<T, N>,
                                       boost::container::small_vector<T, N>>;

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

  // ---- bulk conversion, the interface of the vector kernels ----------------------------------------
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
  static bool gather_exact_monomials(std::span<const Laurent, N> series, int* valuations, T* coefficients,
                                     std::uint32_t& present, int& lowest, int& highest,
                                     [[maybe_unused]] InstructionSet isa = InstructionSet::generic)
    requires(std::is_trivially_copyable_v<T> && N <= 32)
  {
#if G4MOTION_HAVE_VECTOR_EXTENSIONS
    if constexpr (std::is_same_v<T, double> && N == 16) {
      if (isa == InstructionSet::avx512) {
        return gather_exact_monomials_avx512(series.data(), valuations, coefficients, present, lowest, highest);
      }
      if (isa == InstructionSet::avx2_fma) {
        return gather_exact_monomials_avx2(series.data(), valuations, coefficients, present, lowest, highest);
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
  G4MOTION_DETAIL_INLINE_DISPATCH static void assign_exact_monomial_pairs(std::span<Laurent, N> out, const int* valuations, const T* terms,
                                          std::uint32_t present, std::uint32_t two,
                                          [[maybe_unused]] InstructionSet isa = InstructionSet::generic)
    requires(std::is_trivially_copyable_v<T> && N <= 32)
  {
#if G4MOTION_HAVE_VECTOR_EXTENSIONS
    if constexpr (std::is_same_v<T, double> && N == 16) {
      if (isa == InstructionSet::avx512) {
        bool heap = false;
        for (const Laurent& x : out) heap |= x.c_.on_heap();
        if (!heap) [[likely]] {
          assign_exact_monomial_pairs_avx512(out.data(), valuations, terms, present, two);
          return;
        }
      }
      if (isa == InstructionSet::avx2_fma) {
        bool heap = false;
        for (const Laurent& x : out) heap |= x.c_.on_heap();
        if (!heap) [[likely]] {
          assign_exact_monomial_pairs_avx2(out.data(), valuations, terms, present, two);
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
  // The byte layout of a Laurent<double> that the AVX-512 bulk conversions rely on: coefficients (or
  // the heap pointer) in bytes 0–15, then the 32-bit size, capacity, valuation and precision.
  static constexpr bool has_vector_layout() {
    if constexpr (std::is_same_v<T, double>) {
      return offsetof(Laurent, c_) == 0 && decltype(c_)::kInlineCapacity == 2 && decltype(c_)::layout_is(16, 20) &&
             offsetof(Laurent, val_) == 24 && offsetof(Laurent, prec_) == 28 && sizeof(Laurent) == 32 &&
             sizeof(int) == 4;
    } else {
      return false;
    }
  }
  static constexpr long long kExactPrecisionQword = static_cast<long long>(kExact) << 32;
  static constexpr long long kInlineCapacityQword = 2LL << 32;

  // The least and the greatest of the 16 int32 lanes of `valuation` selected by `has` (kExact and
  // -kExact if none is), in one butterfly: the candidates for the least in lanes 0–7 and the
  // complements of the candidates for the greatest in lanes 8–15 (~v = −1 − v reverses the order
  // of all ints, without overflow), then minima only. In the vector extensions that GCC 12 and
  // clang 14 share (GCC 12's _mm512_reduce_* and _mm512_min_epi32 read an undefined vector and
  // trip -Wmaybe-uninitialized).
  __attribute__((target("avx512f"), always_inline)) static void least_and_greatest_avx512(__m512i valuation,
                                                                                           __mmask16 has, int& least,
                                                                                           int& greatest) {
    typedef int v16si __attribute__((vector_size(64)));
    const v16si low = reinterpret_cast<v16si>(_mm512_mask_mov_epi32(_mm512_set1_epi32(kExact), has, valuation));
    const v16si high = reinterpret_cast<v16si>(
        _mm512_mask_xor_epi32(_mm512_set1_epi32(~-kExact), has, valuation, _mm512_set1_epi32(-1)));
    // lane i < 8: min(low[i], low[i + 8]); lane i >= 8: min(high[i], high[i − 8])
    const v16si x = reinterpret_cast<v16si>(
        _mm512_mask_blend_epi32(0xff00, reinterpret_cast<__m512i>(low), reinterpret_cast<__m512i>(high)));
    const v16si y = __builtin_shufflevector(low, high, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23);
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
  __attribute__((target("avx512f"), always_inline)) static __m512i low_halves(__m512i x, __m512i y) {
    typedef long long v8di __attribute__((vector_size(64)));
    return reinterpret_cast<__m512i>(
        __builtin_shufflevector(reinterpret_cast<v8di>(x), reinterpret_cast<v8di>(y), 0, 1, 2, 3, 8, 9, 10, 11));
  }
  __attribute__((target("avx512f"), always_inline)) static __m512i high_halves(__m512i x, __m512i y) {
    typedef long long v8di __attribute__((vector_size(64)));
    return reinterpret_cast<__m512i>(
        __builtin_shufflevector(reinterpret_cast<v8di>(x), reinterpret_cast<v8di>(y), 4, 5, 6, 7, 12, 13, 14, 15));
  }

  // gather_exact_monomials for 16 series of doubles: the 16 records in eight vectors (two records
  // each), their fields sorted out by permutations — per four records one of the first
  // coefficients and one of the 16 dwords of size, capacity, valuation and precision, then the
  // sizes and valuations of all 16 series (the capacities and precisions are checked where they
  // are, in the four-record vectors).
  __attribute__((target("avx512f"))) static bool gather_exact_monomials_avx512(
      const Laurent* series, int* valuations, double* coefficients, std::uint32_t& present, int& lowest,
      int& highest) {
    static_assert(has_vector_layout());
    const unsigned char* bytes = reinterpret_cast<const unsigned char*>(series);
    // Within the records of series 4q .. 4q + 3 (vectors z0, z1), series 4q + k starts at dword 8k:
    // first coefficient at qword 4k, then the dwords size (8k + 4), capacity, valuation, precision.
    const __m512i firsts = _mm512_setr_epi64(0, 4, 8, 12, 0, 4, 8, 12);
    const __m512i fields = _mm512_setr_epi32(4, 12, 20, 28, 5, 13, 21, 29, 6, 14, 22, 30, 7, 15, 23, 31);
    // expected in `fields` order: (any size), capacity 2, (any valuation), precision kExact
    const __m512i inline_exact = _mm512_setr_epi32(0, 0, 0, 0, 2, 2, 2, 2, 0, 0, 0, 0, kExact, kExact, kExact, kExact);
    __m512i first[4], meta[4];  // series 4q .. 4q + 3
    __mmask16 bad = 0;
    // (each pair loaded where it is used: an array of the eight vectors made GCC 12 also store
    // them all to the stack, for nothing)
    for (int q = 0; q < 4; ++q) {
      const __m512i z0 = _mm512_loadu_si512(bytes + 128 * q), z1 = _mm512_loadu_si512(bytes + 128 * q + 64);
      first[q] = _mm512_permutex2var_epi64(z0, firsts, z1);
      meta[q] = _mm512_permutex2var_epi32(z0, fields, z1);
      bad |= _mm512_mask_cmpneq_epi32_mask(0xf0f0, meta[q], inline_exact);
    }
    const __m512i first_lo = low_halves(first[0], first[1]);
    const __m512i first_hi = low_halves(first[2], first[3]);
    // sizes, then valuations, of series 8h .. 8h + 7
    const __m512i sizes_valuations = _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 8, 9, 10, 11, 24, 25, 26, 27);
    const __m512i sv_lo = _mm512_permutex2var_epi32(meta[0], sizes_valuations, meta[1]);
    const __m512i sv_hi = _mm512_permutex2var_epi32(meta[2], sizes_valuations, meta[3]);
    const __m512i size = low_halves(sv_lo, sv_hi);
    const __m512i valuation = high_halves(sv_lo, sv_hi);
    bad |= _mm512_cmpgt_epu32_mask(size, _mm512_set1_epi32(1));
    const __mmask16 has = _mm512_test_epi32_mask(size, size);
    _mm512_storeu_pd(coefficients, _mm512_maskz_mov_pd(static_cast<__mmask8>(has), _mm512_castsi512_pd(first_lo)));
    _mm512_storeu_pd(coefficients + 8,
                     _mm512_maskz_mov_pd(static_cast<__mmask8>(has >> 8), _mm512_castsi512_pd(first_hi)));
    _mm512_storeu_si512(valuations, _mm512_maskz_mov_epi32(has, valuation));
    present = has;
    least_and_greatest_avx512(valuation, has, lowest, highest);
    return bad == 0;
  }

  // assign_exact_monomial_pairs for 16 series of doubles, none on the heap: the 16 records built in
  // eight vectors.
  __attribute__((target("avx512f"))) static void assign_exact_monomial_pairs_avx512(
      Laurent* out, const int* valuations, const double* terms, std::uint32_t present, std::uint32_t two) {
    static_assert(has_vector_layout());
    const __mmask16 p = static_cast<__mmask16>(present), t = static_cast<__mmask16>(two);
    const __m512i one = _mm512_set1_epi32(1);
    const __m512i size = _mm512_add_epi32(_mm512_maskz_mov_epi32(p, one), _mm512_maskz_mov_epi32(t, one));
    // (a plain load, masked after: a masked load would not be forwarded the store that has just
    // written the array)
    const __m512i valuation = _mm512_and_si512(_mm512_loadu_si512(valuations), _mm512_maskz_set1_epi32(p, -1));
    // The metadata of series 4r .. 4r + 3, size | capacity << 32 and valuation | precision << 32 for
    // each: the sizes and valuations by one permutation (the other dwords zeroed), the constant
    // capacity and precision or-ed in.
    const __m512i fields = _mm512_setr_epi32(0, 0, 16, 0, 1, 0, 17, 0, 2, 0, 18, 0, 3, 0, 19, 0);
    const __m512i inline_exact = _mm512_setr_epi32(0, 2, 0, kExact, 0, 2, 0, kExact, 0, 2, 0, kExact, 0, 2, 0, kExact);
    const __m512i first_pair = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
    const __m512i second_pair = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
    unsigned char* bytes = reinterpret_cast<unsigned char*>(out);
#pragma GCC unroll 4
    for (int r = 0; r < 4; ++r) {  // series 4r .. 4r + 3
      const __m512i meta = _mm512_or_si512(
          _mm512_maskz_permutex2var_epi32(0x5555, size, _mm512_add_epi32(fields, _mm512_set1_epi32(4 * r)), valuation),
          inline_exact);
      const __m512i c = _mm512_loadu_si512(terms + 8 * r);
      _mm512_storeu_si512(bytes + 128 * r, _mm512_permutex2var_epi64(c, first_pair, meta));
      _mm512_storeu_si512(bytes + 128 * r + 64, _mm512_permutex2var_epi64(c, second_pair, meta));
    }
  }

  // The low dwords of the four qwords of a, then of b (valuations or masks of eight series).
  __attribute__((target("avx2"), always_inline)) static __m256i low_dwords_avx2(__m256i a, __m256i b) {
    return _mm256_permute4x64_epi64(
        _mm256_castps_si256(_mm256_shuffle_ps(_mm256_castsi256_ps(a), _mm256_castsi256_ps(b), 0x88)), 0xd8);
  }
  // gather_exact_monomials for 16 series of doubles with AVX2: one 32-byte vector per record, four
  // records transposed at a time into their first coefficients, size | capacity and valuation |
  // precision; the arrays written as whole 32-byte vectors (coefficients in fours, valuations in
  // eights), the width at which the AVX2 kernel loads them.
  __attribute__((target("avx2"))) static bool gather_exact_monomials_avx2(const Laurent* series, int* valuations,
                                                                          double* coefficients,
                                                                          std::uint32_t& present, int& lowest,
                                                                          int& highest) {
    static_assert(has_vector_layout());
    const unsigned char* bytes = reinterpret_cast<const unsigned char*>(series);
    const __m256i not_one = _mm256_set1_epi64x(~1LL), sc_ok = _mm256_set1_epi64x(kInlineCapacityQword);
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
      const __m256i lo01 = _mm256_unpacklo_epi64(r[0], r[1]), hi01 = _mm256_unpackhi_epi64(r[0], r[1]);
      const __m256i lo23 = _mm256_unpacklo_epi64(r[2], r[3]), hi23 = _mm256_unpackhi_epi64(r[2], r[3]);
      const __m256i first = _mm256_permute2x128_si256(lo01, lo23, 0x20);
      const __m256i sc = _mm256_permute2x128_si256(lo01, lo23, 0x31);
      const __m256i vp = _mm256_permute2x128_si256(hi01, hi23, 0x31);
      // exact (precision kExact), inline (capacity 2), at most one term
      ok = _mm256_and_si256(ok, _mm256_and_si256(_mm256_cmpeq_epi64(_mm256_and_si256(sc, not_one), sc_ok),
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
    const __m256i exact = _mm256_set1_epi32(kExact), minus_exact = _mm256_set1_epi32(-kExact);
    __m256i lo = _mm256_min_epi32(_mm256_blendv_epi8(exact, v0, h0), _mm256_blendv_epi8(exact, v1, h1));
    __m256i hi = _mm256_max_epi32(_mm256_blendv_epi8(minus_exact, v0, h0), _mm256_blendv_epi8(minus_exact, v1, h1));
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

  // assign_exact_monomial_pairs for 16 series of doubles, none on the heap, with AVX2: four
  // records built at a time from two 32-byte vectors of terms and written as 32-byte vectors.
  __attribute__((target("avx2"))) static void assign_exact_monomial_pairs_avx2(Laurent* out, const int* valuations,
                                                                               const double* terms,
                                                                               std::uint32_t present,
                                                                               std::uint32_t two) {
    static_assert(has_vector_layout());
    unsigned char* bytes = reinterpret_cast<unsigned char*>(out);
    const __m256i p_all = _mm256_set1_epi64x(present), t_all = _mm256_set1_epi64x(two);
    const __m256i one = _mm256_set1_epi64x(1), capacity = _mm256_set1_epi64x(kInlineCapacityQword);
    const __m256i precision = _mm256_set1_epi64x(kExactPrecisionQword), low_word = _mm256_set1_epi64x(0xffffffffLL);
    for (int g = 0; g < 4; ++g) {  // series 4g .. 4g + 3
      const __m256i shift = _mm256_setr_epi64x(4 * g, 4 * g + 1, 4 * g + 2, 4 * g + 3);
      const __m256i p = _mm256_and_si256(_mm256_srlv_epi64(p_all, shift), one);
      const __m256i t = _mm256_and_si256(_mm256_srlv_epi64(t_all, shift), one);
      const __m256i sc = _mm256_add_epi64(_mm256_add_epi64(p, t), capacity);
      const __m256i v = _mm256_cvtepi32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(valuations + 4 * g)));
      const __m256i vp = _mm256_or_si256(_mm256_and_si256(v, _mm256_and_si256(_mm256_sub_epi64(_mm256_setzero_si256(), p), low_word)),
                                         precision);
      const __m256i l = _mm256_unpacklo_epi64(sc, vp), h = _mm256_unpackhi_epi64(sc, vp);  // series 0, 2 / 1, 3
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
  laurent_detail::SmallVector<T, std::is_trivially_copyable_v<T> ? 2 : 4> c_;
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
