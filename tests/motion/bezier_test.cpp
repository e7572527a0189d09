// Bézier motions: Bernstein sum = de Casteljau = explicit eq. (5)–(6) sum, hodograph derivatives
// against closed forms and finite differences (with the expected order of error), domain
// scaling, degree elevation, subdivision, batching, error paths.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/dual.hpp"
#include "g4motion/motion/finite_difference.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using test::max_abs;
using test::max_abs_diff;
using P = Pose<double>;

TEST(Bernstein, HandValuesAndPartitionOfUnity) {
  EXPECT_DOUBLE_EQ(bernstein(3, 1, 0.25), 3 * 0.75 * 0.75 * 0.25);  // 0.421875
  EXPECT_DOUBLE_EQ(bernstein(4, 2, 0.5), 6.0 / 16.0);
  EXPECT_DOUBLE_EQ(bernstein(1, 0, 0.3), 0.7);
  EXPECT_EQ(bernstein(3, 4, 0.3), 0.0);
  EXPECT_EQ(bernstein(3, -1, 0.3), 0.0);
  for (int n = 1; n <= 20; ++n)
    for (double u : {0.0, 0.1, 0.5, 0.77, 1.0}) {
      double s = 0;
      for (int i = 0; i <= n; ++i) s += bernstein(n, i, u);
      EXPECT_NEAR(s, 1.0, 1e-14) << n << " " << u;
    }
  EXPECT_EQ(binomial(10, 3), 120.0);
  EXPECT_EQ(binomial(32, 16), 601080390.0);
}

TEST(BezierMotion, BernsteinEqualsDeCasteljauEqualsExplicitSum) {
  test::Rng rng(1);
  double worst = 0;
  for (int n = 1; n <= 16; ++n) {
    const auto poses = test::random_poses(rng, n + 1, true);
    const BezierMotion<double> m(poses);
    for (double u : {0.0, 0.05, 0.3, 0.5, 0.61, 0.99, 1.0, -0.2, 1.3}) {
      P explicit_sum = P::zero();
      for (int i = 0; i <= n; ++i) explicit_sum += poses[i] * bernstein(n, i, u);
      const double scale = std::max(1.0, max_abs(explicit_sum));
      worst = std::max(worst, max_abs_diff(m.evaluate(u), explicit_sum) / scale);
      worst = std::max(worst, max_abs_diff(m.evaluate_de_casteljau(u), explicit_sum) / scale);
    }
  }
  EXPECT_LT(worst, 1e-12);
  std::cout << "[ bezier ] max relative |Bernstein − de Casteljau/explicit| for n = 1..16: "
            << worst << "\n";
}

TEST(BezierMotion, InterpolatesEndPosesAndHandExample) {
  const P s0 = P::identity();
  const P s1 = P::translation(Vector3<double>(2, 0, 0));
  const P s2 = P::rotation(Vector3<double>(0, 0, 1), 1.0);
  const BezierMotion<double> m({s0, s1, s2});
  EXPECT_EQ(m.degree(), 2);
  EXPECT_LT(max_abs_diff(m.evaluate(0.0), s0), 1e-15);
  EXPECT_LT(max_abs_diff(m.evaluate(1.0), s2), 1e-15);
  // By hand at u = ½: ¼ s0 + ½ s1 + ¼ s2.
  const P expect = s0 * 0.25 + s1 * 0.5 + s2 * 0.25;
  EXPECT_LT(max_abs_diff(m.evaluate(0.5), expect), 1e-15);
  // Scalar part: ¼ + ½ + ¼ cos ½; εe01: ½·1 = 0.5.
  EXPECT_NEAR(m.evaluate(0.5)[0], 0.75 + 0.25 * std::cos(0.5), 1e-15);
  EXPECT_NEAR(m.evaluate(0.5)[1], 0.5, 1e-15);
}

TEST(BezierMotion, CubicHodographClosedForm) {
  test::Rng rng(2);
  const auto s = test::random_poses(rng, 4, true);
  const BezierMotion<double> m(s);
  for (double u : {0.0, 0.2, 0.5, 0.9, 1.0}) {
    const double v = 1 - u;
    const P d1 =
        ((s[1] - s[0]) * (v * v) + (s[2] - s[1]) * (2 * u * v) + (s[3] - s[2]) * (u * u)) * 3.0;
    const P d2 = ((s[2] - s[1] * 2.0 + s[0]) * v + (s[3] - s[2] * 2.0 + s[1]) * u) * 6.0;
    const P d3 = (s[3] - s[2] * 3.0 + s[1] * 3.0 - s[0]) * 6.0;
    EXPECT_LT(max_abs_diff(m.derivative(u, 1), d1), 1e-12);
    EXPECT_LT(max_abs_diff(m.derivative(u, 2), d2), 1e-12);
    EXPECT_LT(max_abs_diff(m.derivative(u, 3), d3), 1e-12);
    EXPECT_EQ(max_abs(m.derivative(u, 4)), 0.0);
    EXPECT_EQ(m.derivative(u, 0), m.evaluate(u));
  }
}

