// The sign rules of sign_rule.hpp: canonical_sign and aligned_sign see only the transform; the
// continuous rule takes every interval the short way; least_energy is the least energy over every
// sign pattern (checked against a brute-force enumeration of all 2^N flips of the poses as
// written, done here separately), the greedy sweep beyond kExhaustiveSignPoses never does worse
// than the continuous pattern, and every rule but `given` gives the same problem, bit for bit,
// whichever signs the poses are written with.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/fitting/sign_rule.hpp"
#include "g4motion/motion/metrics.hpp"
#include "support/problems.hpp"
#include "support/random.hpp"

namespace g4motion::fitting {
namespace {

using P = Pose<double>;
using V3 = Vector3<double>;

double rotor_dot(const P& a, const P& b) { return dot(a.real_quat(), b.real_quat()); }

double bezier_energy(const MotionProblem& q) {
  BezierOptions opt;
  opt.reference_point = q.reference_point;
  return covariant_acceleration_energy(interpolate_bezier(q.poses, opt), Body::box(V3(1, 2, 0.5), 1.3));
}

MotionProblem flipped(const MotionProblem& p, std::uint32_t mask) {
  MotionProblem q = p;
  for (std::size_t k = 0; k < q.poses.size(); ++k)
    if ((mask >> k) & 1U) q.poses[k].pose = -q.poses[k].pose;
  return q;
}

TEST(SignRule, NamesRoundTrip) {
  for (const PoseSignRule r : {PoseSignRule::given, PoseSignRule::least_energy, PoseSignRule::continuous})
    EXPECT_EQ(sign_rule_of_name(sign_rule_name(r)), r);
  EXPECT_FALSE(sign_rule_of_name("Given").has_value());
  EXPECT_FALSE(sign_rule_of_name("").has_value());
}

TEST(SignRule, CanonicalSignIsOneRepresentativeOfTheTransform) {
  test::Rng rng(41);
  std::vector<P> poses;
  for (int i = 0; i < 50; ++i) poses.push_back(test::random_pose(rng, 2.0, -6.0, 6.0));
  poses.push_back(P::rotation(V3(0, 0, 1), std::numbers::pi) * P::translation(V3(1, 2, 3)));  // scalar 0
  poses.push_back(P::rotation(V3(1, 0, 0), std::numbers::pi));  // scalar 0, e12 = e13 = 0
  for (const P& s : poses) {
    const P c = canonical_sign(s);
    EXPECT_EQ(canonical_sign(-s), c);
    EXPECT_TRUE(c == s || c == -s);
    const Quaternion<double> q = c.real_quat();
    const double first = q.w != 0 ? q.w : (q.x != 0 ? q.x : (q.y != 0 ? q.y : q.z));
    EXPECT_GT(first, 0.0);
  }
}

TEST(SignRule, AlignedSignPutsBOnAsSide) {
  test::Rng rng(42);
  for (int i = 0; i < 100; ++i) {
    const P a = test::random_pose(rng, 2.0, -6.0, 6.0), b = test::random_pose(rng, 2.0, -6.0, 6.0);
    const double s = aligned_sign(a, b);
    EXPECT_GE(rotor_dot(a, b * s), 0.0);
    EXPECT_EQ(aligned_sign(-a, b), -s);
    EXPECT_EQ(aligned_sign(a, -b), -s);
  }
  // A half turn between them: the tie goes the same way for either sign of either pose.
  const P a = P::rotation(V3(0, 1, 0), 0.4), b = a * P(0, 0, 0, 0, 1, 0, 0, 0);  // a half turn about z
  EXPECT_EQ(rotor_dot(a, b), 0.0);
  const P c = b * aligned_sign(a, b), d = (-b) * aligned_sign(-a, -b);
  EXPECT_EQ(canonical_sign(a.reverse() * c), a.reverse() * c);
  EXPECT_EQ((-a).reverse() * d, a.reverse() * c);
}

TEST(SignRule, GivenKeepsThePosesAndReportsTheirIntervals) {
  MotionProblem p = test::random_motion_problem(7);
  p.poses[1].pose = -p.poses[1].pose;
  const SignChoice c = choose_signs(p, PoseSignRule::given, {});
  ASSERT_EQ(c.problem.poses.size(), p.poses.size());
  for (std::size_t k = 0; k < p.poses.size(); ++k) EXPECT_EQ(c.problem.poses[k].pose, p.poses[k].pose);
  for (std::size_t k = 0; k + 1 < p.poses.size(); ++k)
    EXPECT_EQ(c.interval_signs[k], rotor_dot(p.poses[k].pose, p.poses[k + 1].pose) >= 0 ? 1 : -1);
  EXPECT_EQ(c.constructions, 0u);
}

TEST(SignRule, ContinuousTakesEveryIntervalTheShortWay) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const MotionProblem p = test::random_motion_problem(300 + seed);
    const SignChoice c = choose_signs(flipped(p, static_cast<std::uint32_t>(seed * 7)), PoseSignRule::continuous, {});
    for (std::size_t k = 0; k + 1 < p.poses.size(); ++k) {
      EXPECT_GE(rotor_dot(c.problem.poses[k].pose, c.problem.poses[k + 1].pose), 0.0);
      EXPECT_EQ(c.interval_signs[k], 1);
      EXPECT_TRUE(c.problem.poses[k].pose == p.poses[k].pose || c.problem.poses[k].pose == -p.poses[k].pose);
    }
  }
}

