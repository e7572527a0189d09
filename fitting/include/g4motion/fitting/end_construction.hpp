// The end construction of Mullineux, Cripps & Cross (CAGD 2018), Section 5, Theorem 5.1:
// from a pose S0, the velocity v of a reference point and the world angular velocity Ω at the
// start of a motion, the second control pose S1.
//
// The rate. For a Bézier motion of degree n on [t0, t1], S'(t0) = m (S1 − S0) with
// m = n/(t1 − t0); the paper works on [0, 1] and writes 2n = 2m. For a clamped B-spline of
// degree d with knots u, m = d/(u_{d+1} − u_1) at the start and d/(u_{M−1} − u_{M−d−1}) at the
// far end (M + 1 knots). Everything below takes the rate m; see bezier_end_rate() and
// bspline_end_rates().
//
// Conventions (conventions.md): k = Ω/|Ω|, w1 = (v·k)k, w0 = v − w1, i = w0/|w0|, j = k × i,
// ρ0 = |w0|/|Ω|, c0 = q0 + ρ0 j; sin β0 = |Ω|/(2m) (eq. (15)), cos β0 > 0 by default;
// T0 = 1 + ½εe0c0 (eq. (11)), R0 = cos β0 + sin β0 b (eq. (12)) with b = k1e23 + k2e31 + k3e12;
// the axial translation (eq. (13), corrected by the erratum) is T = 1 + εαe0k with
// α = v·k/(2m cos β0); S1 = S0 T̄0 R0 T0 T (eq. (10)).
//
// The equivalent closed form (conventions.md): S1 = S0 T̄q X Tq with Tq = T(q0) and
//   X = cos β0 + (Ω/2m)·(e23, e31, e12) + εe0 v/(2m) + ε (Ω·v)/(4m² cos β0) ω.
// It is what end_control_pose() evaluates: it has no division by |Ω| or |w0| and so is
// continuous through the limits Ω → 0 (S1 = S0 T(v/m), pure translation), v ∥ Ω (screw about
// the axis through q0) and v = 0 (pure rotation about q0). end_control_pose_theorem51() follows
// eqs. (10)–(15) literally (with c0 − q0 = Ω × v/|Ω|², which is ρ0 j and stays defined at
// w0 = 0) and serves as the independent check.
//
// The solution family (conventions.md, "Where the construction breaks down"): with Y = S̄0 S1 and
// S0 unit, the constraints fix the bivector part of Tq Y T̄q to (Ω/2m)·b + εe0 v/(2m); its scalar
// and εω parts (equal to those of Y) are free. Unit S1 forces the scalar to ±cos β0 and the εω
// part to (Ω·v)/(4m² scalar); any other choice (e.g. scalar 1) gives a non-unit S1 that still
// meets the constraints, for any |Ω| (end_control_pose_family()).
//
// All functions are templates on the scalar (double, ceres::Jet, Boost.Multiprecision).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "g4motion/algebra/pose.hpp"

namespace g4motion::fitting {

/// Which root of sin β0 = |Ω|/(2m) (eq. (15)): cos β0 > 0 (the paper's choice) or cos β0 < 0.
enum class EndRoot { positive_cos, negative_cos };

/// |Ω| ≥ 2m: no unit S1 exists (sin β0 ≥ 1). `required_rate` is |Ω|/2; a rate m must exceed it.
class InfeasibleEndError : public std::domain_error {
 public:
  InfeasibleEndError(const std::string& what, double omega_norm, double rate)
      : std::domain_error(what), omega_norm_(omega_norm), rate_(rate) {}
  double omega_norm() const { return omega_norm_; }
  double rate() const { return rate_; }
  /// The smallest Bézier degree n with |Ω| < 2n/(t1 − t0); INT_MAX when it is beyond the range
  /// of int (or |Ω|(t1 − t0) overflows).
  int smallest_bezier_degree(double t0, double t1) const {
    const double n = std::floor(omega_norm_ * (t1 - t0) / 2.0) + 1.0;
    return n < static_cast<double>(std::numeric_limits<int>::max()) ? static_cast<int>(n)
                                                                     : std::numeric_limits<int>::max();
  }

