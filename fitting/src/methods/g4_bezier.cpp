#include "g4motion/fitting/methods/g4_bezier.hpp"

#include "g4motion/fitting/interpolation.hpp"

namespace g4motion::fitting::methods {

namespace {

BezierMotion<double> bezier_of(const MotionProblem& q) {
  BezierOptions opt;
  opt.reference_point = q.reference_point;
  return interpolate_bezier(q.poses, opt);
}

}  // namespace

BezierMotion<double> g4_bezier_motion(const CompareProblem& p) {
  return bezier_of(signed_problem(p, bezier_of));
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
          .properties = {meets_constraints, world_invariant, body_invariant, sign_invariant}};
}

}  // namespace g4motion::fitting::methods
