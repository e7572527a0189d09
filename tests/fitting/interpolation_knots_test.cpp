// bspline_interpolation_knots() against Piegl & Tiller, The NURBS Book: the knots of
// interpolation with end derivatives, eq. (9.22), u_{j+d+1} = (1/d) Σ_{i=j}^{j+d−1} t_i for
// j = 0..N−d between d + 1 copies of t_0 and of t_{N−1}, checked on worked cases computed by hand
// and on random parameters against a direct sum (the library keeps a running sum); and their
// relation to the averaging of eq. (9.8), interpolation without derivatives, whose interior knots
// u_{j+d} = (1/d) Σ_{i=j}^{j+d−1} t_i, j = 1..N−1−d, are the middle ones of (9.22). §9.2.1's
// Example 9.1 (t = 0, 5/17, 9/17, 14/17, 1, degree 3) has the single (9.8) knot 28/51.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/motion/bspline.hpp"

namespace g4motion::fitting {
namespace {

/// d + 1 copies of t.front(), the interior knots, d + 1 copies of t.back().
std::vector<double> clamped(const std::vector<double>& t, int d,
                            const std::vector<double>& interior) {
  std::vector<double> u(static_cast<std::size_t>(d + 1), t.front());
  u.insert(u.end(), interior.begin(), interior.end());
  u.insert(u.end(), static_cast<std::size_t>(d + 1), t.back());
  return u;
}

/// (1/d) Σ_{i=j}^{j+d−1} t_i, summed directly.
double average(const std::vector<double>& t, int j, int d) {
  double s = 0;
  for (int i = j; i < j + d; ++i) s += t[static_cast<std::size_t>(i)];
  return s / d;
}

void expect_knots(const std::vector<double>& got, const std::vector<double>& want, double tol) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], tol) << "knot " << i;
}

TEST(InterpolationKnots, NurbsBookExample91CubicWithEndDerivatives) {
  const std::vector<double> t = {0.0, 5.0 / 17, 9.0 / 17, 14.0 / 17, 1.0};
  // (9.22), by hand: (0 + 5 + 9)/51, (5 + 9 + 14)/51, (9 + 14 + 17)/51.
  const std::vector<double> want = clamped(t, 3, {14.0 / 51, 28.0 / 51, 40.0 / 51});
  const std::vector<double> got = bspline_interpolation_knots(t, 3);
  expect_knots(got, want, 1e-15);
  // The middle knot is the one knot of (9.8) in Example 9.1, U = {0,0,0,0, 28/51, 1,1,1,1}.
  EXPECT_NEAR(got[5], 28.0 / 51, 1e-15);
  // N + 2 = 7 control poses: N + d + 3 knots, a valid clamped B-spline knot vector.
  EXPECT_EQ(got.size(), t.size() + 3 + 3);
  EXPECT_NO_THROW(BSplineMotion<double>(std::vector<Pose<double>>(t.size() + 2), got, 3));
}

TEST(InterpolationKnots, QuadraticKnotsAreTheMidpointsOfTheParameters) {
  // d = 2: u_{j+3} = (t_j + t_{j+1})/2, j = 0..N−2.
  const std::vector<double> t = {0.0, 0.1, 0.4, 0.5, 0.9, 1.0};
  expect_knots(bspline_interpolation_knots(t, 2), clamped(t, 2, {0.05, 0.25, 0.45, 0.7, 0.95}),
               1e-15);
}

TEST(InterpolationKnots, QuarticWithSeveralInteriorKnots) {
  // t = (0, 1, 3, 4, 7, 8, 10)/10, d = 4: (0+1+3+4)/40, (1+3+4+7)/40, (3+4+7+8)/40, (4+7+8+10)/40.
  const std::vector<double> t = {0.0, 0.1, 0.3, 0.4, 0.7, 0.8, 1.0};
  const std::vector<double> got = bspline_interpolation_knots(t, 4);
  expect_knots(got, clamped(t, 4, {0.2, 0.375, 0.55, 0.725}), 1e-15);
  // (9.8) without derivatives: u_{j+4} for j = 1, 2 are the middle two, 15/40 and 22/40.
  EXPECT_NEAR(got[6], 15.0 / 40, 1e-15);
  EXPECT_NEAR(got[7], 22.0 / 40, 1e-15);
}

TEST(InterpolationKnots, RandomParametersMatchTheDirectSumsOf922And98) {
  std::mt19937_64 rng(91);
  std::uniform_real_distribution<double> step(0.05, 2.0);
  for (int d = 2; d <= 6; ++d) {
    for (int n_data = std::max(2, d - 1); n_data <= 12; ++n_data) {
      std::vector<double> t = {-1.0};
      for (int i = 1; i < n_data; ++i) t.push_back(t.back() + step(rng));
      std::vector<double> interior;
      for (int j = 0; j <= n_data - d; ++j) interior.push_back(average(t, j, d));
      // The running sum of the library and the direct sums differ by rounding, O(N ε |t|).
      const double tol = 1e-13 * (1.0 + std::abs(t.back()));
      const std::vector<double> got = bspline_interpolation_knots(t, d);
      expect_knots(got, clamped(t, d, interior), tol);
      ASSERT_EQ(got.size(), static_cast<std::size_t>(n_data + d + 3));
      EXPECT_TRUE(std::is_sorted(got.begin(), got.end())) << "d " << d << " N " << n_data;
      // (9.8): n = N − 1, u_{j+d} = average(j), j = 1..n−d, is knot j + d + 1 of (9.22).
      for (int j = 1; j <= n_data - 1 - d; ++j)
        EXPECT_NEAR(got[static_cast<std::size_t>(j + d + 1)], average(t, j, d), tol) << "d " << d;
      // Each interior knot is a mean of d consecutive parameters, so lies between them.
      for (int j = 0; j <= n_data - d; ++j) {
        const double u = got[static_cast<std::size_t>(j + d + 1)];
        EXPECT_GE(u, t[static_cast<std::size_t>(j)]);
        EXPECT_LE(u, t[static_cast<std::size_t>(j + d - 1)]);
      }
    }
  }
}

TEST(InterpolationKnots, TooFewParametersAreRefused) {
  const std::vector<double> t = {0.0, 0.5, 1.0};
  // N = d − 1 = 3 is the least for d = 4: no interior knot.
  EXPECT_EQ(bspline_interpolation_knots(t, 4), clamped(t, 4, {}));
  for (int d : {0, 5}) {
    try {
      bspline_interpolation_knots(t, d);
      ADD_FAILURE() << "degree " << d << " accepted";
    } catch (const ConstraintError& e) {
      EXPECT_EQ(e.kind(), ConstraintError::Kind::invalid);
    }
  }
  EXPECT_THROW(bspline_interpolation_knots(std::vector<double>{0.0}, 1), ConstraintError);
}

}  // namespace
}  // namespace g4motion::fitting
