// The metrics of the comparison of motion-design methods, one component for every method:
// they take any g4motion::Motion (concepts.hpp) and a Body (body.hpp), and use only exact
// derivatives S, S′, S″ (evaluate_with_derivatives) through the formulas of kinematics.hpp — no
// finite differences. The path length of a
// body point, the greatest distance between two motions' paths and the rotation angle between two
// rotation matrices are in path_metrics.hpp.
//
// Conventions (README "Conventions", kinematics.hpp): a pose takes the body point x to
// R x + p; Ω is the world-frame angular velocity with respect to the parameter, Ṙ = [Ω]× R, and
// ω = Rᵀ Ω the body-frame one, Ṙ = R [ω]× (kinematics' angular_velocity_body); ω̇ = dω/dt
// (angular_acceleration_body) equals Rᵀ α with α = dΩ/dt, since d(RᵀΩ)/dt = Rᵀα − [ω]×ω.
//
// Covariant acceleration (Žefran & Kumar 1998). Left-trivialise the velocity of S(t) about the
// centre of mass c: V = (ω, v) with v = Rᵀ ċ, and take the left-invariant metric of the body's
// kinetic energy, ⟨(ω, v), (ω′, v′)⟩ = ωᵀ I ω′ + m v·v′ (I about c in body axes, so no cross term).
// For a left-invariant metric ∇_V V = ξ̇ − ad*_ξ ξ (ξ = V left-trivialised; from Koszul's formula
// ∇_X Y = ½([X, Y] − ad*_X Y − ad*_Y X) for left-invariant fields), where ad*_ξ is the metric
// adjoint of ad_ξ: ⟨ad*_ξ η, ζ⟩ = ⟨η, [ξ, ζ]⟩. On se(3) with body twists,
// [(ω, v), (ω′, v′)] = (ω × ω′, ω × v′ − ω′ × v), so
//   ⟨ad*_ξ ξ, (ω′, v′)⟩ = (Iω)·(ω × ω′) + m v·(ω × v′ − ω′ × v)
//                      = ω′·((Iω) × ω) + m v′·(v × ω),
// i.e. ad*_ξ ξ = (I⁻¹((Iω) × ω), v × ω), and
//   ∇_V V = (ω̇ + I⁻¹(ω × Iω), v̇ + ω × v) = (ω̇ + I⁻¹(ω × Iω), Rᵀ c̈)
// (v̇ = Rᵀc̈ − [ω]× Rᵀ ċ). Its angular part is I⁻¹ times the body torque Iω̇ + ω × Iω of Euler's
// equations (zero on a torque-free motion: the geodesics are the free rigid-body motions, which
// fixes the sign), so
//   ⟨∇_V V, ∇_V V⟩ = m |c̈|² + gᵀ I g,  g = ω̇ + I⁻¹(ω × Iω).
// It is unchanged by a change of world frame (S ↦ S G: c̈ rotates, ω and ω̇ do not).
//
// Swept energy. A body point at r = x_b − c from the centre (body axes) moves as
// x = c(t) + R r, so ẍ = c̈ + R A_b r with A_b = [ω̇]× + [ω]×² (= Rᵀ([α]× + [Ω]×²) R, the world
// form A = [α]× + [Ω]×² acting on R r). As ∫ r dm = 0 about the centre of mass,
//   ∫|ẍ|² dm = m |c̈|² + tr(A_b J A_bᵀ) = m |c̈|² + tr(A J_w Aᵀ),  J = ∫ r rᵀ dm, J_w = R J Rᵀ.
//
// Integrals over t: composite Gauss–Legendre. The domain is first cut at the motion's breakpoints
// (PiecewiseMotion::breakpoints(), the distinct interior knots of BSplineMotion::knots()), where
// the integrands may have kinks; each smooth piece is cut into `panels` equal panels, each
// integrated with the `nodes`-point Gauss–Legendre rule (exact for polynomials of degree 2·nodes −
// 1). The defaults (16 panels of 8 nodes per piece) give a relative error below 1e-10 on the random
// motions of metrics_test.cpp; the integrands are rational in t, so a motion whose norm S̄S comes
// close to 0 (a pole near the real axis) needs more panels.
//
// A parameter where kinematics() flags the motion degenerate (S̄S ≈ 0: the values there are
// meaningless) makes the metric that evaluates it NaN.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/body.hpp"
#include "g4motion/motion/concepts.hpp"
#include "g4motion/motion/invariance.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/path_metrics.hpp"

