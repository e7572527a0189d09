// zefran_kumar (optimal_motion.hpp): closed-form optima (translations: the cubic Hermite
// interpolant; rotations about a fixed principal axis: the cubic in the angle), the integrand
// against metrics.hpp's and against the rate of the angular momentum, and the optimum below the
// other methods (g4_bezier, screw_bezier, product_bezier) on the paper's examples and on seeded
// random problems, every constraint met.
#include "g4motion/fitting/optimal_motion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "g4motion/fitting/lie_methods.hpp"
#include "g4motion/fitting/matrix_methods.hpp"
#include "g4motion/motion/metrics.hpp"
#include "support/problems.hpp"
#include "support/random.hpp"

namespace {

using namespace g4motion;
using namespace g4motion::fitting;
using V3 = Vector3<double>;

/// ∫|p″|² of the cubic Hermite interpolant on an interval of length h (per coordinate summed):
/// (4/h)(|v0|² + v0·v1 + |v1|²) − (12/h²)(v0 + v1)·Δp + (12/h³)|Δp|².
template <class V>
double hermite_energy(double h, const V& dp, const V& v0, const V& v1) {
  return 4 / h * (v0.dot(v0) + v0.dot(v1) + v1.dot(v1)) - 12 / (h * h) * (v0 + v1).dot(dp) +
         12 / (h * h * h) * dp.dot(dp);
}
double hermite_energy(double h, double dp, double v0, double v1) {
  return hermite_energy(h, Eigen::Matrix<double, 1, 1>(dp), Eigen::Matrix<double, 1, 1>(v0),
                        Eigen::Matrix<double, 1, 1>(v1));
}

/// The rotors' dot product (independent of the library's): cos of half the relative angle.
double rotor_dot_for_test(const Pose<double>& a, const Pose<double>& b) {
  return a.real_quat().w * b.real_quat().w + a.real_quat().x * b.real_quat().x +
         a.real_quat().y * b.real_quat().y + a.real_quat().z * b.real_quat().z;
}

PoseConstraint at(double t, const Pose<double>& pose) { return {t, pose, std::nullopt}; }
PoseConstraint at(double t, const Pose<double>& pose, const V3& v, const V3& omega) {
  return {t, pose, Twist{v, omega}};
}

/// metrics.hpp's energy on a fine composite rule (relative error far below the tolerances here).
template <Motion M>
double fine_energy(const M& m, const Body& body) {
  return covariant_acceleration_energy(m, body, Quadrature{32, 10});
}

void expect_constraints_met(const OptimalMotionResult& r, double tol) {
  EXPECT_LE(r.residual_position, tol);
  EXPECT_LE(r.residual_rotation, tol);
  EXPECT_LE(r.residual_velocity, tol);
  EXPECT_LE(r.residual_angular_velocity, tol);
}

TEST(OptimalMotion, TranslationIsTheCubicHermiteInterpolant) {
  // Every pose the same rotation R, angular velocities 0: the centre moves as p(t) + R c, the
  // optimum is the cubic Hermite interpolant of p in each interval — which a degree-d ≥ 3
  // B-spline of translators (a polynomial spline) contains, so E_K is exact for every K.
  const Pose<double> r = Pose<double>::rotation(normalized_axis(V3(1, -2, 0.5)), 0.7);
  const Body body = Body::box(V3(1, 2, 3), 2.5, V3(0.1, 0.2, -0.3));
  const auto pose = [&](const V3& p) { return r * Pose<double>::translation(p); };
  const V3 p0(0, 0, 0), p1(1, 2, -1), p2(3, 1, 0), v0(1, 0, 0), v1(0, 1, 1), v2(-1, 0.5, 2);
  const V3 zero = V3::Zero();
  for (int degree : {3, 8}) {
    OptimalMotionOptions o;
    o.body = body;
    o.degree = degree;
    o.spans_per_interval = 2;
    // One interval.
    MotionProblem one{{at(0, pose(p0), v0, zero), at(1.5, pose(p1), v1, zero)}};
    const OptimalMotionResult a = zefran_kumar(one, o);
    const double ea = body.mass * hermite_energy(1.5, V3(p1 - p0), v0, v1);
    EXPECT_NEAR(a.energy, ea, 1e-8 * ea) << "degree " << degree;
    EXPECT_NEAR(a.energy_half_step, ea, 1e-8 * ea);
    EXPECT_LE(a.discretisation_error, 1e-8 * ea);
    EXPECT_NEAR(fine_energy(a.motion, body), ea, 1e-8 * ea);
    expect_constraints_met(a, 1e-12);
    // Pointwise: the centre on the cubic Hermite of the centre's positions and velocities. The
    // curve error δ of a stationary point enters the energy quadratically (m∫|δ̈|² ≲ |E_K − E|),
    // so with E_K exact to ~1e-9 relative the path agrees to well below 1e-5 of the motion's size
    // (measured: ~1e-10).
    for (double t : {0.1, 0.37, 0.75, 1.2, 1.45}) {
      const double h = 1.5, s = t / h;
      const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s,
                   h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
      const V3 c0 = pose(p0).transform_point(body.centre),
               c1 = pose(p1).transform_point(body.centre);
      const V3 hermite = h00 * c0 + h10 * h * v0 + h01 * c1 + h11 * h * v1;
      const V3 got = a.motion.evaluate(t).transform_point(body.centre);
      EXPECT_LE((got - hermite).norm(), 1e-7 * (1 + (p1 - p0).norm()))
          << "degree " << degree << ", t = " << t;
    }
    // Three poses with an interior velocity: the sum of the intervals' Hermite energies.
    MotionProblem three{
        {at(0, pose(p0), v0, zero), at(1, pose(p1), v1, zero), at(2.5, pose(p2), v2, zero)}};
    const OptimalMotionResult b = zefran_kumar(three, o);
    const double eb = body.mass * (hermite_energy(1, V3(p1 - p0), v0, v1) +
                                   hermite_energy(1.5, V3(p2 - p1), v1, v2));
    EXPECT_NEAR(b.energy, eb, 1e-8 * eb) << "degree " << degree;
    EXPECT_LE(b.discretisation_error, 1e-8 * eb);
    expect_constraints_met(b, 1e-12);
    // The interior velocity free: the optimum is the C² cubic spline, whose interior velocity
    // minimises the quadratic E_0(v0, v) + E_1(v, v2): (8/h0 + 8/h1) v = 12Δp0/h0² + 12Δp1/h1² −
    // 4v0/h0 − 4v2/h1.
    MotionProblem free{{at(0, pose(p0), v0, zero), at(1, pose(p1)), at(2.5, pose(p2), v2, zero)}};
    const OptimalMotionResult c = zefran_kumar(free, o);
    const V3 v =
        (12 * (p1 - p0) / 1.0 + 12 * (p2 - p1) / (1.5 * 1.5) - 4 * v0 / 1.0 - 4 * v2 / 1.5) /
        (8 / 1.0 + 8 / 1.5);
    const double ec = body.mass * (hermite_energy(1, V3(p1 - p0), v0, v) +
                                   hermite_energy(1.5, V3(p2 - p1), v, v2));
    EXPECT_NEAR(c.energy, ec, 1e-8 * ec) << "degree " << degree;
    EXPECT_LT(ec, eb);
    expect_constraints_met(c, 1e-12);
    EXPECT_LE((kinematics(c.motion, 1.0).velocity - v).norm(), 1e-5);
    // No velocity at all: the straight line at constant speed, energy 0.
    MotionProblem line{{at(0, pose(p0)), at(2, pose(p1))}};
    EXPECT_LE(zefran_kumar(line, o).energy, 1e-12);
  }
}

TEST(OptimalMotion, PrincipalAxisRotationIsTheCubicInTheAngle) {
  // Rotation about the body's principal z axis, angular velocities along it: ω × Iω = 0, and the
  // optimum is θ(t) cubic with E = I_z × the Hermite formula in θ. The spline's combinations of
  // rotors about z are not polynomial in θ: the error shrinks as the spans double.
  const Body body = Body::box(V3(1, 2, 3), 1.5);
  const double iz = body.inertia(2, 2);
  const V3 z = V3::UnitZ();
  const double h = 1.2, th0 = 0.3, th1 = 2.4, w0 = 0.5, w1 = -1.0;
  MotionProblem problem{{at(0, Pose<double>::rotation(z, th0), V3::Zero(), w0 * z),
                         at(h, Pose<double>::rotation(z, th1), V3::Zero(), w1 * z)}};
  const double exact = iz * hermite_energy(h, th1 - th0, w0, w1);
  for (int degree : {3, 5, 8}) {
    double previous_error = 1e300;
    for (int spans : {1, 2, 4}) {
      OptimalMotionOptions o;
      o.body = body;
      o.degree = degree;
      o.spans_per_interval = spans;
      o.quadrature_nodes = 12;  // so that the quadrature error is below the discretisation error
      const OptimalMotionResult r = zefran_kumar(problem, o);
      const double error = r.energy - exact;
      std::printf(
          "  rotation: degree %d, K = %d: E_K = %.12g, E_2K = %.12g, exact %.12g, E_K − exact = "
          "%.3g, "
          "|E_K − E_2K| = %.3g, fine quadrature %.12g, %d + %d iterations, %.2f + %.2f ms\n",
          degree, spans, r.energy, r.energy_half_step, exact, error, r.discretisation_error,
          fine_energy(r.motion, body), r.solve.iterations, r.solve_half_step->iterations,
          1e3 * r.solve.seconds, 1e3 * r.solve_half_step->seconds);
      // A feasible curve: not below the optimum (beyond the solver's tolerance).
      EXPECT_GT(error, -1e-9 * exact);
      // The finer energy within the stated error of the exact one; the coarse one within twice
      // it (the error of E_K is the stated one plus that of E_2K, which is smaller).
      EXPECT_LE(std::abs(r.energy_half_step - exact), r.discretisation_error + 1e-9 * exact);
      EXPECT_LE(std::abs(error), 2 * r.discretisation_error + 1e-9 * exact);
      // Doubling the spans shrinks the error, until it reaches the solver's tolerance (1e-10 of E).
      if (previous_error > 1e-8 * exact) {
        EXPECT_LT(std::abs(error), previous_error) << "degree " << degree << ", K = " << spans;
      }
      previous_error = std::abs(error);
      expect_constraints_met(r, 1e-12);
    }
    EXPECT_LT(previous_error, (degree == 3 ? 1e-4 : 1e-8) * exact) << "degree " << degree;
  }
}

/// A few motions with rotation and translation: random B-splines and a Bézier.
std::vector<BSplineMotion<double>> sample_motions() {
  test::Rng rng(814);
  std::vector<BSplineMotion<double>> out;
  for (int degree : {3, 4, 5}) {
    std::vector<Pose<double>> p = test::random_poses(rng, degree + 3, true);
    out.push_back(BSplineMotion<double>::clamped_uniform(p, degree, -0.5, 1.5));
  }
  return out;
}

TEST(OptimalMotion, IntegrandAgreesWithMetrics) {
  // The Jet-templated residual here and metrics.hpp's covariant_acceleration_density are
  // independent implementations of m|c̈|² + gᵀIg; the body is not principal and off-centre.
  Matrix3<double> inertia;
  inertia << 0.9, 0.1, -0.05, 0.1, 0.7, 0.08, -0.05, 0.08, 0.5;
  const Body body = Body::from_inertia(1.7, inertia, V3(0.2, -0.1, 0.3));
  const Eigen::LLT<Matrix3<double>> llt(body.inertia);
  const Matrix3<double> lt = llt.matrixL().transpose();
  for (const BSplineMotion<double>& m : sample_motions()) {
    for (double t : {-0.4, 0.1, 0.5, 0.77, 1.3}) {
      const auto d = m.evaluate_with_derivatives(t);
      const double mine = covariant_acceleration_residual(d, std::sqrt(body.mass), lt, body.inertia,
                                                          body.inertia.inverse(), body.centre)
                              .squaredNorm();
      const double theirs = covariant_acceleration_integrand(m, body, t);
      EXPECT_NEAR(mine, theirs, 1e-10 * std::max(1.0, theirs)) << "t = " << t;
    }
  }
}

TEST(OptimalMotion, AngularResidualIsTheRateOfAngularMomentum) {
  // The sign of the ω × Iω term: for a body of inertia I at its centre, I g = Iω̇ + ω × Iω is the
  // body-axes rate of the world angular momentum L = R I ω, Rᵀ dL/dt (Euler's equations), taken
  // here by central differences of L from the exact ω at neighbouring parameters.
  Matrix3<double> inertia;
  inertia << 0.9, 0.1, -0.05, 0.1, 0.7, 0.08, -0.05, 0.08, 0.5;
  const Body body = Body::from_inertia(1.0, inertia, V3::Zero());
  const Eigen::LLT<Matrix3<double>> llt(body.inertia);
  const Matrix3<double> lt = llt.matrixL().transpose();
  for (const BSplineMotion<double>& m : sample_motions()) {
    const auto momentum = [&](double t) {
      const Kinematics<double> k = kinematics(m, t);
      return V3(k.pose.normalized().rotation_matrix() * body.inertia * k.angular_velocity_body);
    };
    for (double t : {0.1, 0.5, 0.77}) {
      const double e = 1e-5;
      const V3 dl = (momentum(t + e) - momentum(t - e)) / (2 * e);
      const Matrix3<double> r = m.evaluate(t).normalized().rotation_matrix();
      const V3 expected = lt * body.inertia.inverse() * r.transpose() * dl;  // Lᵀ g
      const Eigen::Matrix<double, 6, 1> res =
          covariant_acceleration_residual(m.evaluate_with_derivatives(t), 1.0, lt, body.inertia,
                                          body.inertia.inverse(), body.centre);
      EXPECT_LE((res.tail<3>() - expected).norm(), 1e-6 * std::max(1.0, expected.norm()))
          << "t = " << t;
    }
  }
}

// ---- the optimum below the other methods -------------------------------------------------------

struct Compared {
  double optimum;         // metrics' energy of the K solution
  double error;           // its stated discretisation error
  double seconds;         // both solves
  double quadrature_gap;  // |solver's quadrature − the fine one| / E
  std::vector<std::pair<std::string, double>> others;
};

/// zefran_kumar and the other methods on one problem, all energies by metrics.hpp's integrand and
/// one fine quadrature; the optimum meets the constraints to `tol`.
Compared compare(const MotionProblem& problem, const Body& body, double tol) {
  OptimalMotionOptions o;
  o.body = body;
  const OptimalMotionResult r = zefran_kumar(problem, o);
  expect_constraints_met(r, tol);
  const double fine = fine_energy(r.motion, body);
  Compared c{fine,
             r.discretisation_error,
             r.solve.seconds + r.solve_half_step->seconds,
             std::abs(fine - r.energy) / fine,
             {}};
  // The solver's quadrature (d + 1 nodes per span) and the fine one agree far inside the stated
  // error.
  EXPECT_NEAR(c.optimum, r.energy, 1e-8 * r.energy + 0.1 * r.discretisation_error);
  BezierOptions bo;
  bo.reference_point = problem.reference_point;
  c.others.emplace_back("g4_bezier", fine_energy(interpolate_bezier(problem.poses, bo), body));
  try {
    c.others.emplace_back("screw_bezier", fine_energy(screw_bezier(problem), body));
    c.others.emplace_back("product_bezier", fine_energy(product_bezier(problem), body));
  } catch (const ConstraintError&) {  // |Ω| ≥ 6π/h: no cubic Lie-group segment
  }
  for (const auto& [name, e] : c.others) EXPECT_LE(c.optimum, e + c.error + 1e-9 * e) << name;
  return c;
}

TEST(OptimalMotion, PaperExamplesBelowTheOtherMethods) {
  const std::vector<MotionProblem> examples = test::paper_example_problems();
  for (std::size_t i = 0; i < examples.size(); ++i) {
    const Body body = Body::unit_cube_at(examples[i].reference_point);
    const Compared c = compare(examples[i], body, 1e-10);
    std::printf("  example %zu: optimum %.10g (± %.2g, quadrature gap %.1e, %.1f ms)", i + 1,
                c.optimum, c.error, c.quadrature_gap, 1e3 * c.seconds);
    for (const auto& [method, e] : c.others) std::printf(", %s %.10g", method.c_str(), e);
    std::printf("\n");
  }
}

TEST(OptimalMotion, RandomProblemsBelowTheOtherMethods) {
  double smallest_ratio = 1e300, seconds = 0, gap = 0;
  const int count = 20;
  for (int seed = 0; seed < count; ++seed) {
    const MotionProblem problem =
        test::random_motion_problem(7000 + static_cast<std::uint64_t>(seed));
    test::Rng rng(static_cast<std::uint64_t>(seed));
    const Body body = Body::box(V3(1.0, 0.6, 0.3) + test::random_vector(rng, 0.2).cwiseAbs(), 1.5,
                                test::random_vector(rng, 0.3));
    const Compared c = compare(problem, body, 1e-9);
    seconds += c.seconds;
    gap = std::max(gap, c.quadrature_gap);
    for (const auto& [method, e] : c.others)
      smallest_ratio = std::min(smallest_ratio, e / c.optimum);
  }
  std::printf(
      "  %d random problems: smallest energy ratio (other method / optimum) %.6f, worst quadrature "
      "gap "
      "%.1e, mean solve time %.1f ms\n",
      count, smallest_ratio, gap, 1e3 * seconds / count);
}

TEST(OptimalMotion, SkipsTheHalfStepAndRefusesBadInput) {
  MotionProblem problem{{at(0, Pose<double>::identity(), V3(1, 0, 0), V3(0, 0, 1)),
                         at(1, Pose<double>::translation(V3(1, 1, 0)))}};
  OptimalMotionOptions o;
  o.half_step = false;
  const OptimalMotionResult r = zefran_kumar(problem, o);
  EXPECT_TRUE(std::isnan(r.energy_half_step));
  EXPECT_TRUE(std::isnan(r.discretisation_error));
  EXPECT_FALSE(r.solve_half_step.has_value());
  EXPECT_GT(r.energy, 0);
  expect_constraints_met(r, 1e-12);

  const auto kind_of = [&](const MotionProblem& p, const OptimalMotionOptions& opt) {
    try {
      (void)zefran_kumar(p, opt);
    } catch (const ConstraintError& e) {
      return static_cast<int>(e.kind());
    }
    return -1;
  };
  const int invalid = static_cast<int>(ConstraintError::Kind::invalid);
  OptimalMotionOptions bad = o;
  bad.degree = 2;
  EXPECT_EQ(kind_of(problem, bad), invalid);
  bad = o;
  bad.spans_per_interval = 0;
  EXPECT_EQ(kind_of(problem, bad), invalid);
  bad = o;
  bad.body.mass = -1;
  EXPECT_EQ(kind_of(problem, bad), invalid);
  MotionProblem one{{problem.poses.front()}};
  EXPECT_EQ(kind_of(one, o), invalid);
}

// ---- the Euler–Lagrange equation of an isotropic body ------------------------------------------

TEST(OptimalMotion, IsotropicRotationSolvesEulerLagrange) {
  // With I = λ·1 and the centre at rest, E = λ ∫ |ω̇|² (ω the body angular velocity, Ṙ = R[ω]×),
  // whose extremals satisfy ω⃛ + ω × ω̈ = 0 (Žefran, Kumar & Croke 1998: δω = η̇ + ω × η, twice by
  // parts). ω̇ is exact on the spline (angular_acceleration_body); ω̈ and ω⃛ are its central first
  // and second differences at step e = 1e-3 h (truncation ~e²|ω⁽⁵⁾|, rounding ~1e-16|ω̇|/e², both
  // far below the tolerance). The solves are converged far below the discretisation error
  // (function_tolerance 1e-16), so what is left is the discretisation: the spline matches the
  // optimum's energy to ~1e-9 but its third derivative only to ~(spline error)·(d K/h)³, and the
  // residual relative to the interval's largest |ω⃛| + |ω||ω̈| was measured ≤ 9e-4 at K = 2 and
  // ≤ 2.2e-4 at K = 4 on these problems (the opposite sign, ω⃛ − ω × ω̈, gives O(1)). The test
  // asserts 3e-3 and 1e-3 and that refining the spans lowers the residual.
  // The default body: the unit cube at the body origin, I = (1/6)·1.
  test::Rng rng(2718);
  double worst[2] = {0, 0};
  for (int trial = 0; trial < 4; ++trial) {
    MotionProblem problem;
    Pose<double> r = Pose<double>::rotation(test::random_axis<double>(rng), 0.4 * trial);
    double t = 0;
    const int poses = 2 + trial % 2;
    for (int k = 0; k < poses; ++k) {
      const bool twist = k == 0 || k + 1 == poses;
      problem.poses.push_back(twist ? at(t, r, V3::Zero(), test::random_vector(rng, 2.0))
                                    : at(t, r));
      r = r * Pose<double>::rotation(test::random_axis<double>(rng), 1.0 + 0.5 * trial);
      t += 1.0 + 0.25 * k;
    }
    double residual[2] = {0, 0}, opposite = 0;
    for (int which = 0; which < 2; ++which) {
      OptimalMotionOptions o;
      o.spans_per_interval = 2 << which;
      o.half_step = false;
      o.function_tolerance = 1e-16;  // converged far below the discretisation error
      o.max_iterations = 1000;
      const OptimalMotionResult z = zefran_kumar(problem, o);
      expect_constraints_met(z, 1e-10);
      const auto dw = [&](double u) {
        const auto d = z.motion.evaluate_with_derivatives(u);
        return V3(angular_acceleration_body(d.pose, d.first, d.second));
      };
      for (std::size_t k = 0; k + 1 < problem.poses.size(); ++k) {
        const double a = problem.poses[k].t, b = problem.poses[k + 1].t, h = b - a, e = 1e-3 * h;
        double scale = 0, worst_here = 0, opposite_here = 0;
        for (int i = 1; i < 16; ++i) {
          const double u = a + h * (static_cast<double>(i) / 16);
          const auto d = z.motion.evaluate_with_derivatives(u);
          const V3 w = angular_velocity_body(d.pose, d.first);
          const V3 w2 = (dw(u + e) - dw(u - e)) / (2 * e);
          const V3 w3 = (dw(u + e) - 2 * dw(u) + dw(u - e)) / (e * e);
          scale = std::max(scale, w3.norm() + w.norm() * w2.norm());
          worst_here = std::max(worst_here, (w3 + w.cross(w2)).norm());
          opposite_here = std::max(opposite_here, (w3 - w.cross(w2)).norm());
        }
        residual[which] = std::max(residual[which], worst_here / scale);
        if (which == 1) opposite = std::max(opposite, opposite_here / scale);
      }
    }
    std::printf(
        "  isotropic rotation %d: relative Euler–Lagrange residual %.2e (K = 2), %.2e (K = 4); "
        "the mirror ω⃛ − ω × ω̈: %.2e\n",
        trial, residual[0], residual[1], opposite);
    EXPECT_LE(residual[0], 3e-3) << "trial " << trial;
    EXPECT_LE(residual[1], 1e-3) << "trial " << trial;
    EXPECT_LT(residual[1], residual[0]) << "trial " << trial;
    // The measure tells the equation from its mirror (ω × ω̈ is not small on these motions).
    EXPECT_GT(opposite, 50 * residual[1]) << "trial " << trial;
    worst[0] = std::max(worst[0], residual[0]);
    worst[1] = std::max(worst[1], residual[1]);
  }
  std::printf("  worst: %.2e (K = 2), %.2e (K = 4)\n", worst[0], worst[1]);
}

// ---- the global optimum over the homotopy classes ---------------------------------------------

/// The other methods on a problem: name, motion (as a start), metrics' energy and whether it meets
/// every constraint (metrics.hpp's residuals within 1e-8 of the problem's scale).
struct Other {
  std::string name;
  std::function<Pose<double>(double)> pose;
  double energy;
  bool meets;
};

template <class M>
Other other_of(const std::string& name, M motion, const MotionProblem& problem, const Body& body) {
  std::vector<PoseTarget> targets;
  double scale = 1;
  for (const PoseConstraint& c : problem.poses) {
    PoseTarget target{c.t, c.pose, std::nullopt, std::nullopt};
    if (c.twist) {
      target.velocity = c.twist->velocity;
      target.angular_velocity = c.twist->angular_velocity;
      scale = std::max({scale, 1 + c.twist->velocity.norm(), 1 + c.twist->angular_velocity.norm()});
    }
    scale = std::max(scale, 1 + c.pose.transform_point(problem.reference_point).norm());
    targets.push_back(target);
  }
  const ConstraintResiduals<double> r =
      constraint_residuals(motion, std::span<const PoseTarget>(targets), problem.reference_point);
  const bool meets =
      std::max({r.position, r.rotation, r.velocity, r.angular_velocity}) <= 1e-8 * scale;
  const double e = fine_energy(motion, body);
  auto held = std::make_shared<M>(std::move(motion));
  return {name, [held](double t) { return held->evaluate(t); }, e, meets};
}

std::vector<Other> other_methods(const MotionProblem& problem, const Body& body) {
  std::vector<Other> out;
  BezierOptions bo;
  bo.reference_point = problem.reference_point;
  const auto attempt = [&](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::exception&) {  // a method that cannot build this problem
    }
  };
  attempt([&] {
    out.push_back(other_of("g4_bezier", interpolate_bezier(problem.poses, bo), problem, body));
  });
  attempt([&] { out.push_back(other_of("screw_bezier", screw_bezier(problem), problem, body)); });
  attempt(
      [&] { out.push_back(other_of("product_bezier", product_bezier(problem), problem, body)); });
  attempt(
      [&] { out.push_back(other_of("belta_kumar", belta_kumar(problem, body), problem, body)); });
  return out;
}

