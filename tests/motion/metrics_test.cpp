// The comparison metrics (metrics.hpp) against independent computations: energies in closed form
// (a cubic translation, rotations at constant rate about principal and non-principal axes), the
// gyroscopic sign against the rate of change of angular momentum by finite differences, the swept
// energy against sums over the body's points, invariance under changes of frame, the quadrature
// against a much finer one and against per-segment sums, extreme speeds in closed form and against
// dense grids, and constraint residuals on targets sampled from a motion, exact and perturbed.
#include "g4motion/motion/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/body.hpp"
#include "g4motion/motion/bspline.hpp"
#include "g4motion/motion/invariance.hpp"
#include "g4motion/motion/path_metrics.hpp"
#include "g4motion/motion/piecewise.hpp"
#include "g4motion/motion/slerp.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using P = Pose<double>;
using V = Vector3<double>;
using M3 = Matrix3<double>;

constexpr double kPi = 3.14159265358979323846;

/// S(t) = B · R(a, w t) · W: a rotation at the constant rate w about the axis a through the origin,
/// preceded by the body-frame change B and followed by the world-frame change W. Its derivatives
/// are exact: d^k/dt^k cos(wt/2) = (w/2)^k cos(wt/2 + kπ/2), likewise sin, and S is linear in R.
struct UniformRotation {
  using Scalar = double;
  static constexpr int kMaxDerivativeOrder = kAnyDerivativeOrder;
  V axis;
  double rate;
  double a = 0.0, b = 1.0;
  P before = P();
  P after = P();

  double t0() const { return a; }
  double t1() const { return b; }
  P derivative(double t, int k) const {
    const double f = std::pow(rate / 2, k), phase = rate * t / 2 + k * kPi / 2;
    const double c = f * std::cos(phase), s = f * std::sin(phase);
    return before * P(c, 0.0, 0.0, 0.0, s * axis.z(), -s * axis.y(), s * axis.x(), 0.0) * after;
  }
  P evaluate(double t) const { return derivative(t, 0); }
  PoseDerivatives<double> evaluate_with_derivatives(double t) const {
    return {evaluate(t), derivative(t, 1), derivative(t, 2)};
  }
  double reference_norm() const { return 1.0; }
};
static_assert(Motion<UniformRotation>);

/// The body seen from new body coordinates x′ with x = G x′ (the body-frame change S ↦ G S).
Body body_in_frame(const Body& body, const P& g) {
  const M3 r = g.rotation_matrix();
  return Body::from_inertia(body.mass, r.transpose() * body.inertia * r,
                            reverse(g).transform_point(body.centre));
}

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

BezierMotion<double> random_bezier(test::Rng& rng, int poses, double t0 = 0.0, double t1 = 1.0) {
  return BezierMotion<double>(test::random_poses(rng, poses, true), t0, t1);
}

TEST(Metrics, GaussLegendreRuleIsExactToItsDegree) {
  for (int n = 1; n <= kMaxQuadratureNodes; ++n) {
    const auto rule = motion_detail::gauss_legendre(n);
    for (int k = 0; k <= 2 * n; ++k) {
      double sum = 0;
      for (int i = 0; i < n; ++i)
        sum +=
            rule.w[static_cast<std::size_t>(i)] * std::pow(rule.x[static_cast<std::size_t>(i)], k);
      const double exact = k % 2 == 1 ? 0.0 : 2.0 / (k + 1);
      if (k < 2 * n) {
        EXPECT_NEAR(sum, exact, 1e-14) << "n=" << n << " k=" << k;
      } else if (n <= 6) {  // the first degree it misses: the error is far above rounding
        EXPECT_GT(std::abs(sum - exact), 1e-6) << "n=" << n;
      }
    }
    for (int i = 0; i + 1 < n; ++i)
      EXPECT_LT(rule.x[static_cast<std::size_t>(i)], rule.x[static_cast<std::size_t>(i + 1)]);
  }
  EXPECT_THROW(motion_detail::gauss_legendre(0), std::invalid_argument);
  EXPECT_THROW(motion_detail::gauss_legendre(kMaxQuadratureNodes + 1), std::invalid_argument);
}

