// Kinematics of a motion at one parameter, from exact derivatives of S(t) (valid for the
// unnormalized additive combinations, whose norm S̄(t)S(t) varies along the motion).
//
// For a body point P (homogeneous (x, 1)), H(t) = S̄PS is quadratic in S, so (pose.hpp, and the
// idea behind eq. (8) of Mullineux, Cripps & Cross 2018)
//   H'  = 2 sandwich(S, P, S'),
//   H'' = 2 sandwich(S', P, S') + 2 sandwich(S, P, S''),
// and with y = H_xyz/H_w (Section 4: q = Q/W):
//   y'  = (H'_xyz − y H'_w)/H_w,   y'' = (H''_xyz − 2 y' H'_w − y H''_w)/H_w.
// With the rotation quaternion q = conj(qa) (x ↦ q x q*) and N = |q|², the world-frame angular
// velocity is Ω = 2 vec(q' q*)/N and its rate α = 2 vec(q'' q*)/N − Ω N'/N (vec(q' q'*) = 0);
// in the body frame Ω_b = 2 vec(q* q')/N, α_b = 2 vec(q* q'')/N − Ω_b N'/N.
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/common.hpp"
#include "g4motion/motion/concepts.hpp"

namespace g4motion {

/// Everything at one parameter t (derivatives with respect to t).
template <class T>
struct Kinematics {
  T t;
  Pose<T> pose;    ///< S(t) as evaluated (not normalized)
  Pose<T> first;   ///< S'(t)
  Pose<T> second;  ///< S''(t)
  Vector3<T> body_point;    ///< the point followed, in body coordinates
  Vector3<T> position;      ///< its world position S̄PS
  Vector3<T> velocity;      ///< its velocity
  Vector3<T> acceleration;  ///< its acceleration
  Vector3<T> angular_velocity_world;
  Vector3<T> angular_velocity_body;
  Vector3<T> angular_acceleration_world;
  Vector3<T> angular_acceleration_body;
  PositionAxisAngle<T> axis_angle;  ///< (r, a, γ) of S(t): r is where the body origin goes
  Pseudoscalar<T> norm;             ///< S̄(t)S(t)
  T relative_norm;                  ///< norm.scalar / max_i (S̄_i S_i)
  bool degenerate;                  ///< relative_norm ≤ the tolerance: the values are unreliable
};

/// Relative norm at or below which kinematics() flags a parameter as degenerate.
inline constexpr double kDefaultNormTolerance = 1e-10;

/// World-frame angular acceleration dΩ/dt from S, S', S''.
template <class T>
Vector3<T> angular_acceleration_world(const Pose<T>& s, const Pose<T>& ds, const Pose<T>& dds) {
  const Quaternion<T> qa = s.real_quat();
  const T n = dot(qa, qa);
  const T dn = T(2) * dot(qa, ds.real_quat());
  const Vector3<T> omega = angular_velocity_world(s, ds);
  return T(2) * vector_part(conjugate(dds.real_quat()) * qa) / n - omega * (dn / n);
}

/// Body-frame angular acceleration dΩ_b/dt from S, S', S''.
template <class T>
Vector3<T> angular_acceleration_body(const Pose<T>& s, const Pose<T>& ds, const Pose<T>& dds) {
  const Quaternion<T> qa = s.real_quat();
  const T n = dot(qa, qa);
  const T dn = T(2) * dot(qa, ds.real_quat());
  const Vector3<T> omega = angular_velocity_body(s, ds);
  return T(2) * vector_part(qa * conjugate(dds.real_quat())) / n - omega * (dn / n);
}

/// Acceleration of the body point x from S, S', S'' (file comment).
template <class T>
Vector3<T> point_acceleration(const Pose<T>& s, const Pose<T>& ds, const Pose<T>& dds,
                              const std::type_identity_t<Vector3<T>>& x) {
  Vector4<T> p;
  p << x, T(1);
  const Vector4<T> h = sandwich(s, p, s);
  const Vector4<T> dh = T(2) * sandwich(s, p, ds);
  const Vector4<T> ddh = T(2) * sandwich(ds, p, ds) + T(2) * sandwich(s, p, dds);
  const Vector3<T> y = h.template head<3>() / h.w();
  const Vector3<T> dy = (dh.template head<3>() - y * dh.w()) / h.w();
  return (ddh.template head<3>() - T(2) * dy * dh.w() - y * ddh.w()) / h.w();
}

/// Kinematics from S, S', S'' directly.
template <class T>
Kinematics<T> kinematics_from_derivatives(const T& t, const PoseDerivatives<T>& d,
                                          const std::type_identity_t<Vector3<T>>& body_point,
                                          const std::type_identity_t<T>& reference_norm,
                                          double norm_tolerance = kDefaultNormTolerance) {
  Kinematics<T> k;
  k.t = t;
  k.pose = d.pose;
  k.first = d.first;
  k.second = d.second;
  k.body_point = body_point;
  k.norm = d.pose.norm();
  k.relative_norm = reference_norm > T(0) ? T(k.norm.scalar / reference_norm) : k.norm.scalar;
  k.degenerate = !(k.relative_norm > T(norm_tolerance));
  k.position = d.pose.transform_point(body_point);
  k.velocity = point_velocity(d.pose, d.first, body_point);
  k.acceleration = point_acceleration(d.pose, d.first, d.second, body_point);
  k.angular_velocity_world = angular_velocity_world(d.pose, d.first);
  k.angular_velocity_body = angular_velocity_body(d.pose, d.first);
  k.angular_acceleration_world = angular_acceleration_world(d.pose, d.first, d.second);
  k.angular_acceleration_body = angular_acceleration_body(d.pose, d.first, d.second);
  k.axis_angle = d.pose.to_position_axis_angle();
  return k;
}

/// Kinematics of any Motion (concepts.hpp: BezierMotion, BSplineMotion, SlerpMotion) at t for the
/// body point `body_point` (default: the body origin), from m.evaluate_with_derivatives(t). A
/// parameter where S̄S ≤ norm_tolerance·m.reference_norm() is flagged `degenerate` (its values may
/// be huge or non-finite); nothing throws.
template <Motion M, class T = typename M::Scalar>
Kinematics<T> kinematics(const M& m, const T& t,
                         const std::type_identity_t<Vector3<T>>& body_point = Vector3<T>::Zero(),
                         double norm_tolerance = kDefaultNormTolerance) {
  return kinematics_from_derivatives(t, m.evaluate_with_derivatives(t), body_point,
                                     m.reference_norm(), norm_tolerance);
}

/// Where the norm S̄(t)S(t) is smallest on [t0, t1]: a grid of `samples` + 1 points refined by
/// golden-section search around the best one. `relative_norm` is w / max_i w(S_i).
template <class T>
struct NormMinimum {
  T t;
  T norm;
  T relative_norm;
};

template <Motion M, class T = typename M::Scalar>
NormMinimum<T> minimum_norm(const M& m, int samples = 256) {
  if (samples < 1) throw std::invalid_argument("minimum_norm: samples must be at least 1");
  const T a = m.t0(), b = m.t1();
  const auto w = [&](const T& t) { return m.evaluate(t).norm().scalar; };
  int best = 0;
  T best_w = w(a);
  for (int i = 1; i <= samples; ++i) {
    const T wi = w(a + (b - a) * T(static_cast<double>(i) / samples));
    if (wi < best_w) {
      best_w = wi;
      best = i;
    }
  }
  T lo = a + (b - a) * T(static_cast<double>(best > 0 ? best - 1 : 0) / samples);
  T hi = a + (b - a) * T(static_cast<double>(best < samples ? best + 1 : samples) / samples);
  const T g = T(0.6180339887498949);
  T x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  T f1 = w(x1), f2 = w(x2);
  for (int it = 0; it < 80; ++it) {
    if (f1 < f2) {
      hi = x2; x2 = x1; f2 = f1; x1 = hi - g * (hi - lo); f1 = w(x1);
    } else {
      lo = x1; x1 = x2; f1 = f2; x2 = lo + g * (hi - lo); f2 = w(x2);
    }
  }
  T t_best = f1 < f2 ? x1 : x2;
  T w_best = f1 < f2 ? f1 : f2;
  if (best_w < w_best) {
    w_best = best_w;
    t_best = a + (b - a) * T(static_cast<double>(best) / samples);
  }
  const T ref = m.reference_norm();
  return {t_best, w_best, ref > T(0) ? T(w_best / ref) : w_best};
}

}  // namespace g4motion
