// The comparison experiment of issue 8 as library functions (what `g4motion compare` calls): the
// motion-design methods behind one registry, one set of metrics for all of them, seeded suites of
// problems that can be split into shards and merged, and the output directory (results.csv,
// summary.md, profiles.json, run.json, figures). Nothing here prints.
//
// METHODS (method_registry(); each entry turns a CompareProblem into a ComparedMotion):
//   g4_bezier         fitting::interpolate_bezier at the default degree, as `g4motion solve` does
//                     (Mullineux, Cripps & Cross 2018: Theorem 5.1 at the ends, interior poses and
//                     velocities by the interpolation layer).
//   g4_bspline        fitting::interpolate_bspline (clamped, default degree). An end without a
//                     twist gets the shared rule of fitting/problem.hpp (with_twists); an interior
//                     twist is refused (a row marked failed).
//   slerp_same_poses  SlerpMotion on the g4_bezier control poses (the paper's own comparison,
//                     Section 3; it misses the end velocities).
//   screw_bezier, product_bezier   fitting/lie_methods.hpp (piecewise cubic, SE(3) and SO(3)×R³).
//   belta_kumar       fitting/matrix_methods.hpp (Belta & Kumar 2002, the projected Hermite).
//   zefran_kumar      fitting/optimal_motion.hpp (the reference optimum, Ceres; with the half-step
//                     solve for its discretisation error).
// kDefaultMethods is every registered method but zefran_kumar (expensive: ask for it by name).
//
// METRICS (compare_problem; one MethodRow per method, columns of results.csv):
//   residual_position, residual_rotation, residual_velocity, residual_angular_velocity
//       the worst over the problem's constrained parameters of motion/metrics.hpp's
//       constraint_residuals: reference-point position error, rotation angle (rad) between the
//       motion's and the given pose, |v − v_given| and |Ω − Ω_given| where the problem GIVES a
//       velocity pair (a twist a method fills by a rule is not a constraint).
//   energy_acc       covariant-acceleration energy ∫⟨∇_V V, ∇_V V⟩ dt of the body (metrics.hpp).
//   energy_ratio     energy_acc / energy_acc of zefran_kumar on the same problem; empty when
//                    zefran_kumar was not run or failed.
//   energy_swept     ∫∫|ẍ|² dm dt over the body's points (closed form from mass, centre, inertia).
//   max_speed, max_angular_speed   of the reference point, |Ω| (with respect to t).
//   path_length      of the reference point (polyline of CompareOptions::path_samples).
//   world_frame_defect, body_frame_defect
//       does the method commute with a change of world frame (S ↦ S G_w) and of body frame
//       (S ↦ G_b S)? For a motion built from control poses (ControlPoseMotion) it is
//       metrics.hpp's frame_defects (the control poses mapped); otherwise the method is run again
//       on the transformed problem — every constraint pose S_k ↦ S_k G_w (velocities and Ω
//       rotated by G_w's rotation) or S_k ↦ G_b S_k (the reference point and the body's centre
//       and inertia carried to the new body coordinates G_b⁻¹(·); world velocities unchanged) —
//       and the defect is max over CompareOptions::frame_samples + 1 equally spaced t of max_i |S′(t)_i − (S(t)G)_i| (resp.
//       G S(t)), invariance_defect's formula. G_w = kWorldFrameChange, G_b = kBodyFrameChange.
//   construct_us     wall time of one construction (µs; timing columns vary from run to run).
//   eval_ns          wall time of S(t) per pose over CompareOptions::timing_samples parameters.
//   extra columns: path_deviation (greatest distance of the reference point from its g4_bezier
//   path at the same t, path_metrics.hpp; g4_bezier is built for it when not asked for; empty if
//   it fails), energy_error (zefran_kumar's discretisation error |E_K − E_2K|), meets_constraints
//   (1 when each residual is within kConstraintTolerance of the problem's scale:
//   position ≤ tol·(1 + max|p_k|), rotation ≤ tol, velocity ≤ tol·(1 + max|v_k|), angular
//   velocity ≤ tol·(1 + max|Ω_k|)), status ("ok" or "failed") and reason (the failure message).
//   A method that throws (fitting::ConstraintError, std::domain_error, ...) gives a row with
//   status "failed" and its message, never an abort.
//
// THE SUITE (draw_suite, draw_problem). Problem i of seed S is drawn from its own
// std::mt19937_64 seeded with splitmix64(S ⊕ splitmix64(i)), so it does not depend on the other
// problems (shards draw only their own). Uniform numbers are made from the engine's 64-bit outputs
// by this code (u = (bits >> 11)·2⁻⁵³, integers by bits mod k), not by std::*_distribution (whose
// algorithms the standard leaves to the implementation), and every draw is its own statement (the
// order of evaluation within an expression is unspecified), so a seed gives the same random
// numbers on every conforming platform; the poses made from them go through std::sin, std::cos,
// std::pow and std::sqrt, whose last bit may differ between math libraries. A random unit vector is (√(1 − z²) cos φ, √(1 − z²) sin φ, z) with
// z ~ U(−1, 1), φ ~ U(0, 2π). Each problem:
//   • N ~ {2, 3, 4, 5} poses at t_0 = 0, t_{k+1} = t_k + U(0.5, 1.5);
//   • the body: a box with sides U(0.5, 2) each, mass U(0.5, 2), centred at the reference point
//     (the body origin); its size L = the longest side;
//   • translations: a scale s = L·10^U(−1, 1.5) (from a tenth of the body to 30 body sizes);
//     p_0 = 0, p_{k+1} = p_k + s·U(0.5, 1.5)·(random unit vector);
//   • rotations: R_0 = rotation through U(0, π) about a random axis, R_{k+1} = R_k·(rotation
//     through U(0, 2) rad about a random axis) (so consecutive poses turn by less than 2 rad and
//     the chord of fitting/problem.hpp is well defined); the pose is S_k = R_k·T(p_k), sign as
//     built (cos(γ/2) > 0 for each factor);
//   • velocity pairs at both ends always, and at every interior pose with probability ½ (one
//     draw per problem with N ≥ 3: "with and without interior velocities"); v = (|p_N − p_0| /
//     (t_N − t_0))·U(0.5, 1.5)·(random unit vector), Ω = U(0, 0.9)·B·(random unit vector) with
//     B = 2n/(t_N − t_0) the feasibility bound of Theorem 5.1 for the counted Bézier degree
//     n = (N − 1) + (number of velocity pairs) — |Ω| up to 90 % of the bound.
// Shards: shard K/M (1 ≤ K ≤ M, K 1-based) holds the problems i with i mod M = K − 1.
#pragma once

