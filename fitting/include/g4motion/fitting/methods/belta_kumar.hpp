// belta_kumar: Belta & Kumar (2002), the cubic Hermite interpolant of 4×4 matrices projected onto
// SE(3), weighted by the body's inertia (matrix_methods.hpp).
#pragma once

#include "g4motion/fitting/methods.hpp"
#include "g4motion/motion/piecewise.hpp"
#include "g4motion/motion/projected_hermite.hpp"

namespace g4motion::fitting::methods {

/// fitting::belta_kumar of the problem and its body. Throws ConstraintError.
PiecewiseMotion<ProjectedHermiteMotion> belta_kumar_motion(const CompareProblem& problem);

/// The registry entry (methods.hpp).
Method belta_kumar_method();

}  // namespace g4motion::fitting::methods
