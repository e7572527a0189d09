// The registry of comparison methods: each method is described once, in its own file
// (fitting/src/methods/<name>.cpp, with a header under methods/), by a Method — its name, what it
// is, one construction from the CompareProblem, and what it claims. Everything that runs or
// reports methods (compare, reproduce, the report, the figures, the benchmarks, the tests)
// iterates method_registry() and reads the claims; no method is named elsewhere.
//
// Roles say what a method is FOR (each of reference_optimum and path_reference is held by at most
// one method); properties say what it MEETS, and tests/fitting/method_registry_test.cpp checks each
// claimed property of every registered method on seeded problems.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "g4motion/fitting/compare_problem.hpp"
#include "g4motion/motion/any_motion.hpp"

namespace g4motion::fitting {

enum class MethodRole {
  /// The least-energy motion the energy ratios divide by.
  reference_optimum,
  /// The path path_deviation measures against.
  path_reference,
  /// Too slow for the default list: run only when asked for by name.
  expensive,
  /// Frame defects by rebuilding from the changed problem even when the motion maps its control
  /// poses: the motion depends on the body, which mapping control poses cannot carry.
  rebuild_for_frame_changes,
  /// A method the paper compares its results with (Section 6, its [33] and [34]): drawn beside
  /// the paper's motions in the reproduction's figures.
  paper_comparison,
};

enum class MethodProperty {
  /// Every pose, given velocity and given angular velocity met to the comparison's tolerance
  /// whenever the construction succeeds.
  meets_constraints,
  /// Built from the problem in another world frame (S_k ↦ S_k G), the motion is S(t) G.
  world_invariant,
  /// Built from the problem in another body frame (S_k ↦ G S_k, body carried), it is G S(t).
  body_invariant,
  /// Giving any pose with the other sign (S_k ↦ −S_k, the same rigid transform) leaves every
  /// transform S(t) unchanged (up to the sign of S(t)).
  sign_invariant,
};

inline constexpr MethodRole kMethodRoles[] = {
    MethodRole::reference_optimum, MethodRole::path_reference, MethodRole::expensive,
    MethodRole::rebuild_for_frame_changes, MethodRole::paper_comparison};
inline constexpr MethodProperty kMethodProperties[] = {
    MethodProperty::meets_constraints, MethodProperty::world_invariant,
    MethodProperty::body_invariant, MethodProperty::sign_invariant};

/// The claim's name as written in run.json and results.json ("reference_optimum", ...).
std::string_view to_string(MethodRole role);
std::string_view to_string(MethodProperty property);

/// A constructed motion and what the construction adds to the row.
struct MethodOutput {
  MethodOutput(AnyMotion m, std::optional<double> error = std::nullopt,
               std::optional<std::string> classes = std::nullopt)
      : motion(std::move(m)), energy_error(error), homotopy_classes(std::move(classes)) {}
  AnyMotion motion;
  std::optional<double> energy_error;  ///< of an optimum: its discretisation error
  /// Of an optimum: the homotopy class of each interval, "short;long;…" (optimal_motion.hpp).
  std::optional<std::string> homotopy_classes;
};

struct Method {
  std::string name;
  std::string description;
  /// Where it comes from, one phrase for the reproduction report (may be empty).
  std::string origin;
  /// A short name for figure legends.
  std::string label;
  /// Builds the motion; throws (ConstraintError, std::invalid_argument, std::domain_error, ...)
  /// when the method cannot.
  MethodOutput (*construct)(const CompareProblem&) = nullptr;
  std::vector<MethodRole> roles;
  std::vector<MethodProperty> properties;

  bool has(MethodRole role) const;
  bool claims(MethodProperty property) const;
};

/// Every registered method, in the order of results.csv (fitting/src/methods/registry.cpp).
const std::vector<Method>& method_registry();
/// The entry of `name`; std::invalid_argument naming the known methods otherwise.
const Method& find_method(std::string_view name);
/// The method that holds `role`, or nullptr when none does.
const Method* method_with(MethodRole role);
/// Every registered method that is not expensive, in registry order.
std::vector<std::string> default_methods();
/// "a,b,c" (spaces allowed, no duplicates, each registered) in the order given;
/// std::invalid_argument otherwise.
std::vector<std::string> parse_method_list(const std::string& list);

}  // namespace g4motion::fitting
