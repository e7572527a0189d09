// Ceres cross-checks of Theorem 5.1, the energy fit, and the seeded random suite.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "g4motion/fitting/ceres_fit.hpp"

namespace {

using namespace g4motion;
using namespace g4motion::fitting;
using V3 = Vector3<double>;

double max_diff(const Pose<double>& a, const Pose<double>& b) {
  double m = 0;
  for (int i = 0; i < 8; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

Pose<double> random_pose(std::mt19937_64& rng, double scale = 3.0) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> ang(-3.0, 3.0);
  return Pose<double>::from_position_axis_angle(
      scale * V3(g(rng), g(rng), g(rng)), normalized_axis(V3(g(rng), g(rng), g(rng))), ang(rng));
}
V3 random_vec(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> g(0.0, scale);
  return V3(g(rng), g(rng), g(rng));
}

TEST(PoseManifold, PlusMinusAndJacobians) {
  std::mt19937_64 rng(1);
  const PoseManifold m;
  for (int trial = 0; trial < 50; ++trial) {
    const Pose<double> x = random_pose(rng);
    double d[6];
    for (double& v : d) v = std::normal_distribution<double>(0, 0.3)(rng);
    double y[8], back[6];
    ASSERT_TRUE(m.Plus(x.coefficients().data(), d, y));
    // Plus stays on the unit poses.
    const Pseudoscalar<double> w =
        Pose<double>(std::array<double, 8>{y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7]}).norm();
    EXPECT_NEAR(w.scalar, 1, 1e-13);
    EXPECT_NEAR(w.omega, 0, 1e-12);
    ASSERT_TRUE(m.Minus(y, x.coefficients().data(), back));
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(back[k], d[k], 1e-12);
    // PlusJacobian against central differences of Plus at δ = 0.
    double jp[48], jm[48];
    ASSERT_TRUE(m.PlusJacobian(x.coefficients().data(), jp));
    ASSERT_TRUE(m.MinusJacobian(x.coefficients().data(), jm));
    const double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      double e[6] = {0, 0, 0, 0, 0, 0}, a[8], b[8];
      e[k] = h;
      m.Plus(x.coefficients().data(), e, a);
      e[k] = -h;
      m.Plus(x.coefficients().data(), e, b);
      for (int i = 0; i < 8; ++i) EXPECT_NEAR(jp[i * 6 + k], (a[i] - b[i]) / (2 * h), 1e-7);
    }
    // MinusJacobian · PlusJacobian = identity (6×6).
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) {
        double s = 0;
        for (int i = 0; i < 8; ++i) s += jm[r * 8 + i] * jp[i * 6 + c];
        EXPECT_NEAR(s, r == c ? 1.0 : 0.0, 1e-12);
      }
  }
}

TEST(CeresEndFit, AgreesWithClosedFormAndFindsOtherRoot) {
  std::mt19937_64 rng(2);
  double worst = 0, worst_other = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Pose<double> s0 = trial == 0 ? Pose<double>() : random_pose(rng);
    const V3 p = random_vec(rng, 0.5), v = random_vec(rng, 3.0);
    const double rate = 3 + trial % 4;
    const V3 omega = random_vec(rng, 0.6 * rate);
    if (omega.norm() > 1.6 * rate) continue;
    const Pose<double> closed = end_control_pose(s0, p, v, omega, rate);
    // From the identity relative to S0 (S1 = S0), from the absolute identity at S0 = 1, and from
    // a perturbed closed form.
    std::vector<Pose<double>> starts{
        s0, closed * g4motion::exp(Pose<double>(0, 0.1, -0.2, 0.05, 0.1, 0.1, -0.1, 0))};
    for (const Pose<double>& start : starts) {
      const EndFitResult r = fit_end_control_pose(s0, p, v, omega, rate, start);
      EXPECT_LT(r.final_cost, 1e-20) << r.brief_report;
      worst = std::max(worst, max_diff(r.s1, closed));
      EXPECT_LT(max_diff(r.s1, closed), 1e-9) << trial << " " << r.brief_report;
    }
    // The other root (cos β0 < 0) from the start −S0.
    const Pose<double> other = end_control_pose(s0, p, v, omega, rate, EndRoot::negative_cos);
    const EndFitResult r = fit_end_control_pose(s0, p, v, omega, rate, -s0);
    worst_other = std::max(worst_other, max_diff(r.s1, other));
    EXPECT_LT(max_diff(r.s1, other), 1e-9) << trial << " " << r.brief_report;
  }
  std::printf(
      "Ceres vs closed form: worst coefficient difference %.2e (positive root), %.2e (other "
      "root)\n",
      worst, worst_other);
}

