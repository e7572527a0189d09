#include "g4motion/io/spec.hpp"

#include "g4motion/io/limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "g4motion/io/samples.hpp"
#include "g4motion/motion/kinematics.hpp"

namespace g4motion::io {

Json parse_spec_text(const std::string& text) { return parse_json(text); }

namespace {

bool all_finite(const MotionFile& m) {
  for (const auto& p : m.control_poses)
    if (!p.is_finite()) return false;
  for (double k : m.knots)
    if (!std::isfinite(k)) return false;
  return std::isfinite(m.t0) && std::isfinite(m.t1);
}

// The JSON pointer of a constraint's field for an error from the fitting layer.
std::string pointer_of(const fitting::ConstraintError& e, const char* field) {
  if (!e.index()) return "/poses";
  return "/poses/" + std::to_string(*e.index()) + (field[0] ? std::string("/") + field : "");
}

bool has_rates(const SolveSpec& spec) {
  return std::any_of(spec.poses.begin(), spec.poses.end(), [](const auto& c) { return c.rate.has_value(); });
}

// The spec's "body" (spec.hpp): a box or a mass with an inertia, validated by Body::validate, whose
// message becomes an InputError at the field it is about.
Body parse_body(const Json& b, const Vector3<double>& reference_point) {
  if (!b.is_object()) throw InputError("/body", "expected an object");
  reject_unknown_fields(b, "/body", {"box", "mass", "inertia", "centre"},
                        " (expected box, mass, inertia, centre)");
  if (b.contains("box") && b.contains("inertia"))
    throw InputError("/body/inertia", "a body has a box or an inertia, not both");
  const double mass = b.contains("mass") ? read_number(b["mass"], "/body/mass") : 1.0;
  const Vector3<double> centre =
      b.contains("centre") ? read_vector3(b["centre"], "/body/centre") : reference_point;
  Vector3<double> size = Vector3<double>::Ones();
  Matrix3<double> inertia;
  if (b.contains("box")) size = read_vector3(b["box"], "/body/box");
  if (b.contains("inertia")) {
    const Json& rows = b["inertia"];
    if (!rows.is_array() || rows.size() != 3)
      throw InputError("/body/inertia", "expected an array of 3 rows of 3 numbers");
    for (std::size_t i = 0; i < 3; ++i)
      inertia.row(static_cast<Eigen::Index>(i)) =
          read_vector3(rows[i], "/body/inertia/" + std::to_string(i)).transpose();
  }
  try {
    return b.contains("inertia") ? Body::from_inertia(mass, inertia, centre)
                                 : Body::box(size, mass, centre);
  } catch (const std::invalid_argument& e) {
    // The field at fault: the mass, a side of the box, else the inertia (the box's, if it came
    // from one). The centre is finite: read_vector3 refuses anything else.
    std::string where = b.contains("inertia") ? "/body/inertia" : "/body/box";
    if (!(mass > 0.0)) {
      where = "/body/mass";
    } else if (!b.contains("inertia")) {
      for (int k = 0; k < 3; ++k)
        if (!(size[k] > 0.0)) {
          where = "/body/box/" + std::to_string(k);
          break;
        }
    }
    throw InputError(where, e.what());
  }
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
      throw UnmetConstraintError(at, "the solved motion overflows double precision at t = " + number(c.t) +
                                         " (its position, velocity or angular velocity there is beyond "
                                         "double); scale the inputs");
    if (c.rate && (!k.acceleration.allFinite() || !k.angular_acceleration_world.allFinite()))
      throw UnmetConstraintError(at, "the solved motion overflows double precision at t = " + number(c.t) +
                                         " (its acceleration or angular acceleration there is beyond "
                                         "double); scale the inputs");
    const Quaternion<double> q = k.pose.real_quat(), qc = c.pose.real_quat();
    const double qn = std::sqrt(dot(q, q)), qcn = std::sqrt(dot(qc, qc));
    const Eigen::Vector4d a(q.w / qn, q.x / qn, q.y / qn, q.z / qn), b(qc.w / qcn, qc.x / qcn, qc.y / qcn, qc.z / qcn);
    const double rotation = std::min((a - b).norm(), (a + b).norm());
    const double position = (k.position - c.pose.transform_point(ref)).norm() / length;
    double velocity = 0, angular = 0, linear_rate = 0, angular_rate_error = 0;
    if (c.twist) {
      velocity = (k.velocity - c.twist->velocity).norm() / speed;
      angular = (k.angular_velocity_world - c.twist->angular_velocity).norm() / rate;
    }
    if (c.rate) {
      linear_rate = (k.acceleration - c.rate->acceleration).norm() / acceleration;
      angular_rate_error = (k.angular_acceleration_world - c.rate->angular_acceleration).norm() / angular_rate;
    }
    const double worst = std::max({rotation, position, velocity, angular, linear_rate, angular_rate_error});
    if (!(worst <= kSolutionTolerance))
      throw UnmetConstraintError(
          at, "the constraints are too badly scaled for double precision: the solved motion misses this "
              "constraint by " + number(worst) + " of its scale (rotation " + number(rotation) + ", position " +
              number(position) + ", velocity " + number(velocity) + ", angular velocity " + number(angular) +
              (c.rate ? ", acceleration " + number(linear_rate) + ", angular acceleration " +
                            number(angular_rate_error)
                      : std::string()) +
              "); scale the velocities, the positions or the parameters closer to each other");
  }
}

}  // namespace

