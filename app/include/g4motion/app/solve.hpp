// solve(spec): the motion `g4motion solve` and the Python module's solve() build from a solve spec
// (io/spec.hpp) — a Bézier motion (Theorem 5.1 at the ends, interior poses by the interpolation
// layer) or a clamped B-spline (Section 6) — checked against every constraint.
#pragma once

#include "g4motion/io/motion_file.hpp"
#include "g4motion/io/spec.hpp"

namespace g4motion::app {

/// Solves a spec; the result has only finite numbers. Throws the io errors of spec_errors.hpp, each
/// at the field at fault: InputError (invalid input, e.g. a degree too small for the constraints,
/// at /degree, naming the degree they need), UnmetConstraintError (valid constraints that cannot
/// be met as asked, e.g. interior accelerations on a B-spline; the message says what would work)
/// and its InfeasibleEndError (an end angular velocity or acceleration with no unit solution at
/// the given degree, with the degree that works). Without a degree, constraints that need a Bézier
/// degree above kMaxDegree are an UnmetConstraintError at /poses. The result is checked against
/// every constraint with its exact kinematics, to 1e-6 of the problem's own scale (solve.cpp,
/// check_solution): lengths L = 1 + |reference point| + the largest |position|, rates
/// W = 1 + the largest |Ω| + 1/h (h the shortest parameter step), speeds V = 1 + the largest
/// |v| + L·W, angular accelerations 1 + the largest |dΩ/dt| + W², accelerations
/// 1 + the largest |a| + V·W; a miss is an UnmetConstraintError at the constraint.
io::MotionFile solve(const io::SolveSpec& spec);

}  // namespace g4motion::app
