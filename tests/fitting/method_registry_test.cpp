// The claims of every registered comparison method (fitting/methods.hpp), checked on seeded
// problems of 2–4 poses with velocity pairs at the ends (and at the interior poses of every other
// problem): meets_constraints — every pose, given velocity and angular velocity within the
// comparison's relative tolerance; world_invariant / body_invariant — built from the problem in
// another frame (changed_problem) the motion is S(t) G resp. G S(t); sign_invariant — giving
// poses with the other sign leaves every transform S(t) unchanged. A property a method does not
// claim is not asserted. A method may refuse a problem (it throws), but not every one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "g4motion/fitting/methods.hpp"
#include "g4motion/motion/metrics.hpp"
#include "support/random.hpp"

namespace g4motion::fitting {
namespace {

using P = Pose<double>;
using V3 = Vector3<double>;

// Problem `seed`: poses at t_k = 0, 0.9, 1.7, 2.8 (2 to 4 of them) turning by under 1.5 rad per
// step, steps of about 3, end velocity pairs with |Ω| at a quarter of Theorem 5.1's bound for the
// counted degree; interior velocity pairs on odd seeds.
CompareProblem seeded_problem(int seed) {
  test::Rng rng(static_cast<std::uint64_t>(1000 + seed));
  const int n = 2 + seed % 3;
  const double ts[] = {0.0, 0.9, 1.7, 2.8};
  CompareProblem p;
  p.name = std::to_string(seed);
  p.problem.reference_point = V3(0.2, -0.1, 0.3);
  p.body = Body::box(V3(1.0, 1.5, 0.7), 1.3, V3(0.1, 0.0, -0.2));
  P pose = test::random_pose<double>(rng, 1.0);
  const bool interior = seed % 2 == 1;
  const int pairs = interior ? n : 2;
  const double bound = 2.0 * (n - 1 + pairs) / ts[n - 1];
  for (int k = 0; k < n; ++k) {
    if (k > 0) pose = pose * test::random_pose<double>(rng, 3.0, -1.5, 1.5);
    PoseConstraint c{ts[k], pose.normalized(), std::nullopt};
    if (k == 0 || k == n - 1 || interior) {
      const V3 axis = test::random_axis<double>(rng);
      c.twist = Twist{test::random_vector<double>(rng, 3.0), 0.25 * bound * axis};
    }
    p.problem.poses.push_back(c);
  }
  return p;
}

int problem_count(const Method& m) { return m.has(MethodRole::expensive) ? 3 : 8; }

// max over t of the pose coefficients' distance between `got` and `expected(S(t))`, up to the
// sign of the pose (S and −S are the same transform), both normalized.
template <class F>
double defect(const AnyMotion& m, const AnyMotion& got, F expected) {
  double worst = 0;
  for (int i = 0; i <= 40; ++i) {
    const double t = m.t0() + (m.t1() - m.t0()) * (i / 40.0);
    const P e = expected(m.evaluate(t)).normalized(), g = got.evaluate(t).normalized();
    double same = 0, opposite = 0;
    for (int k = 0; k < 8; ++k) {
      same = std::max(same, std::abs(g[k] - e[k]));
      opposite = std::max(opposite, std::abs(g[k] + e[k]));
    }
    worst = std::max(worst, std::min(same, opposite));
  }
  return worst;
}

// The scale of the pose coefficients (their translation parts grow with the positions).
double scale_of(const CompareProblem& p) {
  double s = 1;
  for (const PoseConstraint& c : p.problem.poses)
    s = std::max(s, c.pose.transform_point(p.problem.reference_point).norm());
  return s;
}

std::vector<PoseTarget> targets_of(const MotionProblem& p) {
  std::vector<PoseTarget> out;
  for (const PoseConstraint& c : p.poses)
    out.push_back({c.t, c.pose, c.twist ? std::optional(c.twist->velocity) : std::nullopt,
                   c.twist ? std::optional(c.twist->angular_velocity) : std::nullopt});
  return out;
}

class MethodClaims : public ::testing::TestWithParam<std::size_t> {
 protected:
  const Method& method() const { return method_registry().at(GetParam()); }
};

TEST_P(MethodClaims, HoldOnSeededProblems) {
  const Method& m = method();
  const P gw = P::from_position_axis_angle(V3(0.5, -1.0, 2.0), V3(1, 2, 3).normalized(), 0.9);
  const P gb = P::from_position_axis_angle(V3(-0.3, 0.2, 0.7), V3(-2, 1, 0.5).normalized(), 1.3);
  int built = 0;
  for (int seed = 0; seed < problem_count(m); ++seed) {
    SCOPED_TRACE(m.name + " on problem " + std::to_string(seed));
    const CompareProblem p = seeded_problem(seed);
    std::optional<AnyMotion> built_motion;
    try {
      built_motion = m.construct(p).motion;
    } catch (const std::exception&) {
      continue;  // a refusal (e.g. an infeasible |Ω| for its pieces)
    }
    const AnyMotion& s = *built_motion;
    ++built;
    const double scale = scale_of(p);
    if (m.claims(MethodProperty::meets_constraints)) {
      const std::vector<PoseTarget> targets = targets_of(p.problem);
      const ConstraintResiduals<double> r =
          constraint_residuals(s, targets, p.problem.reference_point);
      double v = 0, w = 0;
      for (const PoseConstraint& c : p.problem.poses)
        if (c.twist) {
          v = std::max(v, c.twist->velocity.norm());
          w = std::max(w, c.twist->angular_velocity.norm());
        }
      EXPECT_LE(r.position, 1e-8 * scale);
      EXPECT_LE(r.rotation, 1e-8);
      EXPECT_LE(r.velocity, 1e-8 * (1 + v));
      EXPECT_LE(r.angular_velocity, 1e-8 * (1 + w));
    }
    if (m.claims(MethodProperty::world_invariant)) {
      const AnyMotion c = m.construct(changed_problem(p, gw, Frame::kWorld)).motion;
      EXPECT_LE(defect(s, c, [&](const P& x) { return x * gw; }), 1e-8 * scale);
    }
    if (m.claims(MethodProperty::body_invariant)) {
      const AnyMotion c = m.construct(changed_problem(p, gb, Frame::kBody)).motion;
      EXPECT_LE(defect(s, c, [&](const P& x) { return gb * x; }), 1e-8 * scale);
    }
    if (m.claims(MethodProperty::sign_invariant)) {
      CompareProblem flipped = p;
      for (std::size_t k = 1; k < flipped.problem.poses.size(); k += 2)
        flipped.problem.poses[k].pose = -flipped.problem.poses[k].pose;
      const AnyMotion c = m.construct(flipped).motion;
      EXPECT_LE(defect(s, c, [](const P& x) { return x; }), 1e-8 * scale);
    }
  }
  EXPECT_GE(built, 1) << m.name << " refused every seeded problem";
}

std::string method_name(const ::testing::TestParamInfo<std::size_t>& info) {
  return method_registry().at(info.param).name;
}

INSTANTIATE_TEST_SUITE_P(Registry, MethodClaims,
                         ::testing::Range<std::size_t>(0, method_registry().size()), method_name);

}  // namespace
}  // namespace g4motion::fitting
