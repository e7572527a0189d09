// The fast pose type: an even-grade element of G4 reduced to the 8 coefficients the paper prints.
//
// Mullineux, Cripps & Cross (CAGD 2018), Section 2: the even subalgebra of G4 has basis
// 1, e01, e02, e03, e12, e13, e23, ω (ω = e0123). A pose is printed as the ε⁰ coefficients of
// 1, e12, e13, e23 and the ε¹ coefficients of e01, e02, e03, ω, in the order
//     1, εe01, εe02, εe03, e12, e13, e23, εω        (errata.md, "Algebra and coefficients").
// Writing S = A + ε e0 B with A = s + b12 e12 + b13 e13 + b23 e23 (even in Cl(3)) and
// B = t1 e1 + t2 e2 + t3 e3 + p e123 (odd in Cl(3)), the exact product is
//     S S' = A A' − ε B B' + ε e0 (A B' + B A'),
// since e0 commutes with even and anticommutes with odd elements of Cl(3) and e0² = 1/ε. The
// ε B B' term vanishes as ε → 0 and does not change any transform; dropping it gives the
// 8-coefficient algebra implemented here, which multiplies like a dual quaternion:
//     qa = (s, −b23, b13, −b12),  qd = (p, t1, t2, t3),
//     (qa, qd)(qa', qd') = (qa qa', qa qd' + qd qa')         (Hamilton products).
// The exact Laurent-series multivector (multivector.hpp) checks this reduction in the tests.
//
// Conventions (errata.md): a point maps as P ↦ S̄PS; in a product S_A S_B, S_A acts first;
// R = cos(γ/2) + sin(γ/2)(a1 e23 + a2 e31 + a3 e12) rotates right-handedly through γ about a;
// T = 1 + ½ ε e0 d translates through d; the pose (r, a, γ) is R(a, γ) T(r).
// The rotation as an Eigen (Hamilton, x ↦ q x q*) quaternion is q = conj(qa).
//
// Everything is templated on the scalar (double, ceres::Jet, Boost.Multiprecision) and uses no
// heap allocation.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <ostream>
#include <span>
#include <stdexcept>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "g4motion/algebra/detail/kernels/pose_product.hpp"
#include "g4motion/algebra/eigen_types.hpp"
#include "g4motion/algebra/instruction_set.hpp"
#include "g4motion/algebra/quaternion.hpp"

namespace g4motion {

namespace detail {

// sqrt(machine epsilon) of the scalar type: the switch-over point to Taylor series in the
// exp/log formulas, chosen so that the series (kept to φ⁴) is exact to machine precision.
template <class T>
inline T series_threshold() {
  using std::sqrt;
  return T(sqrt(std::numeric_limits<T>::epsilon()));
}

}  // namespace detail

/// A scalar-plus-pseudoscalar element a + ε b ω of G4 (to leading order), e.g. S̄S.
/// A non-zero one generates the identity transform (paper, Section 2).
template <class T>
struct Pseudoscalar {
  T scalar;  ///< a
  T omega;   ///< b, the coefficient of εω
};

/// Unit quaternion plus translation: x ↦ rotation·x + translation.
template <class T>
struct QuaternionTranslation {
  Eigen::Quaternion<T> rotation;
  Vector3<T> translation;
};

/// A dual quaternion real + η dual (η² = 0) in the common convention: x ↦ q x q* + t with
/// real = q and dual = ½ t q. Composition: (B after A) = B·A.
template <class T>
struct DualQuaternion {
  Eigen::Quaternion<T> real;
  Eigen::Quaternion<T> dual;
};

/// Pose as in Section 6 of the paper: position r of the reference point, unit axis a, angle γ.
template <class T>
struct PositionAxisAngle {
  Vector3<T> position;
  Vector3<T> axis;   ///< unit; (0,0,1) when the rotation is the identity (see axis_defined)
  T angle;           ///< in [0, 2π]: γ > π exactly when the pose's scalar part is negative
  bool axis_defined; ///< false when sin(γ/2) = 0, where any axis gives the same pose
};

/// An even-grade element of G4 in the paper's 8-coefficient form (see the file comment).
template <class T>
class Pose {
 public:
  /// Coefficient indices, in the paper's printing order.
  enum Index { kScalar = 0, kE01 = 1, kE02 = 2, kE03 = 3, kE12 = 4, kE13 = 5, kE23 = 6, kOmega = 7 };
  static constexpr int kSize = 8;

