// B-spline motions: span search and basis values against hand computations (Piegl & Tiller's
// Example 2.3/2.4), single-span clamped = Bézier, de Boor = basis sum, derivatives vs finite
// differences, knot insertion, Bézier extraction, error paths.
#include <gtest/gtest.h>

#include <random>

#include "g4motion/motion/bspline.hpp"
#include "g4motion/motion/finite_difference.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using test::max_abs;
using test::max_abs_diff;
using P = Pose<double>;

TEST(BSpline, FindSpan) {
  const std::vector<double> k{0, 0, 0, 1, 2, 3, 3, 3};  // degree 2, 5 poses
  EXPECT_EQ(find_span(2, k, 0.0), 2);
  EXPECT_EQ(find_span(2, k, 0.5), 2);
  EXPECT_EQ(find_span(2, k, 1.0), 3);
  EXPECT_EQ(find_span(2, k, 2.5), 4);
  EXPECT_EQ(find_span(2, k, 3.0), 4);   // right end: last non-empty span
  EXPECT_EQ(find_span(2, k, 7.0), 4);
  EXPECT_EQ(find_span(2, k, -1.0), 2);
  const std::vector<double> u{0, 1, 2, 3,
                              4, 5, 6, 7};  // unclamped, degree 3, 4 poses: domain [3,4]
  EXPECT_EQ(find_span(3, u, 3.0), 3);
  EXPECT_EQ(find_span(3, u, 3.99), 3);
  EXPECT_EQ(find_span(3, u, 4.0), 3);
  const std::vector<double> mult{0, 0, 0, 1, 1, 2, 2, 2};  // double interior knot
  EXPECT_EQ(find_span(2, mult, 1.0), 4);
  EXPECT_THROW(find_span(3, std::vector<double>{0, 0, 1}, 0.5), std::invalid_argument);
}

TEST(BSpline, BasisAndDerivativesHandValues) {
  // The NURBS Book, Ex. 2.3/2.4: U = {0,0,0,1,2,3,4,4,5,5,5}, p = 2, u = 5/2 (span 4):
  // N_{2,2} = 1/8, N_{3,2} = 6/8, N_{4,2} = 1/8; derivatives −1/2, 0, 1/2; second 1, −2, 1.
  const std::vector<double> U{0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5};
  const int span = find_span(2, U, 2.5);
  EXPECT_EQ(span, 4);
  double out[9];
  bspline_basis(2, std::span<const double>(U), span, 2.5, 2, std::span<double>(out, 9));
  const double expect[9] = {0.125, 0.75, 0.125, -0.5, 0.0, 0.5, 1.0, -2.0, 1.0};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(out[i], expect[i], 1e-15) << i;
  // Higher derivatives than the degree are zero.
  double out4[12];
  bspline_basis(2, std::span<const double>(U), span, 2.5, 3, std::span<double>(out4, 12));
  for (int j = 0; j < 3; ++j) EXPECT_EQ(out4[9 + j], 0.0);
  EXPECT_THROW(
      bspline_basis(2, std::span<const double>(U), span, 2.5, 3, std::span<double>(out, 9)),
      std::invalid_argument);
}

TEST(BSpline, PartitionOfUnityDerivativesSumToZero) {
  const std::vector<double> U{0, 0.5, 1,   1, 2, 3.5,
                              4, 5,   6.2, 7, 8};  // unclamped degree 3, 7 poses
  for (double u = 3.0; u <= 6.2; u += 0.13) {
    const int s = find_span(3, U, u);
    double b[16];
    bspline_basis(3, std::span<const double>(U), s, u, 3, std::span<double>(b, 16));
    for (int k = 0; k <= 3; ++k) {
      double sum = 0;
      for (int j = 0; j < 4; ++j) sum += b[k * 4 + j];
      EXPECT_NEAR(sum, k == 0 ? 1.0 : 0.0, 1e-12) << u << " " << k;
    }
  }
}

