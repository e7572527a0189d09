// Past Theorem 5.1: the third control pose from the end accelerations (end_construction.hpp,
// papers/mullineux2018/acceleration.md), checked three ways — the exact kinematics of the motion
// built with it (motion/kinematics.hpp), the literal linear solve of the six acceleration
// equations in the eight numbers of S2, and a Ceres fit from a perturbed start.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include <Eigen/Dense>
#include <boost/multiprecision/cpp_bin_float.hpp>

#include "g4motion/fitting/ceres_fit.hpp"
#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/motion/bspline.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "support/random.hpp"

namespace {

using namespace g4motion;
using namespace g4motion::fitting;
using V3 = Vector3<double>;

// One random end problem: a unit S0, a reference point off the origin, v, Ω with |Ω| within the
// Theorem 5.1 bound, a, α, and a Bézier degree and domain.
struct EndProblem {
  Pose<double> s0;
  V3 p, v, omega, a, alpha;
  int degree;
  double t0, t1;
  double rate() const { return bezier_end_rate(degree, t0, t1); }
  SecondEndRates second() const { return bezier_second_end_rates(degree, t0, t1); }
};

EndProblem draw(test::Rng& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  EndProblem e;
  e.s0 = test::random_pose(rng);
  e.p = test::random_vector(rng, 2.0);
  e.degree = 5 + static_cast<int>(u(rng) * 6);  // 5..10
  e.t0 = -2 + 4 * u(rng);
  e.t1 = e.t0 + 0.2 + 3 * u(rng);
  const double m = e.rate();
  e.omega = test::random_axis(rng) * (0.95 * 2 * m * u(rng));  // up to 95% of the bound
  e.v = test::random_vector(rng, 3.0);
  e.a = test::random_vector(rng, 0.3 * m * m);
  e.alpha = test::random_vector(rng, 0.2 * m * m);
  return e;
}

// S'(t0), S''(t0) of a motion with end control poses s0, s1, s2.
struct Derivatives {
  Pose<double> first, second;
};
Derivatives end_derivatives(const Pose<double>& s0, const Pose<double>& s1, const Pose<double>& s2,
                            double rate, const SecondEndRates& r) {
  return {(s1 - s0) * rate, (s2 - s1) * r.ahead - (s1 - s0) * r.behind};
}

// S1 by Theorem 5.1 and the unit S2 past it, or nothing where no unit S2 exists (|B_r| ≥ 1).
struct StartPair {
  Pose<double> s1, s2;
};
std::optional<StartPair> start_pair(const EndProblem& e) {
  const Pose<double> s1 = end_control_pose(e.s0, e.p, e.v, e.omega, e.rate());
  try {
    return StartPair{s1, second_end_control_pose(e.s0, s1, e.p, e.v, e.omega, e.a, e.alpha,
                                                 e.rate(), e.second())};
  } catch (const InfeasibleSecondEndError&) {
    return std::nullopt;
  }
}

double scale_of(const EndProblem& e) {
  const double m = e.rate();
  return 1 + e.a.norm() + e.alpha.norm() * (1 + e.p.norm() + 3) +
         m * m * (1 + e.v.norm() + e.omega.norm());
}

TEST(SecondEndConstruction, ExactKinematicsOfTheBuiltMotionMeetEveryConstraintAtBothEnds) {
  test::Rng rng(2026);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const EndProblem e = draw(rng);
    const int n = e.degree;
    std::vector<Pose<double>> cp(static_cast<std::size_t>(n + 1));
    for (auto& s : cp) s = test::random_pose(rng);
    const Pose<double> sn = cp.back();
    try {
      cp[0] = e.s0;
      cp[1] = end_control_pose(e.s0, e.p, e.v, e.omega, e.rate());
      cp[2] = second_end_control_pose(e.s0, cp[1], e.p, e.v, e.omega, e.a, e.alpha, e.rate(),
                                      e.second());
      cp[static_cast<std::size_t>(n - 1)] = far_end_control_pose(sn, e.p, e.v, e.omega, e.rate());
      // The far end by time reversal: (v, Ω) → (−v, −Ω), (a, α) unchanged.
      cp[static_cast<std::size_t>(n - 2)] = second_end_control_pose(
          sn, cp[static_cast<std::size_t>(n - 1)], e.p, Vector3<double>(-e.v),
          Vector3<double>(-e.omega), e.a, e.alpha, e.rate(), e.second());
    } catch (const InfeasibleSecondEndError&) {
      continue;  // counted below: most draws are feasible
    }
    ++checked;
    const BezierMotion<double> m(cp, e.t0, e.t1);
    const double tol = 1e-11 * scale_of(e);
    for (const double t : {e.t0, e.t1}) {
      const Kinematics<double> k = kinematics(m, t, e.p);
      EXPECT_LT((k.velocity - e.v).norm(), tol) << trial;
      EXPECT_LT((k.angular_velocity_world - e.omega).norm(), tol) << trial;
      EXPECT_LT((k.acceleration - e.a).norm(), tol) << trial << " at t = " << t;
      EXPECT_LT((k.angular_acceleration_world - e.alpha).norm(), tol) << trial << " at t = " << t;
    }
    // The default member is unit, like S1.
    const Pseudoscalar<double> w = cp[2].norm();
    EXPECT_NEAR(w.scalar, 1.0, 1e-12);
    EXPECT_NEAR(w.omega, 0.0, 1e-11 * (1 + e.s0.norm().omega));
  }
  EXPECT_GT(checked, 300);
}