SolveSpec parse_spec(const Json& j) {
  if (!j.is_object()) throw InputError("", "a spec must be a JSON object");
  reject_unknown_fields(j, "",
                        {"motion", "degree", "reference_point", "angle_unit", "sign_rule", "poses", "body"},
                        " (expected motion, degree, reference_point, angle_unit, sign_rule, poses, body)");
  SolveSpec s;
  if (j.contains("motion")) {
    const Json& m = j["motion"];
    if (!m.is_string() || (m != "bezier" && m != "bspline"))
      throw InputError("/motion", "must be \"bezier\" or \"bspline\"");
    s.motion = m.get<std::string>();
  }
  if (j.contains("degree")) {
    const Json& d = j["degree"];
    if (!d.is_number_integer()) throw InputError("/degree", "expected an integer");
    const long long n = d.is_number_unsigned() ? static_cast<long long>(std::min<std::uint64_t>(
                                                     d.get<std::uint64_t>(), 1u << 30))
                                               : d.get<long long>();
    const int lo = s.motion == "bspline" ? 3 : 1;
    if (n < lo || n > kMaxDegree)
      throw InputError("/degree", "must be between " + std::to_string(lo) + " and " +
                                     std::to_string(kMaxDegree) + " for a " + s.motion + " motion");
    s.degree = static_cast<int>(n);
  }
  if (j.contains("reference_point")) s.reference_point = read_vector3(j["reference_point"], "/reference_point");
  double unit = 1.0;
  if (j.contains("angle_unit")) {
    const Json& u = j["angle_unit"];
    if (!u.is_string() || (u != "rad" && u != "deg"))
      throw InputError("/angle_unit", "must be \"rad\" or \"deg\"");
    if (u == "deg") unit = std::numbers::pi / 180.0;
  }
  if (j.contains("sign_rule")) {
    const Json& r = j["sign_rule"];
    const std::optional<fitting::PoseSignRule> rule =
        r.is_string() ? fitting::sign_rule_of_name(r.get<std::string>()) : std::nullopt;
    if (!rule) throw InputError("/sign_rule", "must be \"given\", \"least_energy\" or \"continuous\"");
    s.sign_rule = *rule;
  }
  const Json& poses = require_field(j, "poses", "");
  if (!poses.is_array()) throw InputError("/poses", "expected an array of poses");
  if (poses.size() < 2) throw InputError("/poses", "at least two poses are required, got " + std::to_string(poses.size()));
  if (poses.size() > limits::kMaxPoses)
    throw InputError("/poses", std::to_string(poses.size()) + " poses, more than the limit of " +
                                   std::to_string(limits::kMaxPoses));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::string ptr = "/poses/" + std::to_string(i);
    const Json& p = poses[i];
    if (!p.is_object()) throw InputError(ptr, "expected an object");
    reject_unknown_fields(p, ptr,
                          {"t", "position", "axis", "angle", "velocity", "angular_velocity", "acceleration",
                           "angular_acceleration"},
                          " (expected t, position, axis, angle, velocity, angular_velocity, acceleration, "
                          "angular_acceleration)");
    fitting::PoseConstraint c;
    c.t = read_number(require_field(p, "t", ptr), ptr + "/t");
    if (i > 0 && !(c.t > s.poses.back().t))
      throw InputError(ptr + "/t", "t must be strictly increasing (previous t = " +
                                      std::to_string(s.poses.back().t) + ")");
    const Vector3<double> r = read_vector3(require_field(p, "position", ptr), ptr + "/position");
    Vector3<double> a = read_vector3(require_field(p, "axis", ptr), ptr + "/axis");
    const double angle = read_number(require_field(p, "angle", ptr), ptr + "/angle") * unit;
    if (!std::isfinite(angle))
      throw InputError(ptr + "/angle", "the angle is not finite in radians");
    // Scaled by its largest component first, so that axes of any finite size normalize (the
    // squares of 1e300 or 1e-300 would overflow or vanish).
    const double largest = a.cwiseAbs().maxCoeff();
    if (largest == 0.0) {
      if (angle != 0.0) throw InputError(ptr + "/axis", "a zero axis needs a zero angle");
      a = Vector3<double>(0, 0, 1);
    } else {
      a /= largest;
      a.normalize();
    }
    // "position" is where the reference point is (spec.hpp): the body origin goes to
    // position − R·reference_point, R the rotation through the angle about the axis.
    const Pose<double> rotation = Pose<double>::rotation(a, angle);
    c.pose = rotation * Pose<double>::translation(r - rotation.transform_point(s.reference_point));
    if (!c.pose.is_finite()) throw InputError(ptr, "the pose is not finite in double precision");
    const bool hv = p.contains("velocity"), hw = p.contains("angular_velocity");
    if (hv != hw)
      throw InputError(ptr + (hv ? "/angular_velocity" : "/velocity"),
                      "missing: velocity and angular_velocity come together");
    // Angular rates in the spec's angle unit per unit t (per unit t² for the acceleration).
    const auto angular = [&](const char* field) {
      const Vector3<double> w = read_vector3(p[field], ptr + "/" + field) * unit;
      if (!w.allFinite()) throw InputError(ptr + "/" + field, "not finite in radians");
      return w;
    };
    if (hv) c.twist = fitting::Twist{read_vector3(p["velocity"], ptr + "/velocity"), angular("angular_velocity")};
    // The accelerations (fitting::TwistRate): together, and only where the velocities are given
    // (the end construction builds the second control pose from the first).
    const bool ha = p.contains("acceleration"), hb = p.contains("angular_acceleration");
    if (ha != hb)
      throw InputError(ptr + (ha ? "/angular_acceleration" : "/acceleration"),
                      "missing: acceleration and angular_acceleration come together");
    if (ha) {
      if (!hv)
        throw InputError(ptr + "/acceleration",
                        "acceleration and angular_acceleration need velocity and angular_velocity on the "
                        "same pose");
      c.rate = fitting::TwistRate{read_vector3(p["acceleration"], ptr + "/acceleration"),
                                  angular("angular_acceleration")};
    }
    s.poses.push_back(c);
  }
  if (j.contains("body")) s.body = parse_body(j["body"], s.reference_point);
  return s;
}

