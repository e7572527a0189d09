// Fuzz target compare_spec: a comparison spec (io/spec.hpp with "body") → io::parse_spec_text →
// io::parse_spec → experiments::problem_from_spec, and the cheap steps every comparison method
// takes on it (the full comparison is far too slow per input). Properties (a violation is a
// finding, fuzz_support.hpp):
//   • every failure of the reader is an io::Error;
//   • the problem carries the spec's poses, twists and reference point unchanged (bit for bit);
//   • its body is a valid rigid body: mass positive and finite, centre finite, inertia finite,
//     symmetric to 1e-12 of its largest entry (Body::validate's own tolerance) and positive
//     definite (Eigen's LLT succeeds and the smallest eigenvalue is > 0); without "body" it is
//     the default unit cube of unit mass at the reference point (I = 1/6);
//   • fitting::with_twists (the rule filling missing velocities, fitting/problem.hpp) either
//     refuses (fitting::ConstraintError, or std::domain_error for a chord through 2π) or gives one
//     finite twist per pose with the given twists unchanged;
//   • experiments::changed_problem to the body frame G and back by Ḡ gives the problem again: the
//     reference point and centre within 1e-9·(1 + |x|) (two rigid transforms in double precision
//     lose a few ulps of the largest coordinate), the inertia within 1e-12 of its largest entry,
//     and the changed body is still valid (Body::validate). Inputs above 4 KB are skipped.
#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "fuzz_support.hpp"
#include "g4motion/experiments/compare.hpp"
#include "g4motion/fitting/problem.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/spec.hpp"

namespace {

using namespace g4motion;
using g4motion::fuzz::finding;
using g4motion::fuzz::same_bits;

bool same_vector(const Vector3<double>& a, const Vector3<double>& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

void check_body(const Body& b, const char* which) {
  const std::string at = std::string(which) + ": ";
  if (!(std::isfinite(b.mass) && b.mass > 0.0)) finding(at + "mass not positive and finite");
  if (!b.centre.allFinite()) finding(at + "centre not finite");
  if (!b.inertia.allFinite()) finding(at + "inertia not finite");
  const double scale = b.inertia.cwiseAbs().maxCoeff();
  if (!((b.inertia - b.inertia.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale))
    finding(at + "inertia not symmetric");
  const Matrix3<double> sym = 0.5 * (b.inertia + b.inertia.transpose());
  if (Eigen::LLT<Matrix3<double>>(sym).info() != Eigen::Success)
    finding(at + "inertia not positive definite (LLT fails)");
  const Eigen::SelfAdjointEigenSolver<Matrix3<double>> eig(sym, Eigen::EigenvaluesOnly);
  if (!(eig.eigenvalues()[0] > 0.0)) finding(at + "inertia has a non-positive principal moment");
}

bool close(const Vector3<double>& a, const Vector3<double>& b) {
  return (a - b).norm() <= 1e-9 * (1.0 + std::max(a.norm(), b.norm()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  io::SolveSpec spec;
  try {
    spec = io::parse_spec(io::parse_spec_text(fuzz::text_of(data, size)));
  } catch (const io::Error&) {
    return 0;
  } catch (const std::exception& e) {
    fuzz::unexpected_exception("parse_spec", e);
  }
  experiments::CompareProblem p;
  try {
    p = experiments::problem_from_spec(spec, "fuzz");
  } catch (const std::exception& e) {
    fuzz::unexpected_exception("problem_from_spec", e);
  }
  if (p.problem.poses.size() != spec.poses.size()) finding("problem_from_spec changed the poses");
  for (std::size_t k = 0; k < spec.poses.size(); ++k) {
    const auto &a = spec.poses[k], &b = p.problem.poses[k];
    bool same = same_bits(a.t, b.t) && a.twist.has_value() == b.twist.has_value();
    for (int i = 0; i < 8; ++i) same = same && same_bits(a.pose[i], b.pose[i]);
    if (same && a.twist)
      same = same_vector(a.twist->velocity, b.twist->velocity) &&
             same_vector(a.twist->angular_velocity, b.twist->angular_velocity);
    if (!same) finding("problem_from_spec changed pose " + std::to_string(k));
  }
  if (!same_vector(p.problem.reference_point, spec.reference_point))
    finding("problem_from_spec changed the reference point");
  check_body(p.body, "the problem's body");
  if (!spec.body) {
    if (!(p.body.mass == 1.0 && same_vector(p.body.centre, spec.reference_point) &&
          (p.body.inertia - Matrix3<double>::Identity() / 6.0).cwiseAbs().maxCoeff() <= 1e-15))
      finding("a spec without a body does not get the unit cube at the reference point");
  }

  try {
    const std::vector<fitting::PoseConstraint> filled = fitting::with_twists(p.problem);
    if (filled.size() != p.problem.poses.size()) finding("with_twists changed the number of poses");
    for (std::size_t k = 0; k < filled.size(); ++k) {
      if (!filled[k].twist)
        finding("with_twists left pose " + std::to_string(k) + " without a twist");
      if (!filled[k].twist->velocity.allFinite() || !filled[k].twist->angular_velocity.allFinite())
        finding("with_twists gave a non-finite twist at pose " + std::to_string(k));
      const auto& given = p.problem.poses[k].twist;
      if (given && !(same_vector(given->velocity, filled[k].twist->velocity) &&
                     same_vector(given->angular_velocity, filled[k].twist->angular_velocity)))
        finding("with_twists changed the given twist of pose " + std::to_string(k));
    }
  } catch (const fitting::ConstraintError&) {
  } catch (const std::domain_error&) {
  } catch (const std::exception& e) {
    fuzz::unexpected_exception("with_twists", e);
  }

  try {
    const Pose<double> g = experiments::body_frame_change();
    const experiments::CompareProblem q = experiments::changed_problem(p, g, Frame::kBody);
    q.body.validate();
    const experiments::CompareProblem back =
        experiments::changed_problem(q, g.reverse(), Frame::kBody);
    if (!close(back.problem.reference_point, p.problem.reference_point))
      finding("a body-frame change and back moved the reference point");
    if (!close(back.body.centre, p.body.centre))
      finding("a body-frame change and back moved the centre");
    if (!((back.body.inertia - p.body.inertia).cwiseAbs().maxCoeff() <=
          1e-12 * p.body.inertia.cwiseAbs().maxCoeff()))
      finding("a body-frame change and back changed the inertia");
  } catch (const std::exception& e) {
    fuzz::unexpected_exception("changed_problem", e);
  }
  return 0;
}
