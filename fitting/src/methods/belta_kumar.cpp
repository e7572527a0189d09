#include "g4motion/fitting/methods/belta_kumar.hpp"

#include "g4motion/fitting/matrix_methods.hpp"

namespace g4motion::fitting::methods {

PiecewiseMotion<ProjectedHermiteMotion> belta_kumar_motion(const CompareProblem& p) {
  return belta_kumar(p.problem, p.body);
}

Method belta_kumar_method() {
  using enum MethodProperty;
  return {.name = "belta_kumar",
          .description = "Hermite interpolant of 4x4 matrices projected onto SE(3)",
          .origin =
              "Belta & Kumar [34]: the Hermite interpolant of the 4×4 matrices projected onto "
              "SE(3) with the body's inertia",
          .label = "Belta-Kumar (projected Hermite)",
          .construct =
              [](const CompareProblem& p) {
                return MethodOutput{belta_kumar_motion(p), {}};
              },
          // Its inertia-weighted projection depends on the body, which mapping control poses
          // cannot carry: only a rebuild says whether it follows a frame change.
          .roles = {MethodRole::rebuild_for_frame_changes, MethodRole::paper_comparison},
          .properties = {meets_constraints, world_invariant, body_invariant, sign_invariant}};
}

}  // namespace g4motion::fitting::methods
