// belta_kumar under changes of frame, compared point by point (not coefficient by coefficient, so
// that the sign of S(t) does not matter): a world-frame change S_i ↦ S_i G moves every body point
// of the motion by G; a body-frame change S_i ↦ G S_i with the reference point, the body's centre
// and its inertia carried into the new body coordinates should describe the same physical motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "g4motion/fitting/matrix_methods.hpp"
#include "support/problems.hpp"
#include "support/random.hpp"

namespace g4motion::fitting {
namespace {

using V3 = Vector3<double>;

struct Defects {
  double world = 0, body = 0;
};

Defects frame_defects(const MotionProblem& p, const Body& body, const Pose<double>& g) {
  const auto m = belta_kumar(p, body);
  const Matrix3<double> r = g.rotation_matrix();
  MotionProblem pw = p, pb = p;
  for (auto& c : pw.poses) {
    c.pose = c.pose * g;
    if (c.twist) c.twist = Twist{r * c.twist->velocity, r * c.twist->angular_velocity};
  }
  for (auto& c : pb.poses) c.pose = g * c.pose;
  const Pose<double> gi = g.reverse();
  pb.reference_point = gi.transform_point(p.reference_point);
  Body bb = body;
  bb.centre = gi.transform_point(body.centre);
  bb.inertia = r.transpose() * body.inertia * r;
  const auto mw = belta_kumar(pw, body);
  const auto mb = belta_kumar(pb, bb);
  Defects d;
  for (int i = 0; i <= 40; ++i) {
    const double t = m.t0() + (m.t1() - m.t0()) * i / 40.0;
    for (const V3& x : {V3(0, 0, 0), V3(1, 0.5, -0.3), V3(-0.7, 1.2, 0.4)}) {
      const V3 y = m.evaluate(t).transform_point(x);
      d.world =
          std::max(d.world, (mw.evaluate(t).transform_point(x) - g.transform_point(y)).norm());
      d.body = std::max(d.body, (mb.evaluate(t).transform_point(gi.transform_point(x)) - y).norm());
    }
  }
  return d;
}

TEST(BeltaKumarFrames, WorldAndBodyFrameChanges) {
  test::Rng rng(3);
  Defects worst;
  for (const MotionProblem& p : test::paper_example_problems()) {
    for (int k = 0; k < 5; ++k) {
      const Pose<double> g = test::random_pose(rng, 1.0);
      const Defects unit = frame_defects(p, Body::unit_cube_at(p.reference_point), g);
      const Defects box =
          frame_defects(p, Body::box(V3(0.5, 1.5, 3.0), 2.0, V3(0.2, -0.3, 0.4)), g);
      worst.world = std::max({worst.world, unit.world, box.world});
      worst.body = std::max({worst.body, unit.body, box.body});
    }
  }
  std::cout << "[ belta_kumar frames ] worst world " << worst.world << ", body " << worst.body
            << '\n';
  EXPECT_LT(worst.world, 1e-9);
  EXPECT_LT(worst.body, 1e-9);
}

}  // namespace
}  // namespace g4motion::fitting
