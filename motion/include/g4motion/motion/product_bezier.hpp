// Product Bézier motions on SO(3) × R³ (the `product_bezier` comparison method): the
// rotation and the path of one body point — the reference point r (body coordinates) — are
// interpolated separately, as in the classical "quaternion plus position" curves:
//   • the rotation by the multiplicative de Casteljau tableau of unit quaternions, each entry
//     U(ŪV)^u (quaternion slerp), here on rotation-only poses (a pose with zero dual part is a
//     unit quaternion, and pose.hpp's slerp on it is quaternion slerp; slerp.hpp does the same on
//     whole poses, Mullineux, Cripps & Cross 2018, Section 3);
//   • the world position p(t) of the reference point by the polynomial Bézier curve of the control
//     points p_i (the additive de Casteljau tableau of eqs. (5)–(6), on points).
// The pose S(t) is then the rotation R(t) about the origin followed by the translation that takes
// R(t)·r to p(t): S(t) = R(t)·T(p(t) − R(t)r) (the file comment of pose.hpp: S_A S_B applies S_A
// first), a unit pose whose body origin follows from the reference point and the rotation.
//
// Control poses. The motion is built from n + 1 control poses S_i and r: each is normalized
// (S_i/√(S̄_i S_i)); R_i is its rotational part, with the sign as given (S and −S give different
// rotation tableaux, as for the slerp motion), and p_i = S̄_i r S_i is where it puts the reference
// point. So S(t0) and S(t1) are the normalized end control poses.
//
// Frame changes (invariance.hpp). A change of world frame S_i ↦ S_i G acts on the rotations by a
// common factor on the same side in every slerp, and on the points by a rigid map, which commutes
// with Bézier combinations: S(t) ↦ S(t) G. A change of body frame S_i ↦ G S_i changes the body
// coordinates of the reference point to G⁻¹(r) (the same material point); the product structure
// depends on which material point is followed, so map_control_poses() carries the reference point
// along (carried_reference_point()), and then S(t) ↦ G S(t). Both are exact for unit G up to
// rounding (the contract test checks it).
//
// Derivatives are exact: the tableaux are evaluated on nested dual numbers (tableau_motion.hpp,
// shared with slerp.hpp). No heap in evaluation (stack buffers of kMaxDegree + 1 entries).
#pragma once

#include <array>
#include <cstddef>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/common.hpp"
#include "g4motion/motion/concepts.hpp"
#include "g4motion/motion/dual.hpp"
#include "g4motion/motion/tableau_motion.hpp"

namespace g4motion {

/// A product Bézier motion of degree n ≥ 1 (n + 1 control poses) on [t0, t1] following the body
/// point `reference_point`; a ControlPoseMotion (concepts.hpp) with derivatives up to order 3.
/// evaluate(t) is S(t) of the file comment; it throws std::domain_error where some R̄_i R_{i+1} of
/// the rotation tableau is a rotation through 2π (log undefined).
template <class T>
class ProductBezierMotion : public motion_detail::TableauMotion<ProductBezierMotion<T>, T> {
 public:
  static constexpr motion_detail::MotionNames kNames{"ProductBezierMotion",
                                                     "ProductBezierMotion::derivative"};

  /// The checks of TableauMotion (tableau_motion.hpp).
  ProductBezierMotion(std::vector<Pose<T>> control_poses, const Vector3<T>& reference_point,
                      T t0 = T(0), T t1 = T(1))
      : ProductBezierMotion::TableauMotion(std::move(control_poses), t0, t1),
        reference_(reference_point) {
    rotations_.reserve(this->unit_control_poses().size());
    points_.reserve(this->unit_control_poses().size());
    for (const Pose<T>& u : this->unit_control_poses()) {
      rotations_.push_back(rotation_part(u));
      points_.push_back(u.transform_point(reference_));
    }
  }

