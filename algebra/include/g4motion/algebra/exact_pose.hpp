// Conversions between the fast 8-coefficient Pose<T> (pose.hpp) and the exact Laurent-series
// multivector of G4 (multivector.hpp).
//
// The paper prints a pose as the ε⁰ coefficients of 1, e12, e13, e23 and the ε¹ coefficients of
// e01, e02, e03, ω (Mullineux, Cripps & Cross 2018, Sections 2 and 6;
// papers/mullineux2018/conventions.md). So
//   to_multivector(s, t1, t2, t3, b12, b13, b23, p)
//     = s + ε(t1 e01 + t2 e02 + t3 e03) + b12 e12 + b13 e13 + b23 e23 + ε p ω      (exact),
// and to_pose is the ε → 0 reduction that reads those eight coefficients back, discarding the
// higher powers that exact products carry (e.g. T̄T = 1 + ε|u|²), which do not change the
// transform.
#pragma once

#include <array>
#include <stdexcept>
#include <string>

#include "g4motion/algebra/laurent.hpp"
#include "g4motion/algebra/multivector.hpp"
#include "g4motion/algebra/pose.hpp"

namespace g4motion {

namespace exact_pose_detail {
// Blade masks in the Pose coefficient order 1, εe01, εe02, εe03, e12, e13, e23, εω, and the power
// of ε at which each is read.
inline constexpr std::array<int, 8> kMask = {0, 3, 5, 9, 6, 10, 12, 15};
inline constexpr std::array<int, 8> kPower = {0, 1, 1, 1, 0, 0, 0, 1};
}  // namespace exact_pose_detail

template <class T>
Multivector<T> to_multivector(const Pose<T>& s) {
  Multivector<T> m;
  for (std::size_t i = 0; i < 8; ++i) {
    m[exact_pose_detail::kMask[i]] =
        Laurent<T>::monomial(s[static_cast<int>(i)], exact_pose_detail::kPower[i]);
  }
  return m;
}

// The ε → 0 reduction. Throws std::domain_error naming the blade if an odd blade is non-zero, if a
// power of ε below the one that is read is present (it would dominate as ε → 0), or if the
// coefficient is not known to the power that is read.
template <class T>
Pose<T> to_pose(const Multivector<T>& m) {
  for (int mask = 0; mask < kBladeCount; ++mask) {
    if (blade_grade(mask) % 2 != 0 && !m[mask].is_zero()) {
      throw std::domain_error(laurent_detail::cat({"to_pose: the odd blade ", blade_name(mask),
                                                   " is non-zero (", m[mask].to_string(), ")"}));
    }
  }
  std::array<T, 8> c;
  for (std::size_t i = 0; i < 8; ++i) {
    const int mask = exact_pose_detail::kMask[i];
    const int power = exact_pose_detail::kPower[i];
    const Laurent<T>& x = m[mask];
    if (x.valuation() < power) {
      throw std::domain_error(laurent_detail::cat(
          {"to_pose: the ", blade_name(mask), " coefficient ", x.to_string(),
           " has a power of ε below ", laurent_detail::epsilon_power(power).empty()
                                           ? std::string("ε⁰")
                                           : laurent_detail::epsilon_power(power)}));
    }
    if (x.precision() <= power) {
      throw std::domain_error(laurent_detail::cat(
          {"to_pose: the ", blade_name(mask), " coefficient is not known to the needed power"}));
    }
    c[i] = x.coefficient(power);
  }
  return Pose<T>(c);
}

}  // namespace g4motion
