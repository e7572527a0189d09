// The motion contract of concepts.hpp, checked for every motion type by one typed suite: the
// domain and its end poses, derivatives of orders 1 to 3 against central differences of the
// order below, evaluate_with_derivatives() against derivative(t, k), frame changes
// (invariance.hpp) and the detection of a vanishing norm S̄S by kinematics(). A new motion method
// adds a factory function and one line to `Cases`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/bspline.hpp"
#include "g4motion/motion/concepts.hpp"
#include "g4motion/motion/finite_difference.hpp"
#include "g4motion/motion/invariance.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/piecewise.hpp"
#include "g4motion/motion/point_trajectory.hpp"
#include "g4motion/motion/product_bezier.hpp"
#include "g4motion/motion/projected_hermite.hpp"
#include "g4motion/motion/slerp.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using P = Pose<double>;
using test::max_abs;
using test::max_abs_diff;

/// What S(t0) and S(t1) are.
enum class Ends {
  kFree,              ///< not the end control poses (an unclamped B-spline)
  kControlPoses,      ///< the first and last control pose as given, weight included
  kUnitControlPoses,  ///< the first and last control pose normalized, S/√(S̄S)
};

/// One motion type under test. Make builds it from Count control poses on a parametrization
/// that is symmetric under reversing the poses (domain and knots symmetric about the middle), so
/// that antisymmetric poses S_{m−1−i} = −S_i give S((t0 + t1)/2) = 0 when NormCanVanish (false
/// for a slerp motion: its tableau of unit poses has S̄S ≡ 1). BodyFrameInvariant is false for a
/// type that a change of body frame does not act on as on its poses (a matrix method weighted by a
/// body that map_control_poses does not move: projected_hermite.hpp); the suite then checks that
/// the defect is real.
template <class M, M (*Make)(std::vector<P>), int Count, Ends EndPoses, bool NormCanVanish,
          bool BodyFrameInvariant = true>
struct Case {
  using Motion = M;
  static M make(std::vector<P> poses) { return Make(std::move(poses)); }
  static constexpr int kCount = Count;
  static constexpr Ends kEnds = EndPoses;
  static constexpr bool kNormCanVanish = NormCanVanish;
  static constexpr bool kBodyFrameInvariant = BodyFrameInvariant;
};

BezierMotion<double> bezier(std::vector<P> s) { return BezierMotion<double>(std::move(s), -1.0, 2.0); }
// Interior knots at ¼, ½, ¾ of the domain [0.5, 2.5].
BSplineMotion<double> clamped_bspline(std::vector<P> s) {
  return BSplineMotion<double>::clamped_uniform(std::move(s), 3, 0.5, 2.5);
}
// Knots 0, 0.5, ..., 5 for 7 poses: the domain [1.5, 3.5] of four spans.
BSplineMotion<double> unclamped_bspline(std::vector<P> s) {
  std::vector<double> knots;
  for (int i = 0; i <= 10; ++i) knots.push_back(0.5 * i);
  return BSplineMotion<double>(std::move(s), std::move(knots), 3);
}
SlerpMotion<double> slerp_motion(std::vector<P> s) { return SlerpMotion<double>(std::move(s), 0.0, 1.5); }
// Two cubic slerp segments on [0, 0.75], [0.75, 1.5] (the shape of screw_bezier).
PiecewiseMotion<SlerpMotion<double>> piecewise_slerp(std::vector<P> s) { return piecewise_from_control_poses(s, std::vector<double>{0.0, 0.75, 1.5}, [](std::vector<P> q, double a, double b) { return SlerpMotion<double>(std::move(q), a, b); }); }
ProductBezierMotion<double> product_bezier(std::vector<P> s) { return ProductBezierMotion<double>(std::move(s), Vector3<double>(0.3, -0.2, 0.5), 0.0, 1.5); }
ProjectedHermiteMotion projected_hermite(std::vector<P> s) { return ProjectedHermiteMotion(std::move(s), 0.0, 1.5, Vector3<double>(0.1, 0.4, 1.3).asDiagonal(), Vector3<double>(0.3, -0.2, 0.5)); }

using Cases = ::testing::Types<Case<BezierMotion<double>, bezier, 5, Ends::kControlPoses, true>,
                               Case<BSplineMotion<double>, clamped_bspline, 7, Ends::kControlPoses, true>,
                               Case<BSplineMotion<double>, unclamped_bspline, 7, Ends::kFree, true>,
                               Case<SlerpMotion<double>, slerp_motion, 4, Ends::kUnitControlPoses, false>,
                               Case<PiecewiseMotion<SlerpMotion<double>>, piecewise_slerp, 7, Ends::kUnitControlPoses, false>,
                               Case<ProductBezierMotion<double>, product_bezier, 4, Ends::kUnitControlPoses, false>,
                               Case<ProjectedHermiteMotion, projected_hermite, 4, Ends::kUnitControlPoses, false, false>>;

