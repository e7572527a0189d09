#include "g4motion/fitting/methods/g4_bezier.hpp"

#include "g4motion/fitting/interpolation.hpp"

namespace g4motion::fitting::methods {

BezierMotion<double> g4_bezier_motion(const CompareProblem& p) {
  BezierOptions opt;
  opt.reference_point = p.problem.reference_point;
  return interpolate_bezier(p.problem.poses, opt);
}

Method g4_bezier_method() {
  using enum MethodProperty;
  return {.name = "g4_bezier",
          .description = "G4 Bezier motion (Theorem 5.1 ends, interpolated interior)",
          .origin = "this paper, as `g4motion solve` builds it",
          .label = "G4 Bezier",
          .construct =
              [](const CompareProblem& p) {
                return MethodOutput{g4_bezier_motion(p), {}};
              },
          .roles = {MethodRole::path_reference},
          .properties = {meets_constraints, world_invariant, body_invariant}};
}

}  // namespace g4motion::fitting::methods
