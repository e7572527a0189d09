#include "g4motion/fitting/methods/g4_bspline.hpp"

#include <vector>

#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/fitting/problem.hpp"

namespace g4motion::fitting::methods {

BSplineMotion<double> g4_bspline_motion(const CompareProblem& p) {
  // Ends without a twist get the shared rule (problem.hpp).
  std::vector<PoseConstraint> c = p.problem.poses;
  if (!c.empty() && (!c.front().twist || !c.back().twist)) {
    const auto filled = with_twists(p.problem);
    if (!c.front().twist) c.front().twist = filled.front().twist;
    if (!c.back().twist) c.back().twist = filled.back().twist;
  }
  BSplineOptions opt;
  opt.reference_point = p.problem.reference_point;
  return interpolate_bspline(c, opt);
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
          .properties = {meets_constraints, world_invariant, body_invariant}};
}

}  // namespace g4motion::fitting::methods