TEST(BezierMotion, DerivativesMatchDualNumbersForAllOrdersAndDegrees) {
  test::Rng rng(3);
  for (int n = 1; n <= 10; ++n) {
    const auto s = test::random_poses(rng, n + 1, true);
    const BezierMotion<double> m(s, -1.0, 2.0);
    std::vector<Pose<Dual<double>>> sd;
    for (const auto& p : s) sd.push_back(p.cast<Dual<double>>());
    const BezierMotion<Dual<double>> md(sd, Dual<double>(-1.0), Dual<double>(2.0));
    for (double t : {-1.0, -0.3, 0.5, 1.7, 2.0}) {
      const Pose<Dual<double>> r = md.evaluate(Dual<double>(t, 1.0));
      const P d = m.derivative(t, 1);
      for (int i = 0; i < 8; ++i) EXPECT_NEAR(r[i].b, d[i], 1e-10 * std::max(1.0, std::abs(d[i])));
    }
  }
}

// Error of a difference scheme at h and h/2: the ratio tells the order (2 → O(h), 4 → O(h²)).
template <class F, class G>
double error_ratio(F f, G exact, double t, double h, FiniteDifference scheme) {
  const double e1 = max_abs_diff(finite_difference(f, t, h, scheme), exact);
  const double e2 = max_abs_diff(finite_difference(f, t, h / 2, scheme), exact);
  return e1 / e2;
}

TEST(BezierMotion, FiniteDifferencesConvergeWithTheExpectedOrder) {
  test::Rng rng(4);
  const auto s = test::random_poses(rng, 5, true);
  const BezierMotion<double> m(s, 0.0, 2.0);
  const auto f = [&](double t) { return m.evaluate(t); };
  for (double t : {0.3, 1.0, 1.6}) {
    const P exact = m.derivative(t, 1);
    const double fwd = error_ratio(f, exact, t, 1e-2, FiniteDifference::kForward);
    const double bwd = error_ratio(f, exact, t, 1e-2, FiniteDifference::kBackward);
    const double cen = error_ratio(f, exact, t, 1e-2, FiniteDifference::kCentral);
    const double f3 = error_ratio(f, exact, t, 1e-2, FiniteDifference::kForwardThreePoint);
    const double b3 = error_ratio(f, exact, t, 1e-2, FiniteDifference::kBackwardThreePoint);
    EXPECT_NEAR(fwd, 2.0, 0.1);
    EXPECT_NEAR(bwd, 2.0, 0.1);
    EXPECT_NEAR(cen, 4.0, 0.2);
    EXPECT_NEAR(f3, 4.0, 0.3);
    EXPECT_NEAR(b3, 4.0, 0.3);
    if (t == 1.0)
      std::cout << "[ bezier ] FD error ratios (h=0.01 → 0.005): forward " << fwd << ", backward "
                << bwd << ", central " << cen << ", 3-pt fwd " << f3 << ", 3-pt bwd " << b3 << "\n";
    // Second derivative by the central second difference, O(h²).
    const P exact2 = m.derivative(t, 2);
    const double e1 = max_abs_diff(second_difference(f, t, 1e-2), exact2);
    const double e2 = max_abs_diff(second_difference(f, t, 5e-3), exact2);
    EXPECT_NEAR(e1 / e2, 4.0, 0.3);
  }
}

TEST(BezierMotion, DomainScalesDerivatives) {
  test::Rng rng(5);
  const auto s = test::random_poses(rng, 5, true);
  const BezierMotion<double> unit(s);
  const BezierMotion<double> m(s, 2.0, 5.0);
  EXPECT_EQ(m.t0(), 2.0);
  EXPECT_EQ(m.t1(), 5.0);
  for (double u : {0.0, 0.25, 0.8, 1.0}) {
    const double t = 2.0 + 3.0 * u;
    EXPECT_LT(max_abs_diff(m.evaluate(t), unit.evaluate(u)), 1e-13);
    for (int k = 1; k <= 4; ++k)
      EXPECT_LT(max_abs_diff(m.derivative(t, k), unit.derivative(u, k) * std::pow(3.0, -k)),
                1e-11 * std::max(1.0, max_abs(unit.derivative(u, k))));
  }
  const auto moved = unit.with_domain(2.0, 5.0);
  EXPECT_LT(max_abs_diff(moved.evaluate(3.5), m.evaluate(3.5)), 1e-15);
}