TEST(BSplineMotion, SingleSpanClampedEqualsBezier) {
  test::Rng rng(11);
  for (int d = 1; d <= 8; ++d) {
    const auto s = test::random_poses(rng, d + 1, true);
    std::vector<double> knots(static_cast<std::size_t>(d + 1), -1.0);
    knots.insert(knots.end(), static_cast<std::size_t>(d + 1), 2.0);
    const BSplineMotion<double> b(s, knots, d);
    const BezierMotion<double> z(s, -1.0, 2.0);
    EXPECT_TRUE(b.is_clamped());
    for (double t : {-1.0, -0.4, 0.5, 1.9, 2.0})
      for (int k = 0; k <= d + 1; ++k)
        EXPECT_LT(max_abs_diff(b.derivative(t, k), z.derivative(t, k)),
                  1e-11 * std::max(1.0, max_abs(z.derivative(t, k))))
            << "degree " << d << " t " << t << " order " << k;
  }
}

TEST(BSplineMotion, DeBoorEqualsBasisSumAndDerivativesBundle) {
  test::Rng rng(12);
  const auto s = test::random_poses(rng, 7, true);
  const std::vector<double> U{0, 0.5, 1, 1, 2, 3.5, 4, 5, 6.2, 7, 8};
  const BSplineMotion<double> m(s, U, 3);
  EXPECT_FALSE(m.is_clamped());
  EXPECT_EQ(m.t0(), 1.0);
  EXPECT_EQ(m.t1(), 5.0);
  for (double t = 1.0; t <= 5.0; t += 0.31) {
    const int k = m.span(t);
    double b[4];
    bspline_basis(3, std::span<const double>(U), k, t, 0, std::span<double>(b, 4));
    P sum = P::zero();
    for (int j = 0; j < 4; ++j) sum += s[k - 3 + j] * b[j];
    EXPECT_LT(max_abs_diff(m.evaluate(t), sum), 1e-12);
    const auto d = m.evaluate_with_derivatives(t);
    EXPECT_LT(max_abs_diff(d.pose, m.evaluate(t)), 1e-12);
    EXPECT_LT(max_abs_diff(d.first, m.derivative(t, 1)), 1e-12);
    EXPECT_LT(max_abs_diff(d.second, m.derivative(t, 2)), 1e-12);
    EXPECT_EQ(max_abs(m.derivative(t, 4)), 0.0);
  }
}

TEST(BSplineMotion, DerivativesAgainstFiniteDifferencesWithOrder) {
  test::Rng rng(13);
  const auto m =
      BSplineMotion<double>::clamped_uniform(test::random_poses(rng, 8, true), 3, 0.0, 2.0);
  const auto f = [&](double t) { return m.evaluate(t); };
  for (double t : {0.1, 0.63, 1.1, 1.9}) {  // away from the knots 0.4, 0.8, 1.2, 1.6
    const P exact = m.derivative(t, 1);
    const double e1 =
        max_abs_diff(finite_difference(f, t, 1e-2, FiniteDifference::kCentral), exact);
    const double e2 =
        max_abs_diff(finite_difference(f, t, 5e-3, FiniteDifference::kCentral), exact);
    EXPECT_NEAR(e1 / e2, 4.0, 0.2) << t;
    const double f1 =
        max_abs_diff(finite_difference(f, t, 1e-2, FiniteDifference::kForward), exact);
    const double f2 =
        max_abs_diff(finite_difference(f, t, 5e-3, FiniteDifference::kForward), exact);
    EXPECT_NEAR(f1 / f2, 2.0, 0.1) << t;
    EXPECT_LT(e2, 1e-3 * std::max(1.0, max_abs(exact)));
    const P exact2 = m.derivative(t, 2);
    EXPECT_LT(max_abs_diff(second_difference(f, t, 1e-3), exact2),
              1e-4 * std::max(1.0, max_abs(exact2)));
  }
}