 private:
  double omega_norm_;
  double rate_;
};

/// The free parts of S̄0 S1 (see the file comment): its scalar and its εω coefficient.
template <class T>
struct EndFreeParts {
  T scalar;
  T omega;
};

/// The rate m = n/(t1 − t0) of a Bézier motion of degree n on [t0, t1] (S'(t0) = m(S1 − S0),
/// S'(t1) = m(Sn − Sn−1)).
inline double bezier_end_rate(int degree, double t0, double t1) {
  return static_cast<double>(degree) / (t1 - t0);
}

/// The rates at the two ends of a clamped B-spline of degree d with knots u_0..u_M:
/// S'(u_0) = d/(u_{d+1} − u_1) (P1 − P0) and S'(u_M) = d/(u_{M−1} − u_{M−d−1}) (P_last − P_last−1).
struct EndRates {
  double start;
  double end;
};
inline EndRates bspline_end_rates(int degree, const std::vector<double>& knots) {
  const std::size_t d = static_cast<std::size_t>(degree);
  const std::size_t m = knots.size() - 1;
  if (knots.size() < 2 * d + 2) throw std::invalid_argument("bspline_end_rates: too few knots");
  return {degree / (knots[d + 1] - knots[1]), degree / (knots[m - 1] - knots[m - d - 1])};
}

/// Non-deduced parameter types, so that Eigen expressions and plain numbers convert.
template <class T>
using Vec3 = std::type_identity_t<Vector3<T>>;
template <class T>
using Same = std::type_identity_t<T>;

namespace detail {

/// x in 6 significant digits ("%.6g": 1e-300 stays 1e-300, where std::to_string writes 0.000000).
inline std::string short_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", x);
  return text;
}

template <class T>
double scalar_value(const T& x) {
  if constexpr (requires { x.a; })
    return static_cast<double>(x.a);  // ceres::Jet
  else
    return static_cast<double>(x);
}

/// sin β0 = |Ω|/(2m) (eq. (15)) and cos β0 of the chosen sign; throws InfeasibleEndError when
/// |Ω| ≥ 2m.
template <class T>
void half_angle(const Vector3<T>& omega, const T& rate, EndRoot root, T& sin_beta, T& cos_beta) {
  using std::sqrt;
  if (!(rate > T(0)))
    throw std::invalid_argument("end construction: the rate n/(t1 - t0) must be positive");
  // s² = |Ω/(2m)|², computed without a square root so that Jets stay smooth at Ω = 0, and from
  // Ω/(2m) rather than |Ω|²/(4m²) so that a tiny Ω over a long domain (|Ω| = 1e-300, m = 1e-300)
  // does not underflow to 0/0.
  const Vector3<T> half_ratio = (omega / rate) / T(2);
  const T s2 = half_ratio.dot(half_ratio);
  if (!(s2 < T(1))) {
    const double on = std::hypot(scalar_value(omega.x()), scalar_value(omega.y()), scalar_value(omega.z()));
    throw InfeasibleEndError("end construction: |Omega| = " + short_number(on) + " >= 2n/(t1 - t0) = " +
                                 short_number(2 * scalar_value(rate)) +
                                 ": sin(beta0) = |Omega|/(2n) >= 1 has no unit solution",
                             on, scalar_value(rate));
  }
  cos_beta = sqrt(T(1) - s2);
  if (root == EndRoot::negative_cos) cos_beta = -cos_beta;
  sin_beta = s2 > T(0) ? T(sqrt(s2)) : T(0);
}

/// The element X of the closed form with given scalar and εω parts: scalar + (Ω/2m)·b +
/// εe0 v/(2m) + ε·omega·ω, i.e. in the coefficient order 1, εe01, εe02, εe03, e12, e13, e23, εω
/// (b = Ω1 e23 + Ω2 e31 + Ω3 e12, and e13 = −e31).
template <class T>
Pose<T> x_element(const Vector3<T>& v, const Vector3<T>& omega, const T& rate, const T& scalar,
                  const T& omega_part) {
  // Divided, not multiplied by 1/(2m), which overflows for m below about 1e-308.
  const T m2 = T(2) * rate;
  return Pose<T>(scalar, v.x() / m2, v.y() / m2, v.z() / m2, omega.z() / m2, -omega.y() / m2,
                 omega.x() / m2, omega_part);
}

/// (Ω·v)/(4m²) as (Ω/2m)·(v/2m): m² underflows to 0 for m below about 1e-154 (a domain longer
/// than 1e154), where the quotients are still ordinary numbers.
template <class T>
T omega_dot_v_over_4m2(const Vector3<T>& velocity, const Vector3<T>& angular_velocity, const T& rate) {
  return ((angular_velocity / rate) / T(2)).dot((velocity / rate) / T(2));
}

}  // namespace detail