  /// The identity pose 1.
  Pose() : c_{T(1), T(0), T(0), T(0), T(0), T(0), T(0), T(0)} {}
  /// From the 8 coefficients 1, εe01, εe02, εe03, e12, e13, e23, εω.
  explicit Pose(const std::array<T, 8>& coefficients) : c_(coefficients) {}
  Pose(const T& s, const T& t1, const T& t2, const T& t3, const T& b12, const T& b13,
       const T& b23, const T& p)
      : c_{s, t1, t2, t3, b12, b13, b23, p} {}

  static Pose identity() { return Pose(); }
  static Pose zero() { return Pose(T(0), T(0), T(0), T(0), T(0), T(0), T(0), T(0)); }

  /// Rotation through `angle` (right-handed) about the unit `axis` through the origin: eq. (3)
  /// with 2θ = angle.
  static Pose rotation(const Vector3<T>& axis, const T& angle) {
    using std::cos;
    using std::sin;
    const T c = cos(angle / T(2));
    const T s = sin(angle / T(2));
    return Pose(c, T(0), T(0), T(0), s * axis.z(), -s * axis.y(), s * axis.x(), T(0));
  }
  /// Translation through d: T = 1 + ½ ε e0 d (eq. (4) with u = d/2).
  static Pose translation(const Vector3<T>& d) {
    return Pose(T(1), d.x() / T(2), d.y() / T(2), d.z() / T(2), T(0), T(0), T(0), T(0));
  }
  /// The pose (r, a, γ) of Section 6: rotate about the origin, then move the reference point to r,
  /// S = R(a, γ) T(r) = c + s b + ε e0 (c u − s a×u) + ε s (a·u) ω with u = r/2 (errata.md).
  /// The axis must be unit (it is not normalized here; see normalized_axis()).
  static Pose from_position_axis_angle(const Vector3<T>& r, const Vector3<T>& axis,
                                       const T& angle) {
    return rotation(axis, angle) * translation(r);
  }
  /// Rotation q (x ↦ q x q*) followed by translation t.
  static Pose from_quaternion_translation(const Eigen::Quaternion<T>& q, const Vector3<T>& t) {
    const Quaternion<T> qa{q.w(), -q.x(), -q.y(), -q.z()};
    const Quaternion<T> qd = qa * (pure_quaternion(t) * T(0.5));
    return from_quats(qa, qd);
  }
  static Pose from_isometry(const Eigen::Transform<T, 3, Eigen::Isometry>& iso) {
    const Matrix3<T> r = iso.linear();
    return from_quaternion_translation(Eigen::Quaternion<T>(r), iso.translation());
  }
  /// From a rigid 4×4 homogeneous matrix; throws std::invalid_argument if it is not one
  /// (rotation block orthonormal with det +1 and last row (0,0,0,1), to `tolerance`).
  static Pose from_matrix(const Matrix4<T>& m, double tolerance = 1e-9) {
    using std::abs;
    const Matrix3<T> r = m.template topLeftCorner<3, 3>();
    const Matrix3<T> defect = r.transpose() * r - Matrix3<T>::Identity();
    T worst(0);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) worst = std::max<T>(worst, abs(defect(i, j)));
    for (int j = 0; j < 3; ++j) worst = std::max<T>(worst, abs(m(3, j)));
    worst = std::max<T>(worst, abs(m(3, 3) - T(1)));
    if (!(worst <= T(tolerance)) || !(r.determinant() > T(0)))
      throw std::invalid_argument("Pose::from_matrix: not a rigid-body (rotation + translation) matrix");
    return from_quaternion_translation(Eigen::Quaternion<T>(r), m.template topRightCorner<3, 1>());
  }
  /// From a dual quaternion in the common convention (see DualQuaternion).
  static Pose from_dual_quaternion(const DualQuaternion<T>& dq) {
    const Quaternion<T> qa{dq.real.w(), -dq.real.x(), -dq.real.y(), -dq.real.z()};
    const Quaternion<T> qd{-dq.dual.w(), dq.dual.x(), dq.dual.y(), dq.dual.z()};
    return from_quats(qa, qd);
  }

