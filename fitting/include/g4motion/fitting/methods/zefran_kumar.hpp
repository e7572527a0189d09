// zefran_kumar: the reference optimum, the motion of least covariant-acceleration energy for the
// problem's body (Žefran & Kumar 1998; Ceres, optimal_motion.hpp), with the half-step solve for
// its discretisation error.
#pragma once

#include "g4motion/fitting/methods.hpp"
#include "g4motion/fitting/optimal_motion.hpp"

namespace g4motion::fitting::methods {

/// fitting::zefran_kumar of the problem with its body and every other registered method's motion
/// as a start of the search (default options otherwise). Throws.
OptimalMotionResult zefran_kumar_result(const CompareProblem& problem);

/// The registry entry (methods.hpp).
Method zefran_kumar_method();

}  // namespace g4motion::fitting::methods
