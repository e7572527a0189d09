// screw_bezier: the piecewise cubic SE(3) de Casteljau motion with screw steps
// (lie_methods.hpp).
#pragma once

#include "g4motion/fitting/methods.hpp"
#include "g4motion/motion/piecewise.hpp"
#include "g4motion/motion/slerp.hpp"

namespace g4motion::fitting::methods {

/// fitting::screw_bezier of the problem. Throws ConstraintError.
PiecewiseMotion<SlerpMotion<double>> screw_bezier_motion(const CompareProblem& problem);

/// The registry entry (methods.hpp).
Method screw_bezier_method();

}  // namespace g4motion::fitting::methods
