// The fitting layer in one include: the end construction of Theorem 5.1, interpolation through
// poses, the comparison problem and its methods, and the Ceres cross-checks.
#pragma once

#include "g4motion/fitting/ceres_fit.hpp"
#include "g4motion/fitting/compare_problem.hpp"
#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/fitting/lie_methods.hpp"
#include "g4motion/fitting/matrix_methods.hpp"
#include "g4motion/fitting/methods.hpp"
#include "g4motion/fitting/optimal_motion.hpp"
#include "g4motion/fitting/problem.hpp"