namespace g4motion {

// ---- quadrature -----------------------------------------------------------------------------

/// The most Gauss–Legendre nodes per panel.
inline constexpr int kMaxQuadratureNodes = 32;

/// Composite Gauss–Legendre in t: every smooth piece of the motion (between breakpoints) is cut
/// into `panels` equal panels with `nodes` nodes each.
struct Quadrature {
  int panels = 16;
  int nodes = 8;
};

namespace motion_detail {

/// Gauss–Legendre nodes and weights on [−1, 1], by Newton's iteration on P_n from the
/// Chebyshev-like guesses cos(π(i + 3/4)/(n + 1/2)) (the three-term recurrence gives P_n, P_n′).
struct GaussLegendreRule {
  int n = 0;
  std::array<double, kMaxQuadratureNodes> x{};
  std::array<double, kMaxQuadratureNodes> w{};
};

inline GaussLegendreRule gauss_legendre(int n) {
  if (n < 1 || n > kMaxQuadratureNodes)
    throw std::invalid_argument("Quadrature: nodes must be in [1, " +
                                std::to_string(kMaxQuadratureNodes) + "], got " +
                                std::to_string(n));
  // P_n(z) and P_n′(z) = n (z P_n − P_{n−1})/(z² − 1) (|z| < 1 at every iterate).
  const auto legendre = [n](double z, double& dp) {
    double p0 = 1.0, p1 = z;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    dp = n * (z * p1 - p0) / (z * z - 1.0);
    return p1;
  };
  GaussLegendreRule r;
  r.n = n;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double z = std::cos(pi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      const double step = legendre(z, dp) / dp;
      z -= step;
      if (std::abs(step) < 1e-16) break;
    }
    legendre(z, dp);
    const double w = 2.0 / ((1.0 - z * z) * dp * dp);
    r.x[static_cast<std::size_t>(i)] = -z;
    r.w[static_cast<std::size_t>(i)] = w;
    r.x[static_cast<std::size_t>(n - 1 - i)] = z;
    r.w[static_cast<std::size_t>(n - 1 - i)] = w;
  }
  if (n % 2 == 1) r.x[static_cast<std::size_t>(n / 2)] = 0.0;
  return r;
}

/// t0, the motion's breakpoints strictly inside (t0, t1) in increasing order, t1.
template <Motion M, class T = typename M::Scalar>
std::vector<T> smooth_pieces(const M& m) {
  std::vector<T> cuts{m.t0()};
  const auto add = [&](const std::vector<T>& values) {
    for (const T& v : values)
      if (v > cuts.back() && v < m.t1()) cuts.push_back(v);
  };
  if constexpr (requires {
                  { m.breakpoints() } -> std::convertible_to<const std::vector<T>&>;
                }) {
    add(m.breakpoints());
  } else if constexpr (requires {
                         { m.knots() } -> std::convertible_to<const std::vector<T>&>;
                       }) {
    add(m.knots());
  }
  cuts.push_back(m.t1());
  return cuts;
}

/// ∫ f over [m.t0(), m.t1()] by the composite rule of `q`; f(t) returns a V (a scalar T, or a
/// vector of them: V + V and T·V), `zero` its zero.
template <Motion M, class V, class F, class T = typename M::Scalar>
V integrate(const M& m, const Quadrature& q, const V& zero, F f) {
  if (q.panels < 1) throw std::invalid_argument("Quadrature: panels must be at least 1");
  const GaussLegendreRule rule = gauss_legendre(q.nodes);
  const std::vector<T> cuts = smooth_pieces(m);
  V sum = zero;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
    const T h = (cuts[p + 1] - cuts[p]) / T(static_cast<double>(q.panels));
    for (int j = 0; j < q.panels; ++j) {
      const T mid = cuts[p] + h * T(j + 0.5);
      V panel = zero;
      for (int i = 0; i < rule.n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        panel = panel + T(rule.w[k]) * f(T(mid + h * T(0.5 * rule.x[k])));
      }
      sum = sum + T(h / T(2)) * panel;
    }
  }
  return sum;
}

template <class T>
T quiet_nan() {
  return T(std::numeric_limits<double>::quiet_NaN());
}

template <class T>
Matrix3<T> cross_matrix(const Vector3<T>& a) {
  Matrix3<T> m;
  m << T(0), -a.z(), a.y(), a.z(), T(0), -a.x(), -a.y(), a.x(), T(0);
  return m;
}

}  // namespace motion_detail

// ---- energies -------------------------------------------------------------------------------

