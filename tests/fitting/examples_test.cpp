// The three worked examples of Mullineux, Cripps & Cross (2018), Section 6, from
// papers/mullineux2018/examples.json (inputs as reconstructed in conventions.md; printed control
// poses and Tables 1–3), and the interpolation properties they rely on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "g4motion/fitting/interpolation.hpp"

namespace {

using namespace g4motion;
using namespace g4motion::fitting;
using V3 = Vector3<double>;
using nlohmann::json;

V3 vec(const json& j) {
  return V3(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
}

json load_examples() {
  const char* dir = std::getenv("G4MOTION_SOURCE_DIR");
  // G4MOTION_SOURCE_DIR is set by ctest; otherwise the source tree this file sits in.
  std::string root = dir ? dir : std::string(__FILE__);
  if (!dir) root = root.substr(0, root.rfind("/tests/"));
  const std::string path = root + "/papers/mullineux2018/examples.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return json::parse(in);
}

std::vector<PoseConstraint> constraints_of(const json& ex) {
  std::vector<PoseConstraint> c;
  for (const json& p : ex.at("poses")) {
    PoseConstraint k;
    k.t = p.at("t").get<double>();
    // Pose (r, a, γ) = R(a, γ) T(r), axis normalized (conventions.md, Section 6).
    k.pose = Pose<double>::from_position_axis_angle(
        vec(p.at("position")), normalized_axis(vec(p.at("axis"))), p.at("angle").get<double>());
    if (p.contains("velocity"))
      k.twist = Twist{vec(p.at("velocity")), vec(p.at("angular_velocity"))};
    c.push_back(k);
  }
  return c;
}

BezierMotion<double> solve(const json& ex) {
  BezierOptions opt;
  opt.degree = ex.at("degree").get<int>();
  opt.reference_point = vec(ex.at("reference_point"));
  return interpolate_bezier(constraints_of(ex), opt);
}

// Every printed coefficient to 3 decimals: |printed − computed| ≤ 0.0005 (+ rounding slack).
double check_printed(const BezierMotion<double>& m, const json& printed, const std::string& name) {
  double worst = 0;
  EXPECT_EQ(printed.size(), m.control_poses().size());
  for (std::size_t i = 0; i < printed.size(); ++i)
    for (int q = 0; q < 8; ++q) {
      const double d =
          std::abs(printed[i][static_cast<std::size_t>(q)].get<double>() - m.control_poses()[i][q]);
      worst = std::max(worst, d);
      EXPECT_LE(d, 0.0005 + 1e-9) << name << " S" << i << " coefficient " << q;
    }
  return worst;
}

// The table of derived properties (Tables 1–3) against the exact derivatives of the motion.
void check_table(const BezierMotion<double>& m, const json& table, const V3& p,
                 const std::string& name) {
  for (const auto& [key, t] : {std::pair<std::string, double>{"t0", m.t0()}, {"t1", m.t1()}}) {
    const json& row = table.at(key);
    const Pose<double> s = m.evaluate(t), ds = m.derivative(t, 1);
    const double tol = 5e-5 + 1e-9;  // the tables print 5 (sometimes 4) decimals
    EXPECT_LT((s.transform_point(p) - vec(row.at("r"))).lpNorm<Eigen::Infinity>(), tol)
        << name << key;
    EXPECT_LT((point_velocity(s, ds, p) - vec(row.at("v"))).lpNorm<Eigen::Infinity>(), tol)
        << name << key;
    EXPECT_LT((angular_velocity_world(s, ds) - vec(row.at("Omega"))).lpNorm<Eigen::Infinity>(), tol)
        << name << key;
    const auto paa = s.to_position_axis_angle();
    EXPECT_NEAR(paa.angle, row.at("gamma").get<double>(), tol) << name << key;
    if (paa.axis_defined) {
      EXPECT_LT((paa.axis - vec(row.at("a"))).lpNorm<Eigen::Infinity>(), tol) << name << key;
    }
  }
}

TEST(PaperExamples, Example1CubicPrintedControlPoses) {
  const json ex = load_examples().at("examples").at("example1");
  const BezierMotion<double> m = solve(ex);
  ASSERT_EQ(m.degree(), 3);
  const double worst = check_printed(m, ex.at("printed_control_poses"), "example1");
  RecordProperty("worst_printed_difference", std::to_string(worst));
  std::printf("example 1: worst |printed - computed| = %.6f\n", worst);
  check_table(m, ex.at("printed_table"), vec(ex.at("reference_point")), "example1");
}

TEST(PaperExamples, Example3QuarticPrintedControlPoses) {
  const json ex = load_examples().at("examples").at("example3");
  const BezierMotion<double> m = solve(ex);
  ASSERT_EQ(m.degree(), 4);
  const double worst = check_printed(m, ex.at("printed_control_poses"), "example3");
  std::printf("example 3: worst |printed - computed| = %.6f\n", worst);
  check_table(m, ex.at("printed_table"), vec(ex.at("reference_point")), "example3");
  // The mid pose is met exactly: S(½) = Pm.
  const auto c = constraints_of(ex);
  for (int q = 0; q < 8; ++q) EXPECT_NEAR(m.evaluate(0.5)[q], c[1].pose[q], 1e-12);
}

TEST(PaperExamples, Example2PlanarQuarticMeetsConstraints) {
  const json ex = load_examples().at("examples").at("example2");
  const BezierMotion<double> m = solve(ex);
  ASSERT_EQ(m.degree(), 4);
  const auto c = constraints_of(ex);
  const V3 p = vec(ex.at("reference_point"));
  for (const auto& k : c) {
    for (int q = 0; q < 8; ++q) EXPECT_NEAR(m.evaluate(k.t)[q], k.pose[q], 1e-12);
    if (k.twist) {
      const Pose<double> s = m.evaluate(k.t), ds = m.derivative(k.t, 1);
      EXPECT_LT((point_velocity(s, ds, p) - k.twist->velocity).norm(), 1e-12);
      EXPECT_LT((angular_velocity_world(s, ds) - k.twist->angular_velocity).norm(), 1e-12);
    }
  }
  // Planar: the motion stays in the plane z = 0 with rotations about k only.
  for (const Pose<double>& s : m.control_poses()) {
    EXPECT_NEAR(s.e03(), 0, 1e-14);
    EXPECT_NEAR(s.e13(), 0, 1e-14);
    EXPECT_NEAR(s.e23(), 0, 1e-14);
    EXPECT_NEAR(s.omega(), 0, 1e-14);
  }
  check_table(m, ex.at("printed_table"), p, "example2");
}

TEST(PaperExamples, FiniteDifferencesOfTheTablesAreNotExact) {
  // conventions.md: the tables agree with exact derivatives, not with step-0.001 differences.
  // Report the central-difference error of example 3's end velocity (the motion is extrapolated).
  const json ex = load_examples().at("examples").at("example3");
  const BezierMotion<double> m = solve(ex);
  const double h = 0.001;
  const V3 p = V3::Zero();
  const V3 fd = (m.evaluate(h).transform_point(p) - m.evaluate(-h).transform_point(p)) / (2 * h);
  const V3 exact = point_velocity(m.evaluate(0.0), m.derivative(0.0, 1), p);
  std::printf("example 3: central difference (h = 0.001) of v0 is off by %.2e\n",
              (fd - exact).norm());
  EXPECT_GT((fd - exact).norm(), 1e-5);
  EXPECT_LT((exact - V3(12, -12, -16)).norm(), 1e-12);
}

TEST(Interpolation, QuarticMidFormulaIsTheLinearSolve) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 50; ++trial) {
    auto rp = [&] {
      return Pose<double>::from_position_axis_angle(
          V3(g(rng), g(rng), g(rng)) * 3, normalized_axis(V3(g(rng), g(rng), g(rng))), g(rng));
    };
    std::vector<PoseConstraint> c{
        {0.0, rp(), Twist{V3(g(rng), g(rng), g(rng)), V3(g(rng), g(rng), g(rng))}},
        {0.5, rp(), {}},
        {1.0, rp(), Twist{V3(g(rng), g(rng), g(rng)), V3(g(rng), g(rng), g(rng))}}};
    const BezierMotion<double> m = interpolate_bezier(c);
    ASSERT_EQ(m.degree(), 4);
    const auto& s = m.control_poses();
    const Pose<double> s2 = quartic_mid_control_pose(s[0], s[1], c[1].pose, s[3], s[4]);
    for (int q = 0; q < 8; ++q) EXPECT_NEAR(s[2][q], s2[q], 1e-12 * (1 + std::abs(s2[q])));
  }
}