  // ---- coefficients -------------------------------------------------------------------------
  const std::array<T, 8>& coefficients() const { return c_; }
  std::array<T, 8>& coefficients() { return c_; }
  const T& operator[](int i) const { return c_[static_cast<std::size_t>(i)]; }
  T& operator[](int i) { return c_[static_cast<std::size_t>(i)]; }
  const T& scalar() const { return c_[kScalar]; }
  const T& e01() const { return c_[kE01]; }
  const T& e02() const { return c_[kE02]; }
  const T& e03() const { return c_[kE03]; }
  const T& e12() const { return c_[kE12]; }
  const T& e13() const { return c_[kE13]; }
  const T& e23() const { return c_[kE23]; }
  const T& omega() const { return c_[kOmega]; }

  /// The rotational (real) quaternion qa and the dual quaternion qd of the file comment.
  Quaternion<T> real_quat() const { return {c_[0], -c_[6], c_[5], -c_[4]}; }
  Quaternion<T> dual_quat() const { return {c_[7], c_[1], c_[2], c_[3]}; }
  static Pose from_quats(const Quaternion<T>& qa, const Quaternion<T>& qd) {
    return Pose(qa.w, qd.x, qd.y, qd.z, -qa.z, qa.y, -qa.x, qd.w);
  }