TEST(SignRule, LeastEnergyIsTheLeastOverEveryPatternAndSeesOnlyTheTransforms) {
  int long_way = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const MotionProblem p = test::random_motion_problem(600 + seed);
    const std::size_t n = p.poses.size();
    // Brute force over the 2^N flips of the poses as written.
    double least = std::numeric_limits<double>::infinity();
    for (std::uint32_t mask = 0; mask < (1U << n); ++mask) least = std::min(least, bezier_energy(flipped(p, mask)));
    const SignChoice c = choose_signs(p, PoseSignRule::least_energy, bezier_energy);
    EXPECT_EQ(c.constructions, std::size_t{1} << (n - 1));
    EXPECT_NEAR(bezier_energy(c.problem), least, 1e-12 * least) << seed;
    for (const int s : c.interval_signs) long_way += s < 0;
    for (std::uint32_t mask = 1; mask < (1U << n); mask += 3) {
      const SignChoice f = choose_signs(flipped(p, mask), PoseSignRule::least_energy, bezier_energy);
      for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(f.problem.poses[k].pose, c.problem.poses[k].pose);
    }
  }
  RecordProperty("long_way_intervals", long_way);
}

TEST(SignRule, ManyPosesGetOneGreedySweepThatIsNoWorseThanContinuous) {
  test::Rng rng(77);
  MotionProblem p;
  P s = test::random_pose(rng);
  const std::size_t n = kExhaustiveSignPoses + 3;
  for (std::size_t k = 0; k < n; ++k) {
    p.poses.push_back({static_cast<double>(k), s * ((k % 3 == 0) ? -1.0 : 1.0), std::nullopt});
    s = s * test::random_pose(rng, 1.0, 1.5, 2.8);
  }
  p.poses.front().twist = Twist{V3(1, 0, 0), V3(0, 0.5, 0)};
  p.poses.back().twist = Twist{V3(0, 1, 0), V3(0.3, 0, 0)};
  const SignChoice c = choose_signs(p, PoseSignRule::least_energy, bezier_energy);
  EXPECT_EQ(c.constructions, n);  // the continuous pattern and one try per interval
  const SignChoice cont = choose_signs(p, PoseSignRule::continuous, {});
  EXPECT_LE(bezier_energy(c.problem), bezier_energy(cont.problem));
  const SignChoice f = choose_signs(flipped(p, 0b1011001), PoseSignRule::least_energy, bezier_energy);
  for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(f.problem.poses[k].pose, c.problem.poses[k].pose);
}

TEST(SignRule, PatternsWhoseConstructionFailsAreSkipped) {
  const MotionProblem p = test::random_motion_problem(11);
  ASSERT_GE(p.poses.size(), 3u);
  const SignChoice cont = choose_signs(p, PoseSignRule::continuous, {});
  // Only the continuous pattern "builds": every other pattern throws or is not finite.
  const auto only_continuous = [&](const MotionProblem& q) {
    for (std::size_t k = 0; k < q.poses.size(); ++k)
      if (!(q.poses[k].pose == cont.problem.poses[k].pose))
        throw std::domain_error("no motion");
    return 1.0;
  };
  const SignChoice c = choose_signs(p, PoseSignRule::least_energy, only_continuous);
  for (std::size_t k = 0; k < p.poses.size(); ++k) EXPECT_EQ(c.problem.poses[k].pose, cont.problem.poses[k].pose);
  const SignChoice none = choose_signs(p, PoseSignRule::least_energy,
                                       [](const MotionProblem&) { return std::nan(""); });
  for (std::size_t k = 0; k < p.poses.size(); ++k) EXPECT_EQ(none.problem.poses[k].pose, cont.problem.poses[k].pose);
}

}  // namespace
}  // namespace g4motion::fitting
