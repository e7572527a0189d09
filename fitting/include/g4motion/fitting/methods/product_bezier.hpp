// product_bezier: the piecewise cubic SO(3) × R³ de Casteljau motion (lie_methods.hpp).
#pragma once

#include "g4motion/fitting/methods.hpp"
#include "g4motion/motion/piecewise.hpp"
#include "g4motion/motion/product_bezier.hpp"

namespace g4motion::fitting::methods {

/// fitting::product_bezier of the problem. Throws ConstraintError.
PiecewiseMotion<ProductBezierMotion<double>> product_bezier_motion(const CompareProblem& problem);

/// The registry entry (methods.hpp).
Method product_bezier_method();

}  // namespace g4motion::fitting::methods
