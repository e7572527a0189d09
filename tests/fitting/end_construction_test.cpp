// Theorem 5.1 (Mullineux, Cripps & Cross 2018, eqs. (10)–(15)) and its closed form
// (conventions.md).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <boost/multiprecision/cpp_bin_float.hpp>

#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/fitting/interpolation.hpp"

namespace {

using namespace g4motion;
using namespace g4motion::fitting;
using V3 = Vector3<double>;

Pose<double> random_pose(std::mt19937_64& rng, double scale = 3.0) {
  std::normal_distribution<double> g(0.0, 1.0);
  const V3 axis = normalized_axis(V3(g(rng), g(rng), g(rng)));
  std::uniform_real_distribution<double> ang(-3.0, 3.0);
  return Pose<double>::from_position_axis_angle(scale * V3(g(rng), g(rng), g(rng)), axis, ang(rng));
}

V3 random_vec(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> g(0.0, scale);
  return V3(g(rng), g(rng), g(rng));
}

double max_diff(const Pose<double>& a, const Pose<double>& b) {
  double m = 0;
  for (int i = 0; i < 8; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// The velocities a motion with S(t0) = s0 and S'(t0) = rate (s1 − s0) has at the body point p.
struct Rates {
  V3 v, omega;
};
Rates start_rates(const Pose<double>& s0, const Pose<double>& s1, double rate, const V3& p) {
  const Pose<double> ds = (s1 - s0) * rate;
  return {point_velocity(s0, ds, p), angular_velocity_world(s0, ds)};
}

TEST(EndConstruction, MeetsConstraintsAndIsUnit) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 500; ++trial) {
    const Pose<double> s0 = random_pose(rng);
    const V3 p = random_vec(rng, 1.0);
    const double rate = 1.5 + trial % 7;
    const V3 omega = random_vec(rng, 0.5 * rate);
    if (omega.norm() >= 1.9 * rate) continue;
    const V3 v = random_vec(rng, 5.0);
    for (EndRoot root : {EndRoot::positive_cos, EndRoot::negative_cos}) {
      const Pose<double> s1 = end_control_pose(s0, p, v, omega, rate, root);
      const Rates r = start_rates(s0, s1, rate, p);
      EXPECT_LT((r.v - v).norm(), 1e-11 * (1 + v.norm() + omega.norm() * 10)) << trial;
      EXPECT_LT((r.omega - omega).norm(), 1e-12 * (1 + omega.norm())) << trial;
      const Pseudoscalar<double> w = s1.norm();
      EXPECT_NEAR(w.scalar, 1.0, 1e-12);
      EXPECT_NEAR(w.omega, 0.0, 1e-10 * (1 + v.norm()));
      // The scalar part of S̄0 S1 is cos β0 with the chosen sign, eq. (15).
      const double cb = std::sqrt(1 - omega.squaredNorm() / (4 * rate * rate));
      EXPECT_NEAR((s0.reverse() * s1).scalar(), root == EndRoot::positive_cos ? cb : -cb, 1e-12);
    }
  }
}

TEST(EndConstruction, Theorem51AgreesWithClosedForm) {
  std::mt19937_64 rng(7);
  double worst = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Pose<double> s0 = random_pose(rng);
    const V3 p = random_vec(rng, 1.0);
    const double rate = 3.0;
    const V3 omega = random_vec(rng, 1.5);
    if (omega.norm() >= 5.5 || omega.norm() < 0.05) continue;
    const V3 v = random_vec(rng, 4.0);
    for (EndRoot root : {EndRoot::positive_cos, EndRoot::negative_cos}) {
      const Pose<double> a = end_control_pose(s0, p, v, omega, rate, root);
      const Pose<double> b = end_control_pose_theorem51(s0, p, v, omega, rate, root);
      worst = std::max(worst, max_diff(a, b) / (1 + v.norm() / omega.norm()));
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(EndConstruction, GeometryOfTheorem51) {
  // S̄0 S1 is the screw T̄0 R0 T0 T (eq. (10)) about the axis through c0 = q0 + ρ0 j in the
  // direction k: the axis point c0 is fixed by T̄q X Tq up to the axial shift 2α k.
  const Pose<double> s0 =
      Pose<double>::from_position_axis_angle(V3(1, 2, 3), normalized_axis(V3(1, -1, 2)), 0.7);
  const V3 v(1, 2, -0.5), omega(0.3, -0.2, 0.9);
  const double rate = 3;
  const Pose<double> s1 = end_control_pose(s0, V3::Zero(), v, omega, rate);
  const V3 q0 = s0.transform_point(V3::Zero());
  const V3 k = omega.normalized();
  const V3 w1 = v.dot(k) * k, w0 = v - w1;
  const V3 i = w0.normalized(), j = k.cross(i);
  const double rho0 = w0.norm() / omega.norm();
  const V3 c0 = q0 + rho0 * j;
  const double sb = omega.norm() / (2 * rate), cb = std::sqrt(1 - sb * sb);
  const double alpha = v.dot(k) / (2 * rate * cb);  // eq. (13) with the erratum
  const Pose<double> u = s0.reverse() * s1;         // acts after S0 (S0 unit)
  // A point on the axis moves only along it, by 2α.
  const V3 world_c0 = c0;
  const Pose<double> world = s0.reverse() * s1;  // x ↦ world motion applied after S0
  EXPECT_LT((world.transform_point(world_c0) - (world_c0 + 2 * alpha * k)).norm(), 1e-12);
  // The rotation is through 2β0 about k.
  const auto paa = u.to_position_axis_angle();
  EXPECT_NEAR(paa.angle, 2 * std::asin(sb), 1e-12);
  EXPECT_LT((paa.axis - k).norm(), 1e-12);
}

TEST(EndConstruction, FarEndByTimeReversal) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose<double> sn = random_pose(rng);
    const V3 p = random_vec(rng, 1.0);
    const V3 omega = random_vec(rng, 1.0), v = random_vec(rng, 3.0);
    const double rate = 4;
    const Pose<double> sm = far_end_control_pose(sn, p, v, omega, rate);
    const Pose<double> ds = (sn - sm) * rate;  // S'(t1) = m (Sn − Sn−1)
    EXPECT_LT((point_velocity(sn, ds, p) - v).norm(), 1e-11 * (1 + v.norm()));
    EXPECT_LT((angular_velocity_world(sn, ds) - omega).norm(), 1e-12);
  }
}

TEST(EndConstruction, LimitOmegaToZeroIsPureTranslation) {
  const Pose<double> s0 =
      Pose<double>::from_position_axis_angle(V3(1, 0, 2), normalized_axis(V3(0, 1, 1)), 1.1);
  const V3 v(2, -1, 0.5), dir(0.3, 0.4, -0.5);
  const double rate = 3;
  const Pose<double> limit = s0 * Pose<double>::translation(v / rate);  // conventions.md
  EXPECT_LT(max_diff(end_control_pose(s0, V3::Zero(), v, V3::Zero().eval(), rate), limit), 1e-15);
  EXPECT_LT(max_diff(end_control_pose_theorem51(s0, V3::Zero(), v, V3::Zero().eval(), rate), limit),
            1e-15);
  for (double h : {1e-2, 1e-4, 1e-6, 1e-8}) {
    const V3 omega = h * dir;
    // Continuity: the distance to the limit shrinks like |Ω|.
    EXPECT_LT(max_diff(end_control_pose(s0, V3::Zero(), v, omega, rate), limit), 2 * h) << h;
    EXPECT_LT(max_diff(end_control_pose_theorem51(s0, V3::Zero(), v, omega, rate), limit),
              2 * h + 1e-15 / h) << h;
  }
}

TEST(EndConstruction, LimitVelocityParallelToOmegaIsScrewThroughQ0) {
  const Pose<double> s0 =
      Pose<double>::from_position_axis_angle(V3(-1, 2, 0.5), normalized_axis(V3(1, 0, 1)), -0.4);
  const V3 k = normalized_axis(V3(1, 2, 2));
  const double rate = 3, speed = 0.9, axial = 1.7;
  const V3 omega = speed * k, p(0.2, -0.1, 0.3);
  const V3 q0 = s0.transform_point(p);
  const double sb = speed / (2 * rate), cb = std::sqrt(1 - sb * sb);
  // w0 = 0: ρ0 = 0, the axis passes through q0; the limit is T̄q R0 Tq T(2α k).
  const Pose<double> tq = Pose<double>::translation(q0);
  const Pose<double> r0(cb, 0, 0, 0, sb * k.z(), -sb * k.y(), sb * k.x(), 0);
  const Pose<double> limit =
      s0 * tq.reverse() * r0 * tq * Pose<double>::translation(2 * axial / (2 * rate * cb) * k);
  EXPECT_LT(max_diff(end_control_pose(s0, p, axial * k, omega, rate), limit), 1e-14);
  EXPECT_LT(max_diff(end_control_pose_theorem51(s0, p, axial * k, omega, rate), limit), 1e-14);
  const V3 perp = k.cross(V3(1, 0, 0)).normalized();
  for (double h : {1e-2, 1e-5, 1e-8}) {
    EXPECT_LT(max_diff(end_control_pose(s0, p, (axial * k + h * perp).eval(), omega, rate), limit),
              2 * h);
    EXPECT_LT(
        max_diff(end_control_pose_theorem51(s0, p, (axial * k + h * perp).eval(), omega, rate),
                 limit),
        2 * h);
  }
  // v = 0: a pure rotation about the axis through q0, which stays where it is.
  const Pose<double> rot = end_control_pose(s0, p, V3::Zero().eval(), omega, rate);
  EXPECT_LT(max_diff(rot, s0 * tq.reverse() * r0 * tq), 1e-14);
  EXPECT_LT((rot.transform_point(p) - q0).norm(), 1e-13);
  for (double h : {1e-3, 1e-6, 1e-9})
    EXPECT_LT(max_diff(end_control_pose(s0, p, (h * perp).eval(), omega, rate), rot), 2 * h);
}

TEST(EndConstruction, InfeasibleNamesSmallestDegree) {
  const Pose<double> s0;
  const V3 omega(0, 0, 6.5), v(1, 0, 0);
  try {
    end_control_pose(s0, V3::Zero(), v, omega, bezier_end_rate(3, 0, 1));
    FAIL() << "expected InfeasibleEndError";
  } catch (const InfeasibleEndError& e) {
    EXPECT_EQ(e.smallest_bezier_degree(0, 1), 4);  // |Ω| = 6.5 < 2·4
    EXPECT_EQ(e.smallest_bezier_degree(0, 2), 7);  // |Ω| = 6.5 < 2·7/2
  }
  // Exactly |Ω| = 2n is infeasible too (cos β0 = 0).
  EXPECT_THROW(end_control_pose(s0, V3::Zero(), v, V3(0, 0, 6), 3.0), InfeasibleEndError);
  // The family meets the constraints anyway.
  const double rate = 3;
  const Pose<double> s1 = end_control_pose_family(s0, V3::Zero(), v, omega, rate,
                                                  scaled_unit_free_parts(v, omega, rate));
  const Rates r = start_rates(s0, s1, rate, V3::Zero());
  EXPECT_LT((r.v - v).norm(), 1e-13);
  EXPECT_LT((r.omega - omega).norm(), 1e-13);
}

TEST(EndConstruction, FamilyMeetsConstraintsForAnyFreeParts) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose<double> s0 = random_pose(rng);
    const V3 p = random_vec(rng, 1), v = random_vec(rng, 3), omega = random_vec(rng, 4);
    const double rate = 2;
    EndFreeParts<double> f{u(rng), u(rng)};
    if (std::abs(f.scalar) < 0.1) f.scalar = 0.5;
    const Pose<double> s1 = end_control_pose_family(s0, p, v, omega, rate, f);
    const Rates r = start_rates(s0, s1, rate, p);
    EXPECT_LT((r.v - v).norm(), 1e-11 * (1 + v.norm()));
    EXPECT_LT((r.omega - omega).norm(), 1e-12 * (1 + omega.norm()));
    const Pose<double> y = s0.reverse() * s1 * (1 / s0.norm().scalar);
    EXPECT_NEAR(y.scalar(), f.scalar, 1e-12);
    EXPECT_NEAR(y.omega(), f.omega, 1e-11 * (1 + v.norm()));
  }
  // The unit members of the family are the two roots.
  const Pose<double> s0 = random_pose(rng);
  const V3 v(1, 2, 3), omega(0.5, -1, 0.2);
  for (EndRoot root : {EndRoot::positive_cos, EndRoot::negative_cos})
    EXPECT_LT(max_diff(end_control_pose_family(s0, V3::Zero(), v, omega, 3.0,
                                               unit_free_parts(v, omega, 3.0, root)),
                       end_control_pose(s0, V3::Zero(), v, omega, 3.0, root)),
              1e-14);
}

