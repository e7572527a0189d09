// PiecewiseMotion (piecewise.hpp): which segment evaluates a parameter (a breakpoint belongs to
// the segment on its right, t1 to the last, parameters outside the domain to the end segments),
// that every member forwards to that segment, the constructor's checks, and the split of one
// control polygon into segments sharing their end poses. The Motion contract itself (derivatives
// against differences, frame changes, ...) is checked by motion_contract_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/invariance.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/piecewise.hpp"
#include "g4motion/motion/slerp.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using P = Pose<double>;
using test::max_abs_diff;

SlerpMotion<double> make_slerp(std::vector<P> q, double a, double b) {
  return SlerpMotion<double>(std::move(q), a, b);
}

/// Three cubic slerp segments on [0, 0.5], [0.5, 1.75], [1.75, 2] (10 control poses).
PiecewiseMotion<SlerpMotion<double>> three_segments(std::uint64_t seed) {
  test::Rng rng(seed);
  return piecewise_from_control_poses(test::random_poses(rng, 10, true),
                                      std::vector<double>{0.0, 0.5, 1.75, 2.0}, make_slerp);
}

TEST(PiecewiseMotion, BreakpointsBelongToTheSegmentOnTheirRightAndT1ToTheLast) {
  const auto m = three_segments(1);
  ASSERT_EQ(m.segment_count(), 3u);
  EXPECT_EQ(m.t0(), 0.0);
  EXPECT_EQ(m.t1(), 2.0);
  EXPECT_EQ(m.breakpoints(), (std::vector<double>{0.0, 0.5, 1.75, 2.0}));
  const std::vector<std::pair<double, std::size_t>> cases{
      {-0.3, 0}, {0.0, 0}, {0.25, 0}, {std::nextafter(0.5, 0.0), 0}, {0.5, 1}, {1.0, 1},
      {std::nextafter(1.75, 0.0), 1}, {1.75, 2}, {1.9, 2}, {2.0, 2}, {2.4, 2}};
  for (const auto& [t, k] : cases) {
    EXPECT_EQ(m.segment_index(t), k) << t;
    const SlerpMotion<double>& s = m.segment(k);
    EXPECT_EQ(m.evaluate(t), s.evaluate(t)) << t;
    EXPECT_EQ(m(t), s.evaluate(t)) << t;
    for (int order = 0; order <= 3; ++order)
      EXPECT_EQ(m.derivative(t, order), s.derivative(t, order)) << t;
    const PoseDerivatives<double> d = m.evaluate_with_derivatives(t),
                                  e = s.evaluate_with_derivatives(t);
    EXPECT_EQ(d.pose, e.pose);
    EXPECT_EQ(d.first, e.first);
    EXPECT_EQ(d.second, e.second);
  }
  // The segments really differ (the test above could not pass with any one of them).
  EXPECT_GT(max_abs_diff(m.segment(0).evaluate(1.0), m.segment(1).evaluate(1.0)), 1e-3);
  EXPECT_THROW(m.derivative(1.0, -1), std::invalid_argument);
  EXPECT_THROW(m.derivative(1.0, 4), std::invalid_argument);
}

TEST(PiecewiseMotion, SharedEndPosesMakeItContinuousAndBatchedEvaluationAgrees) {
  const auto m = three_segments(2);
  // Segment k's last control pose is segment k + 1's first: S is continuous at the breakpoints.
  for (std::size_t k = 0; k + 1 < m.segment_count(); ++k) {
    const double b = m.breakpoints()[k + 1];
    EXPECT_EQ(m.segment(k).control_poses().back(), m.segment(k + 1).control_poses().front());
    EXPECT_LT(max_abs_diff(m.segment(k).evaluate(b), m.evaluate(b)), 1e-14);
  }
  const std::vector<P> all = m.control_poses();
  ASSERT_EQ(all.size(), 12u);  // 3 segments of 4 (the shared ones twice)
  EXPECT_EQ(all.front(), m.segment(0).control_poses().front());
  EXPECT_EQ(all.back(), m.segment(2).control_poses().back());
  const std::vector<double> ts{0.1, 0.5, 1.2, 2.0};
  std::vector<P> out(ts.size());
  m.evaluate(std::span<const double>(ts), std::span<P>(out));
  for (std::size_t i = 0; i < ts.size(); ++i) EXPECT_EQ(out[i], m.evaluate(ts[i]));
  std::vector<P> wrong(2);
  EXPECT_THROW(m.evaluate(std::span<const double>(ts), std::span<P>(wrong)), std::invalid_argument);
  EXPECT_EQ(m.reference_norm(), 1.0);
}

