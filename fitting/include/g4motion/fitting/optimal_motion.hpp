// zefran_kumar — the reference optimum of the comparison: the motion of least covariant
// acceleration energy (Žefran & Kumar 1998)
//     E = ∫ ⟨∇_V V, ∇_V V⟩ dt = ∫ m|c̈|² + gᵀ I g dt,   g = ω̇ + I⁻¹(ω × Iω),
// for the left-invariant metric of the body's mass m and inertia I about its centre c (c̈ the
// centre's world acceleration, ω the body-frame angular velocity, Ṙ = R[ω]×; metrics.hpp derives
// the formula and its sign: g = 0 on the torque-free motions, the geodesics), through every pose of
// a MotionProblem and meeting every velocity and angular velocity the problem GIVES — a pose
// without a twist is free in velocity (no filling rule: the optimum is over all curves, so it is
// below every method that meets the same poses and given twists).
//
// The curve. A clamped B-spline motion (BSplineMotion, bspline.hpp) of degree d on a knot vector
// with K uniform spans inside each interval [t_k, t_{k+1}] and knots of multiplicity d at the
// interior constrained parameters, so that S(t_k) is one control pose and the spline is a chain of
// clamped pieces that meet at the poses. The control poses of the piece on [t_k, t_{k+1}] (spans
// of length s_k = (t_{k+1} − t_k)/K) are
//     Q_0 = P_k,  Q_1 = P_k (1 + (s_k/d)(W_k + a + bεω)),  Q_2 … Q_{K+d−3} free,
//     Q_{K+d−2} = P_{k+1} (1 − (s_k/d)(W_{k+1} + a′ + b′εω)),  Q_{K+d−1} = P_{k+1},
// with P_k the normalized pose (its sign that of the class pattern's lift, below) and W_k its
// world twist (S′ = S W, problem.hpp). At a clamped end S′ = (d/s)(Q_1 − Q_0) = P_k (W_k + a +
// bεω): the scalar a and the εω part b change only the norm S̄S to first order, not v or Ω (the
// Theorem 5.1 family of end_construction.hpp), so every pose and every given twist is met EXACTLY
// (to rounding; no penalty weight), and the motion is C¹ at every t_k because both sides share W_k.
// Unknowns: the free control poses, one (a, b) per side of every pose (|c·a|, |c·b| ≤ ½ for c =
// s_k/d, so that no end weight can grow until the motion rushes between two quadrature nodes), and
// W_k (6 numbers, shared by both sides) where the problem gives no twist. The knots of multiplicity
// d let the acceleration jump at t_k, as the optimum's does at a pose with a given velocity (a
// point "impulse" of the Euler–Lagrange equation); where only the pose is given the optimum is C²
// there, which the refined spaces approach.
//
// The free control poses are all 8 coefficients (a rational-like spline: the norm of each control
// pose acts as a weight), not unit poses on PoseManifold: the control polygon of a curve of unit
// poses lies off the unit poses (by O(s²)), so unit control poses approximate the optimum more
// slowly in K — on the paper's examples and ten random problems of 2–5 poses, at d = 8, K = 2,
// the worst relative error of E_K is 1e−6 with unit control poses and 1e−8 with free ones, for
// the same time. (`unit_control_poses` keeps the manifold version for comparison.)
//
// Degree 8 by default: the pieces are smooth (the optimum is C^∞ inside an interval), so a high
// degree buys accuracy cheaply, while the cost per node barely grows with d (the residual is a
// function of S, S′, S″ only, differentiated with 24-wide Jets and chained through the basis
// values and the affine maps above) and the solves need fewer iterations. Measured on the same
// problems (worst relative error of E_K against d = 8, K = 8; mean CPU time per problem with the
// half-step solve; one core): d = 3, K = 4: 2e−3, 38 ms; d = 4, K = 2: 4e−3, 36 ms; d = 6, K = 2:
// 1e−6, 29 ms; d = 8, K = 2: 1e−8, 19 ms (13 Levenberg–Marquardt iterations for both solves);
// d = 10, K = 2: 1e−10, 20 ms. K = 1 is unreliable at high degree (one span per interval leaves
// the d + 1 nodes too far apart: errors of 1e−2 and more), so K ≥ 2.
//
// Residuals (Ceres, Levenberg–Marquardt): per Gauss–Legendre node of each span,
// √w·(√m c̈, Lᵀ g) with I = L Lᵀ (Cholesky), so Σ residual² is the quadrature of E; c̈ from
// point_acceleration, ω and ω̇ from angular_velocity_body / angular_acceleration_body
// (kinematics.hpp) — exact derivatives of the spline, valid for its unnormalized combinations.
// The discretisation error is reported by solving again with 2K spans per interval (started from
// the K solution) and taking |E_K − E_2K|.
//
// THE GLOBAL SEARCH. A motion through the poses lifts to a continuous curve of unit poses (the
// double cover), and on each interval [t_k, t_{k+1}] the lift from P_k ends at +P_{k+1} or at
// −P_{k+1}: the two homotopy classes of rotation paths between R_k and R_{k+1} (π₁(SO(3)) = Z₂).
// The class is a property of the rigid-body motion, not of the signs the problem writes: SHORT
// when the lift ends at the end pose whose rotor has a non-negative dot product with P_k's (the
// class of the principal logarithm, turning θ ∈ [0, π]), LONG otherwise (the other way round,
// 2π − θ, or θ + 2π: 150° and 510° are the two classes of the same pair of rotations). The spline
// above fixes the class of each interval by the signs of its control poses P_k, so the optimum is
// searched over the class patterns (one class per interval) and the least energy kept:
//   0. Segments. At a pose with a given twist the two sides share no unknown (P_k and W_k are
//      fixed), and the energy is a sum over intervals, so the problem splits there into segments
//      that are searched on their own and joined (a segment's lift negated where its first pose
//      has the other sign).
//   1. The starts: every motion of `initial_motions` (e.g. the other methods' motions on the same
//      problem), screw_bezier through the poses, and for every class pattern the Hermite start:
//      the rotor Q_k exp(y(t)), y the cubic Hermite in the rotation bivectors from 0 to
//      log(Q̄_k Q_{k+1}) (the rotors of the pattern's signs) with slopes the rotation parts of W_k
//      and W_{k+1}, and the reference point on the cubic Hermite of its positions and velocities
//      (given, or where none is given the Bessel tangents of problem.hpp on the pattern's chords).
//      (A Hermite in the full screw algebra couples the translation to the turn and swings it far
//      on the long way round: start energies 10²–10⁵ times the optimum's, against 1.2–1.4 here.)
//      A start is sampled on a grid of 32 per interval and its sign carried continuously (each
//      sample's sign chosen by a non-negative rotor dot product with the previous one, the grid
//      refined where two samples turn by more than 60°), which gives its class pattern and the
//      signs of P_k; its free control poses are its values at the Greville abscissae with those
//      signs, a free twist its derivative at t_k. Starts and solutions are compared by their
//      energy on a finer rule than the solver's (2 panels of 2(d + 1) Gauss nodes per span), so
//      that a long-way curve that rushes between the solver's nodes is not taken for a better one.
//   2. The bound. On an interval of length h whose lift turns through at least Θ (θ for the short
//      class, 2π − θ for the long one; the rotation path of a class is at least the geodesic
//      distance in it), with f = |Iω| = |L| (L = R I ω the world angular momentum about the
//      centre): |ḟ| ≤ |L̇| = |I g| ≤ λ_max |g|, so gᵀ I g ≥ (λ_min/λ_max²) ḟ², and
//      ∫ f ≥ λ_min ∫ |ω| ≥ λ_min Θ. The least ∫ ḟ² with f(0) = a, f(h) = b and ∫ f ≥ Λ is that of a
//      parabola (the Euler–Lagrange equation of ∫ ḟ² − μ ∫ f: f̈ constant):
//          B_rot = (λ_min/λ_max²) [ (b − a)²/h + 12 (Λ − (a + b) h/2)₊² / h³ ],  Λ = λ_min Θ,
//      with a = |I ω(t_k)|, b = |I ω(t_{k+1})| where the problem gives them; with one end free the
//      least over it, (λ_min/λ_max²)·3 (Λ − a h)₊² / h³; with both free 0. The centre c moves
//      with the given end velocities whatever the class, and m ∫ |c̈|² is at least the cubic
//      Hermite energy of c (or 3 |Δc − v h|²/h³ with one end velocity free, 0 with none). The
//      bound of a pattern is the sum over its intervals (each interval relaxed on its own); it is
//      exact for a rotation about a fixed principal axis of an isotropic body (the cubic in the
//      angle). It sees only |Ω|, not its direction, so it excludes the long way only where the
//      end angular momenta are too small to sweep 2π − θ cheaply.
//   3. The search of a segment of at most `exhaustive_intervals` intervals: the patterns in
//      increasing order of bound (the k smallest subset sums of the long-class increments, a
//      heap: every pattern generated once); E_best starts as the least energy of the starts (each
//      a motion of the spline space meeting every constraint) and falls with every solve; a
//      pattern whose bound exceeds E_best (1 + 10⁻⁸) cannot hold a better motion and is not
//      solved (this exclusion is rigorous). Every other pattern gets a screening solve (at most
//      10 Levenberg–Marquardt iterations, relative tolerance 10⁻⁶) from its start of least
//      energy; those within 10 % of the least screened energy are solved to
//      `function_tolerance`, and the least kept. (Not rigorous: a pattern whose screened energy is
//      more than 10 % above could still fall below; compare's invariant guards the result.) At
//      most `max_class_solves` patterns per segment.
//   4. A longer segment (interior poses without twists couple its intervals through W_k): the
//      all-short pattern is solved; each interval is then searched as in 3 on its own twice,
//      with that solution's twists at its ends as if given, and relaxed (an interior end's twist
//      free); the patterns of these two sets of choices are solved where they differ, and the
//      least kept. A coordinate-wise rule, not exhaustive (`search_complete` is false): on seeded
//      3-pose problems that tempt the long way, the fixed-twist choices alone kept the short way
//      24 % above the exhaustive optimum (the long way pays only with both intervals and the
//      interior twist changed together), hence exhaustive_intervals = 2 by default.
//   The half-step solve (2K) is run once, on the joined winner.
// The result depends on the rigid-body problem, not on the signs S_k or −S_k it is written with
// (the classes, the starts' lifts and the residuals see only the rigid-body problem), up to the
// solver's convergence when the initial motions differ with the signs.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "g4motion/fitting/problem.hpp"
#include "g4motion/motion/body.hpp"
#include "g4motion/motion/bspline.hpp"