  // ---- algebra ------------------------------------------------------------------------------
  /// Geometric product, reduced as ε → 0 (file comment). S_A * S_B: S_A acts first.
  G4MOTION_DETAIL_INLINE_DISPATCH friend Pose operator*(const Pose& a, const Pose& b) {
    if constexpr (std::is_same_v<T, double>) {
      return product_with(best_instruction_set(), a, b);
    } else {
      return product_generic(a, b);
    }
  }
  /// The product of doubles by one particular kernel (which must be supported; see
  /// instruction_set_supported). operator* uses the fastest one.
  G4MOTION_DETAIL_INLINE_DISPATCH static Pose product_with(InstructionSet kernel, const Pose& a, const Pose& b)
    requires std::is_same_v<T, double>
  {
    Pose out{Uninitialized{}};  // one named result in every branch, so that it is elided
    switch (kernel) {
#if G4MOTION_HAVE_VECTOR_EXTENSIONS
      case InstructionSet::avx512:
        detail::kernels::pose_product_avx512(a.c_.data(), b.c_.data(), out.c_.data());
        break;
      case InstructionSet::avx2_fma:
        detail::kernels::pose_product_avx2(a.c_.data(), b.c_.data(), out.c_.data());
        break;
#else
      case InstructionSet::avx512:
      case InstructionSet::avx2_fma:
#endif
      case InstructionSet::generic:
        out = product_generic(a, b);
        break;
    }
    return out;
  }
  /// The same product written out coefficient by coefficient (any scalar type).
  static Pose product_generic(const Pose& a, const Pose& b) {
    const T& as = a.c_[0]; const T& at1 = a.c_[1]; const T& at2 = a.c_[2]; const T& at3 = a.c_[3];
    const T& a12 = a.c_[4]; const T& a13 = a.c_[5]; const T& a23 = a.c_[6]; const T& ap = a.c_[7];
    const T& bs = b.c_[0]; const T& bt1 = b.c_[1]; const T& bt2 = b.c_[2]; const T& bt3 = b.c_[3];
    const T& b12 = b.c_[4]; const T& b13 = b.c_[5]; const T& b23 = b.c_[6]; const T& bp = b.c_[7];
    // Real part A A' (quaternion qa = (s, −b23, b13, −b12)); written out in blade terms.
    const T s = as * bs - a12 * b12 - a13 * b13 - a23 * b23;
    const T r12 = as * b12 + a12 * bs - a13 * b23 + a23 * b13;
    const T r13 = as * b13 + a13 * bs + a12 * b23 - a23 * b12;
    const T r23 = as * b23 + a23 * bs - a12 * b13 + a13 * b12;
    // Dual part A B' + B A' (qd = (p, t1, t2, t3)).
    const T p = as * bp + ap * bs + a12 * bt3 - a13 * bt2 + a23 * bt1 + at3 * b12 - at2 * b13 +
                at1 * b23;
    const T t1 = as * bt1 + at1 * bs + a12 * bt2 + a13 * bt3 - a23 * bp - at2 * b12 -
                 at3 * b13 - ap * b23;
    const T t2 = as * bt2 + at2 * bs - a12 * bt1 + a23 * bt3 + a13 * bp + at1 * b12 -
                 at3 * b23 + ap * b13;
    const T t3 = as * bt3 + at3 * bs - a13 * bt1 - a23 * bt2 - a12 * bp + at1 * b13 +
                 at2 * b23 - ap * b12;
    return Pose(s, t1, t2, t3, r12, r13, r23, p);
  }
  Pose& operator*=(const Pose& b) { return *this = *this * b; }
  friend Pose operator+(Pose a, const Pose& b) {
    for (int i = 0; i < 8; ++i) a.c_[i] += b.c_[i];
    return a;
  }
  friend Pose operator-(Pose a, const Pose& b) {
    for (int i = 0; i < 8; ++i) a.c_[i] -= b.c_[i];
    return a;
  }
  friend Pose operator-(Pose a) {
    for (auto& x : a.c_) x = -x;
    return a;
  }
  friend Pose operator*(Pose a, const T& k) {
    for (auto& x : a.c_) x *= k;
    return a;
  }
  friend Pose operator*(const T& k, Pose a) { return a * k; }
  friend Pose operator/(Pose a, const T& k) {
    for (auto& x : a.c_) x /= k;
    return a;
  }
  Pose& operator+=(const Pose& b) { return *this = *this + b; }
  Pose& operator-=(const Pose& b) { return *this = *this - b; }
  /// Multiply by a pseudoscalar a + εbω (commutes with every even element).
  friend Pose operator*(const Pose& x, const Pseudoscalar<T>& l) {
    const Quaternion<T> qa = x.real_quat();
    const Quaternion<T> qd = x.dual_quat();
    return from_quats(qa * l.scalar, qa * l.omega + qd * l.scalar);
  }
  friend bool operator==(const Pose& a, const Pose& b) { return a.c_ == b.c_; }

  /// The reverse S̄: bivectors change sign, 1 and ω do not.
  Pose reverse() const { return Pose(c_[0], -c_[1], -c_[2], -c_[3], -c_[4], -c_[5], -c_[6], c_[7]); }

  /// The norm S̄S = |qa|² + ε·2(qa·qd) ω, a pseudoscalar (to leading order). "Norm" as for dual
  /// quaternions; the word "weight" is kept for w(P), the e0 coefficient of a point (Section 2).
  Pseudoscalar<T> norm() const {
    const Quaternion<T> qa = real_quat();
    return {dot(qa, qa), T(2) * dot(qa, dual_quat())};
  }
  /// S divided by the pseudoscalar square root of S̄S, so that S̄S = 1 to leading order (paper,
  /// Section 2). The transform is unchanged. Throws std::domain_error if the rotational part is 0.
  Pose normalized() const {
    using std::sqrt;
    const Pseudoscalar<T> w = norm();
    if (!(w.scalar > T(0))) throw std::domain_error("Pose::normalized: the pose has zero norm S̄S");
    const T root = sqrt(w.scalar);
    // (√a + ε b/(2√a) ω)⁻¹ = 1/√a − ε b/(2 a √a) ω.
    return *this * Pseudoscalar<T>{T(1) / root, -w.omega / (T(2) * w.scalar * root)};
  }

