// One segment of the Belta–Kumar method (C. Belta and V. Kumar, "An SVD-based
// projection method for interpolation on SE(3)", IEEE Trans. Robotics and Automation 18(3), 2002):
// on [t0, t1], h = t1 − t0, the cubic Hermite interpolant of the 4×4 homogeneous matrices
//     M(t) = [A(t) d(t); 0 1] = h00(u) M_0 + h10(u) h M′_0 + h01(u) M_1 + h11(u) h M′_1,
//     u = (t − t0)/h,  h00 = 2u³ − 3u² + 1, h10 = u³ − 2u² + u, h01 = −2u³ + 3u², h11 = u³ − u²,
// an affine map x ↦ A x + d of the body (in general not rigid: A is no rotation), projected onto
// SE(3) at every parameter.
//
// The projection (Belta & Kumar's construction as reconstructed here). The distance of two affine
// maps of the body is the mass-weighted one, ∫ |X x − Y x|² dm(x) over the body's points. For the
// rigid Y = (R, p) and x = c + y (c the centre of mass in body coordinates, ∫ y dm = 0,
// ∫ y yᵀ dm = J the second moment, body.hpp) it is
//     m |(A − R) c + d − p|² + tr((A − R) J (A − R)ᵀ),
// least for p = A c + d − R c — the centre of mass is carried over: R c + p = A c + d — and for
// the R ∈ SO(3) that maximizes tr(Rᵀ A J): the polar factor of F = A J (polar.hpp), the rotation
// closest to A in ‖X‖²_J = tr(X J Xᵀ). Belta & Kumar put the body frame at the centre of mass
// (c = 0, p = d) and project the curve of GA⁺(3) (det A > 0) by R = UVᵀ of the SVD A J = U Σ Vᵀ;
// the departures here: any centre c (the formula above), and the det-corrected polar factor
// U diag(1, 1, det UVᵀ) Vᵀ where det A ≤ 0, so that the projection stays defined (it is not
// unique where the two smallest eigenvalues of P = Rᵀ A J have sum 0). With J = s·1 (a spherical
// inertia, e.g. the unit cube) R is the unweighted polar factor of A.
//
// Derivatives, exact: F′ = A′ J and F″ = A″ J from the cubic, R′ = R W and R″ = R (W′ + W²) from
// polar.hpp's differentiated polar decomposition, p′ = A′ c + d′ − R′ c, p″ = A″ c + d″ − R″ c, and
// S, S′, S″ from polar.hpp's frame_pose_derivatives.
//
// It meets the Hermite data exactly at t0 and t1 (shown at t0; t1 alike). There A = R_0 (h00 = 1,
// the other weights 0), so F = R_0 J, whose polar factor is R_0 (J is symmetric positive
// semi-definite of rank ≥ 2: P = J); p = d_0: the projection is the identity on SE(3). With A′ = [Ω]× R_0 = R_0 [ω_b]× (ω_b = R_0ᵀ Ω),
//     Rᵀ F′ − F′ᵀ R = [ω_b]× J + J [ω_b]×,   axial: ((tr J) 1 − J) ω_b,
// and the system of polar.hpp, ((tr P) 1 − P) w = that, with P = J has the solution w = ω_b
// ((tr J) 1 − J, with eigenvalues j_a + j_b > 0, is the body's inertia tensor for J =
// Body::second_moment()): R′ = R_0 [ω_b]× = A′, and p′ = A′ c + d′ − R′ c = d′_0. So the derivative of the projection passes the Hermite derivative through: every
// body point x has the velocity A′ x + d′ of the interpolant — the given velocity and angular
// velocity. (S″ is not matched: a piecewise motion of these segments is C¹, not C².)
//
// Control poses. The Hermite data (S_0, S′_0, S_1, S′_1) are held as the four control poses of the
// G4 cubic Bézier with that data, P0 = S_0, P1 = S_0 + (h/3) S′_0, P2 = S_1 − (h/3) S′_1,
// P3 = S_1 (eq. (5): the end derivatives of a cubic are 3(P1 − P0)/h and 3(P3 − P2)/h), so that a
// change of frame maps them (map_control_poses, invariance.hpp). M_0 is the matrix of S_0 and
// M′_0 = [[Ω_0]× R_0, v_0; 0 0] the derivative of the matrix of S(t) along S′_0 (Ω_0 the world
// angular velocity, v_0 the velocity of the body origin: pose.hpp's angular_velocity_world,
// point_velocity, valid for weighted poses too); M′ = Ŵ M with Ŵ the spatial twist.
//
// Sign. S and −S are one rigid motion; the pose of the projected frame is taken with the sign
// whose rotational quaternion has a positive dot product with that of the G4 cubic Bézier of
// P0..P3 at the same parameter. At t0 and t1 this is the sign of the given poses; in between the
// sign is continuous as long as the projected rotation and the G4 cubic's do not differ by a half
// turn (measured in tests/motion/polar_test.cpp and tests/fitting/matrix_methods_test.cpp).
//
// Frame changes (invariance.hpp). World frame (S ↦ S G, M ↦ M_G M): A ↦ R_G A, d ↦ R_G d + d_G,
// polar(R_G A J) = R_G polar(A J), p ↦ R_G p + d_G: invariant for every rigid G. Body frame
// (S ↦ G S, M ↦ M M_G): A ↦ A R_G, and the result is G S(t) only if the body is carried along
// (J ↦ R_Gᵀ J R_G, c ↦ G⁻¹(c)); map_control_poses keeps J and c, so with these fixed it is NOT
// body-frame invariant in general (only for G fixing c with R_G commuting with J).
//
// Scalar = double only (the SVD). No heap allocation in evaluation.
#pragma once