namespace g4motion::fitting {

/// The homotopy class of one interval's rotation path (file comment): the principal way round
/// (θ ∈ [0, π]) or the other (2π − θ).
enum class TurnClass { short_way, long_way };

/// A start of the global search (file comment): a motion through the problem's poses, any sign,
/// any class, need not meet the velocities; `name` is reported when it wins.
struct InitialMotion {
  std::string name;
  std::function<Pose<double>(double)> pose;  ///< S(t) on [t_0, t_N]
};

struct OptimalMotionOptions {
  Body body;                   ///< default: unit cube, unit mass, centred at the body origin
  int spans_per_interval = 2;  ///< K ≥ 1 (2 or more advised, file comment): spans per interval
  int degree = 8;              ///< 3 ≤ d ≤ 10 (file comment)
  int quadrature_nodes = 0;    ///< Gauss–Legendre nodes per span; 0: d + 1
  bool half_step = true;       ///< also solve with 2K spans for the discretisation error
  int max_iterations = 100;    ///< Levenberg–Marquardt iterations per solve
  /// Ceres' relative decrease of the cost at which a solve stops (function_tolerance).
  double function_tolerance = 1e-10;
  /// Keep the free control poses unit (PoseManifold of ceres_fit.hpp) instead of free in all 8
  /// coefficients: slower convergence in K (file comment); for comparison.
  bool unit_control_poses = false;
  /// Further starts of the global search (file comment), e.g. the other methods' motions.
  std::vector<InitialMotion> initial_motions;
  /// At most this many class patterns are solved per segment (file comment).
  int max_class_solves = 64;
  /// Segments of at most this many intervals are searched over every pattern; longer ones by the
  /// interval-wise rule (file comment).
  int exhaustive_intervals = 2;
};

/// What one Ceres solve did.
struct OptimalSolveSummary {
  int spans_per_interval = 0;
  int parameters = 0;  ///< tangent-space unknowns
  int residuals = 0;
  int iterations = 0;
  double initial_energy = 0;  ///< E of the start (quadrature of the residuals)
  double final_energy = 0;
  bool converged = false;  ///< Ceres' termination type is CONVERGENCE
  double seconds = 0;      ///< wall time of the solve (set-up included)
  std::string brief_report;
};

struct OptimalMotionResult {
  explicit OptimalMotionResult(BSplineMotion<double> m) : motion(std::move(m)) {}
  BSplineMotion<double> motion;  ///< the optimum with K spans per interval
  double energy = 0;             ///< E_K: its energy (the solver's quadrature)
  /// E_2K, the optimum with twice the spans (NaN when options.half_step is false).
  double energy_half_step = 0;
  double discretisation_error = 0;  ///< |E_K − E_2K| (NaN without the half-step solve)
  /// The worst constraint residuals of `motion` over the problem's poses and given twists
  /// (metrics.hpp's constraint_residuals): reference-point position, rotation angle (radians),
  /// velocity, world angular velocity.
  double residual_position = 0;
  double residual_rotation = 0;
  double residual_velocity = 0;
  double residual_angular_velocity = 0;
  OptimalSolveSummary solve;
  std::optional<OptimalSolveSummary> solve_half_step;
  /// The global search (file comment): the class of each interval of `motion`, the start it was
  /// solved from ("hermite", "screw_bezier" or an initial motion's name), the patterns solved
  /// and those the bound excluded, and whether every pattern was either solved or excluded.
  std::vector<TurnClass> classes;
  std::string start;
  int class_solves = 0;
  double classes_excluded = 0;  ///< a count (a double: 2^N − solved may exceed an int)
  bool search_complete = true;
  double class_bound = 0;  ///< the lower bound of the winner's pattern
};

/// "short;long;…": the classes, one per interval.
std::string turn_classes_text(const std::vector<TurnClass>& classes);

/// The lower bound of the file comment on the energy of every motion in the class pattern
/// `classes` (one per interval) through the problem's poses with its given twists.
double class_energy_bound(const MotionProblem& problem, const Body& body,
                          const std::vector<TurnClass>& classes);

/// The covariant acceleration integrand as a residual vector (√m c̈, Lᵀ g) at one parameter from
/// S, S′, S″ (file comment), for any scalar (double or a ceres::Jet); its squared norm is
/// ⟨∇_V V, ∇_V V⟩. `sqrt_mass` = √m, `inertia_factor_t` = Lᵀ for I = L Lᵀ, `inertia` = I and
/// `inertia_inverse` = I⁻¹ in body axes, `centre` the centre of mass in body coordinates.
template <class T>
Eigen::Matrix<T, 6, 1> covariant_acceleration_residual(const PoseDerivatives<T>& d,
                                                       double sqrt_mass,
                                                       const Matrix3<double>& inertia_factor_t,
                                                       const Matrix3<double>& inertia,
                                                       const Matrix3<double>& inertia_inverse,
                                                       const Vector3<double>& centre);

/// The optimum (file comment). Throws ConstraintError(invalid) for an invalid problem
/// (validate_constraints), bad options or body, and ConstraintError(singular) when the solve
/// breaks down (a non-finite energy).
OptimalMotionResult zefran_kumar(const MotionProblem& problem,
                                 const OptimalMotionOptions& options = {});

}  // namespace g4motion::fitting

// ---- template definition ----------------------------------------------------------------------

#include "g4motion/motion/kinematics.hpp"

namespace g4motion::fitting {

template <class T>
Eigen::Matrix<T, 6, 1> covariant_acceleration_residual(const PoseDerivatives<T>& d,
                                                       double sqrt_mass,
                                                       const Matrix3<double>& inertia_factor_t,
                                                       const Matrix3<double>& inertia,
                                                       const Matrix3<double>& inertia_inverse,
                                                       const Vector3<double>& centre) {
  const Vector3<T> acc =
      point_acceleration(d.pose, d.first, d.second, Vector3<T>(centre.cast<T>()));
  const Vector3<T> w = angular_velocity_body(d.pose, d.first);
  const Vector3<T> dw = angular_acceleration_body(d.pose, d.first, d.second);
  const Vector3<T> iw = inertia.cast<T>() * w;
  const Vector3<T> g = dw + inertia_inverse.cast<T>() * Vector3<T>(w.cross(iw));
  const Vector3<T> lg = inertia_factor_t.cast<T>() * g;
  Eigen::Matrix<T, 6, 1> r;
  r << acc * T(sqrt_mass), lg;
  return r;
}

}  // namespace g4motion::fitting