std::vector<InitialMotion> starts_of(const std::vector<Other>& others) {
  std::vector<InitialMotion> out;
  for (const Other& o : others) out.push_back({o.name, o.pose});
  return out;
}

/// A turn against its end angular velocities: Ω = −3 about z at both ends, the end pose turned by `degrees`.
MotionProblem turning_example(double degrees) {
  const V3 z = V3::UnitZ();
  return MotionProblem{
      {at(0, Pose<double>::identity(), V3::Zero(), -3 * z),
       at(1, Pose<double>::rotation(z, degrees * std::numbers::pi / 180), V3::Zero(), -3 * z)}};
}

TEST(OptimalMotion, TheTwoWritingsOfATurnHaveOneOptimum) {
  // 150° and 510° are the same rigid-body problem (the rotor changes sign). With Ω = −3 about the
  // principal z axis of the isotropic unit cube, the optimum of each class is the cubic in the
  // angle (PrincipalAxisRotationIsTheCubicInTheAngle): I_z × the Hermite energy of +150° (63.1)
  // or of −210° (0.885) — the long way round is the optimum, written either way, and the bound of
  // optimal_motion.hpp is exact for it (a rotation about a fixed principal axis).
  const Body body = Body::unit_cube_at();
  const double iz = body.inertia(2, 2);
  const double exact_long = iz * hermite_energy(1.0, -210 * std::numbers::pi / 180, -3.0, -3.0);
  std::vector<double> energies;
  for (const double degrees : {150.0, 510.0}) {
    const MotionProblem problem = turning_example(degrees);
    EXPECT_NEAR(class_energy_bound(problem, body, {TurnClass::long_way}), exact_long,
                1e-12 * exact_long);
    // The short way turns 150° against Ω: the bound sees only |Ω| (which could sweep 172°), so
    // it is 0 there (the class's optimum is I_z × the Hermite energy of +150°, 63.1).
    EXPECT_EQ(class_energy_bound(problem, body, {TurnClass::short_way}), 0.0);
    const std::vector<Other> others = other_methods(problem, body);
    for (const bool with_starts : {false, true}) {
      OptimalMotionOptions o;
      o.body = body;
      if (with_starts) o.initial_motions = starts_of(others);
      const OptimalMotionResult z = zefran_kumar(problem, o);
      expect_constraints_met(z, 1e-10);
      const double e = fine_energy(z.motion, body);
      std::printf(
          "  %g°%s: E = %.10g ± %.2g (exact %.10g), classes %s, start %s, %d solves, %g excluded\n",
          degrees, with_starts ? " (other methods as starts)" : "", e, z.discretisation_error,
          exact_long, turn_classes_text(z.classes).c_str(), z.start.c_str(), z.class_solves,
          z.classes_excluded);
      EXPECT_EQ(z.classes, std::vector<TurnClass>{TurnClass::long_way});
      EXPECT_NEAR(e, exact_long, 2 * z.discretisation_error + 1e-8 * exact_long);
      EXPECT_TRUE(z.search_complete);
      for (const Other& other : others) {
        std::printf("    %s: %.10g%s\n", other.name.c_str(), other.energy,
                    other.meets ? "" : " (misses a constraint)");
        if (other.meets) {
          EXPECT_LE(e, other.energy + z.discretisation_error + 1e-9 * other.energy) << other.name;
        }
      }
      energies.push_back(e);
    }
  }
  for (const double e : energies) EXPECT_NEAR(e, energies.front(), 1e-8 * exact_long);
}

