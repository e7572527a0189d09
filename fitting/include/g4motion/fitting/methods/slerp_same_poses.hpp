// slerp_same_poses: the slerp tableau (motion/slerp.hpp) on g4_bezier's control poses — the
// paper's own comparison (Section 3), which misses the end velocities.
#pragma once

#include "g4motion/fitting/methods.hpp"
#include "g4motion/motion/slerp.hpp"

namespace g4motion::fitting::methods {

/// The slerp motion on the Bézier control poses. Throws ConstraintError.
SlerpMotion<double> slerp_same_poses_motion(const CompareProblem& problem);

/// The registry entry (methods.hpp).
Method slerp_same_poses_method();

}  // namespace g4motion::fitting::methods