// The acceleration map S2 ↦ (a, α) for fixed S0, S1 is affine; its 6×8 matrix by columns.
struct AffineMap {
  Eigen::Matrix<double, 6, 8> matrix;
  Eigen::Matrix<double, 6, 1> offset;
};
AffineMap acceleration_map(const EndProblem& e, const Pose<double>& s1) {
  auto f = [&](const Pose<double>& s2) {
    const Derivatives d = end_derivatives(e.s0, s1, s2, e.rate(), e.second());
    Eigen::Matrix<double, 6, 1> out;
    out << point_acceleration(e.s0, d.first, d.second, e.p),
        angular_acceleration_world(e.s0, d.first, d.second);
    return out;
  };
  AffineMap m;
  m.offset = f(Pose<double>::zero());
  for (int j = 0; j < 8; ++j) {
    Pose<double> b = Pose<double>::zero();
    b[j] = 1;
    m.matrix.col(j) = f(b) - m.offset;
  }
  return m;
}

TEST(SecondEndConstruction, LiteralLinearSolveAgreesAndTheFreeDirectionsAreS0TimesTheDualNumbers) {
  test::Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const EndProblem e = draw(rng);
    const std::optional<StartPair> pair = start_pair(e);
    if (!pair) continue;
    const Pose<double>& s1 = pair->s1;
    const Pose<double>& s2 = pair->s2;
    const AffineMap map = acceleration_map(e, s1);
    // Rank 6: the accelerations fix six directions of S2.
    Eigen::JacobiSVD<Eigen::Matrix<double, 6, 8>> svd(map.matrix);
    EXPECT_GT(svd.singularValues()(5), 1e-9 * svd.singularValues()(0)) << trial;
    // The null space is spanned by S0·1 and S0·εω (scaled: the same motion).
    for (const int j : {0, 7}) {
      Pose<double> unit = Pose<double>::zero();
      unit[j] = 1;
      const Pose<double> dir = e.s0 * unit;
      Eigen::Matrix<double, 8, 1> x;
      for (int i = 0; i < 8; ++i) x(i) = dir[i];
      EXPECT_LT((map.matrix * x).norm(), 1e-10 * map.matrix.norm()) << trial << " direction " << j;
    }
    // Solve the six equations with the two free parts of S0⁻¹S2 fixed to those of the closed
    // form: an 8×8 system whose solution must be the closed form's S2.
    const Pose<double> y2 = e.s0.reverse() * s2;  // S0 unit: S0⁻¹ = S̄0
    Eigen::Matrix<double, 8, 8> a = Eigen::Matrix<double, 8, 8>::Zero();
    Eigen::Matrix<double, 8, 1> b;
    a.topRows<6>() = map.matrix;
    b.head<6>() << e.a, e.alpha;
    b.head<6>() -= map.offset;
    for (int row = 0; row < 2; ++row) {
      // The scalar and εω coefficients of S̄0·S2 are linear in S2.
      const int part = row == 0 ? 0 : 7;
      for (int j = 0; j < 8; ++j) {
        Pose<double> bj = Pose<double>::zero();
        bj[j] = 1;
        a(6 + row, j) = (e.s0.reverse() * bj)[part];
      }
      b(6 + row) = y2[part];
    }
    const Eigen::Matrix<double, 8, 1> x = a.fullPivLu().solve(b);
    double diff = 0;
    for (int i = 0; i < 8; ++i) diff = std::max(diff, std::abs(x(i) - s2[i]));
    EXPECT_LT(diff, 1e-9 * (1 + e.v.norm() + e.a.norm() / (e.rate() * e.rate()))) << trial;
  }
}

