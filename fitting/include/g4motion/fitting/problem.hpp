// The problem every comparison method takes, and the one rule by which every piecewise
// method fills a velocity pair that a pose does not give.
//
// A problem is poses at strictly increasing parameters t_0 < ... < t_N (N ≥ 1), each optionally
// with the velocity v of the reference point r (body coordinates) and the world angular velocity
// Ω, both d/dt (interpolation.hpp: PoseConstraint, Twist). A body (mass, inertia) comes later.
//
// A PROBLEM IS RIGID-BODY DATA. S and −S are the same rigid transform (pose.hpp), so a pose given
// as S or as −S is the same problem, and every comparison method's motion — its transforms S(t) up
// to sign, so every metric — is the same either way. The chord below is the principal one; the
// Lie-group methods' legs take the short way (lie_methods.hpp); belta_kumar sees only the twists
// and matrices (matrix_methods.hpp); the paper's additive methods, sign-dependent by construction,
// are handed the poses with the signs of a rule that sees the transforms only (sign_rule.hpp).
// tests/fitting/sign_invariance_test.cpp checks it for every method.
//
// Twists in this algebra. S_A S_B applies S_A first (pose.hpp), so a motion with S′ = S·W moves
// by W *after* S, i.e. W is a twist in world coordinates; end_construction.hpp's world_twist(S, r,
// v, Ω) = T̄q((Ω/2)·b + ½εe0 v)Tq is the W of (v, Ω) at a unit pose S (q = S̄rS). A constant W is a
// uniform screw motion S(t) = S(a) exp((t − a) W) (pose.hpp: exp, log), whose world velocity field
// x ↦ v + Ω × (x − q) does not change with t. (In the 4×4-matrix convention, where M_A M_B applies
// M_B first, S′ = S W reads M′ = Ŵ M: W is the spatial twist, and the chord below is
// log(M_{k+1} M_k⁻¹).)
//
// THE RULE (with_twists). With the poses normalized (S̄_k S_k = 1) and Δ_k = t_{k+1} − t_k, the
// chord twist of the pair (k, k+1) is the principal
//     C_k = log(σ S̄_k S_{k+1}) / Δ_k,   σ = ±1 with ⟨qa_k, σ qa_{k+1}⟩ ≥ 0 (sign_rule.hpp:
// aligned_sign; a half turn exactly: its canonical tie rule),
// the constant world twist of the screw motion S_k exp((t − t_k) C_k) that takes S_k at t_k to
// σS_{k+1} (the same transform as S_{k+1}) at t_{k+1} turning through less than a half turn — the
// logarithm log(M_{k+1} M_k⁻¹) of the 4×4 matrices with the principal rotation logarithm; it is
// the world twist of that screw at both poses, and does not change when S_k or S_{k+1} changes
// sign. A pose without a twist
// gets
//     interior k (0 < k < N):  W_k = (Δ_k C_{k−1} + Δ_{k−1} C_k) / (Δ_{k−1} + Δ_k)
// — the Bessel (Catmull–Rom with parameter weights) tangent: in a vector space it is the
// derivative at t_k of the parabola through the three points — and
//     first pose: W_0 = C_0,   last pose: W_N = C_{N−1}
// — the one chord. The end choice is the screw through the two end poses of the end interval: it
// needs no extrapolation (the Bessel end 2C_0 − W_1 overshoots when the interior turns), it is
// what a two-pose problem without velocities should give (screw_bezier then IS that screw motion,
// lie_methods_test checks it), and it is exact for uniform screw motions, as the interior rule is
// (both chords equal the constant W). The rule is invariant under changes of world frame
// (S ↦ S G: every chord becomes Ḡ C G) and of body frame (S ↦ G S: chords unchanged). v and Ω at
// the pose follow from S′ = S W: v = d/dt(S̄rS), Ω by pose.hpp's angular_velocity_world.
#pragma once

#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/fitting/interpolation.hpp"

namespace g4motion::fitting {

/// Poses (optionally with twists) and the body point whose velocity the twists give.
struct MotionProblem {
  std::vector<PoseConstraint> poses;
  Vector3<double> reference_point = Vector3<double>::Zero();  ///< body coordinates
};

/// The principal chord twist C_k = log(σ S̄_k S_{k+1})/(t_{k+1} − t_k) of the normalized poses
/// k, k + 1 (see the file comment), a bivector; the same for either sign of either pose.
Pose<double> chord_twist(const PoseConstraint& a, const PoseConstraint& b);

/// The world twist W with S′ = S W of a constraint's twist at its normalized pose (world_twist of
/// end_construction.hpp). The constraint must carry a twist.
Pose<double> world_twist_of(const PoseConstraint& c, const Vector3<double>& reference_point);

/// The (v, Ω) of a world twist W at the pose S (normalized): v = d/dt(S̄rS), Ω = the world
/// angular velocity, both of S′ = S W.
Twist twist_of(const Pose<double>& pose, const Pose<double>& world_twist,
               const Vector3<double>& reference_point);

/// Every pose of the problem with a twist: the given ones unchanged, the others by the rule of
/// the file comment (the chords of the given poses, whatever twists they carry). Throws
/// ConstraintError(invalid) for invalid poses (validate_constraints).
std::vector<PoseConstraint> with_twists(const MotionProblem& problem);

}  // namespace g4motion::fitting