/// S1 by the closed form S0 T̄q X Tq (conventions.md), with q0 the world position of the body point
/// `reference_point` under S0. v and Ω are derivatives with respect to the motion's parameter;
/// `rate` is m (see the file comment). Throws InfeasibleEndError when |Ω| ≥ 2m.
template <class T>
Pose<T> end_control_pose(const Pose<T>& s0, const Vec3<T>& reference_point,
                         const Vec3<T>& velocity, const Vec3<T>& angular_velocity,
                         const Same<T>& rate, EndRoot root = EndRoot::positive_cos) {
  T sb, cb;
  detail::half_angle(angular_velocity, rate, root, sb, cb);
  // εω part: (Ω·v)/(4m² cos β0), which makes X̄X = 1 (qa·qd = 0).
  const T w = detail::omega_dot_v_over_4m2(velocity, angular_velocity, rate) / cb;
  const Pose<T> x = detail::x_element(velocity, angular_velocity, rate, cb, w);
  const Pose<T> tq = Pose<T>::translation(s0.transform_point(reference_point));
  return s0 * tq.reverse() * x * tq;
}

/// S1 by Theorem 5.1 as printed, eqs. (10)–(15), with the eq. (13) erratum (T = 1 + εαe0k,
/// α = v·k/(2m cos β0)). At Ω = 0 exactly (no instantaneous axis) it returns the limit
/// S0 T(v/m)·(cos β0 = ±1). Numerically it loses accuracy like ε_mach·|v|/|Ω| as Ω → 0 (the
/// axis point c0 recedes to infinity); end_control_pose() does not.
template <class T>
Pose<T> end_control_pose_theorem51(const Pose<T>& s0, const Vec3<T>& reference_point,
                                   const Vec3<T>& velocity, const Vec3<T>& angular_velocity,
                                   const Same<T>& rate, EndRoot root = EndRoot::positive_cos) {
  using std::sqrt;
  T sb, cb;
  detail::half_angle(angular_velocity, rate, root, sb, cb);
  const T norm2 = angular_velocity.dot(angular_velocity);
  if (!(norm2 > T(0))) {
    // The limit Ω → 0: X = cos β0 + εe0 v/(2m), i.e. the pure translation S0 T(v/m) for
    // cos β0 = 1 (conventions.md).
    return s0 * detail::x_element(velocity, angular_velocity, rate, cb, T(0));
  }
  const T norm = sqrt(norm2);
  const Vector3<T> k = angular_velocity / norm;
  const Vector3<T> q0 = s0.transform_point(reference_point);
  // w1 = (v·k)k, w0 = v − w1; ρ0 j = (|w0|/|Ω|) k × w0/|w0| = Ω × v/|Ω|² (0 when w0 = 0).
  const T vk = velocity.dot(k);
  const Vector3<T> rho_j = angular_velocity.cross(velocity) / norm2;
  const Vector3<T> c0 = q0 + rho_j;                                 // the axis point (X0, Y0, Z0)
  const Pose<T> t0 = Pose<T>::translation(c0);                      // eq. (11)
  const Pose<T> r0(cb, T(0), T(0), T(0), sb * k.z(), -sb * k.y(), sb * k.x(), T(0));  // eq. (12)
  const T alpha = vk / (T(2) * rate * cb);                          // (14) ⊥ part, with erratum
  const Pose<T> ta = Pose<T>::translation(T(2) * alpha * k);        // eq. (13): 1 + εαe0k
  return s0 * t0.reverse() * r0 * t0 * ta;                          // eq. (10)
}

