// Motions through poses with velocity constraints (Mullineux, Cripps & Cross 2018, Sections 5–6).
//
// Bézier: the end control pose pairs come from Theorem 5.1 (end_construction.hpp); the other
// control poses solve the linear system of the remaining constraints, S(t_k) = P_k (eq. (5)) and,
// for an interior velocity, S'(t_k) = P_k W_k with W_k the world twist (end_construction.hpp,
// world_twist), and for an interior acceleration S''(t_k) = P_k (W_k² + W_k'). An end
// acceleration fixes S2 (resp. Sn−2) by the construction past Theorem 5.1 (end_construction.hpp,
// second_end_control_pose; papers/mullineux2018/acceleration.md). The paper's quartic mid formula
// S2 = (16Pm − (S0 + 4S1 + 4S3 + S4))/6 (Section 6) is the case n = 4 with one pose at t = ½. A
// degree above the number of constraints leaves free control poses: they minimise Σ|Δ²S_i|² (second
// differences of the control poses) subject to the constraints.
//
// Clamped B-spline of degree d ≥ 3 through N poses with end velocities, and optionally velocities
// at any interior pose and accelerations at the ends: one control pose per condition (N + 2 with
// end velocities only), knots by averaging the parameters repeated once per condition (Piegl &
// Tiller, The NURBS Book, eq. (9.22) when only the ends have velocities), P1 and P_{last−1} by
// Theorem 5.1 with the B-spline end rates, P2 and P_{last−2} past it (with end accelerations),
// and the remaining ones by a banded solve (O(N d²) time, O(N d) memory); see the B-spline
// section below.
//
// Pose signs: S and −S are the same pose but give different motions (conventions.md). The rule
// SignRule::as_given (default) keeps each pose's sign as it was built, i.e. the sign of
// cos(γ/2) for a pose (r, a, γ) — this is what reproduces the paper's examples (example 3's mid
// pose has γ = −32°, cos(γ/2) > 0). SignRule::continuous flips each pose after the first, in
// order, so that its rotational part has a non-negative 4-dimensional dot product with that of
// the previous one (the shorter way round; sign_rule.hpp's aligned_sign, with its tie rule at a
// half turn). A comparison chooses the signs from the transforms alone (sign_rule.hpp).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/bspline.hpp"

namespace g4motion::fitting {

/// Velocity of the reference point and world angular velocity, both d/dt.
struct Twist {
  Vector3<double> velocity = Vector3<double>::Zero();
  Vector3<double> angular_velocity = Vector3<double>::Zero();
};

/// Acceleration of the reference point and world angular acceleration, both d²/dt² (resp.
/// dΩ/dt), at a pose that also has a Twist (end_construction.hpp, second_end_control_pose).
struct TwistRate {
  Vector3<double> acceleration = Vector3<double>::Zero();
  Vector3<double> angular_acceleration = Vector3<double>::Zero();
  // The copy is out of line (interpolation.cpp): inlined into the copy of a disengaged
  // std::optional<TwistRate> (a PoseConstraint copied from an initializer list), GCC 12 reports
  // its Eigen storage as maybe-uninitialized although an empty optional never copies it.
  TwistRate() = default;
  TwistRate(const Vector3<double>& linear, const Vector3<double>& angular)
      : acceleration(linear), angular_acceleration(angular) {}
  TwistRate(const TwistRate& other);
  TwistRate& operator=(const TwistRate& other);
};

/// A pose to pass through at parameter t, optionally with its velocities and, only with them,
/// its accelerations.
struct PoseConstraint {
  double t = 0;
  Pose<double> pose;
  std::optional<Twist> twist;
  std::optional<TwistRate> rate = std::nullopt;
};

enum class SignRule { as_given, continuous };

/// Why a set of constraints was refused: the kind, the constraint (an index into the constraints)
/// and the quantity of it that is at fault, and for degree_too_small and infeasible the smallest
/// degree that works. The data locate the error without reading the message: the command line
/// and the Python module make their JSON pointers from index() and field() (app/spec_errors.hpp).
class ConstraintError : public std::runtime_error {
 public:
  enum class Kind {
    invalid,            ///< malformed input (t not increasing, too few poses, non-finite, ...)
    degree_too_small,   ///< fewer control poses than constraints
    infeasible,         ///< |Ω| ≥ 2n/(t1 − t0) at an end for the requested degree
    unsupported,        ///< e.g. an interior acceleration for a B-spline
    singular,           ///< the linear system for the interior control poses is singular
  };
  /// The quantity at fault: of the constraint index() when it is set, else of the problem.
  enum class Field {
    constraints,           ///< the constraint as a whole (all of them without an index)
    t,                     ///< its parameter
    pose,                  ///< its pose
    velocity,              ///< its velocity (Twist::velocity), or the twist as a whole
    angular_velocity,      ///< its angular velocity (Twist::angular_velocity)
    acceleration,          ///< its acceleration (TwistRate::acceleration), or the rate as a whole
    angular_acceleration,  ///< its angular acceleration (TwistRate::angular_acceleration)
    degree,                ///< the degree asked for (or the default one)
    knots,                 ///< the knot vector made from the parameters
  };
  ConstraintError(Kind kind, const std::string& what, std::optional<std::size_t> index = {},
                  Field field = Field::constraints, int suggested_degree = 0)
      : std::runtime_error(what),
        kind_(kind),
        index_(index),
        field_(field),
        suggested_degree_(suggested_degree) {}
  Kind kind() const { return kind_; }
  /// The constraint the error is about, if any.
  std::optional<std::size_t> index() const { return index_; }
  /// The quantity at fault (of index() when set).
  Field field() const { return field_; }
  /// For degree_too_small and infeasible: the smallest degree that works; 0 when none is known.
  int suggested_degree() const { return suggested_degree_; }
  /// Whether the error is about the constraint's accelerations (TwistRate) rather than its pose
  /// or velocities: e.g. no unit S2 at this degree, or an interior acceleration a B-spline cannot
  /// take.
  bool about_acceleration() const {
    return field_ == Field::acceleration || field_ == Field::angular_acceleration;
  }

