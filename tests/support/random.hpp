// Shared by every test suite: reproducible random vectors, axes, poses and even elements over any
// scalar type the library is templated on (double, ceres::Jet, Boost.Multiprecision, Dual), and
// pose distances. Values are drawn in double from a std::mt19937_64 and converted, so a seed gives
// the same inputs for every scalar type.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "g4motion/algebra/pose.hpp"

namespace g4motion::test {

using Rng = std::mt19937_64;

/// A vector with components uniform in [−scale, scale].
template <class T = double>
Vector3<T> random_vector(Rng& rng, double scale = 5.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  const double x = u(rng), y = u(rng), z = u(rng);
  return Vector3<T>(T(x), T(y), T(z));
}

/// A vector with independent normal components of standard deviation `sigma`.
template <class T = double>
Vector3<T> random_normal_vector(Rng& rng, double sigma = 1.0) {
  std::normal_distribution<double> g(0.0, sigma);
  const double x = g(rng), y = g(rng), z = g(rng);
  return Vector3<T>(T(x), T(y), T(z));
}

/// A unit axis, uniformly distributed on the sphere.
template <class T = double>
Vector3<T> random_axis(Rng& rng) {
  for (;;) {
    const Vector3<double> a = random_normal_vector<double>(rng);
    const double n = a.norm();
    if (n > 0.1) return (a / n).template cast<T>();
  }
}

/// A unit pose: position uniform in [−position_scale, position_scale]³, a uniform axis and an
/// angle uniform in [min_angle, max_angle).
template <class T = double>
Pose<T> random_pose(Rng& rng, double position_scale = 3.0, double min_angle = -3.0,
                    double max_angle = 3.0) {
  const Vector3<T> r = random_vector<T>(rng, position_scale);
  const Vector3<T> a = random_axis<T>(rng);
  std::uniform_real_distribution<double> ang(min_angle, max_angle);
  return Pose<T>::from_position_axis_angle(r, a, T(ang(rng)));
}

/// A general even element (8 coefficients uniform in [−scale, scale]): neither unit nor meeting the
/// Study condition, for products and algebraic identities.
template <class T = double>
Pose<T> random_even_element(Rng& rng, double scale = 2.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Pose<T> s;
  for (int i = 0; i < 8; ++i) s[i] = T(u(rng));
  return s;
}

/// `count` poses that wander smoothly (each a modest step from the previous), as a designer would
/// place control poses; with `scale_weights` each is multiplied by a random factor in [0.6, 1.6)
/// (non-unit poses, the same transforms).
inline std::vector<Pose<double>> random_poses(Rng& rng, int count, bool scale_weights = false) {
  std::vector<Pose<double>> out;
  std::uniform_real_distribution<double> f(0.6, 1.6);
  Pose<double> p = random_pose(rng, 3.0, 0.0, 2.5);
  for (int i = 0; i < count; ++i) {
    out.push_back(scale_weights ? p * f(rng) : p);
    p = p * random_pose(rng, 1.0, 0.0, 1.0);
  }
  return out;
}

/// A scalar as a double: its value part for a ceres::Jet (the member `a`), static_cast otherwise.
template <class T>
double to_double(const T& x) {
  if constexpr (requires { x.a; }) {
    return to_double(x.a);
  } else {
    return static_cast<double>(x);
  }
}

/// max_k |a_k − b_k| over the 8 coefficients, as a double (for a Jet: of the value parts).
template <class T>
double max_abs_diff(const Pose<T>& a, const Pose<T>& b) {
  using std::abs;
  double m = 0;
  for (int i = 0; i < 8; ++i) m = std::max(m, to_double(T(abs(a[i] - b[i]))));
  return m;
}
inline double max_abs(const Pose<double>& a) { return max_abs_diff(a, Pose<double>::zero()); }

}  // namespace g4motion::test