TEST(BezierMotion, DegreeElevationPreservesTheMotion) {
  test::Rng rng(6);
  const auto s = test::random_poses(rng, 4, true);
  const BezierMotion<double> m(s, 1.0, 3.0);
  auto e = m.elevate_degree();
  EXPECT_EQ(e.degree(), 4);
  e = e.elevate_degree().elevate_degree();
  EXPECT_EQ(e.degree(), 6);
  EXPECT_EQ(e.t0(), 1.0);
  for (double t : {1.0, 1.4, 2.0, 2.9, 3.0}) {
    EXPECT_LT(max_abs_diff(e.evaluate(t), m.evaluate(t)), 1e-12);
    EXPECT_LT(max_abs_diff(e.derivative(t, 2), m.derivative(t, 2)), 1e-10);
  }
  EXPECT_LT(max_abs(e.derivative(2.0, 4)), 1e-9);  // a cubic written with degree 6
}

TEST(BezierMotion, SubdivisionGivesTwoHalvesEqualToTheMotion) {
  test::Rng rng(7);
  const auto s = test::random_poses(rng, 6, true);
  const BezierMotion<double> m(s, 0.0, 2.0);
  const auto [left, right] = m.subdivide(0.7);
  EXPECT_EQ(left.t1(), 0.7);
  EXPECT_EQ(right.t0(), 0.7);
  for (double t : {0.0, 0.2, 0.7}) {
    EXPECT_LT(max_abs_diff(left.evaluate(t), m.evaluate(t)), 1e-12);
    EXPECT_LT(max_abs_diff(left.derivative(t, 1), m.derivative(t, 1)), 1e-10);
  }
  for (double t : {0.7, 1.3, 2.0}) {
    EXPECT_LT(max_abs_diff(right.evaluate(t), m.evaluate(t)), 1e-12);
    EXPECT_LT(max_abs_diff(right.derivative(t, 2), m.derivative(t, 2)), 1e-9);
  }
  EXPECT_THROW(m.subdivide(0.0), std::invalid_argument);
  EXPECT_THROW(m.subdivide(2.5), std::invalid_argument);
}

TEST(BezierMotion, BatchedSampling) {
  test::Rng rng(8);
  const BezierMotion<double> m(test::random_poses(rng, 5), -1.0, 1.0);
  std::vector<double> ts{-1.0, -0.5, 0.1, 1.0};
  std::vector<P> out(ts.size());
  m.evaluate(std::span<const double>(ts), std::span<P>(out));
  for (std::size_t i = 0; i < ts.size(); ++i) EXPECT_EQ(out[i], m.evaluate(ts[i]));
  std::vector<P> wrong(3);
  EXPECT_THROW(m.evaluate(std::span<const double>(ts), std::span<P>(wrong)), std::invalid_argument);
  std::vector<P> uni(5);
  m.sample_uniform(std::span<P>(uni));
  for (int i = 0; i < 5; ++i) EXPECT_LT(max_abs_diff(uni[i], m.evaluate(-1.0 + 0.5 * i)), 1e-14);
}

TEST(BezierMotion, ErrorPaths) {
  EXPECT_THROW(BezierMotion<double>({P()}), std::invalid_argument);
  EXPECT_THROW(BezierMotion<double>({}), std::invalid_argument);
  EXPECT_THROW(BezierMotion<double>({P(), P()}, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(BezierMotion<double>({P(), P()}, 1.0, 0.0), std::invalid_argument);
  EXPECT_NO_THROW(BezierMotion<double>(std::vector<P>(kMaxDegree + 1)));
  try {
    BezierMotion<double> m(std::vector<P>(kMaxDegree + 2));
    FAIL() << "degree 33 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("maximum supported degree 32"), std::string::npos)
        << e.what();
  }
  const BezierMotion<double> m({P(), P()});
  EXPECT_THROW(m.derivative(0.5, -1), std::invalid_argument);
}

TEST(BezierMotion, MaximumDegreeEvaluates) {
  test::Rng rng(9);
  const auto s = test::random_poses(rng, kMaxDegree + 1, true);
  const BezierMotion<double> m(s);
  for (double u : {0.1, 0.5, 0.9}) {
    const P a = m.evaluate(u), b = m.evaluate_de_casteljau(u);
    EXPECT_LT(max_abs_diff(a, b), 1e-10 * std::max(1.0, max_abs(b)));
    EXPECT_TRUE(m.derivative(u, kMaxDegree).is_finite());
  }
}

}  // namespace
}  // namespace g4motion