/// The whole solution family: S1 = S0 T̄q Y Tq with Y = free.scalar + (Ω/2m)·b + εe0 v/(2m) +
/// ε·free.omega·ω. Meets the velocity constraints for any |Ω| (S1 is unit only when
/// free.scalar = ±cos β0 and free.omega = (Ω·v)/(4m² free.scalar)). free.scalar must be non-zero
/// for S(t) to keep a non-zero norm S̄S near the end.
template <class T>
Pose<T> end_control_pose_family(const Pose<T>& s0, const Vec3<T>& reference_point,
                                const Vec3<T>& velocity, const Vec3<T>& angular_velocity,
                                const Same<T>& rate, const EndFreeParts<T>& free) {
  if (!(rate > T(0)))
    throw std::invalid_argument("end construction: the rate n/(t1 - t0) must be positive");
  const Pose<T> x = detail::x_element(velocity, angular_velocity, rate, free.scalar, free.omega);
  const Pose<T> tq = Pose<T>::translation(s0.transform_point(reference_point));
  return s0 * tq.reverse() * x * tq;
}

/// A member of the family that exists for every |Ω|: scalar 1 and εω part (Ω·v)/(4m²), so that
/// Y is a positive scalar multiple √(1 + |Ω|²/4m²) of a unit pose.
template <class T>
EndFreeParts<T> scaled_unit_free_parts(const Vector3<T>& velocity,
                                       const Vec3<T>& angular_velocity, const Same<T>& rate) {
  return {T(1), detail::omega_dot_v_over_4m2(velocity, angular_velocity, rate)};
}

/// The free parts of the unit solution with the given root (for comparison with a fit).
template <class T>
EndFreeParts<T> unit_free_parts(const Vector3<T>& velocity, const Vec3<T>& angular_velocity,
                                const Same<T>& rate, EndRoot root = EndRoot::positive_cos) {
  T sb, cb;
  detail::half_angle(angular_velocity, rate, root, sb, cb);
  return {cb, detail::omega_dot_v_over_4m2(velocity, angular_velocity, rate) / cb};
}

/// The far end by time reversal: S_{n−1} from S_n, v1, Ω1 is the start construction with
/// (v, Ω) → (−v1, −Ω1) (conventions.md, "Theorem 5.1", the far end).
template <class T>
Pose<T> far_end_control_pose(const Pose<T>& sn, const Vec3<T>& reference_point,
                             const Vec3<T>& velocity, const Vec3<T>& angular_velocity,
                             const Same<T>& rate, EndRoot root = EndRoot::positive_cos) {
  return end_control_pose(sn, reference_point, Vector3<T>(-velocity), Vector3<T>(-angular_velocity),
                          rate, root);
}

template <class T>
Pose<T> far_end_control_pose_family(const Pose<T>& sn, const Vec3<T>& reference_point,
                                    const Vec3<T>& velocity, const Vec3<T>& angular_velocity,
                                    const Same<T>& rate, const EndFreeParts<T>& free) {
  return end_control_pose_family(sn, reference_point, Vector3<T>(-velocity),
                                 Vector3<T>(-angular_velocity), rate, free);
}