#include <chrono>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/fitting/problem.hpp"
#include "g4motion/io/json.hpp"
#include "g4motion/io/spec.hpp"
#include "g4motion/motion/body.hpp"
#include "g4motion/motion/concepts.hpp"
#include "g4motion/motion/metrics.hpp"

namespace g4motion::experiments {

// ---- problems -------------------------------------------------------------------------------

/// One problem of a comparison: the constraints, the body, and its name in results.csv (the spec
/// file's name without .json, or the suite index).
struct CompareProblem {
  std::string name;
  fitting::MotionProblem problem;
  Body body;
};

/// A spec (io/spec.hpp) as a problem: its poses, reference point and body (io::body_or_default).
CompareProblem problem_from_spec(const io::SolveSpec& spec, const std::string& name);

/// The spec file's name without its directory and ".json".
std::string problem_name_of_path(const std::string& path);

// ---- a motion of any method -------------------------------------------------------------------

/// A motion of any method behind one value type that models Motion (concepts.hpp) for double: the
/// concrete motion is held (shared, immutable) with a table of its operations, so the metrics
/// (templates on the concept) take it as they take the concrete type. breakpoints() gives the
/// concrete motion's breakpoints or knots, where the quadrature of the energies cuts.
class ComparedMotion {
 public:
  using Scalar = double;
  /// Every method offers at least S″ (the metrics need no more).
  static constexpr int kMaxDerivativeOrder = 2;

  template <class M>
    requires(!std::same_as<M, ComparedMotion> && Motion<M> &&
             std::same_as<typename M::Scalar, double>)
  explicit ComparedMotion(M motion);