std::vector<PoseConstraint> example(const std::string& name, int& degree) {
  const char* dir = std::getenv("G4MOTION_SOURCE_DIR");
  std::string root = dir ? dir : std::string(__FILE__);
  if (!dir) root = root.substr(0, root.rfind("/tests/"));
  std::ifstream in(root + "/papers/mullineux2018/examples.json");
  const nlohmann::json ex = nlohmann::json::parse(in)["examples"][name];
  auto vec = [](const nlohmann::json& j) {
    return V3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  };
  std::vector<PoseConstraint> c;
  for (const auto& p : ex["poses"]) {
    PoseConstraint k;
    k.t = p["t"].get<double>();
    k.pose = Pose<double>::from_position_axis_angle(
        vec(p["position"]), normalized_axis(vec(p["axis"])), p["angle"].get<double>());
    if (p.contains("velocity")) k.twist = Twist{vec(p["velocity"]), vec(p["angular_velocity"])};
    c.push_back(k);
  }
  degree = ex["degree"].get<int>();
  return c;
}

void expect_meets(const BezierMotion<double>& m, const std::vector<PoseConstraint>& c, const V3& p,
                  double tol) {
  for (const auto& k : c) {
    const Pose<double> s = m.evaluate(k.t), ds = m.derivative(k.t, 1);
    // Same pose (up to a pseudoscalar factor for non-unit family members).
    EXPECT_LT((s.transform_point(p) - k.pose.transform_point(p)).norm(), tol);
    EXPECT_LT((s.rotation_matrix() - k.pose.rotation_matrix()).norm(), tol);
    if (k.twist) {
      EXPECT_LT((point_velocity(s, ds, p) - k.twist->velocity).norm(), tol);
      EXPECT_LT((angular_velocity_world(s, ds) - k.twist->angular_velocity).norm(), tol);
    }
  }
}

TEST(CeresEnergyFit, ClosedFormDistanceFromOptimum) {
  for (const char* name : {"example1", "example2", "example3"}) {
    int degree = 0;
    const auto c = example(name, degree);
    for (int extra : {0, 1}) {
      BezierOptions opt;
      opt.degree = degree + extra;
      const EnergyFitResult r = fit_bezier_energy(c, opt);
      EXPECT_LE(r.energy_optimum, r.energy_closed_form * (1 + 1e-12)) << name;
      expect_meets(r.optimum, c, V3::Zero(), 1e-9);
      expect_meets(r.closed_form, c, V3::Zero(), 1e-10);
      EXPECT_NEAR(motion_energy(r.closed_form, {}, V3::Zero()), r.energy_closed_form,
                  1e-9 * r.energy_closed_form);
      std::printf(
          "%s degree %d: energy closed form %.6g, optimum %.6g (closed form %.3g%% above), "
          "max control-pose difference %.4g; S0'S1 free parts (%.4f, %.4f) vs unit (%.4f, %.4f)\n",
          name, degree + extra, r.energy_closed_form, r.energy_optimum, 100 * r.relative_excess,
          r.control_pose_distance, r.start_free.scalar, r.start_free.omega, r.start_unit.scalar,
          r.start_unit.omega);
    }
  }
}