TEST(SecondEndConstruction, EveryFamilyMemberMeetsTheAccelerations) {
  test::Rng rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 100; ++trial) {
    const EndProblem e = draw(rng);
    const Pose<double> s1 = end_control_pose(e.s0, e.p, e.v, e.omega, e.rate());
    EndFreeParts<double> free{u(rng), u(rng)};
    if (std::abs(free.scalar) < 0.1) free.scalar = 0.5;
    const Pose<double> s2 =
        second_end_control_pose(e.s0, s1, e.p, e.v, e.omega, e.a, e.alpha, e.rate(), e.second(),
                                free);
    const Derivatives d = end_derivatives(e.s0, s1, s2, e.rate(), e.second());
    const double tol = 1e-11 * scale_of(e);
    EXPECT_LT((point_acceleration(e.s0, d.first, d.second, e.p) - e.a).norm(), tol) << trial;
    EXPECT_LT((angular_acceleration_world(e.s0, d.first, d.second) - e.alpha).norm(), tol) << trial;
    EXPECT_NEAR((e.s0.reverse() * s2)[0], free.scalar, 1e-12);
  }
}

TEST(SecondEndConstruction, IsExactInFiftyDigitArithmetic) {
  using R = boost::multiprecision::cpp_bin_float_50;
  test::Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const EndProblem e = draw(rng);
    if (!start_pair(e)) continue;
    const Pose<R> s0 = e.s0.cast<R>().normalized();
    const Vector3<R> p = e.p.cast<R>(), v = e.v.cast<R>(), w = e.omega.cast<R>(), a = e.a.cast<R>(),
                     al = e.alpha.cast<R>();
    const R m = R(e.degree) / (R(e.t1) - R(e.t0));
    const R m2 = m * (R(e.degree - 1) / (R(e.t1) - R(e.t0)));
    const SecondEndRates second{static_cast<double>(m2), static_cast<double>(m2)};
    const Pose<R> s1 = end_control_pose(s0, p, v, w, m);
    const Pose<R> s2 = second_end_control_pose(s0, s1, p, v, w, a, al, m, second);
    const R ahead = R(second.ahead);  // the rates as the construction used them
    const Pose<R> ds = (s1 - s0) * m, dds = (s2 - s1) * ahead - (s1 - s0) * ahead;
    const R err_a = (point_acceleration(s0, ds, dds, p) - a).norm();
    const R err_al = (angular_acceleration_world(s0, ds, dds) - al).norm();
    EXPECT_LT(static_cast<double>(err_a), 1e-40 * scale_of(e)) << trial;
    EXPECT_LT(static_cast<double>(err_al), 1e-40 * scale_of(e)) << trial;
  }
}

TEST(SecondEndConstruction, CeresFitFromAPerturbedStartAgrees) {
  test::Rng rng(19);
  std::normal_distribution<double> g(0.0, 0.02);
  int fits = 0;
  for (int trial = 0; trial < 40; ++trial) {
    EndProblem e = draw(rng);
    e.a *= 0.3;  // keep |B_r| moderate so that the positive root is the nearest one
    e.alpha *= 0.3;
    const std::optional<StartPair> pair = start_pair(e);
    if (!pair) continue;
    const Pose<double>& s1 = pair->s1;
    const Pose<double>& s2 = pair->s2;
    Pose<double> start = s2;
    for (int i = 0; i < 8; ++i) start[i] += g(rng);
    const EndFitResult fit =
        fit_second_end_control_pose(e.s0, s1, e.p, e.a, e.alpha, e.rate(), e.second(), start);
    ASSERT_TRUE(fit.converged) << fit.brief_report;
    ++fits;
    double diff = 0;
    for (int i = 0; i < 8; ++i) diff = std::max(diff, std::abs(fit.s1[i] - s2[i]));
    EXPECT_LT(diff, 1e-8) << trial << ": " << fit.brief_report;
  }
  EXPECT_GT(fits, 30);
}

