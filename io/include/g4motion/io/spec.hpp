// The solve spec: the constraints `g4motion solve` turns into a motion (app/solve.hpp).
//   {"motion": "bezier" | "bspline" (default "bezier"), "degree": n (optional),
//    "reference_point": [x, y, z] (optional, body coordinates, default origin),
//    "angle_unit": "rad" | "deg" (default "rad"),
//    "sign_rule": "given" | "least_energy" | "continuous" (optional),
//    "poses": [{"t": .., "position": [..], "axis": [..], "angle": ..,
//               "velocity": [..], "angular_velocity": [..],
//               "acceleration": [..], "angular_acceleration": [..]}, ...],
//    "body": {"box": [a, b, c], "mass": m, "centre": [..]}
//          | {"mass": m, "inertia": [[..], [..], [..]], "centre": [..]} (optional)}
// THE ONE DEFINITION of a spec's pose, which every reader uses (g4motion solve, g4motion compare,
// the reproduction, the Python module: all call parse_spec). "position" is the world position of
// the reference point (as in the paper, Section 6: "the position vector r of the reference
// point"), not of the body origin: the pose is S = R(axis, angle)·T(position − R·reference_point),
// so the body origin goes to position − R·reference_point and S̄ reference_point S = position
// (with the reference point at the origin, as in the paper's examples, both are the same). The
// angle_unit is that of every angular quantity: angle (the rotation, right-handed about the axis),
// angular_velocity (unit per unit t) and angular_acceleration (unit per unit t²); they are
// converted to radians on reading, and everything written out (motion files, samples, compare
// results) is in radians. "sign_rule" is how a comparison orients the poses for the methods that
// depend on a pose's sign (fitting/sign_rule.hpp; g4motion compare's default is least_energy,
// the reproduction's given); solve ignores it and uses the poses as given.
// t strictly increasing (the first and last define the domain); velocity (of the reference
// point) and angular_velocity (world frame) are d/dt, optional, and come together; acceleration
// (d²/dt² of the reference point) and angular_acceleration (dΩ/dt, world frame) are optional,
// come together, and only on a pose that has velocity and angular_velocity
// (fitting::PoseConstraint::rate; a Bézier motion meets them at any pose, a B-spline only at
// the ends). Every number is finite. The axis is normalized (a zero axis is allowed only with a
// zero angle). Unknown keys are errors.
//
// "body" is the rigid body the comparison metrics weigh a motion with (g4motion compare;
// motion/body.hpp): a solid box of side lengths a, b, c along the body axes, or a mass with its
// inertia tensor about the centre of mass in body axes. "centre" is the centre of mass in body
// coordinates (the coordinates of reference_point), by default the reference point; "mass"
// defaults to 1, and a body with neither "box" nor "inertia" is a unit cube of that mass. Without
// "body" the spec's body is unset, which means the default body: a unit cube of unit mass centred
// at the reference point. The body is validated by Body::validate (an InputError at /body/mass,
// /body/box/k, /body/centre or /body/inertia with its message). `g4motion solve` ignores it: a
// motion through the constraints does not depend on the body.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/fitting/sign_rule.hpp"
#include "g4motion/io/json.hpp"
#include "g4motion/io/motion_file.hpp"
#include "g4motion/motion/body.hpp"

namespace g4motion::io {

struct SolveSpec {
  std::string motion = "bezier";
  std::optional<int> degree;
  Vector3<double> reference_point = Vector3<double>::Zero();
  /// Angles and angular rates in radians, axes normalized, each pose S = R·T(position − R·r).
  std::vector<fitting::PoseConstraint> poses;
  /// The spec's "sign_rule"; unset: the comparison's default. app::solve() ignores it.
  std::optional<fitting::PoseSignRule> sign_rule;
  /// The spec's "body" (validated); unset: the default body (body_or_default). app::solve() ignores
  /// it.
  std::optional<Body> body;
};

/// The spec's body, or the default one: a unit cube of unit mass centred at the reference point.
Body body_or_default(const SolveSpec& spec);

/// Parses JSON text (nesting deeper than kMaxJsonDepth is refused); throws InputError.
Json parse_spec_text(const std::string& text);
/// Validates and converts; throws InputError naming the field.
SolveSpec parse_spec(const Json& j);

}  // namespace g4motion::io
