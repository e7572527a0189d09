// Fuzz target spec_solve: solve-spec text → io::parse_spec_text → io::parse_spec → app::solve.
// Properties (a violation is a finding, fuzz_support.hpp):
//   • every failure is an io::Error (InputError / UnmetConstraintError);
//   • a successful solve gives a motion file whose motion (io::make_motion) meets every constraint
//     of the spec (the solve promises S(t_k) = P_k, eq. (5), and at a constraint with a twist the
//     velocity of the reference point and the world angular velocity, Theorem 5.1 / Section 6):
//     at each t_k the motion is not degenerate; its normalized rotation quaternion equals the
//     constraint's up to the overall sign within kTolerance; the reference point's position is
//     the constraint's within kTolerance·L; where given, the velocity is within kTolerance·V and
//     the angular velocity within kTolerance·W (L, V, W: the scales below);
//   • the file's domain is [t_first, t_last], its kind the spec's motion;
//   • io::motion_file_text → io::parse_motion_file_text gives the same file (kind, degree, every
//     control pose coefficient, knot, domain end and reference point bit for bit).
//
// The tolerance: the interior control poses solve a linear system in double precision, so the
// constraints hold to about cond · 1e-16 relative to the problem's own scales; 1e-6 leaves ten
// orders of magnitude for the conditioning (the paper's examples meet theirs to ~1e-15) while
// still catching any real miss (a wrong pose, a lost velocity). The scales: L = 1 + the largest
// |world position of the reference point| + |reference point| (lengths); W = 1 + the largest
// given |Ω| + 1/h_min (angular rates; h_min the shortest parameter step, over which the motion
// may have to turn by O(1)); V = 1 + the largest given |v| + L·W (a velocity is at most a length
// times a rate). Inputs above 4 KB are skipped (one run stays fast).
#include <algorithm>
#include <cmath>
#include <string>
#include <variant>

#include "fuzz_support.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/motion_file.hpp"
#include "g4motion/app/solve.hpp"
#include "g4motion/io/spec.hpp"
#include "g4motion/motion/kinematics.hpp"

namespace {

using namespace g4motion;
using g4motion::fuzz::finding;
using g4motion::fuzz::same_bits;

constexpr double kTolerance = 1e-6;

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

void check_same_file(const io::MotionFile& a, const io::MotionFile& b) {
  if (a.kind != b.kind || a.degree != b.degree) finding("round trip changed the kind or degree");
  if (a.control_poses.size() != b.control_poses.size())
    finding("round trip changed the number of poses");
  for (std::size_t i = 0; i < a.control_poses.size(); ++i)
    for (int k = 0; k < 8; ++k)
      if (!same_bits(a.control_poses[i][k], b.control_poses[i][k]))
        finding("round trip changed control pose " + std::to_string(i) + "[" + std::to_string(k) +
                "]: " + num(a.control_poses[i][k]) + " -> " + num(b.control_poses[i][k]));
  if (a.knots.size() != b.knots.size()) finding("round trip changed the number of knots");
  for (std::size_t i = 0; i < a.knots.size(); ++i)
    if (!same_bits(a.knots[i], b.knots[i])) finding("round trip changed knot " + std::to_string(i));
  if (!same_bits(a.t0, b.t0) || !same_bits(a.t1, b.t1)) finding("round trip changed the domain");
  for (int k = 0; k < 3; ++k)
    if (!same_bits(a.reference_point[k], b.reference_point[k]))
      finding("round trip changed the reference point");
}

template <class M>
void check_constraints(const M& motion, const io::SolveSpec& spec) {
  const auto& poses = spec.poses;
  const Vector3<double>& ref = spec.reference_point;
  double length = 1.0 + ref.norm(), rate = 1.0, speed = 1.0, h_min = INFINITY;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    length = std::max(length, 1.0 + ref.norm() + poses[k].pose.transform_point(ref).norm());
    if (poses[k].twist) {
      rate = std::max(rate, 1.0 + poses[k].twist->angular_velocity.norm());
      speed = std::max(speed, 1.0 + poses[k].twist->velocity.norm());
    }
    if (k > 0) h_min = std::min(h_min, poses[k].t - poses[k - 1].t);
  }
  rate += 1.0 / h_min;
  speed += length * rate;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const auto& c = poses[k];
    const std::string at = "constraint " + std::to_string(k) + " (t = " + num(c.t) + "): ";
    const Kinematics<double> kin = kinematics(motion, c.t, ref);
    if (kin.degenerate) finding(at + "the solved motion is degenerate there");
    const Quaternion<double> q = kin.pose.real_quat(), qc = c.pose.real_quat();
    const double qn = std::sqrt(dot(q, q)), qcn = std::sqrt(dot(qc, qc));
    double plus = 0, minus = 0;
    for (int i = 0; i < 4; ++i) {
      const double a = (i == 0 ? q.w : i == 1 ? q.x : i == 2 ? q.y : q.z) / qn;
      const double b = (i == 0 ? qc.w : i == 1 ? qc.x : i == 2 ? qc.y : qc.z) / qcn;
      plus += (a - b) * (a - b);
      minus += (a + b) * (a + b);
    }
    const double rotation_error = std::sqrt(std::min(plus, minus));
    if (!(rotation_error <= kTolerance)) finding(at + "rotation misses by " + num(rotation_error));
    const double position_error = (kin.position - c.pose.transform_point(ref)).norm();
    if (!(position_error <= kTolerance * length))
      finding(at + "position misses by " + num(position_error) + " (scale " + num(length) + ")");
    if (c.twist) {
      const double v_error = (kin.velocity - c.twist->velocity).norm();
      if (!(v_error <= kTolerance * speed))
        finding(at + "velocity misses by " + num(v_error) + " (scale " + num(speed) + ")");
      const double w_error = (kin.angular_velocity_world - c.twist->angular_velocity).norm();
      if (!(w_error <= kTolerance * rate))
        finding(at + "angular velocity misses by " + num(w_error) + " (scale " + num(rate) + ")");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  const std::string text = fuzz::text_of(data, size);
  io::SolveSpec spec;
  io::MotionFile file;
  try {
    spec = io::parse_spec(io::parse_spec_text(text));
  } catch (const io::Error&) {
    return 0;
  } catch (const std::exception& e) {
    fuzz::unexpected_exception("parse_spec", e);
  }
  try {
    file = app::solve(spec);
  } catch (const io::Error&) {
    return 0;  // InputError or UnmetConstraintError: the solve said why not
  } catch (const std::exception& e) {
    fuzz::unexpected_exception("solve", e);
  }
  if (file.kind != spec.motion)
    finding("solve gave a " + file.kind + " for a " + spec.motion + " spec");
  if (!same_bits(file.t0, spec.poses.front().t) || !same_bits(file.t1, spec.poses.back().t))
    finding("the domain [" + num(file.t0) + ", " + num(file.t1) + "] is not the constraints' span");
  try {
    const AnyMotion motion = io::make_motion(file);
    check_constraints(motion, spec);
    check_same_file(file, io::parse_motion_file_text(io::motion_file_text(file)));
  } catch (const std::exception& e) {
    // Even an io::Error is a finding: solve's output must read back.
    fuzz::unexpected_exception("the solved motion file", e);
  }
  return 0;
}