// The concepts separate what they should: a curve with evaluate() only (like the experiments'
// matrix-method baseline) serves the finite-difference helpers but is no Motion; a Motion whose
// derivatives stop below order 2 is refused (kinematics needs S''); the point trajectory of
// point_trajectory.hpp, whose evaluate() gives points, is neither.
struct OnlyEvaluate {
  using Scalar = double;
  P evaluate(double t) const;
};
struct FirstOrderOnly {
  using Scalar = double;
  static constexpr int kMaxDerivativeOrder = 1;
  P evaluate(double t) const;
  P derivative(double t, int k) const;
  PoseDerivatives<double> evaluate_with_derivatives(double t) const;
  double t0() const;
  double t1() const;
  double reference_norm() const;
};
static_assert(EvaluableMotion<OnlyEvaluate> && !Motion<OnlyEvaluate>);
static_assert(EvaluableMotion<FirstOrderOnly> && !Motion<FirstOrderOnly>);
static_assert(!EvaluableMotion<RationalBezierCurve<double>>);

template <class C>
class MotionContract : public ::testing::Test {
 protected:
  using M = typename C::Motion;
  static_assert(ControlPoseMotion<M>);

  /// A motion of smoothly wandering random poses with random weights.
  static M random_motion(std::uint64_t seed) {
    test::Rng rng(seed);
    return C::make(test::random_poses(rng, C::kCount, true));
  }
  /// Parameters inside the domain at 0.13, 0.37, 0.61, 0.87 of it: at least 0.03 of the domain
  /// from the knots of the B-spline cases (multiples of ¼), far more than the difference steps.
  static std::vector<double> parameters(const M& m) {
    std::vector<double> ts;
    for (double u : {0.13, 0.37, 0.61, 0.87}) ts.push_back(m.t0() + u * (m.t1() - m.t0()));
    return ts;
  }
  static double scale(const P& p) { return std::max(1.0, max_abs(p)); }
};

TYPED_TEST_SUITE(MotionContract, Cases);

TYPED_TEST(MotionContract, DomainEndsAreFiniteAndInterpolateWhereTheTypeDoes) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto m = TestFixture::random_motion(seed);
    ASSERT_LT(m.t0(), m.t1());
    const P a = m.evaluate(m.t0()), b = m.evaluate(m.t1());
    for (int k = 0; k < 8; ++k) {
      EXPECT_TRUE(std::isfinite(a[k])) << seed;
      EXPECT_TRUE(std::isfinite(b[k])) << seed;
    }
    const P first = m.control_poses().front(), last = m.control_poses().back();
    switch (TypeParam::kEnds) {
      case Ends::kControlPoses:
        EXPECT_LT(max_abs_diff(a, first), 1e-13 * TestFixture::scale(first)) << seed;
        EXPECT_LT(max_abs_diff(b, last), 1e-13 * TestFixture::scale(last)) << seed;
        break;
      case Ends::kUnitControlPoses:
        EXPECT_LT(max_abs_diff(a, first.normalized()), 1e-13) << seed;
        EXPECT_LT(max_abs_diff(b, last.normalized()), 1e-13) << seed;
        break;
      case Ends::kFree:  // the case really is one that does not interpolate
        EXPECT_GT(max_abs_diff(a, first), 1e-3) << seed;
        EXPECT_GT(max_abs_diff(b, last), 1e-3) << seed;
        break;
    }
  }
}

TYPED_TEST(MotionContract, DerivativesAgreeWithCentralDifferencesOfTheOrderBelow) {
  // (f(t+h) − f(t−h))/2h with f = d^{k−1}S/dt^{k−1}, h = 1e-5 (t1 − t0): the truncation error
  // h²|S^{(k+2)}|/6 and the rounding ~ε|S^{(k−1)}|/h stay near 1e-8 of max(1, |S^{(k)}|) here
  // (printed), so the tolerance 1e-6 holds with a wide margin, while a missing factor (t1 − t0),
  // a wrong sign or order is off by O(1).
  using M = typename TestFixture::M;
  const int top = std::min(3, M::kMaxDerivativeOrder);
  double worst = 0;
  for (std::uint64_t seed = 11; seed <= 15; ++seed) {
    const auto m = TestFixture::random_motion(seed);
    const double h = 1e-5 * (m.t1() - m.t0());
    for (double t : TestFixture::parameters(m)) {
      EXPECT_EQ(m.derivative(t, 0), m.evaluate(t));
      for (int k = 1; k <= top; ++k) {
        const auto lower = [&](double s) { return m.derivative(s, k - 1); };
        const P exact = m.derivative(t, k);
        const double e = max_abs_diff(finite_difference(lower, t, h, FiniteDifference::kCentral), exact) /
                         TestFixture::scale(exact);
        EXPECT_LT(e, 1e-6) << "seed " << seed << " t " << t << " order " << k;
        worst = std::max(worst, e);
      }
    }
    EXPECT_THROW(m.derivative(m.t0(), -1), std::invalid_argument);
    if constexpr (M::kMaxDerivativeOrder < kAnyDerivativeOrder) {
      EXPECT_THROW(m.derivative(m.t0(), M::kMaxDerivativeOrder + 1), std::invalid_argument);
    }
  }
  std::cout << "[ contract ] orders 1.." << top << ": worst relative |S^(k) − central FD| " << worst << "\n";
}