TEST(Interpolation, InteriorPosesAndVelocitiesAreMet) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g;
  auto rp = [&] {
    return Pose<double>::from_position_axis_angle(
        V3(g(rng), g(rng), g(rng)) * 3, normalized_axis(V3(g(rng), g(rng), g(rng))), g(rng));
  };
  auto rt = [&] { return Twist{V3(g(rng), g(rng), g(rng)), V3(g(rng), g(rng), g(rng)) * 0.5}; };
  const V3 p(0.3, -0.2, 0.1);
  std::vector<PoseConstraint> c{
      {-1.0, rp(), rt()}, {-0.2, rp(), {}}, {0.4, rp(), rt()}, {1.1, rp(), {}}, {2.0, rp(), rt()}};
  for (int extra : {0, 2}) {
    BezierOptions opt;
    opt.reference_point = p;
    opt.degree = counted_bezier_degree(c) + extra;
    const BezierMotion<double> m = interpolate_bezier(c, opt);
    EXPECT_EQ(m.degree(), 7 + extra);
    for (const auto& k : c) {
      const Pose<double> s = m.evaluate(k.t), ds = m.derivative(k.t, 1);
      for (int q = 0; q < 8; ++q) EXPECT_NEAR(s[q], k.pose[q], 1e-10);
      if (k.twist) {
        EXPECT_LT((point_velocity(s, ds, p) - k.twist->velocity).norm(), 1e-9);
        EXPECT_LT((angular_velocity_world(s, ds) - k.twist->angular_velocity).norm(), 1e-9);
      }
    }
  }
  BezierOptions small;
  small.degree = 6;
  try {
    interpolate_bezier(c, small);
    FAIL();
  } catch (const ConstraintError& e) {
    EXPECT_EQ(e.kind(), ConstraintError::Kind::degree_too_small);
    EXPECT_EQ(e.suggested_degree(), 7);
  }
}