TEST(Metrics, PureTranslationEnergiesInClosedForm) {
  // c(t): the cubic Bézier curve of d0..d3 on [0.5, 2.5] (translations combine additively into the
  // translation by c(t)); c̈ = 6((1−u)a + u b)/L², a = Δ²d0, b = Δ²d1, so
  // ∫|c̈|² dt = 12(|a|² + a·b + |b|²)/L³. No rotation: both energies are m ∫|c̈|² dt.
  const std::vector<V> d{V(0.0, 0.0, 0.0), V(1.0, 2.0, -1.0), V(2.5, -1.0, 0.5), V(4.0, 0.5, 2.0)};
  std::vector<P> poses;
  for (const V& x : d) poses.push_back(P::translation(x));
  const double t0 = 0.5, t1 = 2.5, l = t1 - t0;
  const BezierMotion<double> m(poses, t0, t1);
  const V a = d[2] - 2 * d[1] + d[0], b = d[3] - 2 * d[2] + d[1];
  const Body body = Body::box(V(0.5, 1.0, 2.0), 3.0, V(0.2, 0.1, -0.4));
  const double expected =
      body.mass * 12.0 * (a.squaredNorm() + a.dot(b) + b.squaredNorm()) / (l * l * l);
  EXPECT_LT(relative(covariant_acceleration_energy(m, body), expected), 1e-13);
  EXPECT_LT(relative(swept_energy(m, body), expected), 1e-13);
  // The integrand is quadratic in t: one panel of two nodes is already exact.
  EXPECT_LT(relative(covariant_acceleration_energy(m, body, {1, 2}), expected), 1e-13);
  EXPECT_GT(relative(covariant_acceleration_energy(m, body, {1, 1}), expected), 1e-3);
}

TEST(Metrics, RotationAboutAPrincipalAxisAtConstantRate) {
  // ω = w e_z, a principal axis: ω̇ = 0 and ω × Iω = 0, so only the centre's centripetal
  // acceleration w²|d⊥| counts; ∫|ω×(ω×r)|² dm = w⁴ ∫|r⊥|² dm = w⁴ I_zz.
  const double w = 1.7, l = 2.0;
  const UniformRotation m{V(0.0, 0.0, 1.0), w, 0.0, l};
  const Body centred = Body::box(V(1.0, 2.0, 3.0), 2.0);
  const double w4 = std::pow(w, 4);
  const double swept = l * w4 * centred.inertia(2, 2);
  EXPECT_LT(std::abs(covariant_acceleration_energy(m, centred)), 1e-13 * swept);
  EXPECT_LT(relative(swept_energy(m, centred), swept), 1e-13);

  const Body offset = Body::box(V(1.0, 2.0, 3.0), 2.0, V(0.3, -0.4, 0.5));  // |d⊥| = 0.5
  EXPECT_LT(relative(covariant_acceleration_energy(m, offset), l * w4 * 2.0 * 0.25), 1e-13);
  EXPECT_LT(relative(swept_energy(m, offset), l * w4 * (offset.inertia(2, 2) + 2.0 * 0.25)), 1e-13);
}

