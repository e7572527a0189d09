// The matrix-method baseline of the reproduction (experiments, `g4motion reproduce`): a motion
// built in the space of 4×4 homogeneous matrices rather than in G4. The control poses S_i of a
// Bézier motion (Mullineux, Cripps & Cross 2018, eqs. (5)–(6)) are turned into their matrices
// [R_i p_i; 0 1] and blended with the same Bernstein weights,
//     A(t) = Σ B_{n,i}(u) R_i,      p(t) = Σ B_{n,i}(u) p_i,      u = (t − t0)/(t1 − t0),
// and the blended 3×3 block A(t), in general not a rotation, is projected onto SO(3) by the polar
// decomposition A = R P (R the nearest rotation, P symmetric): with the SVD A = U Σ Vᵀ,
// R = U diag(1, 1, det UVᵀ) Vᵀ. The motion is S(t) = the pose of (R(t), p(t)).
//
// This is the project's choice of a standard matrix-space construction, NOT the optimized
// matrix-metric motions of Belta & Kumar (the paper's [34]) or Žefran & Kumar ([33]), from which
// the examples of Section 6 come; it serves as a second baseline beside the slerp motion.
//
// Derivatives are exact (no finite differences): polar.hpp differentiates the polar decomposition
// of A(t) analytically (from A′ and A″ of the blend, R′ = R W) and turns R, ω_b, ω_b′, p, p′, p″
// into S, S′, S″ (the same code serves the projected Hermite segments of projected_hermite.hpp).
// kinematics() of S, S′ gives this motion's own velocity() and angular_velocity()
// (tests/motion/matrix_blend_test.cpp).
//
// Frame changes (invariance.hpp): the blend is linear in the matrices, so a change of the world
// frame (S_i ↦ S_i G, the matrices multiplied on the left by G's) maps A ↦ R_G A, R ↦ R_G R,
// p ↦ R_G p + d: the motion is world-frame invariant for every rigid G. A change of the body frame
// (S_i ↦ G S_i, matrices multiplied on the right) maps A ↦ A R_G, whose polar factor is R R_G, but
// p ↦ A d + p instead of R d + p: body-frame invariant for rotations G only.
//
// Scalar = double only (the SVD). No heap allocation in evaluation (fixed-size Eigen matrices).
#pragma once

#include <utility>
#include <vector>

#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/concepts.hpp"
#include "g4motion/motion/polar.hpp"

namespace g4motion {

/// The matrix-space blend of n + 1 control poses on [t0, t1] (see the file comment); a
/// ControlPoseMotion (concepts.hpp) with exact derivatives up to order 2 and unit poses
/// (FrameMotion, polar.hpp).
class MatrixBlendMotion : public FrameMotion<MatrixBlendMotion> {
 public:
  static constexpr const char* kName = "MatrixBlendMotion";

  /// Throws std::invalid_argument for fewer than 2 poses, degree > kMaxDegree or t1 ≤ t0.
  explicit MatrixBlendMotion(std::vector<Pose<double>> control_poses, double t0 = 0.0,
                             double t1 = 1.0)
      : FrameMotion(std::move(control_poses), t0, t1) {
    rot_.reserve(poses_.size());
    pos_.reserve(poses_.size());
    for (const auto& p : poses_) {
      rot_.push_back(p.rotation_matrix());
      pos_.push_back(p.translation_part());
    }
  }

  int degree() const { return static_cast<int>(poses_.size()) - 1; }

  /// R(t), R′(t), p(t), p′(t).
  struct State {
    M3 rotation, rotation_rate;
    V3 translation, translation_rate;
  };
  State state(double t) const {
    const Blend b = blend(t, false);
    State s;
    s.rotation = b.rotation;
    s.rotation_rate = b.rotation * b.w;
    s.translation = b.translation;
    s.translation_rate = b.translation_rate;
    return s;
  }

  /// S(t), a unit pose.
  Pose<double> evaluate(double t) const {
    const State s = state(t);
    return frame_pose(s.rotation, s.translation);
  }

  /// The world position R x + p of the body point x.
  V3 point(double t, const V3& x) const {
    const State s = state(t);
    return s.rotation * x + s.translation;
  }
  /// Its velocity R′ x + p′.
  V3 velocity(double t, const V3& x) const {
    const State s = state(t);
    return s.rotation_rate * x + s.translation_rate;
  }
  /// The world angular velocity: the axial vector of R′ Rᵀ (its skew part).
  V3 angular_velocity(double t) const {
    const State s = state(t);
    const M3 w = s.rotation_rate * s.rotation.transpose();
    return V3(0.5 * (w(2, 1) - w(1, 2)), 0.5 * (w(0, 2) - w(2, 0)), 0.5 * (w(1, 0) - w(0, 1)));
  }

  /// {S, S′, S″} at t, exact (file comment).
  PoseDerivatives<double> evaluate_with_derivatives(double t) const {
    const Blend b = blend(t, true);
    return frame_pose_derivatives(b.rotation, b.omega_body, b.omega_body_rate, b.translation,
                                  b.translation_rate, b.translation_acceleration);
  }

  /// The motion with f applied to every control pose (same domain).
  template <class F>
  MatrixBlendMotion map_control_poses(F f) const {
    return MatrixBlendMotion(motion_detail::mapped_poses(poses_, f), t0_, t1_);
  }

 private:
  /// The blend and its polar decomposition at t: R, W = Rᵀ R′ (skew), p, p′, and with `second`
  /// also ω_b′ = axial(W′) and p″.
  struct Blend {
    M3 rotation, w;
    V3 translation, translation_rate, translation_acceleration, omega_body, omega_body_rate;
  };

  Blend blend(double t, bool second) const {
    const int n = static_cast<int>(rot_.size()) - 1;
    const double u = (t - t0_) / (t1_ - t0_), du = 1.0 / (t1_ - t0_);
    M3 a = M3::Zero(), da = M3::Zero(), dda = M3::Zero();
    Blend s;
    s.translation = V3::Zero();
    s.translation_rate = V3::Zero();
    s.translation_acceleration = V3::Zero();
    for (int i = 0; i <= n; ++i) {
      const double b = bernstein(n, i, u);
      const double db = n * (bernstein(n - 1, i - 1, u) - bernstein(n - 1, i, u)) * du;
      a += b * rot_[static_cast<std::size_t>(i)];
      da += db * rot_[static_cast<std::size_t>(i)];
      s.translation += b * pos_[static_cast<std::size_t>(i)];
      s.translation_rate += db * pos_[static_cast<std::size_t>(i)];
      if (second) {
        const double ddb = n * (n - 1) *
                           (bernstein(n - 2, i - 2, u) - 2.0 * bernstein(n - 2, i - 1, u) +
                            bernstein(n - 2, i, u)) *
                           du * du;
        dda += ddb * rot_[static_cast<std::size_t>(i)];
        s.translation_acceleration += ddb * pos_[static_cast<std::size_t>(i)];
      }
    }
    // Polar decomposition A = R P and the rates of R (polar.hpp).
    const PolarDecomposition pd = polar_decomposition(a, da, dda, second ? 2 : 1);
    s.rotation = pd.rotation;
    s.w = pd.w;
    s.omega_body = pd.omega_body;
    s.omega_body_rate = pd.omega_body_rate;
    return s;
  }

  std::vector<M3> rot_;
  std::vector<V3> pos_;
};

static_assert(ControlPoseMotion<MatrixBlendMotion>);

}  // namespace g4motion