TEST(PiecewiseMotion, ReferenceNormIsTheLargestOfTheSegments) {
  test::Rng rng(3);
  std::vector<P> a = test::random_poses(rng, 3), b = test::random_poses(rng, 3);
  for (auto& p : a) p = p * 2.0;   // S̄S = 4
  for (auto& p : b) p = p * 3.0;   // S̄S = 9
  const PiecewiseMotion<BezierMotion<double>> m(
      {BezierMotion<double>(a, 0.0, 1.0), BezierMotion<double>(b, 1.0, 2.0)});
  EXPECT_NEAR(m.reference_norm(), 9.0, 1e-12);
}

TEST(PiecewiseMotion, MapControlPosesMapsEverySegmentOnTheSameBreakpoints) {
  const auto m = three_segments(4);
  test::Rng rng(40);
  const P g = test::random_pose(rng, 5.0);
  const auto w = change_frame(m, g, Frame::kWorld);
  ASSERT_EQ(w.breakpoints(), m.breakpoints());
  for (std::size_t k = 0; k < m.segment_count(); ++k)
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_EQ(w.segment(k).control_poses()[i], m.segment(k).control_poses()[i] * g);
  EXPECT_LT(invariance_defect(m, g, Frame::kWorld), 1e-12);
  EXPECT_LT(invariance_defect(m, g, Frame::kBody), 1e-12);
}

TEST(PiecewiseMotion, ConstructionChecksTheSegmentsAndThePolygonSplit) {
  test::Rng rng(5);
  const std::vector<P> q = test::random_poses(rng, 4);
  using PS = PiecewiseMotion<SlerpMotion<double>>;
  EXPECT_THROW(PS(std::vector<SlerpMotion<double>>{}), std::invalid_argument);
  // A gap and an overlap between consecutive domains.
  EXPECT_THROW(PS({make_slerp(q, 0, 1), make_slerp(q, 1.5, 2)}), std::invalid_argument);
  EXPECT_THROW(PS({make_slerp(q, 0, 1), make_slerp(q, 0.5, 2)}), std::invalid_argument);
  EXPECT_NO_THROW(PS({make_slerp(q, 0, 1), make_slerp(q, 1, 2)}));
  const std::vector<P> seven = test::random_poses(rng, 7);
  // 7 = 2·3 + 1 = 3·2 + 1 = 6·1 + 1 poses; not 4·d + 1.
  EXPECT_EQ(piecewise_from_control_poses(seven, std::vector<double>{0, 1, 2}, make_slerp)
                .segment(0)
                .degree(),
            3);
  EXPECT_EQ(piecewise_from_control_poses(seven, std::vector<double>{0, 1, 2, 3}, make_slerp)
                .segment(2)
                .degree(),
            2);
  EXPECT_THROW(piecewise_from_control_poses(seven, std::vector<double>{0, 1, 2, 3, 4}, make_slerp),
               std::invalid_argument);
  EXPECT_THROW(piecewise_from_control_poses(seven, std::vector<double>{0}, make_slerp),
               std::invalid_argument);
  // A breakpoint list that is not increasing is refused by the segments themselves.
  EXPECT_THROW(piecewise_from_control_poses(seven, std::vector<double>{0, 2, 1}, make_slerp),
               std::invalid_argument);
}

TEST(PiecewiseMotion, KinematicsAtABreakpointAreThoseOfTheRightSegment) {
  const auto m = three_segments(6);
  const Vector3<double> r(0.2, -0.1, 0.4);
  const Kinematics<double> k = kinematics(m, 0.5, r);
  const Kinematics<double> right = kinematics(m.segment(1), 0.5, r);
  EXPECT_EQ(k.velocity, right.velocity);
  EXPECT_EQ(k.angular_velocity_world, right.angular_velocity_world);
  const Kinematics<double> left = kinematics(m.segment(0), 0.5, r);
  EXPECT_GT((k.velocity - left.velocity).norm(), 1e-3);  // random segments are not C¹
}

}  // namespace
}  // namespace g4motion