Body body_or_default(const SolveSpec& spec) {
  return spec.body ? *spec.body : Body::unit_cube_at(spec.reference_point);
}



MotionFile solve(const SolveSpec& spec) {
  MotionFile file;
  try {
    if (spec.motion == "bezier") {
      fitting::BezierOptions opt;
      opt.degree = spec.degree;
      opt.reference_point = spec.reference_point;
      const int need = spec.degree ? 0 : fitting::minimal_bezier_degree(spec.poses, opt);
      if (need > kMaxDegree) {
        // The degree counts the constraints and, with an end angular velocity, |Ω|(t1 − t0)/2
        // (Theorem 5.1 needs |Ω| < 2n/(t1 − t0)).
        const std::string degree = need == std::numeric_limits<int>::max() ? "beyond 2147483646"
                                                                           : std::to_string(need);
        throw UnmetConstraintError("/poses",
                         "the constraints need a Bezier motion of degree " + degree + ", above the maximum " +
                             std::to_string(kMaxDegree) +
                             "; use \"motion\": \"bspline\", fewer constraints, or (for an end angular "
                             "velocity) a parameter domain over which |Omega| (t1 - t0) / 2 is smaller");
      }
      file = make_motion_file(fitting::interpolate_bezier(spec.poses, opt), spec.reference_point);
    } else {
      fitting::BSplineOptions opt;
      opt.degree = spec.degree;
      opt.reference_point = spec.reference_point;
      file = make_motion_file(fitting::interpolate_bspline(spec.poses, opt), spec.reference_point);
    }
  } catch (const fitting::ConstraintError& e) {
    using K = fitting::ConstraintError::Kind;
    switch (e.kind()) {
      case K::invalid:
        throw InputError(pointer_of(e, ""), e.what());
      case K::degree_too_small: {
        // The fitting layer's message names the degree the constraints need; with accelerations
        // on a Bézier motion, say that they count (the B-spline's message counts them itself).
        std::string what = e.what();
        if (spec.motion == "bezier" && has_rates(spec))
          what += " (each pose counts one control pose, its velocities one more and its accelerations one more)";
        throw InputError("/degree", what);
      }
      case K::infeasible:
        // |Ω| ≥ 2n/(t1 − t0) (Theorem 5.1), or end accelerations whose unit third control pose
        // does not exist at this degree (end_construction.hpp, second_end_control_pose).
        throw UnmetConstraintError(
            pointer_of(e, e.about_acceleration() ? "angular_acceleration" : "angular_velocity"), e.what());
      case K::unsupported:
      {
        // A B-spline end velocity is invalid input (the spline takes none there: exit 2); an
        // interior velocity or acceleration is a valid constraint this method cannot meet (exit 3).
        const bool rate = e.about_acceleration();
        const bool at_bspline_end = spec.motion == "bspline" && e.index() &&
                                    (*e.index() == 0 || *e.index() + 1 == spec.poses.size());
        if (at_bspline_end && !rate) throw InputError(pointer_of(e, "velocity"), e.what());
        throw UnmetConstraintError(pointer_of(e, rate ? "acceleration" : "velocity"), e.what());
      }
      case K::singular:
        throw UnmetConstraintError("/poses",
                         std::string(e.what()) + "; try another degree or move the interior parameters");
    }
    throw UnmetConstraintError("/poses", e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError("/poses", e.what());
  } catch (const std::domain_error& e) {
    throw UnmetConstraintError("/poses", e.what());
  }
  if (!all_finite(file)) {
    throw UnmetConstraintError("/poses",
                     "the solution overflows double precision (inputs too large, or |Omega| too close "
                     "to 2n/(t1 - t0)); scale the inputs or raise the degree");
  }
  check_solution(spec, make_motion(file));
  for (auto& pose : file.control_poses)
    for (auto& x : pose.coefficients()) x += 0.0;  // write -0 as 0
  return file;
}

}  // namespace g4motion::io
