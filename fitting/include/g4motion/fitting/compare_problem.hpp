// The problem every comparison method takes (methods.hpp): the constraints of problem.hpp, the
// body whose energies are measured (and that the body-weighted methods depend on), and its name
// in the results. A change of world or body frame acts on the whole problem (changed_problem).
#pragma once

#include <string>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/fitting/problem.hpp"
#include "g4motion/fitting/sign_rule.hpp"
#include "g4motion/motion/body.hpp"
#include "g4motion/motion/invariance.hpp"
#include "g4motion/motion/metrics.hpp"

namespace g4motion::fitting {

struct CompareProblem {
  std::string name;  ///< the spec file's name without .json, or the suite index
  MotionProblem problem;
  Body body;
  /// How the sign-dependent methods (g4_bezier, g4_bspline, and slerp_same_poses through
  /// g4_bezier's control poses) sign the poses (sign_rule.hpp): by default the pattern of least
  /// covariant-acceleration energy of the method's motion with this body, so that every row
  /// depends on the rigid-body problem only; the reproduction keeps `given` (the paper's signs).
  PoseSignRule sign_rule = PoseSignRule::least_energy;
};

/// The problem's constraints with the signs of its rule (sign_rule.hpp); least_energy minimizes the
/// covariant-acceleration energy, with the problem's body, of the motion `build` makes of them.
template <class Build>
MotionProblem signed_problem(const CompareProblem& p, Build build) {
  const SignEnergy energy = [&](const MotionProblem& q) {
    return covariant_acceleration_energy(build(q), p.body);
  };
  return choose_signs(p.problem, p.sign_rule, energy).problem;
}

/// The problem after a change of world frame (Frame::kWorld: every pose S_k ↦ S_k G, velocities
/// and Ω rotated by G's rotation) or of body frame (Frame::kBody: S_k ↦ G S_k; the reference point
/// and the body's centre carried to the new body coordinates G⁻¹(x), its inertia to Rᵀ I R; world
/// velocities unchanged), G a unit pose. A frame-invariant method builds S(t) G (resp. G S(t))
/// from it.
CompareProblem changed_problem(const CompareProblem& problem, const Pose<double>& g, Frame frame);

}  // namespace g4motion::fitting