TEST(BSplineMotion, KnotInsertionPreservesTheMotion) {
  test::Rng rng(14);
  const auto s = test::random_poses(rng, 7, true);
  const BSplineMotion<double> m(s, {0, 0.5, 1, 1, 2, 3.5, 4, 5, 6.2, 7, 8}, 3);
  auto r = m.insert_knot(2.7).insert_knot(1.0).insert_knot(4.4, 2).insert_knot(5.0);
  EXPECT_EQ(r.control_poses().size(), 12u);
  EXPECT_EQ(r.t0(), m.t0());
  EXPECT_EQ(r.t1(), m.t1());
  for (double t = 1.0; t <= 5.0; t += 0.17) {
    EXPECT_LT(max_abs_diff(r.evaluate(t), m.evaluate(t)), 1e-12) << t;
    EXPECT_LT(max_abs_diff(r.derivative(t, 1), m.derivative(t, 1)), 1e-10) << t;
  }
  EXPECT_THROW(m.insert_knot(0.5), std::invalid_argument);           // outside the domain
  EXPECT_THROW(m.insert_knot(2.7, 4), std::invalid_argument);        // multiplicity 4 > degree
}

TEST(BSplineMotion, BezierExtraction) {
  test::Rng rng(15);
  for (bool clamped : {true, false}) {
    const auto s = test::random_poses(rng, 7, true);
    const std::vector<double> U = clamped
                                      ? std::vector<double>{0, 0, 0, 0, 1, 1.5, 3, 4, 4, 4, 4}
                                      : std::vector<double>{0, 0.5, 1, 1, 2, 3.5, 4, 5, 6.2, 7, 8};
    const BSplineMotion<double> m(s, U, 3);
    const auto segs = m.to_bezier_segments();
    EXPECT_EQ(segs.size(), 4u);
    for (const auto& b : segs) {
      EXPECT_EQ(b.degree(), 3);
      for (double u : {0.0, 0.3, 0.5, 1.0}) {
        const double t = b.t0() + u * (b.t1() - b.t0());
        EXPECT_LT(max_abs_diff(b.evaluate(t), m.evaluate(t)), 1e-12);
        EXPECT_LT(max_abs_diff(b.derivative(t, 2), m.derivative(t, 2)), 1e-9);
      }
    }
    if (clamped) {  // the first Bézier piece starts at S_0, the last ends at S_6
      EXPECT_LT(max_abs_diff(segs.front().control_poses()[0], s[0]), 1e-15);
      EXPECT_LT(max_abs_diff(segs.back().control_poses()[3], s[6]), 1e-15);
    }
  }
}

TEST(BSplineMotion, ErrorPaths) {
  const std::vector<P> s(4);
  EXPECT_THROW(BSplineMotion<double>(s, {0, 0, 0, 1, 1, 1}, 2),
               std::invalid_argument);  // 6 knots, need 7
  EXPECT_THROW(BSplineMotion<double>(s, {0, 0, 0, 1, 0.5, 1, 1}, 2),
               std::invalid_argument);  // decreasing
  EXPECT_THROW(BSplineMotion<double>(s, {0, 0, 0, 0, 1, 1, 1}, 2),
               std::invalid_argument);  // multiplicity 4
  EXPECT_THROW(BSplineMotion<double>(s, {0, 0, 1, 1, 1, 2, 2}, 2),
               std::invalid_argument);  // interior 3
  EXPECT_THROW(BSplineMotion<double>(s, {0, 0, 0, 0, 0, 0, 0}, 2),
               std::invalid_argument);  // empty domain
  EXPECT_THROW(BSplineMotion<double>(s, {0, 1, 2, 3, 4, 5, 6, 7, 8}, 4),
               std::invalid_argument);  // too few poses
  EXPECT_THROW(BSplineMotion<double>(s, {0, 1, 2, 3, 4}, 0), std::invalid_argument);
  EXPECT_THROW(BSplineMotion<double>(s, {0, 0, 0, std::nan(""), 1, 1, 1}, 2),
               std::invalid_argument);
  EXPECT_NO_THROW(BSplineMotion<double>(s, {0, 0, 0, 0.5, 1, 1, 1}, 2));
}

}  // namespace
}  // namespace g4motion