/// The world twist of a motion at a pose S with reference point velocity v and world angular
/// velocity Ω, as the element W with S' = S·W (W = T̄q ((Ω/2)·b + ½εe0 v) Tq, a bivector;
/// q the reference point's world position). Used for interior velocity constraints.
template <class T>
Pose<T> world_twist(const Pose<T>& s, const Vec3<T>& reference_point, const Vec3<T>& velocity,
                    const Vec3<T>& angular_velocity) {
  // x_element with rate 1 and zero scalar/εω parts is (Ω/2)·b + εe0 v/2.
  const Pose<T> x = detail::x_element(velocity, angular_velocity, T(1), T(0), T(0));
  const Pose<T> tq = Pose<T>::translation(s.transform_point(reference_point));
  return tq.reverse() * x * tq;
}


// ---- past Theorem 5.1: the third control pose from the accelerations ------------------------
//
// (papers/mullineux2018/acceleration.md derives all of this and lists the checks.)
//
// At a clamped end S''(t0) = ahead·(S2 − S1) − behind·(S1 − S0): for a Bézier motion of degree n
// on [t0, t1] ahead = behind = n(n − 1)/(t1 − t0)²; for a clamped B-spline see
// bspline_second_end_rates(). Write S(t) = S0 Z(t) and Z = σ Ẑ with Ẑ unit, Ẑ(t0) = 1 and σ a
// dual number a + bεω (which scales the point map by a² only, so it changes no kinematics).
// With W the world twist of the motion (Ŝ' = Ŝ W, world_twist()), Ẑ'' = Ẑ(W² + W'), so
//   Z'(t0)  = σ1 + W0,                       σ1 = the dual-number part of S0⁻¹ S'(t0),
//   Z''(t0) = σ2 + 2σ1 W0 + W0² + W0',       σ2 free,
// where W0' = T̄q (X' + X E − E X) Tq with X = (Ω/2)·b + ½εe0 v, X' = (α/2)·b + ½εe0 a and
// E = ½εe0 v = Tq' (the reference point moves with velocity v) is the rate of the world twist:
// the acceleration a of the reference point and the world angular acceleration α fix it, and
// with it the bivector part of S0⁻¹S2 (6 linear equations in the 8 numbers of S2). The free
// directions are S0·1 and S0·εω: the dual-number part of Y2 = S0⁻¹S2 (σ2, like the scalar and
// εω parts of S̄0S1 at first order). With
//   K = Y + (behind·(Y − 1) + 2σ1W0 + W0² + W0')/ahead,   Y = S0⁻¹S1,
// Y2 is the bivector part B of K plus any dual number. The default makes Y2 unit (S2 a pose of
// the same weight as S0, as S1 is): Y2 = s + B + pεω with s = ±√(1 − |B_r|²) (B_r the rotational
// part of B; + by default) and p = −(B̄B)_εω/(2s). It exists when |B_r| < 1, which a high enough
// degree always gives (B → 0 as the rates grow); the far end by time reversal (v, Ω) → (−v, −Ω),
// (a, α) unchanged.

/// The coefficients of the second derivative at a clamped end:
/// S''(t_end) = ahead·(S2 − S1) − behind·(S1 − S0), with S0 the end control pose, S1 and S2 the
/// next ones inwards.
struct SecondEndRates {
  double ahead;
  double behind;
};

/// n(n − 1)/(t1 − t0)² at both ends of a Bézier motion of degree n ≥ 2 (as (n/L)·((n − 1)/L): no
/// overflow of L² for a tiny domain).
inline SecondEndRates bezier_second_end_rates(int degree, double t0, double t1) {
  const double length = t1 - t0;
  const double r = (static_cast<double>(degree) / length) * (static_cast<double>(degree - 1) / length);
  return {r, r};
}

