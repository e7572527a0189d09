// screw_bezier and product_bezier (lie_methods.hpp) meet their constraints: on the paper's three
// examples (papers/mullineux2018/examples.json, read directly: io's spec parser is a later layer)
// and on 240 seeded random problems of 2–5 poses, with and without interior and end velocities,
// each method passes through every pose, gives every reference-point velocity and world angular
// velocity — the given ones, and where none is given the shared rule's (problem.hpp, with_twists) —
// and is C¹ at the breakpoints (S′ from the left and right segments agree). Tolerances: pose
// coefficients 1e-12·(1 + max|S|), velocities and S′ 1e-11·(1 + |expected|) (relative; the
// comparison's tolerance is 1e-9; the measured worst, ~2e-14, is printed). Also: a two-pose problem
// without velocities gives the screw motion itself (screw_bezier) and its rotation
// (product_bezier), a uniform screw is reproduced by screw_bezier, and an |Ω| at or above 6π/h is
// refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/fitting/lie_methods.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "support/problems.hpp"
#include "support/random.hpp"

namespace g4motion::fitting {
namespace {

using P = Pose<double>;
using V3 = Vector3<double>;
using test::max_abs;
using test::max_abs_diff;


using Worst = test::ConstraintWorst;

std::vector<MotionProblem> paper_examples() { return test::paper_example_problems(); }
MotionProblem random_problem(std::uint64_t seed) { return test::random_motion_problem(seed); }

/// Every constraint of with_twists(problem) is met and the motion is C¹ at the breakpoints.
template <class M>
void expect_meets(const PiecewiseMotion<M>& m, const MotionProblem& pr, Worst& worst,
                  const std::string& what) {
  test::expect_meets_constraints(m, pr, worst, what);
}

void report(const char* name, const Worst& w) {
  std::cout << "[ lie ] " << name << ": worst relative pose " << w.pose << ", velocity "
            << w.velocity << ", breakpoint jump " << w.continuity << "\n";
}

TEST(LieMethods, PaperExamplesMeetEveryConstraint) {
  Worst screw, product;
  int index = 1;
  for (const MotionProblem& pr : paper_examples()) {
    const std::string name = "example" + std::to_string(index++);
    expect_meets(screw_bezier(pr), pr, screw, "screw " + name);
    expect_meets(product_bezier(pr), pr, product, "product " + name);
  }
  report("screw_bezier, paper", screw);
  report("product_bezier, paper", product);
}

TEST(LieMethods, RandomProblemsMeetEveryConstraintAndAreC1) {
  Worst screw, product;
  int interior_filled = 0, interior_given = 0;
  for (std::uint64_t seed = 1; seed <= 240; ++seed) {
    const MotionProblem pr = random_problem(seed);
    for (std::size_t k = 1; k + 1 < pr.poses.size(); ++k)
      (pr.poses[k].twist ? interior_given : interior_filled)++;
    expect_meets(screw_bezier(pr), pr, screw, "screw seed " + std::to_string(seed));
    expect_meets(product_bezier(pr), pr, product, "product seed " + std::to_string(seed));
  }
  // The suite really has both kinds of interior poses.
  EXPECT_GT(interior_filled, 50);
  EXPECT_GT(interior_given, 50);
  report("screw_bezier, 240 random", screw);
  report("product_bezier, 240 random", product);
}

TEST(LieMethods, WithoutVelocitiesTheSharedRuleIsUsed) {
  // The rule's twists are met (expect_meets compares with with_twists), and they are not some
  // other twist: another twist at an interior pose changes the motion there.
  for (std::uint64_t seed = 300; seed < 320; ++seed) {
    MotionProblem pr = random_problem(seed);
    for (auto& c : pr.poses) c.twist.reset();
    Worst w;
    const auto s = screw_bezier(pr);
    const auto p = product_bezier(pr);
    expect_meets(s, pr, w, "screw");
    expect_meets(p, pr, w, "product");
    const std::vector<PoseConstraint> rule = with_twists(pr);
    MotionProblem other = pr;
    other.poses.front().twist =
        Twist{rule.front().twist->velocity + V3(0.5, 0, 0), rule.front().twist->angular_velocity};
    const double t = 0.5 * (pr.poses[0].t + pr.poses[1].t);
    EXPECT_GT(max_abs_diff(screw_bezier(other).evaluate(t), s.evaluate(t)), 1e-4);
    EXPECT_GT(max_abs_diff(product_bezier(other).evaluate(t), p.evaluate(t)), 1e-4);
  }
}

TEST(LieMethods, TwoPosesWithoutVelocitiesGiveTheScrewMotion) {
  // The end rule gives both ends the chord twist C; screw_bezier's control poses then lie on the
  // one-parameter subgroup S0 exp(sC), and the tableau is S0 exp((t − t0) C). product_bezier's
  // rotation is then the quaternion slerp between the two rotations.
  test::Rng rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const P a = test::random_pose(rng), b = a * test::random_pose(rng, 3.0, -2.5, 2.5);
    MotionProblem pr;
    pr.reference_point = test::random_vector(rng, 1.0);
    pr.poses = {{-0.2, a * 1.3, std::nullopt}, {0.9, b * 0.7, std::nullopt}};
    const P c = chord_twist(pr.poses[0], pr.poses[1]);
    const auto s = screw_bezier(pr);
    const auto p = product_bezier(pr);
    for (double t : {-0.2, 0.1, 0.35, 0.7, 0.9}) {
      const P want = a * exp(c * (t + 0.2));
      EXPECT_LT(max_abs_diff(s.evaluate(t), want), 1e-12) << t;
      const P rot_want = ProductBezierMotion<double>::rotation_part(want);
      EXPECT_LT(max_abs_diff(ProductBezierMotion<double>::rotation_part(p.evaluate(t)), rot_want),
                1e-12)
          << t;
    }
  }
}

TEST(LieMethods, AUniformScrewIsReproducedByScrewBezier) {
  // Poses and velocities sampled from S0 exp(tW): every cubic's control poses lie on the screw.
  test::Rng rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    const P s0 = test::random_pose(rng);
    const V3 r = test::random_vector(rng, 1.0);
    const P w = world_twist(s0, r, test::random_vector(rng, 3.0), test::random_vector(rng, 1.2));
    MotionProblem pr;
    pr.reference_point = r;
    for (double t : {0.0, 0.6, 1.1, 2.0}) pr.poses.push_back({t, s0 * exp(w * t), std::nullopt});
    pr.poses[1].twist = twist_of(pr.poses[1].pose, w, r);  // given, and equal to the rule's
    const auto m = screw_bezier(pr);
    for (double t = 0; t <= 2.0; t += 0.125)
      EXPECT_LT(max_abs_diff(m.evaluate(t), s0 * exp(w * t)), 1e-11) << t;
  }
}