  // ---- action on points ---------------------------------------------------------------------
  /// Leading order of S̄PS for P = W e0 + X e1 + Y e2 + Z e3 given as (X, Y, Z, W): with
  /// qa = (w, v), the e1..e3 part is conj(qa) x qa + 2W vec(conj(qa) qd), the e0 part |qa|² W.
  Vector4<T> act(const Vector4<T>& p) const { return sandwich(*this, p, *this); }
  /// The Cartesian point that S̄PS gives for the Cartesian point x (w(P) = 1).
  Vector3<T> transform_point(const Vector3<T>& x) const {
    const Quaternion<T> qa = real_quat();
    const Quaternion<T> qd = dual_quat();
    const T n = dot(qa, qa);
    const Vector3<T> v(qa.x, qa.y, qa.z);
    // conj(qa) x qa = (w² − v·v) x + 2(v·x) v − 2w (v × x)
    const Vector3<T> rotated =
        (qa.w * qa.w - v.dot(v)) * x + (T(2) * v.dot(x)) * v - (T(2) * qa.w) * v.cross(x);
    const Vector3<T> moved = vector_part(conjugate(qa) * qd);
    return (rotated + T(2) * moved) / n;
  }
  /// The translation part: where the origin goes.
  Vector3<T> translation_part() const {
    const Quaternion<T> qa = real_quat();
    return T(2) * vector_part(conjugate(qa) * dual_quat()) / dot(qa, qa);
  }

  // ---- conversions --------------------------------------------------------------------------
  /// Rotation (unit quaternion, x ↦ q x q*) and translation of the transform.
  QuaternionTranslation<T> to_quaternion_translation() const {
    const Quaternion<T> qa = real_quat();
    using std::sqrt;
    const T n = sqrt(dot(qa, qa));
    return {Eigen::Quaternion<T>(qa.w / n, -qa.x / n, -qa.y / n, -qa.z / n), translation_part()};
  }
  Matrix3<T> rotation_matrix() const {
    const Quaternion<T> qa = real_quat();
    const T n = dot(qa, qa);
    const T w = qa.w, x = -qa.x, y = -qa.y, z = -qa.z;  // Eigen quaternion (unnormalized)
    Matrix3<T> r;
    r << w * w + x * x - y * y - z * z, T(2) * (x * y - w * z), T(2) * (x * z + w * y),
        T(2) * (x * y + w * z), w * w - x * x + y * y - z * z, T(2) * (y * z - w * x),
        T(2) * (x * z - w * y), T(2) * (y * z + w * x), w * w - x * x - y * y + z * z;
    return r / n;
  }
  Eigen::Transform<T, 3, Eigen::Isometry> to_isometry() const {
    Eigen::Transform<T, 3, Eigen::Isometry> iso = Eigen::Transform<T, 3, Eigen::Isometry>::Identity();
    iso.linear() = rotation_matrix();
    iso.translation() = translation_part();
    return iso;
  }
  Matrix4<T> to_matrix() const { return to_isometry().matrix(); }
  /// Dual quaternion in the common convention; for a unit pose it is a unit dual quaternion.
  DualQuaternion<T> to_dual_quaternion() const {
    const Quaternion<T> qa = real_quat();
    const Quaternion<T> qd = dual_quat();
    return {Eigen::Quaternion<T>(qa.w, -qa.x, -qa.y, -qa.z),
            Eigen::Quaternion<T>(-qd.w, qd.x, qd.y, qd.z)};
  }
  /// (r, a, γ) of the transform, with the sign convention of errata.md: the pose's sign is that
  /// of cos(γ/2), so γ ∈ [0, 2π] and sin(γ/2) ≥ 0 (a pose built with a negative angle comes back
  /// with the opposite axis and a positive angle). At the identity rotation the axis is undefined:
  /// axis_defined is false and the axis (0, 0, 1) is returned.
  PositionAxisAngle<T> to_position_axis_angle() const {
    using std::atan2;
    using std::sqrt;
    const Quaternion<T> qa = real_quat();
    const Vector3<T> v(-qa.x, -qa.y, -qa.z);  // sin(γ/2)·a times |qa|
    const T sn = sqrt(v.dot(v));
    PositionAxisAngle<T> out;
    out.position = translation_part();
    out.angle = T(2) * atan2(sn, qa.w);
    out.axis_defined = sn > T(0);
    out.axis = out.axis_defined ? Vector3<T>(v / sn) : Vector3<T>(T(0), T(0), T(1));
    return out;
  }

