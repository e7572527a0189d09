// The shared problem and the twist rule (see problem.hpp).
#include "g4motion/fitting/problem.hpp"

#include <cstddef>

#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/fitting/sign_rule.hpp"

namespace g4motion::fitting {

Pose<double> chord_twist(const PoseConstraint& a, const PoseConstraint& b) {
  // The relative pose with a rotor of non-negative scalar part: the principal logarithm.
  const Pose<double> relative = canonical_sign(a.pose.normalized().reverse() * b.pose.normalized());
  Pose<double> c = log(relative) / (b.t - a.t);
  // A unit relative pose has no scalar or εω part in its logarithm; drop their rounding.
  c[Pose<double>::kScalar] = 0;
  c[Pose<double>::kOmega] = 0;
  return c;
}

Pose<double> world_twist_of(const PoseConstraint& c, const Vector3<double>& reference_point) {
  return world_twist(c.pose.normalized(), reference_point, c.twist->velocity,
                     c.twist->angular_velocity);
}

Twist twist_of(const Pose<double>& pose, const Pose<double>& world_twist,
               const Vector3<double>& reference_point) {
  const Pose<double> s = pose.normalized();
  const Pose<double> ds = s * world_twist;
  return Twist{point_velocity(s, ds, reference_point), angular_velocity_world(s, ds)};
}

std::vector<PoseConstraint> with_twists(const MotionProblem& problem) {
  validate_constraints(problem.poses);
  std::vector<PoseConstraint> out = problem.poses;
  const std::size_t n = out.size() - 1;
  for (std::size_t k = 0; k <= n; ++k) {
    if (out[k].twist) continue;
    Pose<double> w;
    if (k == 0) {
      w = chord_twist(problem.poses[0], problem.poses[1]);
    } else if (k == n) {
      w = chord_twist(problem.poses[n - 1], problem.poses[n]);
    } else {
      const double left = problem.poses[k].t - problem.poses[k - 1].t;    // Δ_{k−1}
      const double right = problem.poses[k + 1].t - problem.poses[k].t;   // Δ_k
      const Pose<double> c_left = chord_twist(problem.poses[k - 1], problem.poses[k]);
      const Pose<double> c_right = chord_twist(problem.poses[k], problem.poses[k + 1]);
      w = (c_left * right + c_right * left) / (left + right);
    }
    out[k].twist = twist_of(out[k].pose, w, problem.reference_point);
  }
  return out;
}

}  // namespace g4motion::fitting