TEST(Interpolation, SignRule) {
  // As given: the pose (r, a, γ) keeps the sign of cos(γ/2); γ and γ + 2π differ by the sign and
  // give different motions. The continuous rule flips the second.
  const Pose<double> a = Pose<double>::from_position_axis_angle(V3(0, 0, 0), V3(0, 0, 1), 0.0);
  const Pose<double> b =
      Pose<double>::from_position_axis_angle(V3(1, 0, 0), V3(0, 0, 1), 0.5 + 2 * std::numbers::pi);
  std::vector<PoseConstraint> c{{0.0, a, {}}, {1.0, b, {}}};
  EXPECT_LT(interpolate_bezier(c).control_poses()[1].scalar(), 0);
  BezierOptions opt;
  opt.sign_rule = SignRule::continuous;
  EXPECT_GT(interpolate_bezier(c, opt).control_poses()[1].scalar(), 0);
}

TEST(Interpolation, BSplineThroughPosesWithEndVelocities) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> g;
  for (int d : {3, 4, 5}) {
    std::vector<PoseConstraint> c;
    double t = 0;
    for (int i = 0; i < 12; ++i) {
      t += 0.3 + std::abs(g(rng)) * 0.2;
      c.push_back({t,
                   Pose<double>::from_position_axis_angle(V3(std::sin(t), std::cos(t), t),
                                                          V3(0, 0, 1), 0.3 * t),
                   {}});
    }
    c.front().twist = Twist{V3(1, 0, 0.5), V3(0.1, 0, 0.9)};
    c.back().twist = Twist{V3(0, -1, 0.5), V3(0, 0.2, 0.4)};
    BSplineOptions opt;
    opt.degree = d;
    opt.reference_point = V3(0.1, 0, 0);
    const BSplineMotion<double> m = interpolate_bspline(c, opt);
    EXPECT_EQ(m.degree(), d);
    EXPECT_EQ(m.control_poses().size(), c.size() + 2);
    for (const auto& k : c) {
      const Pose<double> s = m.evaluate(k.t);
      for (int q = 0; q < 8; ++q) EXPECT_NEAR(s[q], k.pose[q], 1e-11) << d;
      if (k.twist) {
        const Pose<double> ds = m.derivative(k.t, 1);
        EXPECT_LT((point_velocity(s, ds, opt.reference_point) - k.twist->velocity).norm(), 1e-11)
            << d;
        EXPECT_LT((angular_velocity_world(s, ds) - k.twist->angular_velocity).norm(), 1e-11) << d;
      }
    }
  }
  // Interior accelerations are refused with a clear message (interior velocities are met:
  // bspline_hermite_test.cpp).
  std::vector<PoseConstraint> c{{0.0, Pose<double>(), Twist{}}, {0.5, Pose<double>(), Twist{}},
                                {1.0, Pose<double>(), Twist{}}};
  c[1].rate = TwistRate{};
  try {
    interpolate_bspline(c);
    FAIL();
  } catch (const ConstraintError& e) {
    EXPECT_EQ(e.kind(), ConstraintError::Kind::unsupported);
    EXPECT_NE(std::string(e.what()).find("interior"), std::string::npos);
    EXPECT_EQ(e.index().value(), 1u);
  }
}

}  // namespace

