// AnyMotion (any_motion.hpp), the one type-erased motion: it gives exactly what the held motion
// gives (values, derivatives, batches, breakpoints), is a copyable value, hands the held motion
// back by type, and measures frame defects only where the held motion maps its control poses.
#include "g4motion/motion/any_motion.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/bspline.hpp"
#include "g4motion/motion/piecewise.hpp"
#include "g4motion/motion/slerp.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using P = Pose<double>;

// A Motion without map_control_poses: a Bézier motion seen only through the concept.
struct Opaque {
  using Scalar = double;
  static constexpr int kMaxDerivativeOrder = kAnyDerivativeOrder;
  BezierMotion<double> b;
  double t0() const { return b.t0(); }
  double t1() const { return b.t1(); }
  P evaluate(const double& t) const { return b.evaluate(t); }
  P derivative(const double& t, int k) const { return b.derivative(t, k); }
  PoseDerivatives<double> evaluate_with_derivatives(const double& t) const {
    return b.evaluate_with_derivatives(t);
  }
  double reference_norm() const { return b.reference_norm(); }
};
static_assert(Motion<Opaque> && !ControlPoseMotion<Opaque>);

template <class M>
void expect_same(const AnyMotion& a, const M& m) {
  EXPECT_EQ(a.t0(), m.t0());
  EXPECT_EQ(a.t1(), m.t1());
  EXPECT_EQ(a.reference_norm(), m.reference_norm());
  std::vector<double> ts;
  for (int i = 0; i <= 16; ++i) ts.push_back(m.t0() + (m.t1() - m.t0()) * i / 16.0);
  std::vector<P> batch(ts.size());
  a.evaluate(ts, batch);
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const double t = ts[i];
    EXPECT_EQ(a.evaluate(t), m.evaluate(t));
    EXPECT_EQ(a(t), m.evaluate(t));
    EXPECT_EQ(batch[i], m.evaluate(t));
    for (int k = 0; k <= 2; ++k) EXPECT_EQ(a.derivative(t, k), m.derivative(t, k));
    const PoseDerivatives<double> d = a.evaluate_with_derivatives(t),
                                  e = m.evaluate_with_derivatives(t);
    EXPECT_EQ(d.pose, e.pose);
    EXPECT_EQ(d.first, e.first);
    EXPECT_EQ(d.second, e.second);
  }
  EXPECT_THROW(a.derivative(ts[1], 3), std::invalid_argument);
  EXPECT_THROW(a.derivative(ts[1], -1), std::invalid_argument);
  ASSERT_NE(a.template target<M>(), nullptr);
  EXPECT_EQ(a.template target<M>()->evaluate(ts[3]), m.evaluate(ts[3]));
}

TEST(AnyMotion, GivesWhatTheHeldMotionGives) {
  test::Rng rng(7);
  const std::vector<P> poses = test::random_poses(rng, 5, true);
  const BezierMotion<double> bez(poses, -0.5, 2.0);
  const BSplineMotion<double> bsp = BSplineMotion<double>::clamped_uniform(poses, 3, 0.0, 2.0);
  const SlerpMotion<double> slerp(poses, 0.0, 1.0);
  expect_same(AnyMotion(bez), bez);
  expect_same(AnyMotion(bsp), bsp);
  expect_same(AnyMotion(slerp), slerp);
  // A value: a copy gives the same; the wrong type is not handed back.
  const AnyMotion a = bez;
  const AnyMotion copy = a;
  EXPECT_EQ(copy.evaluate(0.3), bez.evaluate(0.3));
  EXPECT_EQ(a.target<BSplineMotion<double>>(), nullptr);
}

TEST(AnyMotion, BreakpointsAreTheHeldMotionsPieces) {
  test::Rng rng(8);
  const std::vector<P> poses = test::random_poses(rng, 7, true);
  const auto pw = piecewise_from_control_poses(
      poses, std::vector<double>{0.0, 0.75, 1.5},
      [](std::vector<P> q, double a, double b) { return SlerpMotion<double>(std::move(q), a, b); });
  EXPECT_EQ(AnyMotion(pw).breakpoints(), (std::vector<double>{0.0, 0.75, 1.5}));
  const BSplineMotion<double> bsp = BSplineMotion<double>::clamped_uniform(poses, 3, 0.0, 2.0);
  EXPECT_EQ(AnyMotion(bsp).breakpoints(), (std::vector<double>{0.0, 0.5, 1.0, 1.5, 2.0}));
  expect_same(AnyMotion(pw), pw);
}

TEST(AnyMotion, FrameDefectsOnlyWhereControlPosesMap) {
  test::Rng rng(9);
  const BezierMotion<double> bez(test::random_poses(rng, 4, false), 0.0, 1.0);
  const P g = test::random_pose(rng, 2.0);
  const auto d = AnyMotion(bez).control_pose_frame_defects(g, g, 16);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->world, invariance_defect(bez, g, Frame::kWorld, 16));
  EXPECT_EQ(d->body, invariance_defect(bez, g, Frame::kBody, 16));
  EXPECT_FALSE(AnyMotion(Opaque{bez}).control_pose_frame_defects(g, g).has_value());
}

}  // namespace
}  // namespace g4motion
