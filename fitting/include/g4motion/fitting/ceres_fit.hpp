// Numerical cross-checks of the end construction (Theorem 5.1) with Ceres.
//
// fit_end_control_pose(): S1 by least squares — the residuals are the velocity and angular
// velocity constraints at the start, evaluated with Jets through the exact motion derivative
// S'(t0) = m(S1 − S0) (point_velocity / angular_velocity_world of pose.hpp), over S1 on the
// manifold of unit poses (PoseManifold: ambient 8, tangent 6, S ⊞ δ = S·exp(δ), δ a bivector).
// The constraints are 6 equations in 6 unknowns with the two isolated roots cos β0 ≷ 0 of
// Theorem 5.1; the start decides which one is found.
//
// fit_bezier_energy(): the whole motion. Over the free parameters of a Bézier motion that meets
// every constraint exactly — the scalar and εω parts of S̄0S1 and S̄nSn−1 (the Theorem 5.1
// family, end_construction.hpp) and the free interior control poses when the degree exceeds the
// counted one (BezierLayout's null space) — minimise the energy
//   E = ∫_{t0}^{t1} Σ_b |ẍ_b(t)|² dt     (x_b the world paths of some body points),
// by Gauss–Legendre quadrature written as a least-squares problem (residuals √w_q ẍ_b(t_q)).
// Reports how far the closed-form motion (interpolate_bezier) is from the optimum.
#pragma once

#include <string>
#include <vector>

#include <ceres/manifold.h>

#include "g4motion/fitting/interpolation.hpp"

namespace g4motion::fitting {

/// Unit poses: ambient size 8 (the paper's coefficients), tangent size 6; Plus(S, δ) = S·exp(δ)
/// with δ = (εe01, εe02, εe03, e12, e13, e23) coefficients; Minus(Y, S) = log(S̄Y).
class PoseManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 8; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

struct EndFitResult {
  Pose<double> s1;  ///< the fitted pose (S1, or S2 for fit_second_end_control_pose)
  double final_cost = 0;    ///< ½ Σ residual²
  int iterations = 0;
  bool converged = false;
  std::string brief_report;
};

/// S1 with S'(t0) = rate (S1 − S0) meeting v, Ω at the body point `reference_point`, by
/// Levenberg–Marquardt on PoseManifold from `initial` (normalized first).
EndFitResult fit_end_control_pose(const Pose<double>& s0, const Vector3<double>& reference_point,
                                  const Vector3<double>& velocity,
                                  const Vector3<double>& angular_velocity, double rate,
                                  const Pose<double>& initial);

/// S2 with S''(t0) = second.ahead (S2 − S1) − second.behind (S1 − S0) and S'(t0) = rate (S1 − S0)
/// meeting the reference point's acceleration and the world angular acceleration (the residuals
/// are point_acceleration / angular_acceleration_world of motion/kinematics.hpp, with Jets), by
/// Levenberg–Marquardt over unit poses (PoseManifold) from `initial`: 6 equations in 6 unknowns,
/// the independent check of second_end_control_pose (end_construction.hpp) for a unit S0.
EndFitResult fit_second_end_control_pose(const Pose<double>& s0, const Pose<double>& s1,
                                         const Vector3<double>& reference_point,
                                         const Vector3<double>& acceleration,
                                         const Vector3<double>& angular_acceleration, double rate,
                                         const SecondEndRates& second, const Pose<double>& initial);

struct EnergyOptions {
  /// Body points whose accelerations enter the energy (body coordinates); default: the
  /// reference point and the points at unit distance along the body axes from it.
  std::vector<Vector3<double>> body_points;
  int quadrature_nodes = 24;  ///< Gauss–Legendre nodes on [t0, t1]
  int max_iterations = 200;
};

struct EnergyFitResult {
  BezierMotion<double> optimum;
  BezierMotion<double> closed_form;
  double energy_optimum = 0;
  double energy_closed_form = 0;
  /// (E_closed − E_opt)/E_opt: how much the closed-form motion gives away.
  double relative_excess = 0;
  /// max |coefficient difference| over the control poses of the two motions.
  double control_pose_distance = 0;
  /// The fitted free parts of S̄0S1 and S̄nSn−1 (if those ends carry twists) and the unit ones.
  EndFreeParts<double> start_free{1, 0}, end_free{1, 0};
  EndFreeParts<double> start_unit{1, 0}, end_unit{1, 0};
  bool converged = false;
  std::string brief_report;
};

/// The energy of a motion as EnergyOptions defines it (the same quadrature).
double motion_energy(const BezierMotion<double>& m, const EnergyOptions& options,
                     const Vector3<double>& reference_point);

/// Minimise the energy over the free parameters (file comment). Throws ConstraintError as
/// interpolate_bezier() does.
EnergyFitResult fit_bezier_energy(std::span<const PoseConstraint> constraints,
                                  const BezierOptions& options = {},
                                  const EnergyOptions& energy = {});

}  // namespace g4motion::fitting
