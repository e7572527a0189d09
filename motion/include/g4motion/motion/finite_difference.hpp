// Finite-difference estimates of motion derivatives, to compare with the exact ones — and with
// the procedure of Mullineux, Cripps & Cross (2018), Section 6: velocities of the body origin and
// of the points at unit distance along the body axes, by differences with step h = 0.001, from
// which Ω is derived. The conventions (conventions.md, "What cannot be reproduced") record that no
// such scheme reproduces the printed tables exactly; exact derivatives do.
#pragma once

#include <stdexcept>
#include <type_traits>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/concepts.hpp"

namespace g4motion {

enum class FiniteDifference {
  kForward,            ///< (f(t+h) − f(t))/h, error O(h)
  kBackward,           ///< (f(t) − f(t−h))/h, error O(h)
  kCentral,            ///< (f(t+h) − f(t−h))/(2h), error O(h²)
  kForwardThreePoint,  ///< (−3f(t) + 4f(t+h) − f(t+2h))/(2h), error O(h²)
  kBackwardThreePoint  ///< (3f(t) − 4f(t−h) + f(t−2h))/(2h), error O(h²)
};

/// The order p of the error O(h^p) of a scheme.
inline int error_order(FiniteDifference scheme) {
  return (scheme == FiniteDifference::kForward || scheme == FiniteDifference::kBackward) ? 1 : 2;
}

/// f'(t) by the scheme, for any f returning something with + − and scaling by a scalar
/// (Vector3, Pose, double). Throws std::invalid_argument for h ≤ 0.
template <class F, class T>
auto finite_difference(F&& f, const T& t, const T& h, FiniteDifference scheme) {
  if (!(h > T(0))) throw std::invalid_argument("finite_difference: the step h must be positive");
  switch (scheme) {
    case FiniteDifference::kForward: return decltype(f(t))((f(t + h) - f(t)) * (T(1) / h));
    case FiniteDifference::kBackward: return decltype(f(t))((f(t) - f(t - h)) * (T(1) / h));
    case FiniteDifference::kCentral:
      return decltype(f(t))((f(t + h) - f(t - h)) * (T(1) / (T(2) * h)));
    case FiniteDifference::kForwardThreePoint:
      return decltype(f(t))((f(t + h) * T(4) - f(t) * T(3) - f(t + T(2) * h)) *
                            (T(1) / (T(2) * h)));
    case FiniteDifference::kBackwardThreePoint:
      return decltype(f(t))((f(t) * T(3) - f(t - h) * T(4) + f(t - T(2) * h)) *
                            (T(1) / (T(2) * h)));
  }
  throw std::invalid_argument("finite_difference: unknown scheme");
}

/// f''(t) by the central second difference (f(t+h) − 2f(t) + f(t−h))/h², error O(h²).
template <class F, class T>
auto second_difference(F&& f, const T& t, const T& h) {
  if (!(h > T(0))) throw std::invalid_argument("second_difference: the step h must be positive");
  return decltype(f(t))((f(t + h) - f(t) * T(2) + f(t - h)) * (T(1) / (h * h)));
}

/// Finite-difference velocity of the body point x (any EvaluableMotion, concepts.hpp: evaluate()
/// at t, t ± h, t ± 2h).
template <EvaluableMotion M, class T = typename M::Scalar>
Vector3<T> fd_point_velocity(const M& m, const T& t, const std::type_identity_t<Vector3<T>>& x,
                             const std::type_identity_t<T>& h,
                             FiniteDifference scheme) {
  return finite_difference(
      [&](const T& s) -> Vector3<T> { return m.evaluate(s).transform_point(x); }, t, h, scheme);
}

/// Finite-difference dS/dt.
template <EvaluableMotion M, class T = typename M::Scalar>
Pose<T> fd_pose_derivative(const M& m, const T& t, const T& h, FiniteDifference scheme) {
  return finite_difference([&](const T& s) -> Pose<T> { return m.evaluate(s); }, t, h, scheme);
}

/// The Section 6 procedure: velocities v0, v1, v2, v3 of the body origin and of the points at
/// unit distance along the body axes by differences; then Ṙ has columns v_k − v0 and the
/// world angular velocity is the axial vector of the skew part of Ṙ Rᵀ.
template <class T>
struct FdRates {
  Vector3<T> velocity;          ///< of the body origin
  Vector3<T> angular_velocity;  ///< world frame
};
template <EvaluableMotion M, class T = typename M::Scalar>
FdRates<T> fd_rates_section6(const M& m, const T& t, const T& h, FiniteDifference scheme) {
  const Vector3<T> v0 = fd_point_velocity(m, t, Vector3<T>::Zero().eval(), h, scheme);
  Matrix3<T> rdot;
  for (int k = 0; k < 3; ++k)
    rdot.col(k) = fd_point_velocity(m, t, Vector3<T>::Unit(k).eval(), h, scheme) - v0;
  const Matrix3<T> r = m.evaluate(t).rotation_matrix();
  const Matrix3<T> w = rdot * r.transpose();
  const Vector3<T> omega(T(0.5) * (w(2, 1) - w(1, 2)), T(0.5) * (w(0, 2) - w(2, 0)),
                         T(0.5) * (w(1, 0) - w(0, 1)));
  return {v0, omega};
}

}  // namespace g4motion