/// The rates at both ends of a clamped B-spline of degree d ≥ 2 with knots u_0..u_M (M + 1 knots,
/// L + 1 = M − d control poses). From the derivative control points (Piegl & Tiller, eq. (3.8)):
///   start: ahead = (d−1)/(u_{d+1} − u_2) · d/(u_{d+2} − u_2), behind = (d−1)/(u_{d+1} − u_2) · d/(u_{d+1} − u_1);
///   end (S0 = P_L, S1 = P_{L−1}, S2 = P_{L−2}): the same on the mirrored knots,
///   ahead = (d−1)/(u_{M−2} − u_{M−d−1}) · d/(u_{M−2} − u_{M−d−2}),
///   behind = (d−1)/(u_{M−2} − u_{M−d−1}) · d/(u_{M−1} − u_{M−d−1}).
struct BSplineSecondEndRates {
  SecondEndRates start;
  SecondEndRates end;
};
inline BSplineSecondEndRates bspline_second_end_rates(int degree, const std::vector<double>& knots) {
  if (degree < 2) throw std::invalid_argument("bspline_second_end_rates: the degree must be at least 2");
  const std::size_t d = static_cast<std::size_t>(degree);
  if (knots.size() < 2 * d + 2 || knots.size() < d + 4)
    throw std::invalid_argument("bspline_second_end_rates: too few knots (at least 3 control poses are needed)");
  const std::size_t m = knots.size() - 1;
  const double dd = static_cast<double>(degree), d1 = dd - 1;
  const double ls = d1 / (knots[d + 1] - knots[2]);
  const double le = d1 / (knots[m - 2] - knots[m - d - 1]);
  return {{ls * (dd / (knots[d + 2] - knots[2])), ls * (dd / (knots[d + 1] - knots[1]))},
          {le * (dd / (knots[m - 2] - knots[m - d - 2])), le * (dd / (knots[m - 1] - knots[m - d - 1]))}};
}

/// |B_r| ≥ 1 (see the comment above): no S2 with S0⁻¹S2 unit exists at these rates. A higher
/// degree (larger rates) or a non-unit member of the family (SecondEndChoice) meets it.
class InfeasibleSecondEndError : public std::domain_error {
 public:
  InfeasibleSecondEndError(const std::string& what, double rotation_norm)
      : std::domain_error(what), rotation_norm_(rotation_norm) {}
  /// |B_r|, which must be below 1.
  double rotation_norm() const { return rotation_norm_; }

 private:
  double rotation_norm_;
};

