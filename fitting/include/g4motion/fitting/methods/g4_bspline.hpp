// g4_bspline: the clamped B-spline through the poses (fitting::interpolate_bspline, default
// degree). An end without a twist gets the shared rule of problem.hpp (with_twists).
#pragma once

#include "g4motion/fitting/methods.hpp"
#include "g4motion/motion/bspline.hpp"

namespace g4motion::fitting::methods {

/// The B-spline motion through the problem. Throws ConstraintError.
BSplineMotion<double> g4_bspline_motion(const CompareProblem& problem);

/// The registry entry (methods.hpp).
Method g4_bspline_method();

}  // namespace g4motion::fitting::methods