// The seeded random suite: ≥ 10^4 constraint sets over degrees 3…8, each with end twists and
// n − 3 interior poses (so the counted degree is n); the exact derivatives of the solved motion
// meet every constraint to 1e-10 relative; Ceres agrees with the closed form on a subset.
TEST(RandomSuite, ExactDerivativesMeetConstraintsAndCeresAgrees) {
  const int count = 12000;
#if defined(__SANITIZE_ADDRESS__)
  const int ceres_every = 5;  // Ceres on a fifth of the sets under AddressSanitizer (slower)
#else
  const int ceres_every = 1;
#endif
  std::mt19937_64 rng(20180403);
  std::uniform_real_distribution<double> u01(0, 1);
  double worst_rel = 0, worst_ceres = 0;
  int ceres_runs = 0;
  const auto started = std::chrono::steady_clock::now();
  for (int trial = 0; trial < count; ++trial) {
    const int n = 3 + trial % 6;
    const double t0 = -1 + 2 * u01(rng), t1 = t0 + 0.5 + 2 * u01(rng);
    const double rate = n / (t1 - t0);
    const V3 p = random_vec(rng, 0.5);
    auto twist = [&] {
      V3 w = random_vec(rng, 0.7 * rate);
      if (w.norm() > 1.9 * rate) w *= 1.9 * rate / w.norm();
      return Twist{random_vec(rng, 4.0), w};
    };
    std::vector<PoseConstraint> c;
    c.push_back({t0, random_pose(rng), twist()});
    std::vector<double> ts;
    for (int k = 0; k < n - 3; ++k)
      ts.push_back(t0 + (t1 - t0) * (0.1 + 0.8 * (k + u01(rng)) / (n - 3)));
    std::sort(ts.begin(), ts.end());
    for (double t : ts) c.push_back({t, random_pose(rng), {}});
    c.push_back({t1, random_pose(rng), twist()});
    BezierOptions opt;
    opt.reference_point = p;
    opt.sign_rule = SignRule::continuous;  // keeps random neighbours from being nearly opposite
    const BezierMotion<double> m = interpolate_bezier(c, opt);
    ASSERT_EQ(m.degree(), n);
    const auto signed_c = apply_sign_rule(c, SignRule::continuous);
    for (const auto& k : signed_c) {
      const Pose<double> s = m.evaluate(k.t);
      for (int q = 0; q < 8; ++q) {
        const double rel = std::abs(s[q] - k.pose[q]) / (1 + std::abs(k.pose[q]));
        worst_rel = std::max(worst_rel, rel);
        ASSERT_LT(rel, 1e-10) << trial;
      }
      if (k.twist) {
        const Pose<double> ds = m.derivative(k.t, 1);
        const double scale = 1 + k.twist->velocity.norm() +
                             k.twist->angular_velocity.norm() * (1 + s.transform_point(p).norm());
        const double ev = (point_velocity(s, ds, p) - k.twist->velocity).norm() / scale;
        const double ew = (angular_velocity_world(s, ds) - k.twist->angular_velocity).norm() /
                          (1 + k.twist->angular_velocity.norm());
        worst_rel = std::max({worst_rel, ev, ew});
        ASSERT_LT(ev, 1e-10) << trial;
        ASSERT_LT(ew, 1e-10) << trial;
      }
    }
    if (trial % ceres_every == 0) {
      ++ceres_runs;
      const auto& a = signed_c.front();
      const EndFitResult r = fit_end_control_pose(a.pose, p, a.twist->velocity,
                                                  a.twist->angular_velocity, rate, a.pose);
      const double d = max_diff(r.s1, m.control_poses()[1]) / (1 + a.twist->velocity.norm() / rate);
      worst_ceres = std::max(worst_ceres, d);
      EXPECT_LT(d, 1e-9) << trial << " " << r.brief_report;
    }
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf(
      "random suite: %d constraint sets (degrees 3..8), worst relative constraint error %.2e; "
      "Ceres on %d: worst difference from the closed form %.2e; %.1f s\n",
      count, worst_rel, ceres_runs, worst_ceres, secs);
}

}  // namespace
