// A problem is rigid-body data (problem.hpp): for every comparison method, flipping the signs of any
// subset of the input poses (S_k ↦ −S_k, the same transforms) leaves the motion's transforms
// unchanged. Checked on a seeded suite — random problems of 2–5 poses, relative rotations near a
// half turn, end angular velocities that argue for the long way round, the 150°/510° example —
// for every subset of flips: screw_bezier, product_bezier, belta_kumar directly; the G4 Bézier
// and B-spline through the least_energy and continuous sign rules (sign_rule.hpp), whose `given`
// rule is (by construction) not invariant, which is checked too. Transforms are compared as
// normalized poses up to one sign per parameter, at 41 parameters, to 1e-12 of their size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/fitting/lie_methods.hpp"
#include "g4motion/fitting/matrix_methods.hpp"
#include "g4motion/fitting/optimal_motion.hpp"
#include "g4motion/fitting/problem.hpp"
#include "g4motion/fitting/sign_rule.hpp"
#include "g4motion/motion/metrics.hpp"
#include "support/problems.hpp"
#include "support/random.hpp"

namespace g4motion::fitting {
namespace {

using P = Pose<double>;
using V3 = Vector3<double>;

/// The largest difference of the transforms of two motions on the same domain: at 41 equally
/// spaced t, the normalized poses compared up to sign, relative to 1 + their largest coefficient.
template <class A, class B>
double transform_defect(const A& a, const B& b) {
  double worst = 0;
  for (int i = 0; i <= 40; ++i) {
    const double t = a.t0() + (a.t1() - a.t0()) * i / 40.0;
    const P x = a.evaluate(t).normalized(), y = b.evaluate(t).normalized();
    const double d = std::min(test::max_abs_diff(x, y), test::max_abs_diff(x, -y));
    worst = std::max(worst, d / (1 + test::max_abs(x)));
  }
  return worst;
}

/// The problem with the poses of the bits of `mask` negated.
MotionProblem flipped(const MotionProblem& p, std::uint32_t mask) {
  MotionProblem q = p;
  for (std::size_t k = 0; k < q.poses.size(); ++k)
    if ((mask >> k) & 1U) q.poses[k].pose = -q.poses[k].pose;
  return q;
}

/// The problem the G4 B-spline takes in a comparison: interior twists dropped, ends filled by the
/// shared rule (as compare.cpp's g4_bspline does).
MotionProblem bspline_problem(MotionProblem p) {
  const std::vector<PoseConstraint> filled = with_twists(p);
  for (std::size_t k = 1; k + 1 < p.poses.size(); ++k) p.poses[k].twist.reset();
  p.poses.front().twist = filled.front().twist;
  p.poses.back().twist = filled.back().twist;
  return p;
}

const Body& test_body() {
  static const Body body = Body::box(V3(0.7, 1.3, 2.1), 1.4, V3(0.1, -0.2, 0.05));
  return body;
}

BezierMotion<double> g4_bezier(const MotionProblem& p) {
  BezierOptions opt;
  opt.reference_point = p.reference_point;
  return interpolate_bezier(p.poses, opt);
}

BSplineMotion<double> g4_bspline(const MotionProblem& p) {
  BSplineOptions opt;
  opt.reference_point = p.reference_point;
  return interpolate_bspline(p.poses, opt);
}

/// A method under a sign rule: the problem with the rule's signs (energy: the method's
/// covariant-acceleration energy of the test body), then the method.
template <class Build>
auto under_rule(const MotionProblem& p, PoseSignRule rule, Build build) {
  const SignEnergy energy = [&](const MotionProblem& q) {
    return covariant_acceleration_energy(build(q), test_body());
  };
  return build(choose_signs(p, rule, energy).problem);
}

// ---- the suite ------------------------------------------------------------------------------

/// Two poses about z at 0 and `degrees` with Ω = (0, 0, −3) at both (the 150° / 510° example: the
/// velocities argue for turning −210°, the written angles for +150°).
MotionProblem long_way_example(double degrees) {
  MotionProblem p;
  const Twist w{V3::Zero(), V3(0, 0, -3)};
  p.poses.push_back({0.0, P::rotation(V3(0, 0, 1), 0.0), w});
  p.poses.push_back({1.0, P::rotation(V3(0, 0, 1), degrees * std::numbers::pi / 180), w});
  return p;
}

/// Poses whose relative rotations are a half turn less `delta`, with end angular velocities
/// against the chord's direction (arguing for the long way round) or along it.
MotionProblem near_half_turn_problem(std::uint64_t seed, double delta, int poses, bool against) {
  test::Rng rng(seed);
  std::uniform_real_distribution<double> gap(0.6, 1.4);
  MotionProblem p;
  p.reference_point = test::random_vector(rng, 0.5);
  P s = test::random_pose(rng, 2.0);
  V3 axis = test::random_axis(rng);
  double t = 0;
  for (int k = 0; k < poses; ++k) {
    p.poses.push_back({t, s, std::nullopt});
    const double h = gap(rng);
    t += h;
    if (k + 1 < poses) {
      axis = test::random_axis(rng);
      // S_{k+1} = S_k R: a world-frame turn of π − δ about S_k's image of the axis.
      s = s * P::rotation(axis, std::numbers::pi - delta) *
          P::translation(test::random_vector(rng, 1.0));
    }
  }
  const auto end_twist = [&](const V3& a, double h) {
    // |Ω| ~ (π − δ)/h, well inside 6π/h and Theorem 5.1's bound at the counted degree.
    const double speed = 0.5 * (std::numbers::pi - delta) / h;
    return Twist{test::random_vector(rng, 1.0), (against ? -speed : speed) * a};
  };
  p.poses.front().twist = end_twist(test::random_axis(rng), p.poses[1].t - p.poses[0].t);
  p.poses.back().twist = end_twist(axis, p.poses.back().t - p.poses[p.poses.size() - 2].t);
  return p;
}

std::vector<std::pair<std::string, MotionProblem>> sign_suite() {
  std::vector<std::pair<std::string, MotionProblem>> out;
  out.emplace_back("150 deg", long_way_example(150));
  out.emplace_back("510 deg", long_way_example(510));
  for (std::uint64_t seed = 0; seed < 24; ++seed)
    out.emplace_back("random " + std::to_string(seed), test::random_motion_problem(9000 + seed));
  int i = 0;
  for (const double delta : {1e-3, 0.05, 0.3})
    for (const int poses : {2, 3, 4})
      for (const bool against : {false, true}) {
        ++i;
        out.emplace_back("near half turn " + std::to_string(i),
                         near_half_turn_problem(500 + static_cast<std::uint64_t>(i), delta, poses, against));
      }
  return out;
}

/// Every subset of flips gives the motion `build` builds from the problem as written, to 1e-12;
/// returns the worst defect seen and counts the pairs.
template <class Build>
double expect_invariant(const std::string& method, Build build, bool bspline, int& pairs) {
  double worst = 0;
  for (const auto& [name, problem_in] : sign_suite()) {
    const MotionProblem problem = bspline ? bspline_problem(problem_in) : problem_in;
    const auto reference = build(problem);
    for (std::uint32_t mask = 1; mask < (1U << problem.poses.size()); ++mask) {
      const double d = transform_defect(reference, build(flipped(problem, mask)));
      worst = std::max(worst, d);
      ++pairs;
      EXPECT_LT(d, 1e-12) << method << ", " << name << ", flips " << mask;
    }
  }
  return worst;
}

TEST(SignInvariance, ScrewBezier) {
  int pairs = 0;
  const double worst = expect_invariant("screw_bezier", [](const MotionProblem& p) { return screw_bezier(p); },
                                        false, pairs);
  RecordProperty("worst", std::to_string(worst));
  EXPECT_GT(pairs, 300);
}

TEST(SignInvariance, ProductBezier) {
  int pairs = 0;
  expect_invariant("product_bezier", [](const MotionProblem& p) { return product_bezier(p); }, false, pairs);
  EXPECT_GT(pairs, 300);
}

TEST(SignInvariance, BeltaKumar) {
  int pairs = 0;
  expect_invariant("belta_kumar", [](const MotionProblem& p) { return belta_kumar(p, test_body()); }, false,
                   pairs);
  EXPECT_GT(pairs, 300);
}

/// A G4 method under the least_energy and the continuous rule.
template <class Build>
void expect_invariant_under_rules(const std::string& method, Build build, bool bspline) {
  for (const PoseSignRule rule : {PoseSignRule::least_energy, PoseSignRule::continuous}) {
    int pairs = 0;
    expect_invariant(method + "/" + sign_rule_name(rule),
                     [&](const MotionProblem& p) { return under_rule(p, rule, build); }, bspline, pairs);
    EXPECT_GT(pairs, 300);
  }
}

TEST(SignInvariance, G4BezierUnderTheLeastEnergyAndContinuousRules) {
  expect_invariant_under_rules("g4_bezier", g4_bezier, false);
}

TEST(SignInvariance, G4BSplineUnderTheLeastEnergyAndContinuousRules) {
  expect_invariant_under_rules("g4_bspline", g4_bspline, true);
}

// The additive methods with the given signs are not invariant (why the rules exist): the 150° and
// 510° spellings of one problem give different G4 Bézier motions.
TEST(SignInvariance, TheGivenRuleIsNotInvariantForTheAdditiveMethods) {
  const BezierMotion<double> a = g4_bezier(long_way_example(150)), b = g4_bezier(long_way_example(510));
  EXPECT_GT(transform_defect(a, b), 0.1);
  const auto ra = under_rule(long_way_example(150), PoseSignRule::given, g4_bezier);
  EXPECT_EQ(transform_defect(a, ra), 0.0);
}

// The 150°/510° example: every closed-form method now turns −210° whichever spelling, as the end
// velocities ask (the mid-parameter rotation is near −105° about z).
TEST(SignInvariance, TheLongWayExampleTurnsTheWayTheVelocitiesAsk) {
  const auto angle_at_half = [](const P& s) {
    const P u = s.normalized();
    return 2 * std::atan2(u[P::kE12], u[P::kScalar]);  // rotation about z: e12 = sin(γ/2)
  };
  for (const double degrees : {150.0, 510.0}) {
    const MotionProblem p = long_way_example(degrees);
    const double s = angle_at_half(screw_bezier(p).evaluate(0.5));
    const double q = angle_at_half(product_bezier(p).evaluate(0.5));
    const double g = angle_at_half(under_rule(p, PoseSignRule::least_energy, g4_bezier).evaluate(0.5));
    // −105° ≡ 255°, written as a rotor angle in (−2π, 2π]: compare the transforms' angles mod 2π.
    for (const double a : {s, q, g}) {
      const double mod = std::remainder(a - (-105.0 * std::numbers::pi / 180), 2 * std::numbers::pi);
      EXPECT_LT(std::abs(mod), 0.15) << degrees << " deg: got " << a * 180 / std::numbers::pi;
    }
  }
}

// The hook for the global optimum: zefran_kumar must be invariant to its discretisation error once
// its search covers the homotopy classes (optimal_motion.hpp). Enable when it does.
TEST(SignInvariance, DISABLED_ZefranKumarToItsDiscretisationError) {
  OptimalMotionOptions opt;
  opt.body = test_body();
  for (const auto& [name, problem] : sign_suite()) {
    const OptimalMotionResult a = zefran_kumar(problem, opt);
    for (std::uint32_t mask = 1; mask < (1U << problem.poses.size()); ++mask) {
      const OptimalMotionResult b = zefran_kumar(flipped(problem, mask), opt);
      EXPECT_LT(transform_defect(a.motion, b.motion), 1e-6 + 10 * a.discretisation_error)
          << name << ", flips " << mask;
    }
  }
}

}  // namespace
}  // namespace g4motion::fitting
