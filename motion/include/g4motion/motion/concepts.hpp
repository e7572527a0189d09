// The motion contract: what every parametrized motion S(t) of this library offers, as C++20
// concepts. The generic code — kinematics() and minimum_norm() (kinematics.hpp), change_frame()
// and invariance_defect() (invariance.hpp), the finite-difference helpers (finite_difference.hpp,
// which need evaluate() only: EvaluableMotion) — is written against these concepts only, and
// tests/motion/motion_contract_test.cpp checks their semantic requirements for every motion type.
// A new motion method (a new way of turning control poses into S(t)) needs to read this file
// only: provide what Motion<M> lists below, and ControlPoseMotion<M> if it is built from control
// poses; then static_assert the concept under the class (for double, and for Dual<double> where
// the class is generic in the scalar) and add one case line to the contract test.
//
// What to provide, for a class M (a value type: copyable, no virtual functions):
//
//   using Scalar = T;            the scalar type (double, a ceres::Jet, Dual<double>, ...).
//   static constexpr int kMaxDerivativeOrder;
//                                the highest k for which derivative(t, k) is defined, at least 2
//                                (kinematics needs S''); kAnyDerivativeOrder when every order is
//                                (polynomial pieces: zero above the degree).
//   T t0() const, T t1() const   the parameter domain [t0, t1], t0 < t1 (constructors throw
//                                std::invalid_argument otherwise).
//   Pose<T> evaluate(const T& t) const
//                                S(t). Must also accept t slightly outside [t0, t1] (extrapolate):
//                                central differences at the ends evaluate at t0 − h and t1 + h.
//                                No heap allocation (fixed buffers of kMaxDegree + 1, common.hpp).
//   Pose<T> derivative(const T& t, int k) const
//                                d^k S/dt^k with respect to t itself (not a local parameter u:
//                                include the factor (t1 − t0)^−k); k = 0 gives evaluate(t);
//                                std::invalid_argument for k < 0 (motion_detail::check_order) and
//                                for k > kMaxDerivativeOrder. Where S is only piecewise smooth (a
//                                knot), the derivative of the piece to the right.
//   PoseDerivatives<T> evaluate_with_derivatives(const T& t) const
//                                {S, S′, S″} at t, equal to {evaluate(t), derivative(t, 1),
//                                derivative(t, 2)} up to rounding (one pass where possible: this
//                                is what kinematics() calls).
//   T reference_norm() const     the scale of the norm S̄S: kinematics() flags t as degenerate
//                                where S̄(t)S(t) ≤ tolerance · reference_norm() (max_i S̄_i S_i
//                                for an additive combination of control poses, 1 for unit poses;
//                                0 means no scale: the norm itself is then compared).
//
// and, for ControlPoseMotion<M>,
//
//   template <class F> M map_control_poses(F f) const
//                                the motion of the same kind and parametrization (domain, knots,
//                                degree) with every control pose S_i replaced by f(S_i). A change
//                                of world frame is f(S) = S G, of body frame f(S) = G S
//                                (invariance.hpp); the motion is frame invariant when S(t) maps
//                                the same way, which the contract test checks for unit G.
//
// The orders supported today: BezierMotion and BSplineMotion every order (zero above the degree),
// SlerpMotion k ≤ 3 (nested dual numbers). The shared pieces a new class can use are in
// common.hpp: motion_detail::check_control_polygon (the constructor checks of a motion on n + 1
// control poses over [t0, t1]), motion_detail::evaluate_each (the batched
// evaluate(span<const T>, span<Pose<T>>) every motion offers besides the concept), check_degree,
// check_order, mapped_poses and max_norm.
#pragma once

#include <concepts>
#include <limits>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/common.hpp"

namespace g4motion {

/// kMaxDerivativeOrder of a motion whose derivatives of every order exist.
inline constexpr int kAnyDerivativeOrder = std::numeric_limits<int>::max();

namespace motion_detail {

/// Stands for the callables map_control_poses() must accept (a pose in, a pose out). Declared
/// only: it is used in unevaluated concept checks.
template <class T>
struct PoseMapArchetype {
  Pose<T> operator()(const Pose<T>& s) const;
};

}  // namespace motion_detail

/// Only S(t): `Scalar` and evaluate(t) → Pose<Scalar>. What the finite-difference helpers need
/// (finite_difference.hpp), so that they also serve curves without exact derivatives (the
/// experiments' matrix-method baseline).
template <class M>
concept EvaluableMotion = requires(const M& m, const typename M::Scalar& t) {
  { m.evaluate(t) } -> std::same_as<Pose<typename M::Scalar>>;
};

/// A motion S(t) on a parameter domain [t0, t1] with exact derivatives (see the file comment for
/// the meaning of each member).
template <class M>
concept Motion =
    EvaluableMotion<M> && std::copy_constructible<M> &&
    requires {
      { M::kMaxDerivativeOrder } -> std::convertible_to<int>;
      requires M::kMaxDerivativeOrder >= 2;
    } &&
    requires(const M& m, const typename M::Scalar& t, int k) {
      { m.t0() } -> std::convertible_to<typename M::Scalar>;
      { m.t1() } -> std::convertible_to<typename M::Scalar>;
      { m.derivative(t, k) } -> std::same_as<Pose<typename M::Scalar>>;
      { m.evaluate_with_derivatives(t) } -> std::same_as<PoseDerivatives<typename M::Scalar>>;
      { m.reference_norm() } -> std::convertible_to<typename M::Scalar>;
    };

/// A Motion built from control poses that a change of frame acts on through
/// map_control_poses(f) (invariance.hpp).
template <class M>
concept ControlPoseMotion =
    Motion<M> &&
    requires(const M& m, const motion_detail::PoseMapArchetype<typename M::Scalar>& f) {
      { m.map_control_poses(f) } -> std::same_as<M>;
    };

}  // namespace g4motion
