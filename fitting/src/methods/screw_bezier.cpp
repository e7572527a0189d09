#include "g4motion/fitting/methods/screw_bezier.hpp"

#include "g4motion/fitting/lie_methods.hpp"

namespace g4motion::fitting::methods {

PiecewiseMotion<SlerpMotion<double>> screw_bezier_motion(const CompareProblem& p) {
  return screw_bezier(p.problem);
}

Method screw_bezier_method() {
  using enum MethodProperty;
  return {.name = "screw_bezier",
          .description = "piecewise cubic SE(3) de Casteljau (screw steps)",
          .origin = "Lie-group de Casteljau on SE(3)",
          .label = "screw Bezier (SE(3))",
          .construct =
              [](const CompareProblem& p) {
                return MethodOutput{screw_bezier_motion(p), {}};
              },
          .roles = {},
          .properties = {meets_constraints, world_invariant, body_invariant, sign_invariant}};
}

}  // namespace g4motion::fitting::methods