  bool is_finite() const {
    using std::isfinite;
    for (const T& x : c_)
      if (!isfinite(x)) return false;
    return true;
  }

  template <class U>
  Pose<U> cast() const {
    return Pose<U>(U(c_[0]), U(c_[1]), U(c_[2]), U(c_[3]), U(c_[4]), U(c_[5]), U(c_[6]), U(c_[7]));
  }

  /// Symmetric point product ½(ŪPV + V̄PU) to leading order (Lemma 2.1: a vector; Lemma 2.4(ii):
  /// its weight is W·(qa_U·qa_V)). P = (X, Y, Z, W). Returns (X', Y', Z', W').
  friend Vector4<T> sandwich(const Pose& u, const Vector4<T>& p, const Pose& v) {
    const Quaternion<T> au = u.real_quat();
    const Quaternion<T> av = v.real_quat();
    const Quaternion<T> du = u.dual_quat();
    const Quaternion<T> dv = v.dual_quat();
    const Vector3<T> x = p.template head<3>();
    const T& w = p.w();
    const Vector3<T> rot = vector_part(conjugate(au) * pure_quaternion(x) * av);
    const Vector3<T> tr = vector_part(conjugate(au) * dv + conjugate(av) * du);
    Vector4<T> out;
    out.template head<3>() = rot + w * tr;
    out.w() = w * dot(au, av);
    return out;
  }

 private:
  struct Uninitialized {};
  explicit Pose(Uninitialized) {}
  std::array<T, 8> c_;
};

/// Reverse, as a free function.
template <class T>
Pose<T> reverse(const Pose<T>& s) {
  return s.reverse();
}

/// Normalize an axis; throws std::invalid_argument for a zero (or non-finite) axis.
template <class T>
Vector3<T> normalized_axis(const Vector3<T>& a) {
  using std::sqrt;
  const T n = sqrt(a.dot(a));
  if (!(n > T(0)) || !(n < T(std::numeric_limits<double>::infinity())))
    throw std::invalid_argument("axis must be a non-zero finite vector");
  return a / n;
}
/// The same for an Eigen expression of a 3-vector (a + b, Vector3d::UnitX(), ...).
template <class D>
  requires std::is_base_of_v<Eigen::MatrixBase<D>, D>
Vector3<typename D::Scalar> normalized_axis(const Eigen::MatrixBase<D>& a) {
  return normalized_axis(Vector3<typename D::Scalar>(a));
}

// ---- exp and log (screw motions) --------------------------------------------------------------
//
// A bivector B of the even subalgebra (the 6 coefficients εe01, εe02, εe03, e12, e13, e23; the
// scalar and εω coefficients zero) generates the screw motion exp(B) = Σ Bᵏ/k!. In the
// dual-quaternion view B = ξr + η ξd with pure quaternions, φ = |ξr| (half the rotation angle):
//   exp(B) = (cos φ + sinc φ ξr) + η(−sinc φ (ξr·ξd) + sinc φ ξd + κ(φ)(ξr·ξd) ξr),
//   κ(φ) = (cos φ − sinc φ)/φ²,
// which follows from exp(x + ηy) = exp(x) + η Dexp(x)[y] and Dexp(x)[y] = exp(x) y for y ∥ x,
// sinc φ · y for y ⊥ x. Near φ = 0 the Taylor series are used (no division, Jet-safe).

namespace detail {
template <class T>
struct HalfAngleFunctions {
  T cos_phi, sinc_phi, kappa;
};
template <class T>
inline HalfAngleFunctions<T> half_angle_functions(const T& phi2) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (phi2 < series_threshold<T>()) {
    return {T(1) - phi2 / T(2) + phi2 * phi2 / T(24), T(1) - phi2 / T(6) + phi2 * phi2 / T(120),
            T(-1) / T(3) + phi2 / T(30) - phi2 * phi2 / T(840)};
  }
  const T phi = sqrt(phi2);
  const T c = cos(phi);
  const T sc = sin(phi) / phi;
  return {c, sc, (c - sc) / phi2};
}
}  // namespace detail