TEST(SecondEndConstruction, LimitsAreContinuous) {
  test::Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const EndProblem e = draw(rng);
    const double m = e.rate();
    const SecondEndRates r = e.second();
    auto s2_of = [&](const V3& omega, const V3& a, const V3& alpha) {
      const Pose<double> s1 = end_control_pose(e.s0, e.p, e.v, omega, m);
      return second_end_control_pose(e.s0, s1, e.p, e.v, omega, a, alpha, m, r);
    };
    auto dist = [](const Pose<double>& x, const Pose<double>& y) {
      double d = 0;
      for (int i = 0; i < 8; ++i) d = std::max(d, std::abs(x[i] - y[i]));
      return d;
    };
    const V3 small_omega = e.omega.normalized() * 0.01;
    const Pose<double> at_zero = s2_of(V3::Zero(), V3::Zero(), V3::Zero());
    // Ω → 0, a = 0, α → 0: S2 moves by O(h) (no division by |Ω| anywhere).
    for (const double h : {1e-4, 1e-8, 1e-12}) {
      const Pose<double> near = s2_of(e.omega * h, e.a * h, e.alpha * h);
      EXPECT_LT(dist(near, at_zero),
                10 * h * (1 + e.omega.norm() + e.a.norm() + e.alpha.norm()) * (1 + e.v.norm()))
          << trial << " h = " << h;
      const Pose<double> only_alpha = s2_of(small_omega, V3::Zero(), e.alpha * h);
      EXPECT_LT(dist(only_alpha, s2_of(small_omega, V3::Zero(), V3::Zero())),
                10 * h * (1 + e.alpha.norm()))
          << trial;
    }
    // At rest (v = Ω = a = α = 0) the end control poses coincide: S2 = S1 = S0.
    const Pose<double> rest1 = end_control_pose(e.s0, e.p, V3::Zero(), V3::Zero(), m);
    const Pose<double> rest2 = second_end_control_pose(e.s0, rest1, e.p, V3::Zero(), V3::Zero(),
                                                       V3::Zero(), V3::Zero(), m, r);
    EXPECT_LT(dist(rest2, e.s0), 1e-14);
  }
}

TEST(SecondEndConstruction, InfeasibleAtLowRatesAndMetAtHigherOnes) {
  const Pose<double> s0 = Pose<double>::identity();
  const V3 zero = V3::Zero();
  const V3 alpha(0, 0, 100);  // |α| = 100 on [0, 1]: |B_r| ≈ |α|/(2 n(n−1)) needs n(n−1) > 50
  const Pose<double> s1_low = end_control_pose(s0, zero, zero, zero, 5.0);
  EXPECT_THROW(second_end_control_pose(s0, s1_low, zero, zero, zero, zero, alpha, 5.0,
                                       bezier_second_end_rates(5, 0, 1)),
               InfeasibleSecondEndError);
  try {
    second_end_control_pose(s0, s1_low, zero, zero, zero, zero, alpha, 5.0,
                            bezier_second_end_rates(5, 0, 1));
  } catch (const InfeasibleSecondEndError& err) {
    EXPECT_NEAR(err.rotation_norm(), 100.0 / (2 * 20), 1e-12);  // |α|/(2·ahead) with Ω = 0
    EXPECT_NE(std::string(err.what()).find("|B_r| = 2.5"), std::string::npos) << err.what();
  }
  const Pose<double> s1 = end_control_pose(s0, zero, zero, zero, 9.0);
  const Pose<double> s2 = second_end_control_pose(s0, s1, zero, zero, zero, zero, alpha, 9.0,
                                                  bezier_second_end_rates(9, 0, 1));
  EXPECT_TRUE(s2.is_finite());
}

TEST(SecondEndConstruction, BSplineSecondRatesGiveTheSecondDerivativeAtBothEnds) {
  test::Rng rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int d = 2; d <= 7; ++d) {
    const int count = d + 4;  // control poses
    std::vector<double> knots;
    for (int i = 0; i <= d; ++i) knots.push_back(0.0);
    double x = 0;
    for (int i = 0; i < count - d - 1; ++i) knots.push_back(x += 0.1 + u(rng));
    x += 0.1 + u(rng);
    for (int i = 0; i <= d; ++i) knots.push_back(x);
    std::vector<Pose<double>> cp;
    for (int i = 0; i < count; ++i) cp.push_back(test::random_pose(rng));
    const BSplineMotion<double> m(cp, knots, d);
    const BSplineSecondEndRates r = bspline_second_end_rates(d, knots);
    const auto start = m.evaluate_with_derivatives(knots.front());
    const auto end = m.evaluate_with_derivatives(knots.back());
    const std::size_t l = cp.size() - 1;
    const Pose<double> start_formula =
        (cp[2] - cp[1]) * r.start.ahead - (cp[1] - cp[0]) * r.start.behind;
    const Pose<double> end_formula =
        (cp[l - 2] - cp[l - 1]) * r.end.ahead - (cp[l - 1] - cp[l]) * r.end.behind;
    for (int i = 0; i < 8; ++i) {
      EXPECT_NEAR(start.second[i], start_formula[i], 1e-9 * (1 + std::abs(start_formula[i]))) << d;
      EXPECT_NEAR(end.second[i], end_formula[i], 1e-9 * (1 + std::abs(end_formula[i]))) << d;
    }
  }
}