  /// The rotational part of a pose: the same 1, e12, e13, e23 coefficients, zero dual part (a
  /// rotation about the origin; S = rotation_part(S)·T(where S takes the origin)).
  static Pose<T> rotation_part(const Pose<T>& s) {
    return Pose<T>(s[0], T(0), T(0), T(0), s[4], s[5], s[6], T(0));
  }
  /// The unit pose with the rotation of the rotation-only unit pose `rotation` that takes the
  /// body point `body_point` to the world point `position`: rotation·T(position − rotation(r)).
  template <class S>
  static Pose<S> pose_from(const Pose<S>& rotation,
                           const std::type_identity_t<Vector3<S>>& position,
                           const std::type_identity_t<Vector3<S>>& body_point) {
    const Vector3<S> d = position - rotation.transform_point(body_point);
    return rotation * Pose<S>::translation(d);
  }

  /// The reference point r in body coordinates.
  const Vector3<T>& reference_point() const { return reference_; }
  /// The control rotations R_i (rotation-only unit poses) and control points p_i.
  const std::vector<Pose<T>>& control_rotations() const { return rotations_; }
  const std::vector<Vector3<T>>& control_points() const { return points_; }
  /// The motion with f applied to every control pose and the reference point carried by f
  /// (carried_reference_point); same domain.
  template <class F>
  ProductBezierMotion map_control_poses(F f) const {
    return ProductBezierMotion(motion_detail::mapped_poses(this->control_poses(), f),
                               carried_reference_point(f), this->t0(), this->t1());
  }

  /// Where a map of poses f(X) = λ L X R (λ ≠ 0; a change of body frame L and of world frame R,
  /// invariance.hpp) takes the reference point: the body coordinates L⁻¹(r) of the same material
  /// point. Found without knowing L: f(X) f(1)⁻¹ = L X L⁻¹ (normalized), and for X a rotation
  /// about r that is a rotation about L⁻¹(r); its fixed point c solves (I − R_Y) c = d_Y for
  /// Y: x ↦ R_Y x + d_Y. Two probes (quarter turns about the x and y directions through r) fix c
  /// by the 3×3 normal equations Σ (I − R_Y)ᵀ(I − R_Y) c = Σ (I − R_Y)ᵀ d_Y, whose matrix is
  /// diag(2, 2, 4) rotated (well conditioned). For a world change alone (L = 1) c = r.
  template <class F>
  Vector3<T> carried_reference_point(F f) const {
    const Pose<T> inverse_image_of_one = f(Pose<T>::identity()).normalized().reverse();
    const T quarter = T(std::numbers::pi / 2);
    const Pose<T> to_origin = Pose<T>::translation(Vector3<T>(-reference_));
    const Pose<T> back = Pose<T>::translation(reference_);
    Matrix3<T> a = Matrix3<T>::Zero();
    Vector3<T> b = Vector3<T>::Zero();
    for (int probe = 0; probe < 2; ++probe) {
      const Vector3<T> axis = probe == 0 ? Vector3<T>(T(1), T(0), T(0)) : Vector3<T>(T(0), T(1), T(0));
      const Pose<T> x = to_origin * Pose<T>::rotation(axis, quarter) * back;
      const Pose<T> y = f(x).normalized() * inverse_image_of_one;
      const Matrix3<T> m = Matrix3<T>::Identity() - y.rotation_matrix();
      a += m.transpose() * m;
      b += m.transpose() * y.translation_part();
    }
    return a.inverse() * b;
  }

  /// The two tableaux at u (file comment): S(u) from the rotation and the point of the reference.
  template <class S>
  Pose<S> tableau(const S& u) const {
    const int n = this->degree();
    motion_detail::PoseBuffer<S> q;
    std::array<Vector3<S>, kMaxDegree + 1> p;
    for (int i = 0; i <= n; ++i) {
      q[i] = rotations_[i].template cast<S>();
      p[i] = points_[i].template cast<S>();
    }
    const S v = S(1) - u;
    for (int r = 1; r <= n; ++r)
      for (int i = 0; i <= n - r; ++i) {
        q[i] = slerp(q[i], q[i + 1], u);
        p[i] = p[i] * v + p[i + 1] * u;
      }
    return pose_from<S>(q[0], p[0], reference_.template cast<S>());
  }

 private:
  Vector3<T> reference_;
  std::vector<Pose<T>> rotations_;
  std::vector<Vector3<T>> points_;
};

static_assert(ControlPoseMotion<ProductBezierMotion<double>>);
static_assert(ControlPoseMotion<ProductBezierMotion<Dual<double>>>);

}  // namespace g4motion