TEST(EndConstruction, DomainAndBSplineRates) {
  EXPECT_DOUBLE_EQ(bezier_end_rate(4, 2.0, 4.0), 2.0);
  // Clamped cubic with knots 0,0,0,0,1,3,6,6,6,6: d/(u_4 − u_1) = 3, d/(u_8 − u_5) = 1.
  const EndRates r = bspline_end_rates(3, {0, 0, 0, 0, 1, 3, 6, 6, 6, 6});
  EXPECT_DOUBLE_EQ(r.start, 3.0);
  EXPECT_DOUBLE_EQ(r.end, 1.0);
  // On [2, 4] a quartic: the motion's t-derivatives meet the constraints.
  const Pose<double> s0 =
      Pose<double>::from_position_axis_angle(V3(1, 1, 1), normalized_axis(V3(0, 0, 1)), 0.3);
  const Pose<double> s4 =
      Pose<double>::from_position_axis_angle(V3(5, 1, 0), normalized_axis(V3(1, 0, 0)), 1.0);
  std::vector<PoseConstraint> c{{2.0, s0, Twist{V3(1, 0, 0), V3(0, 0, 3.5)}},
                                {4.0, s4, Twist{V3(0, 1, 0), V3(1, 0, 0)}}};
  BezierOptions opt;
  opt.degree = 4;
  const BezierMotion<double> m = interpolate_bezier(c, opt);
  EXPECT_LT(
      (point_velocity(m.evaluate(2.0), m.derivative(2.0, 1), V3(0, 0, 0)) - V3(1, 0, 0)).norm(),
      1e-13);
  EXPECT_LT((angular_velocity_world(m.evaluate(2.0), m.derivative(2.0, 1)) - V3(0, 0, 3.5)).norm(),
            1e-13);
  EXPECT_LT((angular_velocity_world(m.evaluate(4.0), m.derivative(4.0, 1)) - V3(1, 0, 0)).norm(),
            1e-13);
  // |Ω| = 3.5 needs 2n/(t1 − t0) = n > 3.5: degree 3 is refused on [2, 4] and naming 4.
  opt.degree = 3;
  try {
    interpolate_bezier(c, opt);
    FAIL();
  } catch (const ConstraintError& e) {
    EXPECT_EQ(e.kind(), ConstraintError::Kind::infeasible);
    EXPECT_EQ(e.suggested_degree(), 4);
  }
  EXPECT_EQ(minimal_bezier_degree(c), 4);
}

template <class T>
void multiprecision_case() {
  using std::abs;
  const Pose<T> s0 = Pose<T>::from_position_axis_angle(
      Vector3<T>(T(1), T(2), T(3)), normalized_axis(Vector3<T>(T(1), T(-1), T(2))), T(0.7));
  const Vector3<T> v(T(1), T(2), T(-0.5)), omega(T(0.3), T(-0.2), T(0.9)),
      p(T(0.1), T(0.2), T(0.3));
  const T rate(3);
  const Pose<T> a = end_control_pose(s0, p, v, omega, rate);
  const Pose<T> b = end_control_pose_theorem51(s0, p, v, omega, rate);
  const Pose<T> ds = (a - s0) * rate;
  T err = (point_velocity(s0, ds, p) - v).norm() + (angular_velocity_world(s0, ds) - omega).norm();
  for (int i = 0; i < 8; ++i) err += abs(a[i] - b[i]);
  EXPECT_LT(static_cast<double>(err), 1e-45);
}

TEST(EndConstruction, Multiprecision) {
  multiprecision_case<boost::multiprecision::cpp_bin_float_50>();
}

}  // namespace
