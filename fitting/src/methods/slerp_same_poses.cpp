#include "g4motion/fitting/methods/slerp_same_poses.hpp"

#include "g4motion/fitting/methods/g4_bezier.hpp"

namespace g4motion::fitting::methods {

SlerpMotion<double> slerp_same_poses_motion(const CompareProblem& p) {
  const BezierMotion<double> b = g4_bezier_motion(p);
  return SlerpMotion<double>(b.control_poses(), b.t0(), b.t1());
}

Method slerp_same_poses_method() {
  using enum MethodProperty;
  return {.name = "slerp_same_poses",
          .description = "slerp tableau on the g4_bezier control poses",
          .origin = "the slerp tableau on the control poses of g4_bezier, = slerp above",
          .label = "slerp on the G4 Bezier control poses",
          .construct =
              [](const CompareProblem& p) {
                return MethodOutput{slerp_same_poses_motion(p), {}};
              },
          .roles = {},
          .properties = {world_invariant, body_invariant, sign_invariant}};
}

}  // namespace g4motion::fitting::methods
