#include "g4motion/fitting/methods/product_bezier.hpp"

#include "g4motion/fitting/lie_methods.hpp"

namespace g4motion::fitting::methods {

PiecewiseMotion<ProductBezierMotion<double>> product_bezier_motion(const CompareProblem& p) {
  return product_bezier(p.problem);
}

Method product_bezier_method() {
  using enum MethodProperty;
  return {.name = "product_bezier",
          .description = "piecewise cubic SO(3) x R3 de Casteljau",
          .origin = "Lie-group de Casteljau on SO(3) × R³",
          .label = "product Bezier (SO(3) x R3)",
          .construct =
              [](const CompareProblem& p) {
                return MethodOutput{product_bezier_motion(p), {}};
              },
          .roles = {},
          .properties = {meets_constraints, world_invariant, body_invariant, sign_invariant}};
}

}  // namespace g4motion::fitting::methods
