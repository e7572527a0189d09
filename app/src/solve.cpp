#include "g4motion/app/solve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "g4motion/app/spec_errors.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/samples.hpp"
#include "g4motion/motion/kinematics.hpp"

namespace g4motion::app {

using io::make_motion;
using io::make_motion_file;
using io::MotionFile;
using io::reference_norm;
using io::SolveSpec;
using io::UnmetConstraintError;

namespace {

bool all_finite(const MotionFile& m) {
  for (const auto& p : m.control_poses)
    if (!p.is_finite()) return false;
  for (double k : m.knots)
    if (!std::isfinite(k)) return false;
  return std::isfinite(m.t0) && std::isfinite(m.t1);
}

// The solve's promise, checked on the solved motion with its exact kinematics: at every constraint
// the pose (rotation up to sign, position of the reference point) and, where given, the velocity,
// angular velocity, acceleration and angular acceleration, each within kSolutionTolerance of the
// problem's own scale — lengths L = 1 + |reference point| + the largest constrained position;
// rates W = 1 + the largest |Ω| + 1/h (h the shortest parameter step); speeds V = 1 + the largest
// |v| + L·W; angular accelerations R = 1 + the largest |dΩ/dt| + W²; accelerations A = 1 + the
// largest |a| + V·W (each derivative one more factor W: a motion over a step h turns at rates
// ~1/h and moves at ~L/h). Finite control poses can still overflow where the motion is
// evaluated (positions near 1e308 over a short domain), and badly scaled inputs (a velocity of
// 1e21 against positions of 1) lose the constraints to rounding; both are UnmetConstraintError at
// the constraint concerned.
constexpr double kSolutionTolerance = 1e-6;

void check_solution(const SolveSpec& spec, const AnyMotion& motion) {
  const Vector3<double>& ref = spec.reference_point;
  double length = 1.0 + ref.norm(), rate = 1.0, speed = 1.0, h = INFINITY;
  double angular_rate = 1.0, acceleration = 1.0;
  for (std::size_t i = 0; i < spec.poses.size(); ++i) {
    const auto& c = spec.poses[i];
    length = std::max(length, 1.0 + ref.norm() + c.pose.transform_point(ref).norm());
    if (c.twist) {
      rate = std::max(rate, 1.0 + c.twist->angular_velocity.norm());
      speed = std::max(speed, 1.0 + c.twist->velocity.norm());
    }
    if (c.rate) {
      angular_rate = std::max(angular_rate, 1.0 + c.rate->angular_acceleration.norm());
      acceleration = std::max(acceleration, 1.0 + c.rate->acceleration.norm());
    }
    if (i > 0) h = std::min(h, c.t - spec.poses[i - 1].t);
  }
  rate += 1.0 / h;
  speed += length * rate;
  angular_rate += rate * rate;
  acceleration += speed * rate;
  const auto number = [](double x) { return fmt::format("{:.3g}", x); };
  const double norm_scale = reference_norm(motion);  // O(control poses): once
  for (std::size_t i = 0; i < spec.poses.size(); ++i) {
    const auto& c = spec.poses[i];
    const std::string at = "/poses/" + std::to_string(i);
    const Kinematics<double> k =
        kinematics_from_derivatives(c.t, motion.evaluate_with_derivatives(c.t), ref, norm_scale);
    if (!k.pose.is_finite() || !k.position.allFinite() || !k.velocity.allFinite() ||
        !k.angular_velocity_world.allFinite() || !std::isfinite(k.relative_norm))
      throw UnmetConstraintError(
          at, "the solved motion overflows double precision at t = " + number(c.t) +
                  " (its position, velocity or angular velocity there is beyond "
                  "double); scale the inputs");
    if (c.rate && (!k.acceleration.allFinite() || !k.angular_acceleration_world.allFinite()))
      throw UnmetConstraintError(
          at, "the solved motion overflows double precision at t = " + number(c.t) +
                  " (its acceleration or angular acceleration there is beyond "
                  "double); scale the inputs");
    const Quaternion<double> q = k.pose.real_quat(), qc = c.pose.real_quat();
    const double qn = std::sqrt(dot(q, q)), qcn = std::sqrt(dot(qc, qc));
    const Eigen::Vector4d a(q.w / qn, q.x / qn, q.y / qn, q.z / qn),
        b(qc.w / qcn, qc.x / qcn, qc.y / qcn, qc.z / qcn);
    const double rotation = std::min((a - b).norm(), (a + b).norm());
    const double position = (k.position - c.pose.transform_point(ref)).norm() / length;
    double velocity = 0, angular = 0, linear_rate = 0, angular_rate_error = 0;
    if (c.twist) {
      velocity = (k.velocity - c.twist->velocity).norm() / speed;
      angular = (k.angular_velocity_world - c.twist->angular_velocity).norm() / rate;
    }
    if (c.rate) {
      linear_rate = (k.acceleration - c.rate->acceleration).norm() / acceleration;
      angular_rate_error =
          (k.angular_acceleration_world - c.rate->angular_acceleration).norm() / angular_rate;
    }
    const double worst =
        std::max({rotation, position, velocity, angular, linear_rate, angular_rate_error});
    if (!(worst <= kSolutionTolerance))
      throw UnmetConstraintError(
          at,
          "the constraints are too badly scaled for double precision: the solved motion misses "
          "this "
          "constraint by " +
              number(worst) + " of its scale (rotation " + number(rotation) + ", position " +
              number(position) + ", velocity " + number(velocity) + ", angular velocity " +
              number(angular) +
              (c.rate ? ", acceleration " + number(linear_rate) + ", angular acceleration " +
                            number(angular_rate_error)
                      : std::string()) +
              "); scale the velocities, the positions or the parameters closer to each other");
  }
}

}  // namespace

MotionFile solve(const SolveSpec& spec) {
  MotionFile file = with_spec_errors([&] {
    if (spec.motion == "bezier") {
      fitting::BezierOptions opt;
      opt.degree = spec.degree;
      opt.reference_point = spec.reference_point;
      const int need = spec.degree ? 0 : fitting::minimal_bezier_degree(spec.poses, opt);
      if (need > kMaxDegree) {
        // The degree counts the constraints and, with an end angular velocity, |Ω|(t1 − t0)/2
        // (Theorem 5.1 needs |Ω| < 2n/(t1 − t0)).
        const std::string degree =
            need == std::numeric_limits<int>::max() ? "beyond 2147483646" : std::to_string(need);
        throw UnmetConstraintError(
            "/poses",
            "the constraints need a Bezier motion of degree " + degree + ", above the maximum " +
                std::to_string(kMaxDegree) +
                "; use \"motion\": \"bspline\", fewer constraints, or (for an end angular "
                "velocity) a parameter domain over which |Omega| (t1 - t0) / 2 is smaller");
      }
      return make_motion_file(fitting::interpolate_bezier(spec.poses, opt), spec.reference_point);
    }
    fitting::BSplineOptions opt;
    opt.degree = spec.degree;
    opt.reference_point = spec.reference_point;
    return make_motion_file(fitting::interpolate_bspline(spec.poses, opt), spec.reference_point);
  });
  if (!all_finite(file)) {
    throw UnmetConstraintError(
        "/poses",
        "the solution overflows double precision (inputs too large, or |Omega| too close "
        "to 2n/(t1 - t0)); scale the inputs or raise the degree");
  }
  check_solution(spec, make_motion(file));
  for (auto& pose : file.control_poses)
    for (auto& x : pose.coefficients()) x += 0.0;  // write -0 as 0
  return file;
}

}  // namespace g4motion::app