namespace detail {

/// The bivector part (εe01, εe02, εe03, e12, e13, e23) of x.
template <class T>
Pose<T> bivector_part(const Pose<T>& x) {
  return Pose<T>(T(0), x[1], x[2], x[3], x[4], x[5], x[6], T(0));
}

/// (a + bεω)⁻¹ = 1/a − (b/a²)εω (to leading order, εω·εω = ε).
template <class T>
Pseudoscalar<T> inverse(const Pseudoscalar<T>& w) {
  return {T(1) / w.scalar, -(w.omega / w.scalar) / w.scalar};
}

/// The rate of the world twist W' = T̄q (X' + X E − E X) Tq (the comment above).
template <class T>
Pose<T> world_twist_rate(const Pose<T>& s, const Vector3<T>& reference_point, const Vector3<T>& velocity,
                         const Vector3<T>& angular_velocity, const Vector3<T>& acceleration,
                         const Vector3<T>& angular_acceleration) {
  const Pose<T> x = x_element(velocity, angular_velocity, T(1), T(0), T(0));
  const Pose<T> dx = x_element(acceleration, angular_acceleration, T(1), T(0), T(0));
  const Pose<T> e(T(0), velocity.x() / T(2), velocity.y() / T(2), velocity.z() / T(2), T(0), T(0), T(0), T(0));
  const Pose<T> tq = Pose<T>::translation(s.transform_point(reference_point));
  return tq.reverse() * (dx + x * e - e * x) * tq;
}

/// K of the comment above: S0⁻¹S2 is its bivector part plus the free dual number.
template <class T>
Pose<T> second_end_k(const Pose<T>& s0, const Pose<T>& s1, const Vector3<T>& reference_point,
                     const Vector3<T>& velocity, const Vector3<T>& angular_velocity, const Vector3<T>& acceleration,
                     const Vector3<T>& angular_acceleration, const T& rate, const SecondEndRates& second) {
  if (!(rate > T(0)) || !(second.ahead > 0) || !(second.behind > 0))
    throw std::invalid_argument("end construction: the end rates must be positive");
  const Pseudoscalar<T> n0 = s0.norm();
  if (!(n0.scalar > T(0))) throw std::invalid_argument("end construction: S0 has zero norm");
  const Pose<T> y = s0.reverse() * s1 * inverse(n0);
  const Pose<T> a1 = (y - Pose<T>::identity()) * rate;  // S0⁻¹ S'(t0) = σ1 + W0
  const Pose<T> sigma1(a1[0], T(0), T(0), T(0), T(0), T(0), T(0), a1[7]);
  const Pose<T> w0 = world_twist(s0, reference_point, velocity, angular_velocity);
  const Pose<T> w0_rate =
      world_twist_rate(s0, reference_point, velocity, angular_velocity, acceleration, angular_acceleration);
  const Pose<T> z2 = T(2) * (sigma1 * w0) + w0 * w0 + w0_rate;  // Z''(t0) − σ2
  return y + (z2 + (y - Pose<T>::identity()) * T(second.behind)) / T(second.ahead);
}

}  // namespace detail

/// The free parts of Y2 = S0⁻¹S2 (its scalar and εω coefficients) of the unit solution with the
/// given root, from K (second_end_control_pose). Throws InfeasibleSecondEndError when |B_r| ≥ 1.
template <class T>
EndFreeParts<T> unit_second_free_parts(const Pose<T>& k, EndRoot root = EndRoot::positive_cos) {
  using std::sqrt;
  const Pseudoscalar<T> bb = detail::bivector_part(k).norm();  // B̄B = |B_r|² + (B̄B)_εω εω
  if (!(bb.scalar < T(1))) {
    const double r = std::sqrt(detail::scalar_value(bb.scalar));
    throw InfeasibleSecondEndError(
        "end construction: the rotational part of S0^-1 S2 has |B_r| = " + detail::short_number(r) +
            " >= 1 at these rates, so no unit S2 meets the accelerations (a higher degree does)",
        r);
  }
  T scalar = sqrt(T(1) - bb.scalar);
  if (root == EndRoot::negative_cos) scalar = -scalar;
  return {scalar, -bb.omega / (T(2) * scalar)};
}

/// Which S2 of the family past Theorem 5.1: the unit member, its scalar of the sign `root`, or
/// the member with the given free parts (S0⁻¹S2 = B + free.scalar + free.omega εω, unit only for
/// unit_second_free_parts()).
template <class T>
using SecondEndChoice = std::variant<EndRoot, EndFreeParts<T>>;

/// S2 from S0, S1 (S1 meeting v, Ω: Theorem 5.1 or its family), the reference point's
/// acceleration and the world angular acceleration at t0 (derivatives with respect to the motion
/// parameter), the first-order rate m (S'(t0) = m(S1 − S0)) and the second-order rates: the
/// member `which` of the family, each of which meets the accelerations. Throws
/// InfeasibleSecondEndError when the unit member is asked for and none exists.
template <class T>
Pose<T> second_end_control_pose(const Pose<T>& s0, const Pose<T>& s1,
                                const Vec3<T>& reference_point, const Vec3<T>& velocity,
                                const Vec3<T>& angular_velocity, const Vec3<T>& acceleration,
                                const Vec3<T>& angular_acceleration, const Same<T>& rate,
                                const SecondEndRates& second,
                                const SecondEndChoice<Same<T>>& which = EndRoot::positive_cos) {
  const Pose<T> k = detail::second_end_k(s0, s1, Vector3<T>(reference_point), Vector3<T>(velocity),
                                         Vector3<T>(angular_velocity), Vector3<T>(acceleration),
                                         Vector3<T>(angular_acceleration), T(rate), second);
  const EndFreeParts<T> f = std::holds_alternative<EndRoot>(which)
                                ? unit_second_free_parts(k, std::get<EndRoot>(which))
                                : std::get<EndFreeParts<T>>(which);
  Pose<T> y2 = detail::bivector_part(k);
  y2[0] = f.scalar;
  y2[7] = f.omega;
  return s0 * y2;
}

