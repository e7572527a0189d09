// The matrix comparison method (method 6), `belta_kumar`: C. Belta and V. Kumar, "An
// SVD-based projection method for interpolation on SE(3)", IEEE Trans. Robotics and Automation
// 18(3), 2002 — the examples of Section 6 of Mullineux, Cripps & Cross (2018) come from this paper
// (their [34]).
//
// Per interval [t_k, t_{k+1}] of a MotionProblem (problem.hpp) one ProjectedHermiteMotion
// (motion/projected_hermite.hpp, where the construction, the projection and its derivatives are
// derived): the cubic Hermite interpolant of the 4×4 homogeneous matrices M_k, M_{k+1} with the
// derivatives M′ = Ŵ M of the constraints' velocities (Ŵ the spatial twist), projected onto SE(3)
// at every parameter — the rotation by the polar factor of A·J (J = body.second_moment(), the
// rotation nearest to A in ‖X‖²_J = tr(X J Xᵀ)), the translation so that the body's centre of mass
// is carried over. The twists are the given ones, and at a pose without them the shared rule of
// problem.hpp (with_twists); in the G4 algebra S′_k = S_k W_k with W_k = world_twist_of (S_k
// normalized, signs as given), which the segment turns into M′_k.
//
// It meets every pose, reference-point velocity and world angular velocity exactly (the projection
// is the identity at the t_k and passes the Hermite derivative through: projected_hermite.hpp),
// and is C¹ at the breakpoints; it needs no angular-speed bound. It is world-frame invariant; a
// change of the body frame changes it unless the body (J, centre) is carried along.
//
// Throws ConstraintError: invalid input (validate_constraints, through with_twists, or a body that
// Body::validate refuses).
#pragma once

#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/fitting/problem.hpp"
#include "g4motion/motion/body.hpp"
#include "g4motion/motion/piecewise.hpp"
#include "g4motion/motion/projected_hermite.hpp"

namespace g4motion::fitting {

/// The piecewise projected cubic Hermite motion through the problem's poses, weighted by the
/// body's inertia (file comment). Throws ConstraintError.
PiecewiseMotion<ProjectedHermiteMotion> belta_kumar(const MotionProblem& problem, const Body& body);

}  // namespace g4motion::fitting