/// What the energies need at one instant: the acceleration c̈ of the centre of mass, the body
/// angular velocity ω and its rate ω̇ (kinematics.hpp's formulas, without the rest of
/// kinematics()), and whether the motion is degenerate there (as kinematics() flags it).
template <class T>
struct CentreMotion {
  Vector3<T> acceleration;
  Vector3<T> angular_velocity_body;
  Vector3<T> angular_acceleration_body;
  bool degenerate;
};

namespace motion_detail {

template <Motion M, class T = typename M::Scalar>
bool degenerate_at(const M& m, const Pose<T>& s) {
  const T ref = m.reference_norm();
  const T n = s.norm().scalar;
  return !((ref > T(0) ? T(n / ref) : n) > T(kDefaultNormTolerance));
}

template <Motion M, class T = typename M::Scalar>
CentreMotion<T> centre_motion(const M& m, const T& t, const Body& body) {
  const PoseDerivatives<T> d = m.evaluate_with_derivatives(t);
  return {point_acceleration(d.pose, d.first, d.second, Vector3<T>(body.centre.template cast<T>())),
          angular_velocity_body(d.pose, d.first),
          angular_acceleration_body(d.pose, d.first, d.second), degenerate_at(m, d.pose)};
}

}  // namespace motion_detail

/// ⟨∇_V V, ∇_V V⟩ = m|c̈|² + gᵀ I g, g = ω̇ + I⁻¹(ω × Iω) (file comment).
template <class T>
T covariant_acceleration_density(const CentreMotion<T>& c, const Body& body) {
  const Matrix3<T> inertia = body.inertia.template cast<T>();
  const Matrix3<T> inverse = body.inertia.inverse().template cast<T>();
  const Vector3<T>& w = c.angular_velocity_body;
  const Vector3<T> g = c.angular_acceleration_body + inverse * w.cross(Vector3<T>(inertia * w));
  return T(body.mass) * c.acceleration.squaredNorm() + g.dot(inertia * g);
}

/// ∫|ẍ|² dm = m|c̈|² + tr(A_b J A_bᵀ), A_b = [ω̇]× + [ω]×² (file comment).
template <class T>
T swept_density(const CentreMotion<T>& c, const Body& body) {
  const Matrix3<T> w = motion_detail::cross_matrix(c.angular_velocity_body);
  const Matrix3<T> a = motion_detail::cross_matrix(c.angular_acceleration_body) + w * w;
  const Matrix3<T> j = body.second_moment().template cast<T>();
  return T(body.mass) * c.acceleration.squaredNorm() + (a * j * a.transpose()).trace();
}

/// The integrand of covariant_acceleration_energy at t (NaN where the motion is degenerate).
template <Motion M, class T = typename M::Scalar>
T covariant_acceleration_integrand(const M& m, const Body& body, const T& t) {
  const CentreMotion<T> c = motion_detail::centre_motion(m, t, body);
  return c.degenerate ? motion_detail::quiet_nan<T>() : covariant_acceleration_density(c, body);
}

/// The integrand of swept_energy at t: ∫|ẍ|² dm over the body (NaN where degenerate).
template <Motion M, class T = typename M::Scalar>
T swept_integrand(const M& m, const Body& body, const T& t) {
  const CentreMotion<T> c = motion_detail::centre_motion(m, t, body);
  return c.degenerate ? motion_detail::quiet_nan<T>() : swept_density(c, body);
}

/// ∫_{t0}^{t1} ⟨∇_V V, ∇_V V⟩ dt for the left-invariant metric of the body's mass and inertia at
/// its centre (Žefran & Kumar 1998; file comment), by the composite Gauss–Legendre rule `q`.
template <Motion M, class T = typename M::Scalar>
T covariant_acceleration_energy(const M& m, const Body& body, const Quadrature& q = {}) {
  return motion_detail::integrate(
      m, q, T(0), [&](const T& t) { return covariant_acceleration_integrand(m, body, t); });
}

/// ∫_{t0}^{t1} ∫_body |ẍ|² dm dt, the squared accelerations of all the body's points (file
/// comment), by the composite Gauss–Legendre rule `q`.
template <Motion M, class T = typename M::Scalar>
T swept_energy(const M& m, const Body& body, const Quadrature& q = {}) {
  return motion_detail::integrate(m, q, T(0),
                                  [&](const T& t) { return swept_integrand(m, body, t); });
}

/// Both energies from one evaluation of the motion per node.
template <class T>
struct Energies {
  T covariant_acceleration;
  T swept;
};