/// exp of a bivector (the scalar and εω coefficients of `b` must be zero; they are ignored only
/// in the sense that a general element is handled by exp(s + εpω + B) = eˢ(1 + εpω)exp(B)).
template <class T>
Pose<T> exp(const Pose<T>& b) {
  using std::exp;
  const Quaternion<T> xr = b.real_quat();
  const Quaternion<T> xd = b.dual_quat();
  const Vector3<T> r(xr.x, xr.y, xr.z);
  const Vector3<T> d(xd.x, xd.y, xd.z);
  const auto f = detail::half_angle_functions<T>(r.dot(r));
  const T rd = r.dot(d);
  const Quaternion<T> er{f.cos_phi, f.sinc_phi * r.x(), f.sinc_phi * r.y(), f.sinc_phi * r.z()};
  const Vector3<T> dv = f.sinc_phi * d + (f.kappa * rd) * r;
  const Quaternion<T> ed{-f.sinc_phi * rd, dv.x(), dv.y(), dv.z()};
  const Pose<T> screw = Pose<T>::from_quats(er, ed);
  // Scalar and pseudoscalar parts: e^s (1 + ε p ω).
  const T es = exp(xr.w);
  return screw * Pseudoscalar<T>{es, es * xd.w};
}

/// log of a pose: the element L with exp(L) = S. For a unit pose (S̄S = 1) L is a bivector; in
/// general L = log|λ| + B with S = λ exp(B), λ = √(S̄S). Throws std::domain_error at a rotation
/// through 2π (qa = −|qa|), where the screw axis is undefined, or for a zero pose.
template <class T>
Pose<T> log(const Pose<T>& s) {
  using std::atan2;
  using std::log;
  using std::sqrt;
  const Pseudoscalar<T> w = s.norm();
  if (!(w.scalar > T(0))) throw std::domain_error("log: the pose has zero norm S̄S");
  const Pose<T> u = s.normalized();
  const Quaternion<T> qr = u.real_quat();
  const Quaternion<T> qd = u.dual_quat();
  const Vector3<T> v(qr.x, qr.y, qr.z);
  const T v2 = v.dot(v);
  // φ = atan2(|v|, w) ∈ [0, π]; ξr = v / sinc φ.
  T phi2, inv_sinc;
  if (v2 < detail::series_threshold<T>() && qr.w > T(0)) {
    // φ = asin|v| for w > 0: φ/sin φ = 1 + |v|²/6 + 3|v|⁴/40.
    inv_sinc = T(1) + v2 / T(6) + T(3) * v2 * v2 / T(40);
    phi2 = v2 * inv_sinc * inv_sinc;
  } else {
    const T sn = sqrt(v2);
    const T phi = atan2(sn, qr.w);
    if (!(sn > T(1e-300))) throw std::domain_error("log: rotation through 2π has no unique screw");
    inv_sinc = phi / sn;
    phi2 = phi * phi;
  }
  const auto f = detail::half_angle_functions<T>(phi2);
  const Vector3<T> r = inv_sinc * v;
  // From the dual part of exp: qd_w = −sinc φ (ξr·ξd), qd_vec = sinc φ ξd + κ (ξr·ξd) ξr.
  const T rd = -qd.w * inv_sinc;
  const Vector3<T> dvec(qd.x, qd.y, qd.z);
  const Vector3<T> d = (dvec - (f.kappa * rd) * r) * inv_sinc;
  const Pose<T> screw = Pose<T>::from_quats({T(0), r.x(), r.y(), r.z()}, {T(0), d.x(), d.y(), d.z()});
  // log λ = log √a + ε (b/(2a)) ω for λ = √a + ε b/(2√a) ω.
  Pose<T> out = screw;
  out[Pose<T>::kScalar] = log(w.scalar) / T(2);
  out[Pose<T>::kOmega] = w.omega / (T(2) * w.scalar);
  return out;
}