// ---- interpolate_bezier with accelerations ------------------------------------------------------

std::vector<PoseConstraint> two_pose_problem(test::Rng& rng, double t0, double t1) {
  std::vector<PoseConstraint> c(2);
  c[0].t = t0;
  c[1].t = t1;
  for (auto& k : c) {
    k.pose = test::random_pose(rng);
    k.twist = Twist{test::random_vector(rng, 1.0), test::random_vector(rng, 0.5)};
    k.rate = TwistRate{test::random_vector(rng, 1.0), test::random_vector(rng, 0.5)};
  }
  return c;
}

TEST(InterpolateWithAccelerations, DefaultDegreeCountsThemAndTheMotionMeetsThem) {
  test::Rng rng(31);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<PoseConstraint> c = two_pose_problem(rng, 0.0, 1.0);
    EXPECT_EQ(counted_bezier_degree(c), 5);
    BezierOptions o;
    o.reference_point = test::random_vector(rng, 1.0);
    const BezierMotion<double> m = interpolate_bezier(c, o);
    EXPECT_GE(m.degree(), 5);
    EXPECT_EQ(m.degree(), minimal_bezier_degree(c, o));
    for (const auto& k : c) {
      const Kinematics<double> kin = kinematics(m, k.t, o.reference_point);
      EXPECT_LT((kin.position - k.pose.transform_point(o.reference_point)).norm(), 1e-12);
      EXPECT_LT((kin.velocity - k.twist->velocity).norm(), 1e-11);
      EXPECT_LT((kin.angular_velocity_world - k.twist->angular_velocity).norm(), 1e-11);
      EXPECT_LT((kin.acceleration - k.rate->acceleration).norm(), 1e-10);
      EXPECT_LT((kin.angular_acceleration_world - k.rate->angular_acceleration).norm(), 1e-10);
    }
  }
}

TEST(InterpolateWithAccelerations, InteriorAccelerationsAreMetByLinearRows) {
  test::Rng rng(37);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<PoseConstraint> c = two_pose_problem(rng, 0.0, 2.0);
    PoseConstraint mid;
    mid.t = 0.7;
    mid.pose = test::random_pose(rng);
    mid.twist = Twist{test::random_vector(rng, 1.0), test::random_vector(rng, 0.5)};
    mid.rate = TwistRate{test::random_vector(rng, 1.0), test::random_vector(rng, 0.5)};
    c.insert(c.begin() + 1, mid);
    if (c[0].pose.real_quat().w * mid.pose.real_quat().w < 0) c[1].pose = -c[1].pose;
    const V3 p(0.3, -0.2, 0.5);
    BezierOptions o;
    o.reference_point = p;
    const BezierMotion<double> m = interpolate_bezier(c, o);
    EXPECT_EQ(m.degree(), std::max(8, minimal_bezier_degree(c, o)));
    const Kinematics<double> k = kinematics(m, mid.t, p);
    const double tol = 1e-8 * (1 + m.reference_norm());
    EXPECT_LT((k.position - mid.pose.transform_point(p)).norm(), tol) << trial;
    EXPECT_LT((k.velocity - mid.twist->velocity).norm(), tol) << trial;
    EXPECT_LT((k.angular_velocity_world - mid.twist->angular_velocity).norm(), tol) << trial;
    EXPECT_LT((k.acceleration - mid.rate->acceleration).norm(), tol) << trial;
    EXPECT_LT((k.angular_acceleration_world - mid.rate->angular_acceleration).norm(), tol) << trial;
  }
}

