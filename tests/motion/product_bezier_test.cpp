// ProductBezierMotion (product_bezier.hpp): the reference point follows the polynomial Bézier
// curve of the control points (against the Bernstein sum and its hodograph), the rotation the
// quaternion de Casteljau tableau (against Eigen's quaternion slerp, and the closed form for
// coaxial rotations), the end rates, the Dual<double> instantiation, the frame changes — a body
// change needs the reference point carried along (without it the motion is not invariant) — and
// the constructor's checks. Derivatives against differences: motion_contract_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/invariance.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/product_bezier.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using P = Pose<double>;
using V3 = Vector3<double>;
using test::max_abs_diff;
using PB = ProductBezierMotion<double>;

const V3 kRef(0.4, -0.3, 0.7);

/// Eigen's rotation of a pose (x ↦ q x q*).
Eigen::Quaterniond rotation_of(const P& s) { return s.to_quaternion_translation().rotation; }

TEST(ProductBezierMotion, TheReferencePointFollowsTheBernsteinPolynomialOfTheControlPoints) {
  test::Rng rng(1);
  for (int n : {1, 2, 3, 5}) {
    const std::vector<P> s = test::random_poses(rng, n + 1, true);
    const PB m(s, kRef, -1.0, 1.5);
    std::vector<V3> p;
    for (const P& x : s) p.push_back(x.transform_point(kRef));  // weights do not move points
    for (double t : {-1.0, -0.4, 0.3, 1.1, 1.5}) {
      const double u = (t + 1.0) / 2.5;
      V3 expected = V3::Zero(), rate = V3::Zero();
      for (int i = 0; i <= n; ++i) {
        expected += bernstein(n, i, u) * p[i];
        if (i < n) rate += (n / 2.5) * bernstein(n - 1, i, u) * (p[i + 1] - p[i]);  // hodograph
      }
      const Kinematics<double> k = kinematics(m, t, kRef);
      EXPECT_LT((k.position - expected).norm(), 1e-12 * (1 + expected.norm())) << n << " " << t;
      EXPECT_LT((k.velocity - rate).norm(), 1e-11 * (1 + rate.norm())) << n << " " << t;
      EXPECT_NEAR(k.norm.scalar, 1.0, 1e-13);
    }
  }
}

TEST(ProductBezierMotion, TheRotationIsTheQuaternionDeCasteljauTableau) {
  // Consecutive control rotations within 1 rad (random_poses), so every slerp of the tableau is
  // between quaternions with a positive dot product and Eigen's shortest-arc slerp agrees.
  test::Rng rng(2);
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<P> s = test::random_poses(rng, 4, true);
    const PB m(s, kRef, 0.0, 2.0);
    for (double t : {0.0, 0.5, 1.3, 2.0}) {
      std::vector<Eigen::Quaterniond> q;
      for (const P& x : s) q.push_back(rotation_of(x));
      for (int r = 1; r < 4; ++r)
        for (int i = 0; i < 4 - r; ++i) q[i] = q[i].slerp(t / 2.0, q[i + 1]);
      const Eigen::Matrix3d expected = q[0].toRotationMatrix();
      EXPECT_LT((m.evaluate(t).rotation_matrix() - expected).norm(), 1e-12) << t;
    }
  }
}

TEST(ProductBezierMotion, CoaxialRotationsAverageTheAnglesAndTheBodyOriginFollows) {
  const V3 a = V3(2, -1, 2) / 3.0;
  const double th[4] = {0.2, 1.0, -0.5, 1.7};
  const V3 pts[4] = {V3(0, 0, 0), V3(1, 2, 0), V3(3, -1, 1), V3(4, 0, 2)};
  std::vector<P> s;
  for (int i = 0; i < 4; ++i) s.push_back(PB::pose_from(P::rotation(a, th[i]), pts[i], kRef));
  const PB m(s, kRef);
  for (double u : {0.0, 0.25, 0.6, 1.0}) {
    const double v = 1 - u;
    const double b[4] = {v * v * v, 3 * v * v * u, 3 * v * u * u, u * u * u};
    double ang = 0;
    V3 p = V3::Zero();
    for (int i = 0; i < 4; ++i) {
      ang += b[i] * th[i];
      p += b[i] * pts[i];
    }
    const P expected =
        P::rotation(a, ang) * P::translation(p - P::rotation(a, ang).transform_point(kRef));
    EXPECT_LT(max_abs_diff(m.evaluate(u), expected), 1e-13) << u;
    // The body origin is where the rotation leaves it relative to the reference point.
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(ang, a).toRotationMatrix();
    EXPECT_LT((m.evaluate(u).translation_part() - (p - rot * kRef)).norm(), 1e-13) << u;
  }
}

