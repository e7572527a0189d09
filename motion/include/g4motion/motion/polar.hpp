// The polar decomposition of a 3×3 matrix curve F(t) with the exact derivatives of its rotation
// factor, and the pose S(t) (with S′, S″) of a frame given by a rotation matrix and a translation:
// what the matrix methods share (matrix_blend.hpp: F = the Bernstein blend of rotations;
// projected_hermite.hpp: F = A J, the Hermite interpolant weighted by the body's second moment).
//
// Polar decomposition F = R P (R ∈ SO(3), P symmetric) by the SVD: R is the rotation nearest to F
// in the Frobenius norm, smooth in F where (tr P)·1 − P is invertible. Its derivatives are exact:
// from R′ = R W, the axial vectors of W and W′ solve ((tr P) 1 − P) x = axial(...) with one
// factorization; the pose of the frame (R, p) and its S′, S″ follow through the quaternion of R.
// The derivation is papers/mullineux2018/polar_derivatives.md.
//
// Scalar = double (the SVD). No heap allocation (fixed-size Eigen matrices).
#pragma once

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "g4motion/algebra/eigen_types.hpp"
#include "g4motion/algebra/pose.hpp"
#include "g4motion/algebra/quaternion.hpp"
#include "g4motion/motion/common.hpp"

namespace g4motion {

/// The axial vector w of a skew matrix k = [w]×, read as (k21, k02, k10).
inline Vector3<double> axial_vector(const Matrix3<double>& k) {
  return Vector3<double>(k(2, 1), k(0, 2), k(1, 0));
}

/// The skew matrix [w]× with [w]× x = w × x.
inline Matrix3<double> skew_matrix(const Vector3<double>& w) {
  Matrix3<double> wx;
  wx << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return wx;
}

/// F = R P at one parameter and the derivatives of R (papers/mullineux2018/polar_derivatives.md,
/// section 2).
struct PolarDecomposition {
  Matrix3<double> rotation;         ///< R, the rotation nearest to F
  Matrix3<double> stretch;          ///< P = Rᵀ F, symmetric
  Matrix3<double> w;                ///< W = Rᵀ R′ = [ω_b]× (zero for order 0)
  Vector3<double> omega_body;       ///< ω_b (zero for order 0)
  Vector3<double> omega_body_rate;  ///< ω_b′ = axial(W′) (zero below order 2)
};

/// The polar decomposition of f and, for order ≥ 1, the derivatives of its rotation factor along
/// the curve with F′ = df (and, for order 2, F″ = ddf; ignored below). Where (tr P) 1 − P is
/// singular the projection is not differentiable and the rates are not finite.
inline PolarDecomposition polar_decomposition(const Matrix3<double>& f, const Matrix3<double>& df,
                                              const Matrix3<double>& ddf, int order) {
  using M3 = Matrix3<double>;
  using V3 = Vector3<double>;
  PolarDecomposition s;
  Eigen::JacobiSVD<M3> svd(f, Eigen::ComputeFullU | Eigen::ComputeFullV);
  M3 d = M3::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  s.rotation = svd.matrixU() * d * svd.matrixV().transpose();
  M3 p = s.rotation.transpose() * f;
  p = (0.5 * (p + p.transpose())).eval();
  s.stretch = p;
  s.w = M3::Zero();
  s.omega_body = V3::Zero();
  s.omega_body_rate = V3::Zero();
  if (order < 1) return s;
  // Rᵀ F′ − F′ᵀ R = W P + P W: axial vector ((tr P) 1 − P) ω_b.
  const M3 k = s.rotation.transpose() * df - df.transpose() * s.rotation;
  const auto lu = (p.trace() * M3::Identity() - p).fullPivLu();
  const V3 wb = lu.solve(axial_vector(k));
  const M3 wx = skew_matrix(wb);
  s.w = wx;
  s.omega_body = wb;
  if (order >= 2) {
    // P′ = Rᵀ F′ − W P (symmetric); M = Rᵀ F″ − W² P − 2 W P′ = W′ P + P″.
    M3 dp = s.rotation.transpose() * df - wx * p;
    dp = (0.5 * (dp + dp.transpose())).eval();
    const M3 m = s.rotation.transpose() * ddf - wx * wx * p - 2.0 * wx * dp;
    s.omega_body_rate = lu.solve(axial_vector(m - m.transpose()));
  }
  return s;
}

/// The unit pose of the frame x ↦ R x + p (the quaternion's sign is Eigen's).
inline Pose<double> frame_pose(const Matrix3<double>& rotation,
                               const Vector3<double>& translation) {
  return Pose<double>::from_quaternion_translation(Eigen::Quaterniond(rotation), translation);
}

/// {S, S′, S″} of the frame (R, p) with body angular velocity ω_b (R′ = R [ω_b]×), its rate ω_b′,
/// and p′, p″ (papers/mullineux2018/polar_derivatives.md, section 3).
inline PoseDerivatives<double> frame_pose_derivatives(
    const Matrix3<double>& rotation, const Vector3<double>& omega_body,
    const Vector3<double>& omega_body_rate, const Vector3<double>& translation,
    const Vector3<double>& translation_rate, const Vector3<double>& translation_acceleration) {
  PoseDerivatives<double> out;
  const Eigen::Quaterniond qe(rotation);
  out.pose = Pose<double>::from_quaternion_translation(qe, translation);
  const Quaternion<double> q{qe.w(), qe.x(), qe.y(), qe.z()};
  const Quaternion<double> wb = pure_quaternion(omega_body);
  const Quaternion<double> dwb = pure_quaternion(omega_body_rate);
  const Quaternion<double> dq = (q * wb) * 0.5;
  const Quaternion<double> ddq = (dq * wb + q * dwb) * 0.5;
  const Quaternion<double> qa = conjugate(q), dqa = conjugate(dq), ddqa = conjugate(ddq);
  const Quaternion<double> hp = pure_quaternion(translation) * 0.5;
  const Quaternion<double> dhp = pure_quaternion(translation_rate) * 0.5;
  const Quaternion<double> ddhp = pure_quaternion(translation_acceleration) * 0.5;
  out.first = Pose<double>::from_quats(dqa, dqa * hp + qa * dhp);
  out.second = Pose<double>::from_quats(ddqa, ddqa * hp + (dqa * dhp) * 2.0 + qa * ddhp);
  return out;
}

/// What the matrix methods share (matrix_blend.hpp, projected_hermite.hpp), for Derived = the
/// motion, which defines evaluate(t) and evaluate_with_derivatives(t) and names itself in kName:
/// the control poses and the domain (checked as for a Bézier motion, common.hpp), unit poses, and
/// derivative(t, order) — evaluate(t) for order 0, evaluate_with_derivatives(t).first and .second
/// for orders 1 and 2, std::invalid_argument ("<kName>::derivative: ...") for other orders.
template <class Derived>
class FrameMotion {
 public:
  using Scalar = double;
  using V3 = Vector3<double>;
  using M3 = Matrix3<double>;
  /// The highest derivative order derivative() supports (concepts.hpp).
  static constexpr int kMaxDerivativeOrder = 2;