namespace {

TEST(Interpolation, SolutionFamilyMeetsLargeOmega) {
  // |Ω0| = 8 ≥ 2n = 6 at degree 3: no unit S1; the family option meets the constraints anyway.
  const Pose<double> a = Pose<double>::from_position_axis_angle(V3(0, 0, 0), V3(0, 0, 1), 0.0);
  const Pose<double> b = Pose<double>::from_position_axis_angle(V3(3, 1, 0), V3(1, 0, 0), 1.0);
  std::vector<PoseConstraint> c{{0.0, a, Twist{V3(1, 2, 0), V3(0, 0, 8)}},
                                {1.0, b, Twist{V3(0, 1, 1), V3(1, 0, 0)}}};
  BezierOptions opt;
  opt.degree = 3;
  EXPECT_THROW(interpolate_bezier(c, opt), ConstraintError);
  opt.start_free = scaled_unit_free_parts(V3(1, 2, 0), V3(0, 0, 8), bezier_end_rate(3, 0, 1));
  const BezierMotion<double> m = interpolate_bezier(c, opt);
  const Pose<double> s = m.evaluate(0.0), ds = m.derivative(0.0, 1);
  EXPECT_LT((point_velocity(s, ds, V3(0, 0, 0)) - V3(1, 2, 0)).norm(), 1e-13);
  EXPECT_LT((angular_velocity_world(s, ds) - V3(0, 0, 8)).norm(), 1e-13);
  const Pose<double> e = m.evaluate(1.0), de = m.derivative(1.0, 1);
  EXPECT_LT((angular_velocity_world(e, de) - V3(1, 0, 0)).norm(), 1e-13);
  // The weight stays positive along the motion (a usable rational motion).
  for (int i = 0; i <= 100; ++i) EXPECT_GT(m.evaluate(i / 100.0).norm().scalar, 0.1);
  EXPECT_EQ(minimal_bezier_degree(c, opt), 3);
}

}  // namespace