TEST(Metrics, SpinAboutANonPrincipalAxisMatchesTheHandFormula) {
  // Constant ω = w a with a = (1, 1, 1)/√3 not principal for the box: ω̇ = 0,
  // g = I⁻¹(ω × Iω), energy L·(ω × Iω)ᵀ I⁻¹ (ω × Iω) > 0; swept L w⁴ aᵀ I a.
  const double w = 1.3, l = 1.5;
  const V axis = V(1.0, 1.0, 1.0).normalized();
  const Body body = Body::box(V(1.0, 2.0, 3.0), 2.0);
  const V omega = w * axis;
  const V h = omega.cross(body.inertia * omega);
  const double expected = l * h.dot(body.inertia.inverse() * h);
  const double swept = l * std::pow(w, 4) * axis.dot(body.inertia * axis);
  EXPECT_GT(expected, 0.1);
  const UniformRotation m{axis, w, 0.0, l};
  EXPECT_LT(relative(covariant_acceleration_energy(m, body), expected), 1e-13);
  EXPECT_LT(relative(swept_energy(m, body), swept), 1e-13);

  // The same rotation as a library motion: the slerp de Casteljau of poses on one one-parameter
  // subgroup exp(uξ) is exp(uξ) itself.
  std::vector<P> poses;
  for (int i = 0; i <= 3; ++i) poses.push_back(P::rotation(axis, w * l * i / 3.0));
  const SlerpMotion<double> slerp(poses, 0.0, l);
  EXPECT_LT(relative(covariant_acceleration_energy(slerp, body), expected), 1e-11);
  EXPECT_LT(relative(swept_energy(slerp, body), swept), 1e-11);

  // A world-frame change (the rotation about a displaced axis, then anywhere) changes neither.
  test::Rng rng(81);
  for (int trial = 0; trial < 5; ++trial) {
    UniformRotation moved = m;
    moved.after = test::random_pose(rng, 5.0);
    EXPECT_LT(relative(covariant_acceleration_energy(moved, body), expected), 1e-12);
    EXPECT_LT(relative(swept_energy(moved, body), swept), 1e-12);
    // A body-frame change with the body described in the new coordinates: the same physical motion.
    UniformRotation rebodied = m;
    rebodied.before = test::random_pose(rng, 2.0);
    const Body b2 = body_in_frame(body, rebodied.before);
    EXPECT_LT(relative(covariant_acceleration_energy(rebodied, b2), expected), 1e-12);
    EXPECT_LT(relative(swept_energy(rebodied, b2), swept), 1e-12);
  }
}

