#include "g4motion/fitting/methods/g4_bspline.hpp"

#include <vector>

#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/fitting/problem.hpp"

namespace g4motion::fitting::methods {

namespace {

BSplineMotion<double> bspline_of(const MotionProblem& q) {
  // Ends without a twist get the shared rule (problem.hpp).
  std::vector<PoseConstraint> c = q.poses;
  if (!c.empty() && (!c.front().twist || !c.back().twist)) {
    const auto filled = with_twists(q);
    if (!c.front().twist) c.front().twist = filled.front().twist;
    if (!c.back().twist) c.back().twist = filled.back().twist;
  }
  BSplineOptions opt;
  opt.reference_point = q.reference_point;
  return interpolate_bspline(c, opt);
}

}  // namespace

BSplineMotion<double> g4_bspline_motion(const CompareProblem& p) {
  return bspline_of(signed_problem(p, bspline_of));
}

Method g4_bspline_method() {
  using enum MethodProperty;
  return {.name = "g4_bspline",
          .description = "clamped G4 B-spline through the poses",
          .origin = "",
          .label = "G4 B-spline",
          .construct =
              [](const CompareProblem& p) {
                return MethodOutput{g4_bspline_motion(p), {}};
              },
          .roles = {},
          .properties = {meets_constraints, world_invariant, body_invariant, sign_invariant}};
}

}  // namespace g4motion::fitting::methods