TEST(InterpolateWithAccelerations, ErrorsNameWhatIsWrong) {
  test::Rng rng(41);
  std::vector<PoseConstraint> c = two_pose_problem(rng, 0.0, 1.0);
  // An acceleration without the velocities.
  std::vector<PoseConstraint> bad = c;
  bad[1].twist.reset();
  try {
    interpolate_bezier(bad);
    ADD_FAILURE() << "no error";
  } catch (const ConstraintError& e) {
    EXPECT_EQ(e.kind(), ConstraintError::Kind::invalid);
    EXPECT_EQ(e.index(), std::optional<std::size_t>(1));
    EXPECT_NE(std::string(e.what()).find("acceleration needs the velocities"), std::string::npos)
        << e.what();
  }
  // Too small a degree.
  BezierOptions o;
  o.degree = 4;
  try {
    interpolate_bezier(c, o);
    ADD_FAILURE() << "no error";
  } catch (const ConstraintError& e) {
    EXPECT_EQ(e.kind(), ConstraintError::Kind::degree_too_small);
    EXPECT_EQ(e.suggested_degree(), 5);
  }
  // An angular acceleration that degree 5 cannot meet with a unit S2, and the degree that can.
  c[0].twist = Twist{};
  c[0].rate = TwistRate{V3::Zero(), V3(0, 0, 100)};
  o.degree = 5;
  try {
    interpolate_bezier(c, o);
    ADD_FAILURE() << "no error";
  } catch (const ConstraintError& e) {
    EXPECT_EQ(e.kind(), ConstraintError::Kind::infeasible);
    EXPECT_EQ(e.index(), std::optional<std::size_t>(0));
    EXPECT_GT(e.suggested_degree(), 5);
    EXPECT_NE(std::string(e.what()).find("use degree " + std::to_string(e.suggested_degree())),
              std::string::npos)
        << e.what();
    o.degree = e.suggested_degree();
    EXPECT_NO_THROW(interpolate_bezier(c, o));
    o.degree.reset();
    EXPECT_EQ(interpolate_bezier(c, o).degree(), e.suggested_degree());
  }
}

TEST(InterpolateWithAccelerations, ANonFiniteComponentOfEitherAccelerationIsRefused) {
  // Each of the two vectors of an acceleration is checked, whichever is not finite.
  test::Rng rng(43);
  const std::vector<PoseConstraint> c = two_pose_problem(rng, 0.0, 1.0);
  for (const bool angular : {false, true}) {
    for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
      std::vector<PoseConstraint> b = c;
      (angular ? b[1].rate->angular_acceleration : b[1].rate->acceleration).y() = bad;
      try {
        interpolate_bezier(b);
        ADD_FAILURE() << "accepted " << bad
                      << (angular ? " in angular_acceleration" : " in acceleration");
      } catch (const ConstraintError& e) {
        EXPECT_EQ(e.kind(), ConstraintError::Kind::invalid);
        EXPECT_EQ(e.index(), std::optional<std::size_t>(1));
        EXPECT_NE(std::string(e.what()).find("acceleration is not finite"), std::string::npos)
            << e.what();
      }
    }
  }
}

TEST(InterpolateWithAccelerations, TheDefaultDegreeSearchReachesTheLargestDegree) {
  // A start angular acceleration (no start velocity) between the largest that degree
  // kMaxDegree − 1 meets with a unit S2 and the largest that kMaxDegree meets (bisection on
  // end_accelerations_feasible): the default degree is kMaxDegree, and the motion meets it by its
  // exact kinematics.
  test::Rng rng(47);
  std::vector<PoseConstraint> c = two_pose_problem(rng, 0.0, 1.0);
  c[0].twist = Twist{};
  const auto with = [&](double s) {
    std::vector<PoseConstraint> k = c;
    k[0].rate = TwistRate{V3::Zero(), V3(0, 0, s)};
    return k;
  };
  double lo = 0, hi = 1;
  while (end_accelerations_feasible(with(hi), kMaxDegree - 1, {})) hi *= 2;
  for (int i = 0; i < 60; ++i) {
    const double mid = (lo + hi) / 2;
    (end_accelerations_feasible(with(mid), kMaxDegree - 1, {}) ? lo : hi) = mid;
  }
  const std::vector<PoseConstraint> k = with(hi);
  ASSERT_FALSE(end_accelerations_feasible(k, kMaxDegree - 1, {}));
  ASSERT_TRUE(end_accelerations_feasible(k, kMaxDegree, {}));
  EXPECT_EQ(minimal_bezier_degree(k, {}), kMaxDegree);
  const BezierMotion<double> m = interpolate_bezier(k);
  EXPECT_EQ(m.degree(), kMaxDegree);
  const Kinematics<double> kin = kinematics(m, 0.0, V3(0, 0, 0));
  EXPECT_LT((kin.angular_acceleration_world - k[0].rate->angular_acceleration).norm(), 1e-8 * hi);
  EXPECT_LT(kin.angular_velocity_world.norm(), 1e-8);
}

}  // namespace