#include <Eigen/Eigenvalues>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

#include "g4motion/algebra/quaternion.hpp"
#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/concepts.hpp"
#include "g4motion/motion/polar.hpp"

namespace g4motion {

/// The projected cubic Hermite segment on [t0, t1] (see the file comment); a ControlPoseMotion
/// (concepts.hpp) of unit poses with exact derivatives up to order 2 (FrameMotion, polar.hpp).
class ProjectedHermiteMotion : public FrameMotion<ProjectedHermiteMotion> {
 public:
  using M4 = Matrix4<double>;
  static constexpr const char* kName = "ProjectedHermiteMotion";

  /// From the four control poses P0..P3 of the file comment, on [t0, t1], with the projection's
  /// weight J (the body's second moment about its centre, Body::second_moment()) and the centre c
  /// (body coordinates). Throws std::invalid_argument unless there are 4 poses, t1 > t0, P0 and
  /// P3 have a nonzero norm, and J is finite, symmetric and positive semi-definite of rank ≥ 2.
  ProjectedHermiteMotion(std::vector<Pose<double>> control_poses, double t0, double t1,
                         const M3& weight = M3::Identity(), const V3& centre = V3::Zero())
      : FrameMotion(std::move(control_poses), t0, t1), weight_(weight), centre_(centre) {
    if (poses_.size() != 4)
      throw std::invalid_argument("ProjectedHermiteMotion: exactly 4 control poses (a cubic) are required");
    check_weight(weight_, centre_);
    if (!(poses_.front().norm().scalar > 0.0) || !(poses_.back().norm().scalar > 0.0))
      throw std::invalid_argument("ProjectedHermiteMotion: the end poses must have a nonzero norm");
    const double h = t1_ - t0_;
    for (std::size_t i = 0; i < 4; ++i) ref_[i] = poses_[i].real_quat();
    ends_[0] = end_data(poses_[0], (poses_[1] - poses_[0]) * (3.0 / h), h);
    ends_[1] = end_data(poses_[3], (poses_[3] - poses_[2]) * (3.0 / h), h);
  }

  /// The segment with S(t0) = s0, S′(t0) = ds0, S(t1) = s1, S′(t1) = ds1 (control poses of the
  /// file comment).
  static ProjectedHermiteMotion from_hermite(const Pose<double>& s0, const Pose<double>& ds0,
                                             const Pose<double>& s1, const Pose<double>& ds1,
                                             double t0, double t1, const M3& weight = M3::Identity(),
                                             const V3& centre = V3::Zero()) {
    const double k = (t1 - t0) / 3.0;
    return ProjectedHermiteMotion({s0, s0 + ds0 * k, s1 - ds1 * k, s1}, t0, t1, weight, centre);
  }

  /// J and c of the projection.
  const M3& weight() const { return weight_; }
  const V3& centre() const { return centre_; }

  /// The unprojected interpolant M(t) = [A d; 0 1].
  M4 hermite_matrix(double t) const {
    const Hermite m = hermite(t, 0);
    M4 out = M4::Identity();
    out.topLeftCorner<3, 3>() = m.a[0];
    out.topRightCorner<3, 1>() = m.d[0];
    return out;
  }

  /// S(t), a unit pose.
  Pose<double> evaluate(double t) const {
    const Hermite m = hermite(t, 0);
    const PolarDecomposition pd = polar_decomposition(m.a[0] * weight_, M3::Zero(), M3::Zero(), 0);
    const V3 p = m.a[0] * centre_ + m.d[0] - pd.rotation * centre_;
    const Pose<double> s = frame_pose(pd.rotation, p);
    return flipped(s, t) ? -s : s;
  }

