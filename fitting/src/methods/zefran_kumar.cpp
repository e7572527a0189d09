#include "g4motion/fitting/methods/zefran_kumar.hpp"

#include <utility>

namespace g4motion::fitting::methods {

OptimalMotionResult zefran_kumar_result(const CompareProblem& p) {
  OptimalMotionOptions opt;
  opt.body = p.body;
  return zefran_kumar(p.problem, opt);
}

Method zefran_kumar_method() {
  using enum MethodProperty;
  return {
      .name = "zefran_kumar",
      .description = "least covariant-acceleration energy (Ceres optimum)",
      .origin =
          "Žefran & Kumar [33]: the least covariant-acceleration energy through the same "
          "constraints, solved numerically",
      .label = "Zefran-Kumar optimum",
      .construct =
          [](const CompareProblem& p) {
            OptimalMotionResult z = zefran_kumar_result(p);
            return MethodOutput{std::move(z.motion), z.discretisation_error};
          },
      .roles = {MethodRole::reference_optimum, MethodRole::expensive, MethodRole::paper_comparison},
      // Rebuilt in another world or body frame it agrees with the changed motion only to the
      // solver's convergence (defects ~1e-6 on the seeded problems of the registry test),
      // not to rounding: no invariance is claimed.
      .properties = {meets_constraints}};
}

}  // namespace g4motion::fitting::methods
