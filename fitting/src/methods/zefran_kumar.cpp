#include "g4motion/fitting/methods/zefran_kumar.hpp"

#include <exception>
#include <utility>

namespace g4motion::fitting::methods {

OptimalMotionResult zefran_kumar_result(const CompareProblem& p) {
  OptimalMotionOptions opt;
  opt.body = p.body;
  // Every other registered method's motion on the problem is a start of the search (whatever
  // methods a comparison asks for, so that the optimum depends on the problem alone); a method
  // that cannot build the problem gives none.
  for (const Method& m : method_registry()) {
    if (m.has(MethodRole::reference_optimum)) continue;
    try {
      const AnyMotion motion = m.construct(p).motion;
      opt.initial_motions.push_back({m.name, [motion](double t) { return motion.evaluate(t); }});
    } catch (const std::exception&) {
    }
  }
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
            return MethodOutput{std::move(z.motion), z.discretisation_error,
                                turn_classes_text(z.classes)};
          },
      .roles = {MethodRole::reference_optimum, MethodRole::expensive, MethodRole::paper_comparison},
      // Rebuilt in another world or body frame it agrees with the changed motion only to the
      // solver's convergence (defects ~1e-6 on the seeded problems of the registry test),
      // not to rounding: no invariance is claimed.
      .properties = {meets_constraints}};
}

}  // namespace g4motion::fitting::methods
