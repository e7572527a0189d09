// Sampling a motion as `g4motion sample` reports it: at each parameter t the pose S(t) as evaluated,
// the position and velocity of a body point, the axis and angle of the rotation and the world-frame
// angular velocity — all from exact derivatives (motion/kinematics.hpp) — and the three output
// formats (JSON array, CSV rows, text).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "g4motion/io/json.hpp"
#include "g4motion/io/motion_file.hpp"
#include "g4motion/motion/kinematics.hpp"

namespace g4motion::io {

struct MotionSample {
  double t;
  Pose<double> pose;  ///< S(t) as evaluated (not normalized)
  Vector3<double> position, velocity, axis, angular_velocity;
  double angle;       ///< in [0, 2π], sin(γ/2) ≥ 0
  bool axis_defined;  ///< false at the identity rotation (axis printed as (0, 0, 1))
};

/// n ≥ 1 parameters equally spaced over [t0, t1], both ends exact (n = 1: t0).
std::vector<double> uniform_parameters(double t0, double t1, long long n);

/// The sample at t of the body point `point`. Throws io::Error (invalid input) with a message that
/// names t when the motion cannot be evaluated there, its norm S̄(t)S(t) is (close to) zero
/// (kinematics() flags it degenerate), or a value is not finite.
MotionSample sample_motion(const AnyMotion& motion, double t, const Vector3<double>& point);

/// The sample at t from the kinematics of any motion there (kinematics(m, t, point)), with the
/// checks of sample_motion (io::Error naming t for a degenerate norm or a non-finite value) and its
/// output convention (no negative zeros).
MotionSample sample_from_kinematics(const Kinematics<double>& k, double t);

/// The samples as a JSON array of objects {t, pose, position, velocity, axis, axis_defined, angle,
/// angular_velocity}.
Json samples_json(const std::vector<MotionSample>& samples);
/// The samples as CSV: a header line, then one row per sample, full precision.
std::string samples_csv(const std::vector<MotionSample>& samples);
/// The samples as text, 9 significant digits.
void write_samples_text(std::ostream& out, const std::vector<MotionSample>& samples);

}  // namespace g4motion::io
