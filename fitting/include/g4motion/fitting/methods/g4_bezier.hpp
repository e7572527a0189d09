// g4_bezier: the paper's motion as `g4motion solve` builds it — fitting::interpolate_bezier at
// the default degree (Mullineux, Cripps & Cross 2018: Theorem 5.1 at the ends, the interior poses
// and velocities by the interpolation layer), on the poses signed by the problem's sign_rule
// (compare_problem.hpp, sign_rule.hpp: by default the pattern of least energy of this motion).
#pragma once

#include "g4motion/fitting/methods.hpp"
#include "g4motion/motion/bezier.hpp"

namespace g4motion::fitting::methods {

/// The Bézier motion through the problem (what the entry wraps). Throws ConstraintError.
BezierMotion<double> g4_bezier_motion(const CompareProblem& problem);

/// The registry entry (methods.hpp).
Method g4_bezier_method();

}  // namespace g4motion::fitting::methods