template <Motion M, class T = typename M::Scalar>
Energies<T> energies(const M& m, const Body& body, const Quadrature& q = {}) {
  using V = Eigen::Matrix<T, 2, 1>;
  const V e = motion_detail::integrate(m, q, V(V::Zero()), [&](const T& t) -> V {
    const CentreMotion<T> c = motion_detail::centre_motion(m, t, body);
    if (c.degenerate) return V::Constant(motion_detail::quiet_nan<T>());
    return V(covariant_acceleration_density(c, body), swept_density(c, body));
  });
  return {e[0], e[1]};
}

// ---- extreme speeds -------------------------------------------------------------------------

/// Samples of the grid that max_speed and max_angular_speed refine.
inline constexpr int kExtremumSamples = 128;

/// Where a function of t is largest on [t0, t1], and its value there.
template <class T>
struct Extremum {
  T t;
  T value;
};

namespace motion_detail {

/// The maximum of f over [a, b]: `samples` + 1 equally spaced values, then golden-section search
/// on the two intervals around the largest (60 steps: the bracket shrinks by 0.618⁶⁰ ≈ 3e-13, to
/// below 1e-14 of [a, b]). A maximum narrower than the grid spacing may be missed. f(t) returns
/// the value and sets `degenerate` where it is meaningless; then the result's value is NaN.
template <class T, class F>
Extremum<T> maximize(const T& a, const T& b, int samples, F f, const char* who) {
  if (samples < 1) throw std::invalid_argument(std::string(who) + ": samples must be at least 1");
  bool degenerate = false;
  const auto g = [&](const T& t) { return f(t, degenerate); };
  const auto at = [&](int i) { return T(a + (b - a) * T(static_cast<double>(i) / samples)); };
  int best = 0;
  T best_v = g(a);
  for (int i = 1; i <= samples; ++i) {
    const T v = g(at(i));
    if (v > best_v) {
      best_v = v;
      best = i;
    }
  }
  T lo = at(std::max(best - 1, 0)), hi = at(std::min(best + 1, samples));
  const T ratio = T(0.6180339887498949);
  T x1 = hi - ratio * (hi - lo), x2 = lo + ratio * (hi - lo);
  T f1 = g(x1), f2 = g(x2);
  for (int it = 0; it < 60; ++it) {
    if (f1 > f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - ratio * (hi - lo);
      f1 = g(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + ratio * (hi - lo);
      f2 = g(x2);
    }
  }
  Extremum<T> e{at(best), best_v};
  if (f1 > e.value) e = {x1, f1};
  if (f2 > e.value) e = {x2, f2};
  if (degenerate) e.value = quiet_nan<T>();
  return e;
}

}  // namespace motion_detail

/// The greatest speed |ẋ| (with respect to the parameter) of the body point `point` over
/// [t0, t1]: `samples` + 1 equally spaced parameters, then golden-section refinement around the
/// largest (motion_detail::maximize).
template <Motion M, class T = typename M::Scalar>
Extremum<T> max_speed(const M& m, const std::type_identity_t<Vector3<T>>& point,
                      int samples = kExtremumSamples) {
  return motion_detail::maximize<T>(
      m.t0(), m.t1(), samples,
      [&](const T& t, bool& degenerate) {
        const PoseDerivatives<T> d = m.evaluate_with_derivatives(t);
        degenerate = degenerate || motion_detail::degenerate_at(m, d.pose);
        return T(point_velocity(d.pose, d.first, point).norm());
      },
      "max_speed");
}

/// The greatest angular speed |Ω| (= |ω|, with respect to the parameter) over [t0, t1], found as
/// max_speed finds the speed.
template <Motion M, class T = typename M::Scalar>
Extremum<T> max_angular_speed(const M& m, int samples = kExtremumSamples) {
  return motion_detail::maximize<T>(
      m.t0(), m.t1(), samples,
      [&](const T& t, bool& degenerate) {
        const PoseDerivatives<T> d = m.evaluate_with_derivatives(t);
        degenerate = degenerate || motion_detail::degenerate_at(m, d.pose);
        return T(angular_velocity_world(d.pose, d.first).norm());
      },
      "max_angular_speed");
}

// ---- constraint residuals -------------------------------------------------------------------

/// A constraint at one parameter, in the motion layer's terms (the fitting layer converts its
/// constraints to these): the pose, and optionally the velocity of the reference point and the
/// world angular velocity Ω, both with respect to the parameter.
struct PoseTarget {
  double t;
  Pose<double> pose;
  std::optional<Vector3<double>> velocity;
  std::optional<Vector3<double>> angular_velocity;
};

/// How far a motion is from one target (Euclidean norms; angle in radians).
template <class T>
struct TargetResidual {
  T t;
  T position;  ///< |S(t) x_ref − P x_ref|: the reference point's position error
  T rotation;  ///< the angle in [0, π] of the rotation between the motion's and the target's
  std::optional<T> velocity;          ///< |ẋ_ref − v|, where the target has a velocity
  std::optional<T> angular_velocity;  ///< |Ω − Ω_target|, where the target has one
};

/// Every target's residual, and the worst of each kind (0 when no target has that kind).
template <class T>
struct ConstraintResiduals {
  std::vector<TargetResidual<T>> at;
  T position = T(0);
  T rotation = T(0);
  T velocity = T(0);
  T angular_velocity = T(0);
};

/// The rotation angle in [0, π] between the rotations of two poses (of any norm): for their real
/// quaternions qa, qb, 2·atan2(|vec(qa q̄b)|, |qa·qb|) — exact to rounding near 0, where an acos of
/// the trace (path_metrics.hpp's rotation_angle_between) has an error of order √ε ≈ 1.5e-8.
template <class T>
T rotation_angle_between_poses(const Pose<T>& a, const Pose<T>& b) {
  using std::abs;
  using std::atan2;
  const Quaternion<T> qa = a.real_quat(), qb = b.real_quat();
  return T(2) * atan2(T(vector_part(qa * conjugate(qb)).norm()), T(abs(dot(qa, qb))));
}

/// The residuals of the motion at every target, for the body point `reference_point` (the point
/// the targets' velocities are of and whose position they fix; the body origin by default).
/// Targets are evaluated where they are, also outside [t0, t1] (motions extrapolate); a
/// degenerate parameter gives NaN residuals there.
template <Motion M, class T = typename M::Scalar>
ConstraintResiduals<T> constraint_residuals(
    const M& m, std::span<const PoseTarget> targets,
    const std::type_identity_t<Vector3<T>>& reference_point = Vector3<T>::Zero()) {
  using std::max;
  ConstraintResiduals<T> out;
  out.at.reserve(targets.size());
  const auto worse = [](T& worst, const T& v) {
    if (!(v <= worst)) worst = v;  // NaN wins
  };
  for (const PoseTarget& target : targets) {
    const T t(target.t);
    const Kinematics<T> k = kinematics(m, t, reference_point);
    std::array<T, 8> c;
    for (int i = 0; i < 8; ++i) c[static_cast<std::size_t>(i)] = T(target.pose[i]);
    const Pose<T> pose(c);
    TargetResidual<T> r{t, T((k.position - pose.transform_point(reference_point)).norm()),
                        rotation_angle_between_poses(k.pose, pose), std::nullopt, std::nullopt};
    if (target.velocity) r.velocity = T((k.velocity - target.velocity->template cast<T>()).norm());
    if (target.angular_velocity)
      r.angular_velocity =
          T((k.angular_velocity_world - target.angular_velocity->template cast<T>()).norm());
    if (k.degenerate) {
      r.position = r.rotation = motion_detail::quiet_nan<T>();
      if (r.velocity) r.velocity = motion_detail::quiet_nan<T>();
      if (r.angular_velocity) r.angular_velocity = motion_detail::quiet_nan<T>();
    }
    worse(out.position, r.position);
    worse(out.rotation, r.rotation);
    if (r.velocity) worse(out.velocity, *r.velocity);
    if (r.angular_velocity) worse(out.angular_velocity, *r.angular_velocity);
    out.at.push_back(r);
  }
  return out;
}

// ---- frame defects --------------------------------------------------------------------------

/// invariance_defect (invariance.hpp) for a change of world frame (S ↦ S G) and of body frame
/// (S ↦ G S): 0 up to rounding for a frame-invariant method.
template <class T>
struct FrameDefects {
  T world;
  T body;
};

/// For a ControlPoseMotion, whose change of frame maps its control poses. A motion built
/// otherwise (from constraints, say) is rebuilt by its caller from the transformed inputs and
/// compared with invariance_defect's formula there; this overload covers the motions that carry
/// their control poses.
template <ControlPoseMotion M, class T = typename M::Scalar>
FrameDefects<T> frame_defects(const M& m, const Pose<T>& g, int samples = 64) {
  return {invariance_defect(m, g, Frame::kWorld, samples),
          invariance_defect(m, g, Frame::kBody, samples)};
}

}  // namespace g4motion