/// The world-twist rate as a public function: W' for a motion at pose S whose reference point has
/// velocity v and acceleration a and whose world angular velocity and acceleration are Ω, α
/// (S'' = S(W² + W') for unit S). Used for interior acceleration rows.
template <class T>
Pose<T> world_twist_rate(const Pose<T>& s, const Vec3<T>& reference_point, const Vec3<T>& velocity,
                         const Vec3<T>& angular_velocity, const Vec3<T>& acceleration,
                         const Vec3<T>& angular_acceleration) {
  return detail::world_twist_rate(s, Vector3<T>(reference_point), Vector3<T>(velocity), Vector3<T>(angular_velocity),
                                  Vector3<T>(acceleration), Vector3<T>(angular_acceleration));
}

/// Which end of a motion: the start (S0, S1, S2) or the far end (Sn, Sn−1, Sn−2, by time reversal).
enum class EndSide { start, end };

/// S1 (or Sn−1) of an end: the family member `free` if set, else the unit solution with `root`.
/// The one dispatch the interpolations share (Bézier and B-spline ends).
template <class T>
Pose<T> end_control_pose_of(EndSide side, const Pose<T>& s0, const Vec3<T>& reference_point, const Vec3<T>& velocity,
                            const Vec3<T>& angular_velocity, const Same<T>& rate,
                            const std::optional<EndFreeParts<Same<T>>>& free, EndRoot root) {
  const bool far = side == EndSide::end;
  if (free)
    return far ? far_end_control_pose_family(s0, reference_point, velocity, angular_velocity, rate, *free)
               : end_control_pose_family(s0, reference_point, velocity, angular_velocity, rate, *free);
  return far ? far_end_control_pose(s0, reference_point, velocity, angular_velocity, rate, root)
             : end_control_pose(s0, reference_point, velocity, angular_velocity, rate, root);
}

/// S2 (or Sn−2) of an end from S0, S1 there (Sn, Sn−1): the family member `free` if set, else the
/// unit solution with `root`. The far end is the start construction by time reversal: s(τ) = S(−τ)
/// has s' = −S', s'' = S'', so (v, Ω) → (−v, −Ω) with (a, α) unchanged.
template <class T>
Pose<T> second_end_control_pose_of(EndSide side, const Pose<T>& s0, const Pose<T>& s1,
                                   const Vec3<T>& reference_point, const Vec3<T>& velocity,
                                   const Vec3<T>& angular_velocity, const Vec3<T>& acceleration,
                                   const Vec3<T>& angular_acceleration, const Same<T>& rate,
                                   const SecondEndRates& second,
                                   const std::optional<EndFreeParts<Same<T>>>& free, EndRoot root) {
  const SecondEndChoice<T> which = free ? SecondEndChoice<T>(*free) : SecondEndChoice<T>(root);
  const bool far = side == EndSide::end;
  return second_end_control_pose(s0, s1, reference_point,
                                 far ? Vector3<T>(-velocity) : Vector3<T>(velocity),
                                 far ? Vector3<T>(-angular_velocity) : Vector3<T>(angular_velocity),
                                 acceleration, angular_acceleration, rate, second, which);
}

}  // namespace g4motion::fitting
