// Frame changes of a comparison problem (compare_problem.hpp).
#include "g4motion/fitting/compare_problem.hpp"

namespace g4motion::fitting {

CompareProblem changed_problem(const CompareProblem& p, const Pose<double>& g, Frame frame) {
  CompareProblem q = p;
  const Matrix3<double> r = g.rotation_matrix();
  for (PoseConstraint& c : q.problem.poses) {
    if (frame == Frame::kWorld) {
      c.pose = c.pose * g;
      if (c.twist) {
        c.twist->velocity = r * c.twist->velocity;
        c.twist->angular_velocity = r * c.twist->angular_velocity;
      }
    } else {
      c.pose = g * c.pose;
    }
  }
  if (frame == Frame::kBody) {
    const Pose<double> inverse = g.reverse();
    q.problem.reference_point = inverse.transform_point(p.problem.reference_point);
    q.body.centre = inverse.transform_point(p.body.centre);
    q.body.inertia = r.transpose() * p.body.inertia * r;
  }
  return q;
}

}  // namespace g4motion::fitting