/// A seeded problem that tempts the long way: 2–3 poses, each turning by π ∓ U(0, 0.4) from the
/// last, with end angular velocities against the short way (|Ω| ≈ the long way's mean rate) and
/// some translation.
MotionProblem long_way_problem(std::uint64_t seed) {
  test::Rng rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  MotionProblem problem;
  problem.reference_point = test::random_vector(rng, 0.3);
  const int poses = 2 + static_cast<int>(seed % 2);
  Pose<double> s = test::random_pose(rng, 1.0);
  double t = 0;
  std::vector<double> params;
  std::vector<Pose<double>> unit;
  for (int k = 0; k < poses; ++k) {
    params.push_back(t);
    unit.push_back(s);
    s = s *
        Pose<double>::rotation(test::random_axis<double>(rng),
                               std::numbers::pi + (u(rng) - 0.5) * 0.8) *
        Pose<double>::translation(test::random_vector(rng, 0.5));
    t += 0.8 + 0.4 * u(rng);
  }
  for (int k = 0; k < poses; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    PoseConstraint c = at(params[uk], unit[uk] * (u(rng) < 0.5 ? -1.0 : 1.0));
    if (k == 0 || k + 1 == poses) {
      // The short chord's world angular velocity at this end, reversed and scaled to the long way.
      const std::size_t a = k == 0 ? 0 : uk - 1;
      Pose<double> next = unit[a + 1];
      if (rotor_dot_for_test(unit[a], next) < 0) next = -next;
      const Pose<double> chord = log(unit[a].reverse() * next) / (params[a + 1] - params[a]);
      const Pose<double> at_pose = k == 0 ? unit[0] : next;
      const Twist w = twist_of(at_pose, chord, problem.reference_point);
      const double angle =
          2 * std::acos(std::min(1.0, std::abs(rotor_dot_for_test(unit[a], next))));
      const double rate = (2 * std::numbers::pi - angle) / angle * (0.7 + 0.6 * u(rng));
      c.twist = Twist{test::random_vector(rng, 1.0),
                      -rate * w.angular_velocity + test::random_vector(rng, 0.3)};
    }
    problem.poses.push_back(c);
  }
  return problem;
}