TEST(ProductBezierMotion, EndRatesAreTheFirstLegs) {
  // p′(t0) = n(p1 − p0)/h; the world angular velocity is n·(angle·axis of q1 q0⁻¹)/h.
  test::Rng rng(3);
  for (int n : {1, 3, 4}) {
    const std::vector<P> s = test::random_poses(rng, n + 1, true);
    const double h = 0.8;
    const PB m(s, kRef, 1.0, 1.0 + h);
    const auto check = [&](double t, const P& a, const P& b, double sign) {
      const Kinematics<double> k = kinematics(m, t, kRef);
      const V3 v = sign * n * (b.transform_point(kRef) - a.transform_point(kRef)) / h;
      const Eigen::AngleAxisd rel(rotation_of(b) * rotation_of(a).inverse());
      const V3 omega = sign * n * rel.angle() * rel.axis() / h;
      EXPECT_LT((k.velocity - v).norm(), 1e-12 * (1 + v.norm())) << n;
      EXPECT_LT((k.angular_velocity_world - omega).norm(), 1e-12 * (1 + omega.norm())) << n;
    };
    check(1.0, s[0], s[1], 1.0);
    check(1.0 + h, s[n], s[n - 1], -1.0);
  }
}

TEST(ProductBezierMotion, DualScalarGivesTheSameValuesAndTheRateOfAShift) {
  test::Rng rng(4);
  const std::vector<P> s = test::random_poses(rng, 4, true);
  const PB m(s, kRef, 0.0, 1.0);
  std::vector<Pose<Dual<double>>> sd;
  for (const P& x : s) sd.push_back(x.cast<Dual<double>>());
  const ProductBezierMotion<Dual<double>> md(sd, kRef.cast<Dual<double>>(), Dual<double>(0.0),
                                             Dual<double>(1.0));
  for (double t : {0.1, 0.55, 0.9}) {
    // t + η: the η part of S is S′(t).
    const Pose<Dual<double>> x = md.evaluate(Dual<double>(t, 1.0));
    const P value = m.evaluate(t), rate = m.derivative(t, 1);
    for (int i = 0; i < 8; ++i) {
      EXPECT_NEAR(x[i].a, value[i], 1e-14);
      EXPECT_NEAR(x[i].b, rate[i], 1e-12 * (1 + std::abs(rate[i])));
    }
  }
}

TEST(ProductBezierMotion, ABodyChangeCarriesTheReferencePointToTheSameMaterialPoint) {
  test::Rng rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<P> s = test::random_poses(rng, 4, true);
    const PB m(s, kRef, 0.0, 1.0);
    const P g = test::random_pose(rng, 6.0);
    // Body change G S: the material point r has body coordinates G⁻¹(r) = Ḡ r G.
    const V3 body = m.carried_reference_point([&](const P& x) { return g * x; });
    EXPECT_LT((body - g.reverse().transform_point(kRef)).norm(), 1e-12);
    const V3 world = m.carried_reference_point([&](const P& x) { return x * g; });
    EXPECT_LT((world - kRef).norm(), 1e-12);
    // Both at once (and a weight): f(X) = 2·G X H.
    const P h = test::random_pose(rng, 6.0);
    const V3 both = m.carried_reference_point([&](const P& x) { return g * x * h * 2.0; });
    EXPECT_LT((both - g.reverse().transform_point(kRef)).norm(), 1e-12);
    EXPECT_LT(invariance_defect(m, g, Frame::kBody), 1e-12);
    EXPECT_LT(invariance_defect(m, g, Frame::kWorld), 1e-12);
    // Without carrying it (the same reference coordinates r), the product structure follows
    // another material point and the motion is not G S(t): the carrying is needed.
    std::vector<P> moved;
    for (const P& x : s) moved.push_back(g * x);
    const PB naive(moved, kRef, 0.0, 1.0);
    EXPECT_GT(max_abs_diff(naive.evaluate(0.5), g * m.evaluate(0.5)), 1e-4);
  }
}

TEST(ProductBezierMotion, ConstructionAndOrderChecks) {
  test::Rng rng(6);
  const std::vector<P> s = test::random_poses(rng, 3);
  EXPECT_THROW(PB({s[0]}, kRef), std::invalid_argument);
  EXPECT_THROW(PB(s, kRef, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(PB({s[0], P::zero(), s[2]}, kRef), std::invalid_argument);
  const PB m(s, kRef);
  EXPECT_EQ(m.degree(), 2);
  EXPECT_EQ(m.control_poses(), s);
  EXPECT_EQ(m.reference_point(), kRef);
  EXPECT_EQ(m.control_points().size(), 3u);
  EXPECT_THROW(m.derivative(0.5, -1), std::invalid_argument);
  EXPECT_THROW(m.derivative(0.5, 4), std::invalid_argument);
  EXPECT_EQ(m.derivative(0.5, 0), m.evaluate(0.5));
  EXPECT_EQ(m.reference_norm(), 1.0);
  // S and −S are different control rotations: the tableau turns the other way round.
  const PB flipped({s[0], -s[1], s[2]}, kRef);
  EXPECT_GT((flipped.evaluate(0.5).rotation_matrix() - m.evaluate(0.5).rotation_matrix()).norm(),
            1e-3);
}

}  // namespace
}  // namespace g4motion