  double t0() const { return t0_; }
  double t1() const { return t1_; }
  Pose<double> evaluate(const double& t) const { return ops_->evaluate(held_.get(), t); }
  Pose<double> operator()(const double& t) const { return evaluate(t); }
  Pose<double> derivative(const double& t, int k) const {
    if (k < 0 || k > kMaxDerivativeOrder)
      throw std::invalid_argument("ComparedMotion::derivative: order must be in [0, 2]");
    return ops_->derivative(held_.get(), t, k);
  }
  PoseDerivatives<double> evaluate_with_derivatives(const double& t) const {
    return ops_->with_derivatives(held_.get(), t);
  }
  double reference_norm() const { return reference_norm_; }
  /// t0, the interior breakpoints (or knots), t1.
  const std::vector<double>& breakpoints() const { return breakpoints_; }
  /// metrics.hpp's frame_defects when the concrete motion is a ControlPoseMotion, else nullopt.
  std::optional<FrameDefects<double>> control_pose_frame_defects(const Pose<double>& world,
                                                                 const Pose<double>& body,
                                                                 int samples = 64) const {
    return ops_->frame_defects(held_.get(), world, body, samples);
  }
  /// Wall time of S(t) per pose (ns), over `samples` equally spaced t of [t0, t1], in the
  /// concrete type (no indirection per pose).
  double evaluation_ns(int samples) const { return ops_->evaluation_ns(held_.get(), samples); }

 private:
  struct Ops {
    Pose<double> (*evaluate)(const void*, double);
    Pose<double> (*derivative)(const void*, double, int);
    PoseDerivatives<double> (*with_derivatives)(const void*, double);
    std::optional<FrameDefects<double>> (*frame_defects)(const void*, const Pose<double>&,
                                                         const Pose<double>&, int);
    double (*evaluation_ns)(const void*, int);
  };
  template <class M>
  static const Ops* ops_for();

