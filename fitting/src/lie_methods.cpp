// screw_bezier and product_bezier (see lie_methods.hpp).
#include "g4motion/fitting/lie_methods.hpp"

#include <algorithm>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/fitting/sign_rule.hpp"

namespace g4motion::fitting {

namespace {

using K = ConstraintError::Kind;

/// The problem's poses normalized, each with a twist (problem.hpp's rule where none is given),
/// after checking |Ω| < 6π/h on both sides of every pose.
std::vector<PoseConstraint> prepared(const MotionProblem& problem) {
  std::vector<PoseConstraint> c = with_twists(problem);
  for (std::size_t k = 0; k < c.size(); ++k) {
    c[k].pose = c[k].pose.normalized();
    const double omega = c[k].twist->angular_velocity.norm();
    double h = 0;
    if (k > 0) h = c[k].t - c[k - 1].t;
    if (k + 1 < c.size()) h = std::max(h, c[k + 1].t - c[k].t);
    if (!(omega < lie_cubic_max_angular_speed(h)))
      throw ConstraintError(K::infeasible,
                            "constraint " + std::to_string(k) + ": |Omega| = " +
                                std::to_string(omega) + " >= 6 pi/h = " +
                                std::to_string(lie_cubic_max_angular_speed(h)) +
                                " (the end step of a cubic Lie-group segment would turn through "
                                "2 pi or more)",
                            k, ConstraintError::Field::angular_velocity);
  }
  return c;
}

/// Throws ConstraintError(singular) when the segment cannot be evaluated in its middle (a middle
/// leg through 2π: no unique screw).
template <class Segment>
Segment checked(Segment s, std::size_t k) {
  try {
    (void)s.evaluate(0.5 * (s.t0() + s.t1()));
  } catch (const std::domain_error& e) {
    throw ConstraintError(K::singular,
                          "segment " + std::to_string(k) + ": " + e.what(), k);
  }
  return s;
}

/// The rotational part (Ω/2)·b of a world twist with angular velocity Ω, times `scale`.
Pose<double> rotation_twist(const Vector3<double>& omega, double scale) {
  // x_element with v = 0, rate 1 and zero free parts is (Ω/2)·b (end_construction.hpp).
  return detail::x_element<double>(Vector3<double>::Zero(), omega, 1.0, 0.0, 0.0) * scale;
}

}  // namespace

double lie_cubic_max_angular_speed(double h) { return 6.0 * std::numbers::pi / h; }

PiecewiseMotion<SlerpMotion<double>> screw_bezier(const MotionProblem& problem) {
  std::vector<PoseConstraint> c = prepared(problem);
  const Vector3<double>& r = problem.reference_point;
  std::vector<SlerpMotion<double>> segments;
  segments.reserve(c.size() - 1);
  for (std::size_t k = 0; k + 1 < c.size(); ++k) {
    const double h = c[k + 1].t - c[k].t;
    const Pose<double> w0 = world_twist_of(c[k], r);
    const Pose<double> w1 = world_twist_of(c[k + 1], r);
    // P1 follows P0's sign and P3 P2's; P2's is P1's (the middle leg the short way), and the next
    // segment starts from this one's P3 (one continuous curve of rotors).
    const Pose<double> p1 = c[k].pose * exp(w0 * (h / 3));
    const double sigma = aligned_sign(p1, c[k + 1].pose * exp(w1 * (-h / 3)));
    c[k + 1].pose = c[k + 1].pose * sigma;
    std::vector<Pose<double>> p{c[k].pose, p1, c[k + 1].pose * exp(w1 * (-h / 3)), c[k + 1].pose};
    segments.push_back(checked(SlerpMotion<double>(std::move(p), c[k].t, c[k + 1].t), k));
  }
  return PiecewiseMotion<SlerpMotion<double>>(std::move(segments));
}

PiecewiseMotion<ProductBezierMotion<double>> product_bezier(const MotionProblem& problem) {
  using PB = ProductBezierMotion<double>;
  std::vector<PoseConstraint> c = prepared(problem);
  const Vector3<double>& r = problem.reference_point;
  std::vector<PB> segments;
  segments.reserve(c.size() - 1);
  for (std::size_t k = 0; k + 1 < c.size(); ++k) {
    const double h = c[k + 1].t - c[k].t;
    const Pose<double> r0 = PB::rotation_part(c[k].pose);
    const Pose<double> r1 = r0 * exp(rotation_twist(c[k].twist->angular_velocity, h / 3));
    const Pose<double> step = exp(rotation_twist(c[k + 1].twist->angular_velocity, -h / 3));
    // R2 takes R1's side (the middle leg the short way), S_{k+1} its sign, and the next segment
    // starts from this one's end.
    c[k + 1].pose = c[k + 1].pose * aligned_sign(r1, PB::rotation_part(c[k + 1].pose) * step);
    const Pose<double> r2 = PB::rotation_part(c[k + 1].pose) * step;
    const Vector3<double> p0 = c[k].pose.transform_point(r);
    const Vector3<double> p3 = c[k + 1].pose.transform_point(r);
    const Vector3<double> p1 = p0 + c[k].twist->velocity * (h / 3);
    const Vector3<double> p2 = p3 - c[k + 1].twist->velocity * (h / 3);
    std::vector<Pose<double>> s{c[k].pose, PB::pose_from(r1, p1, r), PB::pose_from(r2, p2, r),
                                c[k + 1].pose};
    segments.push_back(checked(PB(std::move(s), r, c[k].t, c[k + 1].t), k));
  }
  return PiecewiseMotion<PB>(std::move(segments));
}

}  // namespace g4motion::fitting
