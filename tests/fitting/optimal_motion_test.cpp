// zefran_kumar (optimal_motion.hpp): closed-form optima (translations: the cubic Hermite
// interpolant; rotations about a fixed principal axis: the cubic in the angle), the integrand
// against metrics.hpp's and against the rate of the angular momentum, and the optimum below the
// other methods (g4_bezier, screw_bezier, product_bezier) on the paper's examples and on seeded
// random problems, every constraint met.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "g4motion/fitting/lie_methods.hpp"
#include "g4motion/fitting/optimal_motion.hpp"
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
  double optimum;  // metrics' energy of the K solution
  double error;    // its stated discretisation error
  double seconds;  // both solves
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
  Compared c{fine, r.discretisation_error, r.solve.seconds + r.solve_half_step->seconds,
             std::abs(fine - r.energy) / fine, {}};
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
  for (const auto& [name, e] : c.others)
    EXPECT_LE(c.optimum, e + c.error + 1e-9 * e) << name;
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

}  // namespace
