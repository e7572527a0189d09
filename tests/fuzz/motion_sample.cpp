// Fuzz target motion_sample: motion-file text → io::parse_motion_file_text → io::make_motion →
// io::sample_motion (what `g4motion sample` does). Properties (a violation is a finding,
// fuzz_support.hpp):
//   • every failure is an io::Error (the reader's InputError, the sampler's named error);
//   • a file that parses makes its motion (parse_motion_file already checked that it can);
//   • at t0, t1 and three interior parameters (io::uniform_parameters(t0, t1, 5)) a sample is
//     either an io::Error or finite: pose, position, velocity, axis, angular velocity and angle
//     all finite, the angle in [0, 2π], the axis of unit length (to 1e-9) where it is defined and
//     (0, 0, 1) where it is not, s.t == t; the JSON, CSV and text of the samples are written
//     without an exception, and the JSON reads back with the same poses and angles (a non-finite
//     number would be written as null);
//   • io::motion_file_text → io::parse_motion_file_text gives the same file, bit for bit (kind,
//     degree, control poses, knots, domain, reference point).
// Inputs above 4 KB are skipped.
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/motion_file.hpp"
#include "g4motion/io/samples.hpp"

namespace {

using namespace g4motion;
using g4motion::fuzz::finding;
using g4motion::fuzz::same_bits;

bool finite3(const Vector3<double>& v) { return v.allFinite(); }

void check_same_file(const io::MotionFile& a, const io::MotionFile& b) {
  bool same = a.kind == b.kind && a.degree == b.degree &&
              a.control_poses.size() == b.control_poses.size() &&
              a.knots.size() == b.knots.size() && same_bits(a.t0, b.t0) && same_bits(a.t1, b.t1);
  for (std::size_t i = 0; same && i < a.control_poses.size(); ++i)
    for (int k = 0; k < 8; ++k)
      same = same && same_bits(a.control_poses[i][k], b.control_poses[i][k]);
  for (std::size_t i = 0; same && i < a.knots.size(); ++i) same = same_bits(a.knots[i], b.knots[i]);
  for (int k = 0; k < 3; ++k) same = same && same_bits(a.reference_point[k], b.reference_point[k]);
  if (!same) finding("motion_file_text -> parse_motion_file_text changed the file");
}

void check_sample(const io::MotionSample& s, double t) {
  const std::string at = "sample at t = " + std::to_string(t) + ": ";
  if (!same_bits(s.t, t + 0.0)) finding(at + "s.t differs from t");
  if (!s.pose.is_finite()) finding(at + "non-finite pose");
  if (!finite3(s.position) || !finite3(s.velocity) || !finite3(s.axis) ||
      !finite3(s.angular_velocity))
    finding(at + "a non-finite vector");
  if (!(s.angle >= 0.0 && s.angle <= 2.0 * std::numbers::pi)) finding(at + "angle outside [0, 2π]");
  if (s.axis_defined) {
    if (!(std::abs(s.axis.norm() - 1.0) <= 1e-9)) finding(at + "axis not of unit length");
  } else if (!(s.axis == Vector3<double>(0, 0, 1))) {
    finding(at + "undefined axis not printed as (0, 0, 1)");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  io::MotionFile file;
  try {
    file = io::parse_motion_file_text(fuzz::text_of(data, size));
  } catch (const io::Error&) {
    return 0;
  } catch (const std::exception& e) {
    fuzz::unexpected_exception("parse_motion_file_text", e);
  }
  try {
    check_same_file(file, io::parse_motion_file_text(io::motion_file_text(file)));
  } catch (const std::exception& e) {
    fuzz::unexpected_exception("the motion file's text read back", e);
  }
  std::optional<AnyMotion> motion;
  try {
    motion.emplace(io::make_motion(file));
  } catch (const std::exception& e) {
    fuzz::unexpected_exception("make_motion of a parsed file", e);
  }
  std::vector<io::MotionSample> samples;
  for (const double t : io::uniform_parameters(file.t0, file.t1, 5)) {
    try {
      const io::MotionSample s = io::sample_motion(*motion, t, file.reference_point);
      check_sample(s, t);
      samples.push_back(s);
    } catch (const io::Error&) {
      // a named error (degenerate, overflow, cannot be evaluated)
    } catch (const std::exception& e) {
      fuzz::unexpected_exception("sample_motion", e);
    }
  }
  try {
    const io::Json j = io::samples_json(samples);
    const io::Json back = io::Json::parse(j.dump());
    if (back.size() != samples.size()) finding("samples_json lost samples");
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const io::Json& pose = back[i]["pose"];
      for (int k = 0; k < 8; ++k)
        if (!pose[static_cast<std::size_t>(k)].is_number() ||
            pose[static_cast<std::size_t>(k)].get<double>() != samples[i].pose[k])
          finding("samples_json does not read back with the same pose");
      if (!back[i]["angle"].is_number() || back[i]["angle"].get<double>() != samples[i].angle)
        finding("samples_json does not read back with the same angle");
    }
    (void)io::samples_csv(samples);
    std::ostringstream text;
    io::write_samples_text(text, samples);
  } catch (const std::exception& e) {
    fuzz::unexpected_exception("writing the samples", e);
  }
  return 0;
}
