// Slerp motions: the multiplicative tableau against closed forms (coaxial rotations, n = 1
// against pose.hpp's slerp), and its exact dual-number derivatives against the analytic
// d/du U(ŪV)^u = U(ŪV)^u log(ŪV) and against finite differences with the expected order.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "g4motion/motion/finite_difference.hpp"
#include "g4motion/motion/slerp.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using test::max_abs;
using test::max_abs_diff;
using P = Pose<double>;

TEST(SlerpMotion, DegreeOneIsThePoseSlerpAndItsAnalyticDerivative) {
  test::Rng rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    const P u = test::random_pose(rng, 3.0, 0.0, 2.5), v = test::random_pose(rng, 3.0, 0.0, 2.5);
    const SlerpMotion<double> m({u, v});
    const P x = u.reverse() * v;
    for (double s : {0.0, 0.3, 0.5, 1.0}) {
      EXPECT_LT(max_abs_diff(m.evaluate(s), slerp(u, v, s)), 1e-13);
      // d/du U X^u = U X^u log X (X^u and log X commute).
      EXPECT_LT(max_abs_diff(m.derivative(s, 1), u * pow(x, s) * log(x)), 1e-11);
      EXPECT_LT(max_abs_diff(m.derivative(s, 2), u * pow(x, s) * log(x) * log(x)), 1e-10);
      EXPECT_LT(max_abs_diff(m.derivative(s, 3), u * pow(x, s) * log(x) * log(x) * log(x)), 1e-9);
    }
    EXPECT_LT(max_abs_diff(m.evaluate(1.0), v), 1e-13);  // unit poses: S(1) = V
  }
}

TEST(SlerpMotion, CoaxialRotationsGiveTheBernsteinAverageOfTheAngles) {
  // Rotations about one axis commute; the slerp tableau then interpolates the angle by the
  // additive de Casteljau tableau: S(u) = R(a, Σ B_{n,i}(u) θ_i), |S'| = Σ B'_{n,i} θ_i / 2.
  const Vector3<double> a = Vector3<double>(1, -2, 2) / 3.0;
  const double th[4] = {0.1, 1.2, -0.4, 2.0};
  std::vector<P> s;
  for (double x : th) s.push_back(P::rotation(a, x));
  const SlerpMotion<double> m(s, 0.0, 2.0);
  for (double t : {0.0, 0.4, 1.0, 1.5, 2.0}) {
    const double u = t / 2.0, v = 1 - u;
    const double ang =
        v * v * v * th[0] + 3 * v * v * u * th[1] + 3 * v * u * u * th[2] + u * u * u * th[3];
    const double dang =
        3 * (v * v * (th[1] - th[0]) + 2 * u * v * (th[2] - th[1]) + u * u * (th[3] - th[2])) / 2.0;
    EXPECT_LT(max_abs_diff(m.evaluate(t), P::rotation(a, ang)), 1e-13);
    // d/dt R(a, φ(t)) = ½φ' · (−sin φ/2, a-bivector · cos φ/2).
    const P r = P::rotation(a, ang + M_PI);  // cos→−sin, sin→cos
    EXPECT_LT(max_abs_diff(m.derivative(t, 1), r * (0.5 * dang)), 1e-12);
  }
}

TEST(SlerpMotion, DerivativesAgainstFiniteDifferencesWithOrder) {
  test::Rng rng(22);
  for (int n : {2, 3, 4, 6}) {
    const auto s = test::random_poses(rng, n + 1, true);
    const SlerpMotion<double> m(s, 0.0, 3.0);
    const auto f = [&](double t) { return m.evaluate(t); };
    for (double t : {0.2, 1.5, 2.7}) {
      const P exact = m.derivative(t, 1);
      const double e1 =
          max_abs_diff(finite_difference(f, t, 1e-2, FiniteDifference::kCentral), exact);
      const double e2 =
          max_abs_diff(finite_difference(f, t, 5e-3, FiniteDifference::kCentral), exact);
      EXPECT_NEAR(e1 / e2, 4.0, 0.25) << n << " " << t;
      const double f1 =
          max_abs_diff(finite_difference(f, t, 1e-2, FiniteDifference::kForward), exact);
      const double f2 =
          max_abs_diff(finite_difference(f, t, 5e-3, FiniteDifference::kForward), exact);
      EXPECT_NEAR(f1 / f2, 2.0, 0.12) << n << " " << t;
      const P exact2 = m.derivative(t, 2);
      const double s1 = max_abs_diff(second_difference(f, t, 1e-2), exact2);
      const double s2 = max_abs_diff(second_difference(f, t, 5e-3), exact2);
      EXPECT_NEAR(s1 / s2, 4.0, 0.3) << n << " " << t;
      // Third derivative: central difference of the exact second derivative.
      const auto g = [&](double x) { return m.derivative(x, 2); };
      EXPECT_LT(max_abs_diff(finite_difference(g, t, 1e-4, FiniteDifference::kCentral),
                             m.derivative(t, 3)),
                1e-5 * std::max(1.0, max_abs(m.derivative(t, 3))));
      const auto d = m.evaluate_with_derivatives(t);
      EXPECT_LT(max_abs_diff(d.pose, m.evaluate(t)), 1e-13);
      EXPECT_LT(max_abs_diff(d.first, exact), 1e-13);
      EXPECT_LT(max_abs_diff(d.second, exact2), 1e-12);
    }
  }
}

TEST(SlerpMotion, ErrorPaths) {
  EXPECT_THROW(SlerpMotion<double>({P()}), std::invalid_argument);
  EXPECT_THROW(SlerpMotion<double>({P(), P()}, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(SlerpMotion<double>({P(), P::translation(Vector3<double>(1, 0, 0)) * 0.0}),
               std::invalid_argument);
  EXPECT_THROW(SlerpMotion<double>(std::vector<P>(kMaxDegree + 2)), std::invalid_argument);
  const SlerpMotion<double> m({P(), P::rotation(Vector3<double>(0, 0, 1), 1.0)});
  EXPECT_THROW(m.derivative(0.5, 4), std::invalid_argument);
  EXPECT_THROW(m.derivative(0.5, -1), std::invalid_argument);
  // ŪV a rotation through 2π: the logarithm is undefined.
  const SlerpMotion<double> bad({P(), -P()});
  EXPECT_THROW(bad.evaluate(0.5), std::domain_error);
}

}  // namespace
}  // namespace g4motion