TYPED_TEST(MotionContract, EvaluateWithDerivativesIsDerivativeOfOrdersZeroToTwo) {
  for (std::uint64_t seed = 21; seed <= 25; ++seed) {
    const auto m = TestFixture::random_motion(seed);
    std::vector<double> ts = TestFixture::parameters(m);
    ts.push_back(m.t0());
    ts.push_back(m.t1());
    for (double t : ts) {
      const PoseDerivatives<double> d = m.evaluate_with_derivatives(t);
      const P s0 = m.evaluate(t), s1 = m.derivative(t, 1), s2 = m.derivative(t, 2);
      EXPECT_LT(max_abs_diff(d.pose, s0), 1e-12 * TestFixture::scale(s0)) << t;
      EXPECT_LT(max_abs_diff(d.first, s1), 1e-12 * TestFixture::scale(s1)) << t;
      EXPECT_LT(max_abs_diff(d.second, s2), 1e-12 * TestFixture::scale(s2)) << t;
    }
  }
}

TYPED_TEST(MotionContract, FrameChangesActOnTheMotionAsOnItsPoses) {
  // S_i ↦ S_i G gives S(t) G and S_i ↦ G S_i gives G S(t), for unit G (invariance.hpp); the
  // defect is a coefficient difference of values of size up to ~10 (|position of G| ≤ 10).
  double worst = 0;
  for (std::uint64_t seed = 31; seed <= 35; ++seed) {
    const auto m = TestFixture::random_motion(seed);
    test::Rng rng(seed + 1000);
    for (int trial = 0; trial < 8; ++trial) {
      const P g = test::random_pose(rng, 10.0);
      const double world = invariance_defect(m, g, Frame::kWorld);
      const double body = invariance_defect(m, g, Frame::kBody);
      EXPECT_LT(world, 1e-12) << seed;
      if constexpr (TypeParam::kBodyFrameInvariant) {
        EXPECT_LT(body, 1e-12) << seed;
        worst = std::max(worst, body);
      } else {
        EXPECT_GT(body, 1e-6) << seed;
      }
      worst = std::max(worst, world);
      // The changed motion is another motion (the defect compares different values).
      const auto w = change_frame(m, g, Frame::kWorld);
      const double t = TestFixture::parameters(m)[1];
      EXPECT_GT(max_abs_diff(w.evaluate(t), m.evaluate(t)), 1e-3);
    }
  }
  std::cout << "[ contract ] worst frame-change defect " << worst << "\n";
}

TYPED_TEST(MotionContract, VanishingNormIsFlaggedByKinematicsAndANormalMotionIsNot) {
  using M = typename TestFixture::M;
  for (std::uint64_t seed = 41; seed <= 45; ++seed) {
    const M m = TestFixture::random_motion(seed);
    for (double t : TestFixture::parameters(m)) {
      const Kinematics<double> k = kinematics(m, t);
      EXPECT_FALSE(k.degenerate) << t;
      EXPECT_DOUBLE_EQ(k.relative_norm, k.norm.scalar / m.reference_norm());
    }
    const NormMinimum<double> low = minimum_norm(m);
    EXPECT_GT(low.relative_norm, 1e-3) << seed;
    EXPECT_FALSE(kinematics(m, low.t).degenerate);
    if constexpr (!TypeParam::kNormCanVanish) {
      EXPECT_NEAR(low.relative_norm, 1.0, 1e-12) << seed;  // unit poses throughout
    } else {
      // Antisymmetric control poses (a zero one in the middle for an odd count): S(mid) = 0.
      test::Rng rng(seed);
      std::vector<P> s = test::random_poses(rng, TypeParam::kCount, true);
      const std::size_t n = s.size();
      for (std::size_t i = 0; i < n / 2; ++i) s[n - 1 - i] = -s[i];
      if (n % 2 == 1) s[n / 2] = P::zero();
      const M z = TypeParam::make(s);
      const double mid = 0.5 * (z.t0() + z.t1());
      const Kinematics<double> k = kinematics(z, mid);
      EXPECT_TRUE(k.degenerate) << seed;
      EXPECT_LT(k.relative_norm, 1e-20) << seed;
      EXPECT_FALSE(kinematics(z, z.t0()).degenerate) << seed;
      const NormMinimum<double> w = minimum_norm(z);
      EXPECT_LE(w.relative_norm, kDefaultNormTolerance) << seed;
      EXPECT_TRUE(kinematics(z, w.t).degenerate) << seed;
    }
  }
}

}  // namespace
}  // namespace g4motion
