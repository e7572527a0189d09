// A minimal forward-mode dual number a + b·η (η² = 0), nestable (Dual<Dual<double>> carries second
// derivatives), so that the slerp tableau can be differentiated exactly without linking Ceres.
// It provides exactly what pose.hpp's templates use: arithmetic, comparisons on the value part,
// sin, cos, exp, log, sqrt, atan2, abs, isfinite, std::numeric_limits and Eigen::NumTraits.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>

#include <Eigen/Core>

namespace g4motion {

template <class T>
struct Dual {
  T a;  ///< value
  T b;  ///< derivative (coefficient of η)

  Dual() : a(0), b(0) {}
  Dual(const T& value, const T& derivative) : a(value), b(derivative) {}
  /// A constant (zero derivative) from anything the value type is built from (double, T, ...).
  template <class U>
    requires(std::is_constructible_v<T, const U&> && !std::is_same_v<std::remove_cvref_t<U>, Dual>)
  Dual(const U& x) : a(x), b(0) {}  // NOLINT(google-explicit-constructor): scalar literals

  friend Dual operator+(const Dual& x, const Dual& y) { return {x.a + y.a, x.b + y.b}; }
  friend Dual operator-(const Dual& x, const Dual& y) { return {x.a - y.a, x.b - y.b}; }
  friend Dual operator-(const Dual& x) { return {-x.a, -x.b}; }
  friend Dual operator*(const Dual& x, const Dual& y) { return {x.a * y.a, x.a * y.b + x.b * y.a}; }
  friend Dual operator/(const Dual& x, const Dual& y) {
    const T inv = T(1) / y.a;
    const T q = x.a * inv;
    return {q, (x.b - q * y.b) * inv};
  }
  Dual& operator+=(const Dual& y) { return *this = *this + y; }
  Dual& operator-=(const Dual& y) { return *this = *this - y; }
  Dual& operator*=(const Dual& y) { return *this = *this * y; }
  Dual& operator/=(const Dual& y) { return *this = *this / y; }

  friend bool operator<(const Dual& x, const Dual& y) { return x.a < y.a; }
  friend bool operator>(const Dual& x, const Dual& y) { return x.a > y.a; }
  friend bool operator<=(const Dual& x, const Dual& y) { return x.a <= y.a; }
  friend bool operator>=(const Dual& x, const Dual& y) { return x.a >= y.a; }
  friend bool operator==(const Dual& x, const Dual& y) { return x.a == y.a; }
  friend bool operator!=(const Dual& x, const Dual& y) { return x.a != y.a; }

  friend Dual sin(const Dual& x) {
    using std::cos;
    using std::sin;
    return {sin(x.a), cos(x.a) * x.b};
  }
  friend Dual cos(const Dual& x) {
    using std::cos;
    using std::sin;
    return {cos(x.a), -sin(x.a) * x.b};
  }
  friend Dual exp(const Dual& x) {
    using std::exp;
    const T e = exp(x.a);
    return {e, e * x.b};
  }
  friend Dual log(const Dual& x) {
    using std::log;
    return {log(x.a), x.b / x.a};
  }
  friend Dual sqrt(const Dual& x) {
    using std::sqrt;
    const T s = sqrt(x.a);
    return {s, x.b / (T(2) * s)};
  }
  friend Dual atan2(const Dual& y, const Dual& x) {
    using std::atan2;
    return {atan2(y.a, x.a), (x.a * y.b - y.a * x.b) / (x.a * x.a + y.a * y.a)};
  }
  friend Dual abs(const Dual& x) { return x.a < T(0) ? -x : x; }
  friend bool isfinite(const Dual& x) {
    using std::isfinite;
    return isfinite(x.a) && isfinite(x.b);
  }
};

/// The value part of a (possibly nested) dual number.
template <class T>
T value_of(const T& x) {
  return x;
}
template <class T>
auto value_of(const Dual<T>& x) {
  return value_of(x.a);
}

}  // namespace g4motion

template <class T>
struct std::numeric_limits<g4motion::Dual<T>> : public std::numeric_limits<T> {
  static g4motion::Dual<T> epsilon() { return g4motion::Dual<T>(std::numeric_limits<T>::epsilon()); }
  static g4motion::Dual<T> min() { return g4motion::Dual<T>(std::numeric_limits<T>::min()); }
  static g4motion::Dual<T> max() { return g4motion::Dual<T>(std::numeric_limits<T>::max()); }
  static g4motion::Dual<T> lowest() { return g4motion::Dual<T>(std::numeric_limits<T>::lowest()); }
  static g4motion::Dual<T> infinity() { return g4motion::Dual<T>(std::numeric_limits<T>::infinity()); }
  static g4motion::Dual<T> quiet_NaN() { return g4motion::Dual<T>(std::numeric_limits<T>::quiet_NaN()); }
};

namespace Eigen {
template <class T>
struct NumTraits<g4motion::Dual<T>> : NumTraits<T> {
  using Real = g4motion::Dual<T>;
  using NonInteger = g4motion::Dual<T>;
  using Nested = g4motion::Dual<T>;
  using Literal = g4motion::Dual<T>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2 * NumTraits<T>::ReadCost,
    AddCost = 2 * NumTraits<T>::AddCost,
    MulCost = 3 * NumTraits<T>::MulCost
  };
  static Real epsilon() { return Real(NumTraits<T>::epsilon()); }
  static Real dummy_precision() { return Real(NumTraits<T>::dummy_precision()); }
  static Real highest() { return Real(NumTraits<T>::highest()); }
  static Real lowest() { return Real(NumTraits<T>::lowest()); }
  static int digits10() { return NumTraits<T>::digits10(); }
};
}  // namespace Eigen
