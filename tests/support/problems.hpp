// Shared by the fitting suites that compare the methods on one problem set: the paper's three
// examples as MotionProblems (papers/mullineux2018/examples.json, read directly: io's spec parser
// is a later layer), seeded random problems, and the check that a piecewise method meets every
// constraint and is C¹ at its breakpoints (GoogleTest assertions).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "g4motion/fitting/problem.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/piecewise.hpp"
#include "support/random.hpp"

namespace g4motion::test {

/// The paper's examples 1–3 as problems (pose (r, a, γ) = R(a, γ)T(r), axis normalized, angles in
/// radians), read from $G4MOTION_SOURCE_DIR or the source tree this file is in.
inline std::vector<fitting::MotionProblem> paper_example_problems() {
  using V3 = Vector3<double>;
  const char* dir = std::getenv("G4MOTION_SOURCE_DIR");
  const std::string file = std::string(__FILE__);
  const std::string root = dir ? std::string(dir) : file.substr(0, file.rfind("/tests/"));
  std::ifstream in(root + "/papers/mullineux2018/examples.json");
  if (!in) throw std::runtime_error("cannot read the paper's examples under " + root);
  const nlohmann::json all = nlohmann::json::parse(in).at("examples");
  const auto v3 = [](const nlohmann::json& j) {
    return V3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  };
  std::vector<fitting::MotionProblem> out;
  for (const char* name : {"example1", "example2", "example3"}) {
    fitting::MotionProblem pr;
    pr.reference_point = v3(all.at(name).at("reference_point"));
    for (const nlohmann::json& p : all.at(name).at("poses")) {
      fitting::PoseConstraint c{
          p.at("t").get<double>(),
          Pose<double>::from_position_axis_angle(
              v3(p.at("position")), normalized_axis(v3(p.at("axis"))), p.at("angle").get<double>()),
          std::nullopt};
      if (p.contains("velocity"))
        c.twist = fitting::Twist{v3(p.at("velocity")), v3(p.at("angular_velocity"))};
      pr.poses.push_back(c);
    }
    out.push_back(pr);
  }
  return out;
}

/// A seeded random problem: 2–5 poses with gaps in [0.3, 1.5], relative rotations below 1.5 rad,
/// weights in [0.5, 2); velocity pairs at the ends with probability ¾ and inside with ½, |v| ≲ 5,
/// |Ω| ≲ 2.6. (The distribution of tests/fitting/lie_methods_test.cpp.)
inline fitting::MotionProblem random_motion_problem(std::uint64_t seed) {
  Rng rng(seed);
  std::uniform_int_distribution<int> count(2, 5);
  std::uniform_real_distribution<double> gap(0.3, 1.5), weight(0.5, 2.0), coin(0.0, 1.0);
  fitting::MotionProblem pr;
  pr.reference_point = random_vector(rng, 1.0);
  const int n = count(rng);
  double t = coin(rng) - 0.5;
  Pose<double> s = random_pose(rng, 3.0, -2.5, 2.5);
  for (int k = 0; k < n; ++k) {
    fitting::PoseConstraint c{t, s * weight(rng), std::nullopt};
    const bool end = k == 0 || k == n - 1;
    if (coin(rng) < (end ? 0.75 : 0.5))
      c.twist = fitting::Twist{random_vector(rng, 3.0), random_vector(rng, 1.5)};
    pr.poses.push_back(c);
    t += gap(rng);
    s = s * random_pose(rng, 2.0, -1.5, 1.5);
  }
  return pr;
}

/// The largest relative errors expect_meets_constraints saw.
struct ConstraintWorst {
  double pose = 0, velocity = 0, continuity = 0;
};

/// Every constraint of with_twists(pr) is met by the piecewise motion m — pose coefficients to
/// 1e-12·(1 + max|S|), reference-point velocity and world angular velocity to 1e-11·(1 +
/// |expected|) — and m is C¹ at the interior breakpoints (the left segment ends where the right
/// one starts, with the same S′, to the same tolerances). `what` names the case in failures.
template <class Segment>
void expect_meets_constraints(const PiecewiseMotion<Segment>& m, const fitting::MotionProblem& pr,
                              ConstraintWorst& worst, const std::string& what) {
  using V3 = Vector3<double>;
  const auto rel = [](const V3& got, const V3& want) {
    return (got - want).norm() / (1 + want.norm());
  };
  const std::vector<fitting::PoseConstraint> c = fitting::with_twists(pr);
  const V3& r = pr.reference_point;
  ASSERT_EQ(m.segment_count() + 1, c.size()) << what;
  EXPECT_EQ(m.t0(), c.front().t) << what;
  EXPECT_EQ(m.t1(), c.back().t) << what;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Kinematics<double> kin = kinematics(m, c[k].t, r);
    // S and −S are one pose (problem.hpp): the motion meets it with either sign.
    Pose<double> want = c[k].pose.normalized();
    if (max_abs_diff(kin.pose, -want) < max_abs_diff(kin.pose, want)) want = -want;
    const double ep = max_abs_diff(kin.pose, want) / (1 + max_abs(want));
    const double ev = std::max(rel(kin.velocity, c[k].twist->velocity),
                               rel(kin.angular_velocity_world, c[k].twist->angular_velocity));
    EXPECT_LT(ep, 1e-12) << what << " pose " << k;
    EXPECT_LT(ev, 1e-11) << what << " velocity " << k;
    worst.pose = std::max(worst.pose, ep);
    worst.velocity = std::max(worst.velocity, ev);
    if (k > 0 && k + 1 < c.size()) {
      const Segment& left = m.segment(k - 1);
      const Pose<double> d_left = left.derivative(c[k].t, 1), d_right = m.derivative(c[k].t, 1);
      const double e0 = max_abs_diff(left.evaluate(c[k].t), kin.pose) / (1 + max_abs(want));
      const double e1 = max_abs_diff(d_left, d_right) / (1 + max_abs(d_right));
      EXPECT_LT(e0, 1e-12) << what << " C0 at " << k;
      EXPECT_LT(e1, 1e-11) << what << " C1 at " << k;
      worst.continuity = std::max({worst.continuity, e0, e1});
    }
  }
}

}  // namespace g4motion::test
