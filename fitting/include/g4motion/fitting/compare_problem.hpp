// The problem every comparison method takes (methods.hpp): the constraints of problem.hpp, the
// body whose energies are measured (and that the body-weighted methods depend on), and its name
// in the results. A change of world or body frame acts on the whole problem (changed_problem).
#pragma once

#include <string>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/fitting/problem.hpp"
#include "g4motion/motion/body.hpp"
#include "g4motion/motion/invariance.hpp"

namespace g4motion::fitting {

struct CompareProblem {
  std::string name;  ///< the spec file's name without .json, or the suite index
  MotionProblem problem;
  Body body;
};

/// The problem after a change of world frame (Frame::kWorld: every pose S_k ↦ S_k G, velocities
/// and Ω rotated by G's rotation) or of body frame (Frame::kBody: S_k ↦ G S_k; the reference point
/// and the body's centre carried to the new body coordinates G⁻¹(x), its inertia to Rᵀ I R; world
/// velocities unchanged), G a unit pose. A frame-invariant method builds S(t) G (resp. G S(t))
/// from it.
CompareProblem changed_problem(const CompareProblem& problem, const Pose<double>& g, Frame frame);

}  // namespace g4motion::fitting
