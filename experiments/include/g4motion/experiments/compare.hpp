// The comparison of `g4motion compare`: every registered method (fitting/methods.hpp) on a
// problem, measured by one set of metrics into one MethodRow each (method_row.hpp):
//   residual_*          the worst over the constrained parameters of motion/metrics.hpp's
//                       constraint_residuals (position of the reference point, rotation angle,
//                       |v − v_given|, |Ω − Ω_given| where the problem GIVES a velocity pair);
//   energy_acc, energy_swept   ∫⟨∇_V V, ∇_V V⟩ dt and ∫∫|ẍ|² dm dt of the body (metrics.hpp);
//   energy_ratio        energy_acc over the reference optimum's on the same problem (unset when
//                       the optimum was not run or failed); energy_error its discretisation error;
//                       homotopy_classes its class per interval ("short;long;…": which way round
//                       each interval turns, fitting/optimal_motion.hpp);
//   max_speed, max_angular_speed, path_length   of the reference point (path_samples polyline);
//   path_deviation      the greatest distance of the reference point from the path reference's at
//                       the same t (path_metrics.hpp; unset when that method fails);
//   world_frame_defect, body_frame_defect   does the method commute with S ↦ S G_w and
//                       S ↦ G_b S? invariance_defect's formula on the mapped control poses, or on
//                       the motion rebuilt from changed_problem (fitting/compare_problem.hpp) for a
//                       motion without control poses or a method that rebuilds for frame changes;
//   construct_us, eval_ns   wall time of one construction and of S(t) per pose (timing columns);
//   meets_constraints   each residual within kConstraintTolerance of the problem's scale:
//                       position ≤ tol·(1 + max|p_k|), rotation ≤ tol, velocity ≤ tol·(1 + max|v_k|),
//                       angular velocity ≤ tol·(1 + max|Ω_k|).
// THE OPTIMUM'S INVARIANT: on every problem the reference optimum's energy_acc is at most that of
// every other row that meets the constraints, plus its energy_error and kOptimumEnergyTolerance of
// its energy (the metrics' quadrature); a violation fails the optimum's row with the reason (no
// energy ratio is then printed for the problem), so no ratio below 1 beyond that error is ever
// printed.
// A method that throws gives a row with status "failed" and its message, never an abort. The
// problems come from specs (compare_spec.hpp) or the seeded suite (compare_suite.hpp); the output
// directory is compare_output.hpp's.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/experiments/compare_spec.hpp"
#include "g4motion/experiments/method_row.hpp"
#include "g4motion/fitting/compare_problem.hpp"
#include "g4motion/fitting/methods.hpp"
#include "g4motion/motion/any_motion.hpp"
#include "g4motion/motion/metrics.hpp"

namespace g4motion::experiments {

using fitting::changed_problem;
using fitting::CompareProblem;
using fitting::default_methods;
using fitting::find_method;
using fitting::Method;
using fitting::method_registry;
using fitting::method_with;
using fitting::MethodOutput;
using fitting::MethodProperty;
using fitting::MethodRole;
using fitting::parse_method_list;

/// The frame changes of the frame defects: G_w = R((1, 2, 3)/√14, 0.9)·T(0.5, −1, 2) and
/// G_b = R((−2, 1, 0.5)/√5.25, 1.3)·T(−0.3, 0.2, 0.7) (from_position_axis_angle).
Pose<double> world_frame_change();
Pose<double> body_frame_change();

/// The relative tolerance of meets_constraints (file comment).
inline constexpr double kConstraintTolerance = 1e-8;
/// The relative allowance of the optimum's invariant for the metrics' quadrature (file comment;
/// CompareOptions' default rule integrates the energies to ~1e-9 relative).
inline constexpr double kOptimumEnergyTolerance = 1e-8;

/// How finely the metrics sample. The defaults let a 1000-problem suite of the default methods
/// run in seconds: 8 Gauss–Legendre panels of 8 nodes per smooth piece (on the paper's examples
/// the energies agree with 16 panels to ~1e-9 relative), a grid of 32 before the golden-section
/// refinement of the extreme speeds, polylines of 257 points (relative error ~1e-5 in the path
/// length), 33 parameters for the frame defects, 200 evaluations timed.
struct CompareOptions {
  Quadrature quadrature{8, 8};       ///< of the energies (metrics.hpp)
  int extremum_samples = 32;         ///< grid of max_speed / max_angular_speed before refinement
  int path_samples = 257;            ///< polyline of path_length and path_deviation
  int frame_samples = 32;            ///< frame defects: samples + 1 parameters
  int timing_samples = 200;          ///< eval_ns
  bool profiles = false;             ///< also sample paths, frames and speeds (profiles.json)
  int profile_samples = 101;
};

/// The sampled profiles of one method on one problem (for the figures).
struct MethodProfile {
  std::string method;
  SampledPaths<double> paths;  ///< reference point and the body axes' tips
  std::vector<double> speed, angular_speed;
};

struct ProblemResult {
  std::string problem;
  std::vector<MethodRow> rows;          ///< in the order of the methods asked for
  std::vector<MethodProfile> profiles;  ///< with CompareOptions::profiles, the succeeded methods
  /// True when at least one method succeeded.
  bool any_succeeded() const;
};

/// Every metric of the file comment for each method of `methods` (names of the registry, in that
/// order). Never throws for a method that fails (its row says why); std::invalid_argument for an
/// unknown method name.
ProblemResult compare_problem(const CompareProblem& problem, const std::vector<std::string>& methods,
                              const CompareOptions& options = {});

/// compare_problem over `problems` on `threads` threads (a shared counter hands out problems);
/// the results in problem order. `completed(result)` and then `progress(done, total)` are called
/// after each problem, from the worker threads one at a time (progress may print; the library does
/// not; completed may journal the result, compare_shards.hpp).
std::vector<ProblemResult> compare_problems(
    const std::vector<CompareProblem>& problems, const std::vector<std::string>& methods,
    const CompareOptions& options, int threads,
    const std::function<void(std::size_t, std::size_t)>& progress = {},
    const std::function<void(const ProblemResult&)>& completed = {});

/// Wall time of S(t) per pose (ns) over `samples` equally spaced t of [t0, t1], evaluated as one
/// batch in the held type (no indirection per pose).
double evaluation_ns(const AnyMotion& motion, int samples);

}  // namespace g4motion::experiments