 private:
  Kind kind_;
  std::optional<std::size_t> index_;
  Field field_;
  int suggested_degree_;
};

/// What the Bézier and the B-spline interpolation both take (BezierOptions, BSplineOptions).
struct InterpolationOptions {
  /// Unset: the smallest degree that works (see BezierOptions, BSplineOptions).
  std::optional<int> degree;
  Vector3<double> reference_point = Vector3<double>::Zero();  ///< body coordinates
  /// The root of Theorem 5.1 (end_construction.hpp) at the start and at the end.
  EndRoot start_root = EndRoot::positive_cos;
  EndRoot end_root = EndRoot::positive_cos;
  /// The solution family of Theorem 5.1 (end_construction.hpp): when set, the scalar and εω
  /// parts of S̄0S1 (resp. S̄nSn−1) are these instead of the unit root; meets any |Ω|.
  std::optional<EndFreeParts<double>> start_free;
  std::optional<EndFreeParts<double>> end_free;
  /// The family past Theorem 5.1 (end_construction.hpp, second_end_control_pose with a
  /// SecondEndChoice): when set, the scalar and εω parts of S0⁻¹S2 (resp. Sn⁻¹Sn−2) at an end with
  /// an acceleration; unset: the unit solution with the scalar of the sign start_root / end_root.
  std::optional<EndFreeParts<double>> start_second_free;
  std::optional<EndFreeParts<double>> end_second_free;
  SignRule sign_rule = SignRule::as_given;
};

/// Options of interpolate_bezier(); `degree` unset: minimal_bezier_degree().
struct BezierOptions : InterpolationOptions {};

/// Throws ConstraintError(invalid) unless there are ≥ 2 constraints with strictly increasing
/// finite t, finite poses with non-zero norm S̄S and finite twists.
void validate_constraints(std::span<const PoseConstraint> constraints);

/// The poses with the sign rule applied (copies).
std::vector<PoseConstraint> apply_sign_rule(std::span<const PoseConstraint> constraints,
                                            SignRule rule);

/// The number of control poses the constraints need minus one: (#poses − 1) + #twists +
/// #accelerations (a Bézier motion with velocities and accelerations at both ends: degree ≥ 5).
int counted_bezier_degree(std::span<const PoseConstraint> constraints);

/// The smallest degree that meets every constraint: counted_bezier_degree() and, at each end
/// with a twist (unless that end uses the family option), |Ω| < 2n/(t1 − t0); with an end
/// acceleration, the smallest degree up to kMaxDegree at which end_accelerations_feasible().
int minimal_bezier_degree(std::span<const PoseConstraint> constraints,
                          const BezierOptions& options = {});

/// Whether the end constructions (Theorem 5.1 and, with accelerations, the unit S2 and Sn−2 of
/// end_construction.hpp) exist at degree n for these constraints (validated, sign rule applied).
bool end_accelerations_feasible(std::span<const PoseConstraint> constraints, int n,
                                const InterpolationOptions& options);

/// The Bézier motion on [t_first, t_last] through every constraint (see the file comment).
/// Throws ConstraintError.
BezierMotion<double> interpolate_bezier(std::span<const PoseConstraint> constraints,
                                        const BezierOptions& options = {});

/// The paper's quartic mid-pose formula (Section 6): S2 = (16Pm − (S0 + 4S1 + 4S3 + S4))/6.
Pose<double> quartic_mid_control_pose(const Pose<double>& s0, const Pose<double>& s1,
                                      const Pose<double>& pm, const Pose<double>& s3,
                                      const Pose<double>& s4);

// ---- clamped B-spline interpolation ---------------------------------------------------------
//
// The clamped B-spline of degree d ≥ 3 through N poses P_k at t_0 < ... < t_{N−1}, with the
// velocities at the first and last poses, optionally a velocity at any interior pose and the
// accelerations at either end: one control pose per condition (S(t_k) = P_k, S'(t_k) = P_k W_k,
// S'' at an end), knots by averaging the parameters repeated once per condition (Piegl & Tiller
// eq. (9.8), which is their eq. (9.22) with end velocities only), the end control poses by Theorem
// 5.1 and past it at the B-spline end rates, and the rest by a banded solve (O(N d²) time, O(N d)
// memory; partial pivoting once derivative rows are present). The knots, why the system is
// non-singular (Schoenberg–Whitney) and the solve: papers/mullineux2018/bspline_interpolation.md.

/// Options of interpolate_bspline(): degree d ≥ 3; `degree` unset: the smallest d ≥ 3 (up to
/// min(kMaxDegree, M − 1)) for which both ends, with their accelerations, are feasible.
struct BSplineOptions : InterpolationOptions {};

/// The knots for N data parameters t_0 < ... < t_{N−1} with end derivatives (Piegl & Tiller,
/// eq. (9.22)): d + 1 copies of t_0 and of t_{N−1}, and interior knots
/// u_{j+d+1} = (t_j + ... + t_{j+d−1})/d, j = 0..N−d. Needs N ≥ d − 1. (The overload below with
/// conditions {2, 1, ..., 1, 2}.)
std::vector<double> bspline_interpolation_knots(std::span<const double> t, int degree);

/// The knots for conditions[k] ∈ {1, 2, 3} conditions at t_k (its pose; and its velocity; and
/// its acceleration), see the section comment: eq. (9.8) averaging of the list with t_k repeated
/// conditions[k] times, M = Σ conditions[k] control poses, M + d + 1 knots. Throws
/// ConstraintError(invalid) for sizes that differ, a count outside 1..3, N < 2 or M < d + 1.
std::vector<double> bspline_interpolation_knots(std::span<const double> t,
                                                std::span<const int> conditions, int degree);

/// The clamped B-spline of degree d through the poses at the parameters with the end twists:
/// N + 2 control poses; P1 and P_N by Theorem 5.1 with bspline_end_rates(); the interior ones by
/// a banded solve without pivoting (the collocation matrix is totally positive). O(N d²) time.
/// Throws ConstraintError (invalid input, infeasible ends).
BSplineMotion<double> interpolate_bspline(std::span<const double> t,
                                          std::span<const Pose<double>> poses, const Twist& start,
                                          const Twist& end, const BSplineOptions& options = {});

/// The same from constraints (see the section comment): the first and last must carry twists
/// (else ConstraintError::Kind::invalid at that end's velocity); any interior pose may carry one; the
/// first and last may carry accelerations (TwistRate). Throws ConstraintError: unsupported for an
/// acceleration at an interior pose (only the ends take accelerations); invalid for an
/// acceleration without a twist or not finite; degree_too_small when there are fewer than d + 1
/// conditions for an explicit degree; infeasible when Theorem 5.1 or the second-order end
/// construction has no unit solution at this degree (InfeasibleEndError /
/// InfeasibleSecondEndError; index: that end); singular when the interior system cannot be solved
/// in double precision.
BSplineMotion<double> interpolate_bspline(std::span<const PoseConstraint> constraints,
                                          const BSplineOptions& options = {});

// ---- the linear algebra of the interior control poses ---------------------------------------

/// The affine map from the known control poses (S0, Sn, and S1 / Sn−1 where an end has a twist)
/// and the interior right-hand sides (P_k for a pose, P_k W_k for a twist) to the unknown control
/// poses: unknown = from_known·known + from_rhs·rhs + null_basis·z, with z ∈ (R^8)^{#null}
/// free (none when the degree is the counted one). Used by interpolate_bezier() and by the
/// energy fit (ceres_fit.hpp), where S1 and Sn−1 vary over the Theorem 5.1 family.
struct BezierLayout {
  int degree = 0;
  double t0 = 0, t1 = 1;
  std::vector<int> known;    ///< control pose indices, ascending
  std::vector<int> unknown;  ///< the others, ascending
  Eigen::MatrixXd from_known;
  Eigen::MatrixXd from_rhs;
  Eigen::MatrixXd null_basis;
  std::vector<Pose<double>> rhs;
  bool start_twist = false, end_twist = false;
  bool start_rate = false, end_rate = false;  ///< S2 / Sn−2 known (end accelerations)
};

/// The layout for constraints (validated, sign rule applied) at a given degree. Throws
/// ConstraintError(degree_too_small / singular).
BezierLayout bezier_layout(std::span<const PoseConstraint> constraints, int degree,
                           const Vector3<double>& reference_point);

/// The control polygon from the layout, the known poses (in layout.known order) and z (one
/// pose per null-space column).
std::vector<Pose<double>> assemble_control_poses(const BezierLayout& layout,
                                                 std::span<const Pose<double>> known,
                                                 std::span<const Pose<double>> z);

/// The z that minimises Σ|Δ²S_i|² for the given known poses (empty if there is no freedom).
std::vector<Pose<double>> smoothest_null_coefficients(const BezierLayout& layout,
                                                      std::span<const Pose<double>> known);

}  // namespace g4motion::fitting