  std::shared_ptr<const void> held_;
  const Ops* ops_ = nullptr;
  double t0_ = 0, t1_ = 1, reference_norm_ = 1;
  std::vector<double> breakpoints_;
};

static_assert(Motion<ComparedMotion>);

/// A constructed motion and what the construction adds to the row.
struct MethodOutput {
  ComparedMotion motion;
  std::optional<double> energy_error;  ///< zefran_kumar: |E_K − E_2K|
};

/// One method of the registry.
struct MethodEntry {
  std::string name;
  std::string description;
  /// Builds the motion; throws (fitting::ConstraintError, std::invalid_argument,
  /// std::domain_error, ...) when the method cannot.
  std::function<MethodOutput(const CompareProblem&)> construct;
  /// Measure the frame-change defects by rebuilding the motion from the changed problem (with the
  /// body carried into the new frame) even when the motion maps its control poses: for a method
  /// whose motion depends on the body (belta_kumar's inertia-weighted projection), mapping control
  /// poses cannot carry the body, so only a rebuild says whether the method is invariant.
  bool rebuild_for_frame_changes = false;
};

/// Every registered method, in the order of results.csv (the file comment).
const std::vector<MethodEntry>& method_registry();
/// The entry of `name`; std::invalid_argument naming the known methods otherwise.
const MethodEntry& find_method(const std::string& name);
/// Every registered method but zefran_kumar.
std::vector<std::string> default_methods();
/// "a,b,c" (spaces allowed, no duplicates, each registered) in the order given;
/// std::invalid_argument otherwise.
std::vector<std::string> parse_method_list(const std::string& list);

// ---- metrics --------------------------------------------------------------------------------

/// The frame changes of the frame defects: G_w = R((1, 2, 3)/√14, 0.9)·T(0.5, −1, 2) and
/// G_b = R((−2, 1, 0.5)/√5.25, 1.3)·T(−0.3, 0.2, 0.7) (from_position_axis_angle).
Pose<double> world_frame_change();
Pose<double> body_frame_change();

/// The problem after a change of world frame (Frame::kWorld: every pose S_k ↦ S_k G, velocities
/// and Ω rotated by G's rotation) or of body frame (Frame::kBody: S_k ↦ G S_k; the reference point
/// and the body's centre carried to the new body coordinates G⁻¹(x), its inertia to Rᵀ I R; world
/// velocities unchanged), G a unit pose. A frame-invariant method builds S(t) G (resp. G S(t))
/// from it.
CompareProblem changed_problem(const CompareProblem& problem, const Pose<double>& g, Frame frame);

/// The relative tolerance of meets_constraints (file comment).
inline constexpr double kConstraintTolerance = 1e-8;

/// How finely the metrics sample. The defaults are chosen so that a 1000-problem suite of the
/// default methods runs in seconds: 8 Gauss–Legendre panels of 8 nodes per smooth piece (half
/// metrics.hpp's default; on the paper's examples the energies agree with 16 panels to ~1e-9
/// relative), a grid of 32 before the golden-section refinement of the extreme speeds, polylines of
/// 257 points (a relative error of order 1e-5 in the path length), 33 parameters for the frame
/// defects, 200 evaluations timed.
struct CompareOptions {
  Quadrature quadrature{8, 8};       ///< of the energies (metrics.hpp)
  int extremum_samples = 32;         ///< grid of max_speed / max_angular_speed before refinement
  int path_samples = 257;            ///< polyline of path_length and path_deviation
  int frame_samples = 32;            ///< frame defects: samples + 1 parameters
  int timing_samples = 200;          ///< eval_ns
  bool profiles = false;             ///< also sample paths, frames and speeds (profiles.json)
  int profile_samples = 101;
};

/// One row of results.csv. Numbers of a failed row are NaN / unset.
struct MethodRow {
  std::string problem, method;
  bool ok = false;
  std::string reason;  ///< why it failed
  double residual_position = 0, residual_rotation = 0, residual_velocity = 0,
         residual_angular_velocity = 0;
  double energy_acc = 0;
  std::optional<double> energy_ratio;
  double energy_swept = 0, max_speed = 0, max_angular_speed = 0, path_length = 0;
  double world_frame_defect = 0, body_frame_defect = 0;
  double construct_us = 0, eval_ns = 0;
  std::optional<double> path_deviation, energy_error;
  bool meets_constraints = false;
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
/// the results in problem order. `progress(done, total)` is called after each problem, from the
/// worker threads one at a time (it may print; the library does not).
std::vector<ProblemResult> compare_problems(
    const std::vector<CompareProblem>& problems, const std::vector<std::string>& methods,
    const CompareOptions& options, int threads,
    const std::function<void(std::size_t, std::size_t)>& progress = {});

// ---- the suite --------------------------------------------------------------------------------

/// Problem `index` of the suite of `seed` (file comment), named by its index.
CompareProblem draw_problem(std::uint64_t seed, std::size_t index);

/// 1-based K of M: the problems i with i mod M = K − 1.
struct Shard {
  int k = 1, m = 1;
  bool holds(std::size_t index) const {
    return index % static_cast<std::size_t>(m) == static_cast<std::size_t>(k - 1);
  }
};
/// "K/M" with 1 ≤ K ≤ M (decimal integers); std::invalid_argument otherwise.
Shard parse_shard(const std::string& text);

/// The problems 0 … n − 1 of the seed's suite that the shard holds, in index order.
std::vector<CompareProblem> draw_suite(std::size_t n, std::uint64_t seed, Shard shard = {});

// ---- results on disk --------------------------------------------------------------------------

/// What was run, recorded in run.json (and checked by merge): "kind" ("specs" or "suite"),
/// "methods", and for a suite "n", "seed" and "shards" (the shards it holds, e.g. ["1/3"]).
struct RunInfo {
  std::string kind = "specs";
  std::vector<std::string> methods;
  std::size_t n = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> shards;
};

/// The rows of a run, problem after problem, and how it was run.
struct CompareRun {
  RunInfo info;
  std::vector<MethodRow> rows;
  std::vector<ProblemResult> problems;  ///< with profiles (empty after a merge)
};

/// The columns of results.csv: the issue's, then the extras of the file comment.
const std::vector<std::string>& results_columns();
/// The columns that measure time (they differ between runs).
bool is_timing_column(const std::string& column);

/// results.csv: a header, then one row per problem and method; numbers with 17 significant
/// digits (they read back exactly), empty fields for unset values, the reason quoted as CSV.
std::string results_csv(const std::vector<MethodRow>& rows);
/// The rows of results.csv text (as results_csv writes them); io::InputError("<name>:<line>", ..)
/// for anything else.
std::vector<MethodRow> parse_results_csv(const std::string& text, const std::string& name);

/// summary.md: for each method, how many rows failed, and the median, 90th percentile and worst
/// (largest) of each metric over its succeeded rows; the methods whose every row met every
/// constraint are marked.
std::string summary_markdown(const CompareRun& run);

/// profiles.json: {"problems": [{"problem": P, "methods": [{"method": M, "t": [..],
/// "position": [[x, y, z], ..], "axes": [[[..], ..] × 3], "speed": [..], "angular_speed": [..]}]}]}.
io::Json profiles_json(const std::vector<ProblemResult>& problems);

io::Json run_info_json(const RunInfo& info);

/// The run built from problem results (rows in problem order).
CompareRun make_run(RunInfo info, std::vector<ProblemResult> problems);

/// Reads DIR/results.csv and DIR/run.json of each directory and merges them: the same kind,
/// methods, n and seed, no problem twice; rows sorted by problem (suite indices numerically) and
/// then in the methods' order. io::IoError if unreadable, io::InputError if inconsistent.
CompareRun merge_run_directories(const std::vector<std::string>& dirs);

/// find_script("compare_figures.py") (reproduction.hpp: from any working directory).
std::string default_compare_figures_script();

struct WrittenComparison {
  std::string dir;
  std::vector<std::string> files;  ///< relative to dir
};

/// Writes DIR/results.csv, DIR/summary.md, DIR/run.json, DIR/profiles.json (when a problem has
/// profiles) and, with a figures script, DIR/figures/*.png (`/usr/bin/python3 SCRIPT DIR_STAGED`),
/// all or nothing (io::StagedDirectory). Throws io::IoError.
WrittenComparison write_comparison(const CompareRun& run, const std::string& dir,
                                   const std::optional<std::string>& figures_script);

// ---- template definition ----------------------------------------------------------------------

template <class M>
const ComparedMotion::Ops* ComparedMotion::ops_for() {
  static const Ops ops{
      [](const void* p, double t) { return static_cast<const M*>(p)->evaluate(t); },
      [](const void* p, double t, int k) { return static_cast<const M*>(p)->derivative(t, k); },
      [](const void* p, double t) { return static_cast<const M*>(p)->evaluate_with_derivatives(t); },
      [](const void* p, const Pose<double>& world, const Pose<double>& body,
         int samples) -> std::optional<FrameDefects<double>> {
        if constexpr (ControlPoseMotion<M>) {
          const M& m = *static_cast<const M*>(p);
          return FrameDefects<double>{invariance_defect(m, world, Frame::kWorld, samples),
                                      invariance_defect(m, body, Frame::kBody, samples)};
        } else {
          (void)p, (void)world, (void)body, (void)samples;
          return std::nullopt;
        }
      },
      [](const void* p, int samples) {
        const M& m = *static_cast<const M*>(p);
        const double a = m.t0(), b = m.t1();
        double sink = 0;
        const auto start = std::chrono::steady_clock::now();
        for (int i = 0; i < samples; ++i)
          sink += m.evaluate(a + (b - a) * (static_cast<double>(i) / (samples - 1))).scalar();
        const auto stop = std::chrono::steady_clock::now();
        volatile double keep = sink;
        (void)keep;
        return std::chrono::duration<double, std::nano>(stop - start).count() / samples;
      }};
  return &ops;
}

template <class M>
  requires(!std::same_as<M, ComparedMotion> && Motion<M> &&
           std::same_as<typename M::Scalar, double>)
ComparedMotion::ComparedMotion(M motion)
    : t0_(motion.t0()), t1_(motion.t1()), reference_norm_(motion.reference_norm()) {
  breakpoints_ = motion_detail::smooth_pieces(motion);
  held_ = std::make_shared<const M>(std::move(motion));
  ops_ = ops_for<M>();
}

}  // namespace g4motion::experiments