/// S^t = exp(t log S): the power used by the slerp U(ŪV)^t of Section 3.
template <class T>
Pose<T> pow(const Pose<T>& s, const T& t) {
  return exp(log(s) * t);
}

/// Slerp between two poses (Section 3): U(ŪV)^t. S(0) = U and S(1) = (ŪU)V.
template <class T>
Pose<T> slerp(const Pose<T>& u, const Pose<T>& v, const T& t) {
  return u * pow(u.reverse() * v, t);
}

// ---- batched point transforms -----------------------------------------------------------------

/// A pose turned into a 3×4 matrix once, to move many points (Klein-style batching).
template <class T>
struct PointTransform {
  Matrix3<T> rotation;
  Vector3<T> translation;
  explicit PointTransform(const Pose<T>& s)
      : rotation(s.rotation_matrix()), translation(s.translation_part()) {}
  Vector3<T> operator()(const Vector3<T>& x) const { return rotation * x + translation; }
};

/// out[i] = the Cartesian point S̄ P_i S for every in[i]. Throws std::invalid_argument when the
/// spans differ in size. No allocation.
template <class T>
void transform_points(const Pose<T>& s, std::span<const Vector3<T>> in, std::span<Vector3<T>> out) {
  if (in.size() != out.size())
    throw std::invalid_argument("transform_points: input and output sizes differ");
  const PointTransform<T> f(s);
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = f(in[i]);
}

// ---- rates: derivatives of the action ---------------------------------------------------------

/// Velocity of the body point x (body coordinates) under a motion with S(t) = s, S'(t) = ds.
/// The homogeneous image H = S̄PS is quadratic in S, so H' = 2·½(S̄PS' + S̄'PS) = 2 sandwich(S,P,S')
/// (the idea behind eq. (8)); the Cartesian velocity is (H'_xyz − y H'_w)/H_w. Valid for the
/// unnormalized additive combinations whose norm S̄S varies.
template <class T>
Vector3<T> point_velocity(const Pose<T>& s, const Pose<T>& ds,
                          const std::type_identity_t<Vector3<T>>& x) {
  Vector4<T> p;
  p << x, T(1);
  const Vector4<T> h = sandwich(s, p, s);
  const Vector4<T> dh = T(2) * sandwich(s, p, ds);
  const Vector3<T> y = h.template head<3>() / h.w();
  return (dh.template head<3>() - y * dh.w()) / h.w();
}

/// World-frame angular velocity Ω with respect to the parameter: with the rotation quaternion
/// q = conj(qa) (x ↦ q x q*), Ω = 2 vec(q' q*)/|q|² = 2 vec(conj(qa') qa)/|qa|².
template <class T>
Vector3<T> angular_velocity_world(const Pose<T>& s, const Pose<T>& ds) {
  const Quaternion<T> qa = s.real_quat();
  return T(2) * vector_part(conjugate(ds.real_quat()) * qa) / dot(qa, qa);
}

/// Body-frame angular velocity: 2 vec(q* q')/|q|² = 2 vec(qa conj(qa'))/|qa|².
template <class T>
Vector3<T> angular_velocity_body(const Pose<T>& s, const Pose<T>& ds) {
  const Quaternion<T> qa = s.real_quat();
  return T(2) * vector_part(qa * conjugate(ds.real_quat())) / dot(qa, qa);
}

/// Paper-style printing: 0.782 + 0.167εe01 + ... (all 8 coefficients).
template <class T>
std::ostream& operator<<(std::ostream& os, const Pose<T>& s) {
  static const char* const names[8] = {"", "εe01", "εe02", "εe03", "e12", "e13", "e23", "εω"};
  for (int i = 0; i < 8; ++i) {
    if (i > 0) os << (s[i] < T(0) ? " - " : " + ");
    os << (i > 0 && s[i] < T(0) ? T(-s[i]) : s[i]) << names[i];
  }
  return os;
}

}  // namespace g4motion