TEST(OptimalMotion, SignFlipsLeaveTheGlobalOptimumUnchanged) {
  // On seeded problems that tempt the long way, flipping the signs of any subset of the poses
  // changes nothing of the rigid-body problem: zefran_kumar's energy, classes and transforms
  // agree to the discretisation error (the search sees only the rigid-body problem; the other
  // methods' starts differ, the optimum does not), and the optimum is never above another method
  // that meets the constraints beyond its discretisation error — with the other methods as starts,
  // and without (the class search alone).
  const Body body = Body::box(V3(1.0, 0.7, 0.4), 1.3, V3(0.05, -0.1, 0.02));
  int long_chosen = 0, count = 0, solves = 0;
  double excluded = 0;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    const MotionProblem problem = long_way_problem(900 + seed);
    MotionProblem flipped = problem;
    for (std::size_t k = 0; k < flipped.poses.size(); ++k)
      if (((seed + 1) >> k) & 1) flipped.poses[k].pose = -flipped.poses[k].pose;
    const std::vector<Other> others = other_methods(problem, body);
    OptimalMotionOptions o;
    o.body = body;
    const OptimalMotionResult alone = zefran_kumar(problem, o);
    o.initial_motions = starts_of(others);
    const OptimalMotionResult a = zefran_kumar(problem, o);
    o.initial_motions = starts_of(other_methods(flipped, body));
    const OptimalMotionResult b = zefran_kumar(flipped, o);
    expect_constraints_met(a, 1e-9);
    expect_constraints_met(b, 1e-9);
    const double ea = fine_energy(a.motion, body), eb = fine_energy(b.motion, body);
    const double ealone = fine_energy(alone.motion, body);
    const double err = std::max(a.discretisation_error, b.discretisation_error);
    EXPECT_NEAR(ea, eb, err + 1e-9 * ea) << "seed " << seed;
    EXPECT_EQ(a.classes, b.classes) << "seed " << seed;
    double transform_gap = 0;
    for (int i = 0; i <= 32; ++i) {
      const double t = a.motion.t0() + (a.motion.t1() - a.motion.t0()) * i / 32.0;
      const Matrix4<double> ma = a.motion.evaluate(t).normalized().to_matrix();
      const Matrix4<double> mb = b.motion.evaluate(t).normalized().to_matrix();
      transform_gap = std::max(transform_gap, (ma - mb).cwiseAbs().maxCoeff());
    }
    // A stationary point: the solver's relative cost tolerance τ = 1e-10 and the discretisation
    // error leave the transforms unsettled by ~√τ + √(error/E) (the energy is quadratic near the
    // optimum); measured ≤ 3e-6.
    EXPECT_LE(transform_gap, 10 * (std::sqrt(1e-10) + std::sqrt(err / ea))) << "seed " << seed;
    std::printf(
        "  seed %llu: E = %.8g ± %.1g (flipped %.8g, without starts %.8g), classes %s, start %s, "
        "%d "
        "solves, %g excluded, transform gap %.1e\n",
        static_cast<unsigned long long>(seed), ea, a.discretisation_error, eb, ealone,
        turn_classes_text(a.classes).c_str(), a.start.c_str(), a.class_solves, a.classes_excluded,
        transform_gap);
    for (const Other& other : others) {
      if (!other.meets) continue;
      EXPECT_LE(ea, other.energy + a.discretisation_error + 1e-9 * other.energy)
          << other.name << ", seed " << seed;
      EXPECT_LE(ealone, other.energy + alone.discretisation_error + 1e-9 * other.energy)
          << other.name << " (no starts), seed " << seed;
    }
    for (const TurnClass c : a.classes) long_chosen += c == TurnClass::long_way;
    count += static_cast<int>(a.classes.size());
    solves += a.class_solves;
    excluded += a.classes_excluded;
    // The bound of the winner's pattern is below its energy.
    EXPECT_LE(a.class_bound, a.energy * (1 + 1e-9)) << "seed " << seed;
  }
  std::printf("  %d of %d intervals the long way; %d solves, %g patterns excluded by the bound\n",
              long_chosen, count, solves, excluded);
  EXPECT_GT(long_chosen, 0);
}

}  // namespace
