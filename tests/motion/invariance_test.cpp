// Frame changes: S_i ↦ S_i G (world) and G S_i (body) transform the Bézier, B-spline and slerp
// motions exactly as the poses (invariance.hpp), on random poses; the defect is printed.
#include <gtest/gtest.h>

#include <random>

#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/bspline.hpp"
#include "g4motion/motion/invariance.hpp"
#include "g4motion/motion/slerp.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using P = Pose<double>;
using V = Vector3<double>;

template <class Motion>
void check(const Motion& m, test::Rng& rng, const char* name) {
  double worst_world = 0, worst_body = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const P g = test::random_pose(rng, 10.0, 0.0, 3.0);
    worst_world = std::max(worst_world, invariance_defect(m, g, Frame::kWorld));
    worst_body = std::max(worst_body, invariance_defect(m, g, Frame::kBody));
    // Geometrically: the world change moves every point by G after S, the body change before.
    const auto w = change_frame(m, g, Frame::kWorld);
    const auto b = change_frame(m, g, Frame::kBody);
    const V x(0.4, 1.0, -0.6);
    for (double u : {0.2, 0.7}) {
      const double t = m.t0() + u * (m.t1() - m.t0());
      EXPECT_LT(
          (w.evaluate(t).transform_point(x) - g.transform_point(m.evaluate(t).transform_point(x)))
              .norm(),
          1e-10);
      EXPECT_LT(
          (b.evaluate(t).transform_point(x) - m.evaluate(t).transform_point(g.transform_point(x)))
              .norm(),
          1e-10);
    }
  }
  EXPECT_LT(worst_world, 1e-11) << name;
  EXPECT_LT(worst_body, 1e-11) << name;
  std::cout << "[ invariance ] " << name << ": max coefficient defect world " << worst_world
            << ", body " << worst_body << "\n";
}

TEST(Invariance, BezierBSplineSlerp) {
  test::Rng rng(51);
  check(BezierMotion<double>(test::random_poses(rng, 5, true)), rng, "bezier n4");
  check(BSplineMotion<double>::clamped_uniform(test::random_poses(rng, 7, true), 3, 0.0, 2.0), rng,
        "bspline d3");
  check(BSplineMotion<double>(test::random_poses(rng, 5), {0, 1, 2, 3, 4, 5, 6, 7, 8}, 3), rng,
        "bspline d3 unclamped");
  check(SlerpMotion<double>(test::random_poses(rng, 5)), rng, "slerp n4");
}

TEST(Invariance, AdditiveMotionsAreInvariantEvenForNonUnitG) {
  test::Rng rng(52);
  const BezierMotion<double> m(test::random_poses(rng, 4, true));
  const P g = test::random_pose(rng, 3.0, 0.0, 2.5) * 2.5;
  EXPECT_LT(invariance_defect(m, g, Frame::kWorld), 1e-12);
  EXPECT_LT(invariance_defect(m, g, Frame::kBody), 1e-12);
}

}  // namespace
}  // namespace g4motion