  const std::vector<Pose<double>>& control_poses() const { return poses_; }
  double t0() const { return t0_; }
  double t1() const { return t1_; }
  Pose<double> operator()(double t) const { return self().evaluate(t); }

  /// d^k S/dt^k for 0 ≤ k ≤ 2, exact; std::invalid_argument for other orders.
  Pose<double> derivative(double t, int order = 1) const {
    switch (order) {
      case 0:
        return self().evaluate(t);
      case 1:
        return self().evaluate_with_derivatives(t).first;
      case 2:
        return self().evaluate_with_derivatives(t).second;
      default: {
        const std::string name = std::string(Derived::kName) + "::derivative";
        motion_detail::check_order(order, name.c_str());
        throw std::invalid_argument(name + ": orders above 2 are not supported");
      }
    }
  }

  /// 1: the motion is made of unit poses.
  double reference_norm() const { return 1.0; }

 protected:
  /// Throws std::invalid_argument for fewer than 2 poses, degree > kMaxDegree or t1 ≤ t0.
  FrameMotion(std::vector<Pose<double>> control_poses, double t0, double t1)
      : poses_(std::move(control_poses)), t0_(t0), t1_(t1) {
    motion_detail::check_control_polygon(poses_.size(), t0_, t1_, Derived::kName);
  }

  std::vector<Pose<double>> poses_;
  double t0_, t1_;

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace g4motion