TEST(LieMethods, AnAngularSpeedAtOrAbove6PiOverHIsRefused) {
  MotionProblem pr;
  const double h = 0.5;
  const double bound = lie_cubic_max_angular_speed(h);
  EXPECT_NEAR(bound, 6 * std::numbers::pi / h, 1e-12);
  pr.poses = {{0.0, P(), Twist{V3(1, 0, 0), V3(0, 0, 0.999 * bound)}},
              {h, P::translation(V3(1, 0, 0)), std::nullopt},
              {h + 2.0, P::translation(V3(2, 0, 0)), std::nullopt}};
  EXPECT_NO_THROW(screw_bezier(pr));
  EXPECT_NO_THROW(product_bezier(pr));
  // Pose 1 sits between intervals of 0.5 and 2: its bound is 6π/2.
  pr.poses[1].twist = Twist{V3(1, 0, 0), V3(0, 0, 3.01 * std::numbers::pi)};
  for (int method = 0; method < 2; ++method) {
    try {
      if (method == 0) (void)screw_bezier(pr);
      else (void)product_bezier(pr);
      ADD_FAILURE() << "accepted |Omega| above 6 pi / h";
    } catch (const ConstraintError& e) {
      EXPECT_EQ(e.kind(), ConstraintError::Kind::infeasible);
      EXPECT_EQ(e.index(), std::optional<std::size_t>(1));
    }
  }
  pr.poses[1].twist.reset();
  pr.poses[0].twist->angular_velocity = V3(0, 0, bound);
  EXPECT_THROW(screw_bezier(pr), ConstraintError);
  pr.poses[0].t = 0.1;
  pr.poses[1].t = 0.0;
  EXPECT_THROW(product_bezier(pr), ConstraintError);  // t not increasing
}

}  // namespace
}  // namespace g4motion::fitting