TEST(Metrics, GyroscopicSignMatchesTheRateOfAngularMomentum) {
  // Independently: the body torque is τ = Rᵀ dL/dt with the world angular momentum L = R I ω
  // (Euler), so the rotational part of the integrand is τᵀ I⁻¹ τ; dL/dt by a 4th-order central
  // difference of S(t) and S′(t) (first derivatives only). The body's mass is made negligible so
  // that the rotational part is all there is; its linear part m|c̈|² is checked against a second
  // difference of the centre's path. With the opposite sign of the gyroscopic term,
  // g = ω̇ − I⁻¹(ω × Iω), the value is visibly different.
  test::Rng rng(17);
  const M3 inertia = M3(V(0.9, 1.4, 2.1).asDiagonal());
  const Body spinning = Body::from_inertia(1e-12, inertia, V(0.2, -0.3, 0.1));
  const Body point_mass = Body::from_inertia(1.0, inertia * 1e-12, V(0.2, -0.3, 0.1));
  const M3 inv = inertia.inverse();
  double worst = 0, worst_linear = 0, least_wrong = 1e300;
  for (int trial = 0; trial < 3; ++trial) {
    const BezierMotion<double> m = random_bezier(rng, 5);
    for (double t : {0.2, 0.55, 0.9}) {
      const auto momentum = [&](double s) -> V {
        const P pose = m.evaluate(s);
        return pose.rotation_matrix() * inertia * angular_velocity_body(pose, m.derivative(s, 1));
      };
      const auto centre = [&](double s) -> V {
        return m.evaluate(s).transform_point(spinning.centre);
      };
      const double h = 1e-3;
      const V dl =
          (momentum(t - 2 * h) - 8 * momentum(t - h) + 8 * momentum(t + h) - momentum(t + 2 * h)) /
          (12 * h);
      const V tau = m.evaluate(t).rotation_matrix().transpose() * dl;
      const double independent = tau.dot(inv * tau);
      const double got = covariant_acceleration_integrand(m, spinning, t);
      worst = std::max(worst, relative(got, independent));

      const auto k = kinematics(m, t, spinning.centre);
      const V& om = k.angular_velocity_body;
      const V wrong = k.angular_acceleration_body - inv * om.cross(inertia * om);
      least_wrong = std::min(least_wrong, relative(wrong.dot(inertia * wrong), independent));

      const double h2 = 5e-3;
      const V cdd = (-centre(t - 2 * h2) + 16 * centre(t - h2) - 30 * centre(t) +
                     16 * centre(t + h2) - centre(t + 2 * h2)) /
                    (12 * h2 * h2);
      worst_linear =
          std::max(worst_linear,
                   relative(covariant_acceleration_integrand(m, point_mass, t), cdd.squaredNorm()));
    }
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_LT(worst_linear, 1e-6);
  EXPECT_GT(least_wrong, 1e-5);
  EXPECT_GT(least_wrong, 1e3 * worst);
  std::cout << "[ metrics ] gyroscopic term against dL/dt: relative difference " << worst
            << " (opposite sign: at least " << least_wrong
            << "); linear part against a second difference " << worst_linear << "\n";
}

TEST(Metrics, SweptIntegrandMatchesSumsOverTheBodysPoints) {
  // At one instant, ∫|ẍ|² dm over a box from kinematics() at each point (point_acceleration, not
  // the closed form): by the 3-point Gauss rule per axis (exact: the integrand is quadratic in the
  // point) and by the midpoint rule on a 40³ grid (below it, by less than 1/n² relatively: the
  // integrand is convex, and the rule's error is h_a²/24 ∫∂²f/∂r_a² ≤ (1/n²) ∫ f).
  test::Rng rng(5);
  const V size(0.8, 1.2, 2.0);
  const Body body = Body::box(size, 3.0, V(0.3, -0.2, 0.5));
  const BezierMotion<double> m = random_bezier(rng, 5);
  const double t = 0.37;
  const double closed = swept_integrand(m, body, t);
  const auto acc2 = [&](const V& local) {  // local ∈ [−½, ½]³
    return kinematics(m, t, V(body.centre + local.cwiseProduct(size))).acceleration.squaredNorm();
  };
  const double gx[3] = {-std::sqrt(0.6) / 2, 0.0, std::sqrt(0.6) / 2},
               gw[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
  double gauss = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) gauss += gw[i] * gw[j] * gw[k] * acc2(V(gx[i], gx[j], gx[k]));
  gauss *= body.mass;
  EXPECT_LT(relative(gauss, closed), 1e-11);
  const int n = 40;
  double grid = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        grid += acc2(V((i + 0.5) / n - 0.5, (j + 0.5) / n - 0.5, (k + 0.5) / n - 0.5));
  grid *= body.mass / (n * n * n);
  EXPECT_LE(grid, closed * (1 + 1e-12));
  EXPECT_LT(closed - grid, closed / (n * n));
  EXPECT_GT(closed - grid, 0.0);
  std::cout << "[ metrics ] swept integrand " << closed << ", Gauss 3³ " << gauss
            << ", midpoint 40³ " << grid << "\n";
}

TEST(Metrics, EnergiesAreInvariantUnderAWorldFrameChange) {
  test::Rng rng(29);
  const Body body = Body::box(V(0.6, 1.0, 1.8), 2.2, V(0.1, 0.3, -0.2));
  for (int trial = 0; trial < 5; ++trial) {
    const BezierMotion<double> m = random_bezier(rng, 5, -1.0, 2.0);
    const Energies<double> e = energies(m, body);
    const P g = test::random_pose(rng, 10.0);
    const Energies<double> ew = energies(change_frame(m, g, Frame::kWorld), body);
    EXPECT_LT(relative(ew.covariant_acceleration, e.covariant_acceleration), 1e-11);
    EXPECT_LT(relative(ew.swept, e.swept), 1e-11);
    // The body frame: the same physical motion when the body is described in the new coordinates.
    const Energies<double> eb = energies(change_frame(m, g, Frame::kBody), body_in_frame(body, g));
    EXPECT_LT(relative(eb.covariant_acceleration, e.covariant_acceleration), 1e-11);
    EXPECT_LT(relative(eb.swept, e.swept), 1e-11);
    // ... but not with the body left as it was (the test can tell).
    EXPECT_GT(relative(energies(change_frame(m, g, Frame::kBody), body).swept, e.swept), 1e-6);
  }
}

TEST(Metrics, QuadratureAccuracyAndBreakpoints) {
  test::Rng rng(3);
  const Body body = Body::box(V(1.0, 0.5, 0.7), 1.5, V(0.2, 0.0, 0.1));
  const Quadrature fine{64, 16};
  double worst = 0;
  const auto check = [&](const auto& m, const char* name) {
    const Energies<double> e = energies(m, body), f = energies(m, body, fine);
    EXPECT_LT(relative(e.covariant_acceleration, f.covariant_acceleration), 1e-10) << name;
    EXPECT_LT(relative(e.swept, f.swept), 1e-10) << name;
    // energies() is the two integrals in one pass.
    EXPECT_LT(relative(covariant_acceleration_energy(m, body), e.covariant_acceleration), 1e-14)
        << name;
    EXPECT_LT(relative(swept_energy(m, body), e.swept), 1e-14) << name;
    worst = std::max({worst, relative(e.covariant_acceleration, f.covariant_acceleration),
                      relative(e.swept, f.swept)});
  };
  for (int trial = 0; trial < 5; ++trial) {
    check(random_bezier(rng, 5), "bezier");
    check(random_bezier(rng, 2 + trial), "bezier (low degree)");
    check(BSplineMotion<double>::clamped_uniform(test::random_poses(rng, 8, true), 3, 0.0, 2.0),
          "bspline");
  }
  std::cout << "[ metrics ] default quadrature (16 panels x 8 nodes per piece): worst relative "
               "difference from "
               "64 x 16: "
            << worst << "\n";

  // Cut at breakpoints: a piecewise motion's energy is the sum of its segments' (the integrand
  // jumps where the segments meet only in S″).
  const std::vector<double> breaks{0.0, 0.4, 1.0, 1.3};
  const auto pw = piecewise_from_control_poses(test::random_poses(rng, 10, true), breaks,
                                               [](std::vector<P> p, double a, double b) {
                                                 return BezierMotion<double>(std::move(p), a, b);
                                               });
  double cov = 0, swept = 0;
  for (const auto& s : pw.segments()) {
    cov += covariant_acceleration_energy(s, body);
    swept += swept_energy(s, body);
  }
  EXPECT_LT(relative(covariant_acceleration_energy(pw, body), cov), 1e-13);
  EXPECT_LT(relative(swept_energy(pw, body), swept), 1e-13);
  EXPECT_EQ(motion_detail::smooth_pieces(pw), breaks);
  const auto spline =
      BSplineMotion<double>::clamped_uniform(test::random_poses(rng, 6, true), 3, 0.0, 3.0);
  EXPECT_EQ(motion_detail::smooth_pieces(spline), (std::vector<double>{0.0, 1.0, 2.0, 3.0}));
  EXPECT_THROW(energies(spline, body, {0, 8}), std::invalid_argument);
}

TEST(Metrics, MaxSpeedInClosedFormAndAgainstDenseGrids) {
  // x(t): the cubic Bézier of 0, 1, 3, 3.5 along e1 on [1, 3]: ẋ = 3(1 + 2u − 2.5u²)/L, largest
  // 3·1.4/L at u = 0.4 (t = 1.8).
  std::vector<P> poses;
  for (double x : {0.0, 1.0, 3.0, 3.5}) poses.push_back(P::translation(V(x, 0.0, 0.0)));
  const BezierMotion<double> line(poses, 1.0, 3.0);
  const Extremum<double> s = max_speed(line, V(0.3, 0.2, 0.1));
  EXPECT_NEAR(s.value, 2.1, 1e-13);
  EXPECT_NEAR(s.t, 1.8, 1e-6);
  const UniformRotation spin{V(0.0, 0.6, 0.8), 2.5, 0.0, 1.0};
  EXPECT_NEAR(max_angular_speed(spin).value, 2.5, 1e-13);
  EXPECT_NEAR(max_speed(spin, V(2.0, 0.0, 0.0)).value, 5.0, 1e-12);  // |x⊥| = 2

  test::Rng rng(11);
  const V point(0.4, -0.7, 0.2);
  for (int trial = 0; trial < 5; ++trial) {
    const BezierMotion<double> m = random_bezier(rng, 5, 0.0, 2.0);
    double grid_v = 0, grid_w = 0;
    for (int i = 0; i <= 20000; ++i) {
      const auto k = kinematics(m, 2.0 * i / 20000, point);
      grid_v = std::max(grid_v, k.velocity.norm());
      grid_w = std::max(grid_w, k.angular_velocity_world.norm());
    }
    const Extremum<double> v = max_speed(m, point), w = max_angular_speed(m);
    EXPECT_GE(v.value, grid_v * (1 - 1e-14));
    EXPECT_LT(v.value, grid_v * (1 + 1e-7));
    EXPECT_GE(w.value, grid_w * (1 - 1e-14));
    EXPECT_LT(w.value, grid_w * (1 + 1e-7));
    EXPECT_NEAR(kinematics(m, v.t, point).velocity.norm(), v.value, 1e-15 * v.value);
  }
  EXPECT_THROW(max_speed(line, V::Zero(), 0), std::invalid_argument);
}

TEST(Metrics, ExtremeSpeedsAtTheEndOfTheDomainAreFoundThere) {
  // The grid includes t1: a speed that grows to the end is largest at t1 exactly (the refinement
  // only approaches the end of its bracket). x(t): the cubic Bézier of 0, 1, 2.5, 4.5 along e1
  // on [1, 3]: ẋ = 3(1 + u)/L, L = 2, largest 3 at t = 3.
  std::vector<P> poses;
  for (double x : {0.0, 1.0, 2.5, 4.5}) poses.push_back(P::translation(V(x, 0.0, 0.0)));
  const BezierMotion<double> line(poses, 1.0, 3.0);
  for (int samples : {1, 7, kExtremumSamples}) {
    const Extremum<double> s = max_speed(line, V(0.3, 0.2, 0.1), samples);
    EXPECT_EQ(s.t, 3.0) << samples;
    EXPECT_NEAR(s.value, 3.0, 1e-14) << samples;
  }
  // A rotation about e3 through the angles 0, 0.1, 0.5, 1.5 (control poses R(a) of the cubic
  // Bézier on [0, 1]): its angular speed, sampled densely, grows to the end; the largest is
  // reported at t1 with the kinematics' value there.
  std::vector<P> turns;
  for (double a : {0.0, 0.1, 0.5, 1.5})
    turns.push_back(P::from_position_axis_angle(V::Zero(), V(0, 0, 1), a));
  const BezierMotion<double> turn(turns, 0.0, 1.0);
  const V origin(0.0, 0.0, 0.0);
  double previous = -1;
  for (int i = 0; i <= 1000; ++i) {
    const double w = kinematics(turn, i / 1000.0, origin).angular_velocity_world.norm();
    ASSERT_GT(w, previous) << i;
    previous = w;
  }
  const Extremum<double> w = max_angular_speed(turn);
  EXPECT_EQ(w.t, 1.0);
  EXPECT_NEAR(w.value, previous, 1e-14 * previous);
}

TEST(Metrics, ConstraintResidualsOnSampledAndPerturbedTargets) {
  test::Rng rng(7);
  const BezierMotion<double> m = random_bezier(rng, 5, 0.0, 2.0);
  const V ref(0.2, 0.1, -0.3);
  std::vector<PoseTarget> targets;
  for (double t : {0.0, 0.7, 2.0}) {
    const auto k = kinematics(m, t, ref);
    targets.push_back(
        {t, m.evaluate(t), std::nullopt, std::nullopt});  // unnormalized, as evaluated
    if (t > 0.0) targets.back().angular_velocity = k.angular_velocity_world;
    if (t == 0.7) targets.back().velocity = k.velocity;
  }
  targets[2].pose = targets[2].pose * -1.0;  // the same rotation and transform
  const ConstraintResiduals<double> exact = constraint_residuals(m, targets, ref);
  ASSERT_EQ(exact.at.size(), 3u);
  EXPECT_FALSE(exact.at[0].velocity.has_value());
  EXPECT_FALSE(exact.at[0].angular_velocity.has_value());
  EXPECT_TRUE(exact.at[1].velocity.has_value());
  EXPECT_FALSE(exact.at[2].velocity.has_value());
  EXPECT_TRUE(exact.at[2].angular_velocity.has_value());
  EXPECT_LT(exact.position, 1e-13);
  EXPECT_LT(exact.rotation, 1e-14);
  EXPECT_LT(exact.velocity, 1e-13);
  EXPECT_LT(exact.angular_velocity, 1e-13);

  // Perturbed: target 0 moved by d after its pose; target 1 turned through β about a world axis
  // through its reference point (the point stays), its velocity off by δv; target 2's Ω off by δw.
  const V d(0.01, -0.02, 0.03), dv(0.0, 0.5, -0.1), dw(-0.03, 0.0, 0.04);
  const double beta = 0.05;
  std::vector<PoseTarget> moved = targets;
  moved[0].pose = moved[0].pose * P::translation(d);
  const V p = m.evaluate(0.7).transform_point(ref);
  moved[1].pose =
      moved[1].pose * P::translation(-p) * P::rotation(V(0.6, 0.0, 0.8), beta) * P::translation(p);
  *moved[1].velocity += dv;
  *moved[2].angular_velocity += dw;
  const ConstraintResiduals<double> r = constraint_residuals(m, moved, ref);
  EXPECT_NEAR(r.at[0].position, d.norm(), 1e-13);
  EXPECT_LT(r.at[0].rotation, 1e-14);
  EXPECT_LT(r.at[1].position, 1e-13);
  EXPECT_NEAR(r.at[1].rotation, beta, 1e-13);
  EXPECT_NEAR(*r.at[1].velocity, dv.norm(), 1e-13);
  EXPECT_NEAR(*r.at[2].angular_velocity, dw.norm(), 1e-13);
  EXPECT_LT(r.at[2].position, 1e-13);
  EXPECT_EQ(r.position, r.at[0].position);
  EXPECT_EQ(r.rotation, r.at[1].rotation);
  EXPECT_EQ(r.velocity, *r.at[1].velocity);
  EXPECT_EQ(r.angular_velocity, std::max(*r.at[1].angular_velocity, *r.at[2].angular_velocity));
  // An empty list: nothing is violated.
  const ConstraintResiduals<double> none =
      constraint_residuals(m, std::span<const PoseTarget>(), ref);
  EXPECT_TRUE(none.at.empty());
  EXPECT_EQ(none.position + none.rotation + none.velocity + none.angular_velocity, 0.0);
}

TEST(Metrics, RotationAngleBetweenPosesAgreesWithTheMatrixFormAndResolvesSmallAngles) {
  test::Rng rng(23);
  for (int trial = 0; trial < 50; ++trial) {
    const P a = test::random_pose(rng), b = test::random_pose(rng) * 1.7;
    EXPECT_NEAR(rotation_angle_between_poses(a, b),
                rotation_angle_between(a.rotation_matrix(), b.rotation_matrix()), 1e-7);
    EXPECT_NEAR(rotation_angle_between_poses(a, a * -2.0), 0.0, 1e-15);
    const double small = 1e-9 * (trial + 1);
    const V axis = test::random_axis(rng);
    EXPECT_NEAR(rotation_angle_between_poses(a, P::rotation(axis, small) * a), small, 1e-15);
  }
}

TEST(Metrics, FrameDefectsWrapTheInvarianceDefect) {
  test::Rng rng(31);
  for (int trial = 0; trial < 5; ++trial) {
    const BezierMotion<double> m = random_bezier(rng, 5);
    const P g = test::random_pose(rng, 10.0);
    const FrameDefects<double> f = frame_defects(m, g);
    EXPECT_EQ(f.world, invariance_defect(m, g, Frame::kWorld));
    EXPECT_EQ(f.body, invariance_defect(m, g, Frame::kBody));
    EXPECT_LT(f.world, 1e-11);
    EXPECT_LT(f.body, 1e-11);
  }
}

TEST(Metrics, DegenerateParametersGiveNaN) {
  // S(t) = (1 − u) S0 − u S0 vanishes at u = ½, a node of the one-point rule and a grid sample.
  const P s0 = P::from_position_axis_angle(V(1.0, 2.0, 0.0), V(0.0, 0.0, 1.0), 0.5);
  const BezierMotion<double> m({s0, s0 * -1.0});
  const Body body;
  EXPECT_TRUE(std::isnan(covariant_acceleration_energy(m, body, {1, 1})));
  EXPECT_TRUE(std::isnan(energies(m, body, {1, 1}).swept));
  EXPECT_TRUE(std::isnan(max_speed(m, V::Zero(), 2).value));
  EXPECT_TRUE(std::isnan(max_angular_speed(m, 2).value));
  const PoseTarget target{0.5, s0, V::Zero(), std::nullopt};
  const ConstraintResiduals<double> r =
      constraint_residuals(m, std::span<const PoseTarget>(&target, 1));
  EXPECT_TRUE(std::isnan(r.position));
  EXPECT_TRUE(std::isnan(r.rotation));
  EXPECT_TRUE(std::isnan(r.velocity));
}

}  // namespace
}  // namespace g4motion
