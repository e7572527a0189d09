#include "g4motion/io/spec.hpp"

#include "g4motion/io/limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace g4motion::io {

Json parse_spec_text(const std::string& text) { return parse_json(text); }

namespace {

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

}  // namespace g4motion::io