  /// {S, S′, S″} at t, exact (file comment).
  PoseDerivatives<double> evaluate_with_derivatives(double t) const {
    const Hermite m = hermite(t, 2);
    const PolarDecomposition pd =
        polar_decomposition(m.a[0] * weight_, m.a[1] * weight_, m.a[2] * weight_, 2);
    const M3& r = pd.rotation;
    const M3 dr = r * pd.w;
    const M3 ddr = r * (skew_matrix(pd.omega_body_rate) + pd.w * pd.w);
    const V3 p = m.a[0] * centre_ + m.d[0] - r * centre_;
    const V3 dp = m.a[1] * centre_ + m.d[1] - dr * centre_;
    const V3 ddp = m.a[2] * centre_ + m.d[2] - ddr * centre_;
    PoseDerivatives<double> out =
        frame_pose_derivatives(r, pd.omega_body, pd.omega_body_rate, p, dp, ddp);
    if (flipped(out.pose, t)) {
      out.pose = -out.pose;
      out.first = -out.first;
      out.second = -out.second;
    }
    return out;
  }

  /// The segment with f applied to every control pose (same domain, weight and centre).
  template <class F>
  ProjectedHermiteMotion map_control_poses(F f) const {
    return ProjectedHermiteMotion(motion_detail::mapped_poses(poses_, f), t0_, t1_, weight_, centre_);
  }

 private:
  /// The matrix data at one end: R, h·R′, d, h·d′.
  struct End {
    M3 r, dr;
    V3 d, dd;
  };
  /// A, A′, A″ and d, d′, d″ at one parameter (derivatives with respect to t).
  struct Hermite {
    std::array<M3, 3> a;
    std::array<V3, 3> d;
  };

  static End end_data(const Pose<double>& s, const Pose<double>& ds, double h) {
    End e;
    e.r = s.rotation_matrix();
    e.d = s.translation_part();
    e.dr = skew_matrix(angular_velocity_world(s, ds)) * e.r * h;
    e.dd = point_velocity(s, ds, V3(V3::Zero())) * h;
    return e;
  }

  static void check_weight(const M3& j, const V3& c) {
    if (!j.allFinite() || !c.allFinite())
      throw std::invalid_argument("ProjectedHermiteMotion: the weight and the centre must be finite");
    if ((j - j.transpose()).cwiseAbs().maxCoeff() > 1e-12 * j.cwiseAbs().maxCoeff())
      throw std::invalid_argument("ProjectedHermiteMotion: the weight must be symmetric");
    const Eigen::SelfAdjointEigenSolver<M3> eig(j, Eigen::EigenvaluesOnly);
    const V3 e = eig.eigenvalues();  // increasing
    if (!(e[0] >= -1e-12 * e[2]) || !(e[1] > 0.0))
      throw std::invalid_argument(
          "ProjectedHermiteMotion: the weight must be positive semi-definite of rank at least 2");
  }

  Hermite hermite(double t, int order) const {
    const double h = t1_ - t0_, u = (t - t0_) / h;
    const double u2 = u * u, u3 = u2 * u;
    std::array<std::array<double, 4>, 3> b{};  // [order][h00, h10, h01, h11]
    b[0] = {2 * u3 - 3 * u2 + 1, u3 - 2 * u2 + u, -2 * u3 + 3 * u2, u3 - u2};
    if (order >= 1) b[1] = {(6 * u2 - 6 * u) / h, (3 * u2 - 4 * u + 1) / h, (-6 * u2 + 6 * u) / h, (3 * u2 - 2 * u) / h};
    if (order >= 2) {
      const double h2 = h * h;
      b[2] = {(12 * u - 6) / h2, (6 * u - 4) / h2, (-12 * u + 6) / h2, (6 * u - 2) / h2};
    }
    Hermite m;
    const End& e0 = ends_[0];
    const End& e1 = ends_[1];
    for (int k = 0; k <= order; ++k) {
      const auto& w = b[static_cast<std::size_t>(k)];
      m.a[static_cast<std::size_t>(k)] = w[0] * e0.r + w[1] * e0.dr + w[2] * e1.r + w[3] * e1.dr;
      m.d[static_cast<std::size_t>(k)] = w[0] * e0.d + w[1] * e0.dd + w[2] * e1.d + w[3] * e1.dd;
    }
    return m;
  }

  /// Whether s has the sign opposite to the G4 cubic Bézier of the control poses at t.
  bool flipped(const Pose<double>& s, double t) const {
    const double u = (t - t0_) / (t1_ - t0_);
    Quaternion<double> ref = ref_[0] * bernstein(3, 0, u);
    for (int i = 1; i < 4; ++i) ref = ref + ref_[static_cast<std::size_t>(i)] * bernstein(3, i, u);
    return dot(s.real_quat(), ref) < 0;
  }

  M3 weight_;
  V3 centre_;
  std::array<Quaternion<double>, 4> ref_;
  std::array<End, 2> ends_;
};

static_assert(ControlPoseMotion<ProjectedHermiteMotion>);

}  // namespace g4motion
