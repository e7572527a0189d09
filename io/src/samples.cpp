#include "g4motion/io/samples.hpp"

#include <cmath>
#include <variant>

#include <fmt/format.h>

#include "g4motion/motion/kinematics.hpp"

namespace g4motion::io {

namespace {

bool finite(const Vector3<double>& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

std::string fmt_t(double t) { return fmt::format("{}", t); }

Json vec(const Vector3<double>& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::vector<double> uniform_parameters(double t0, double t1, long long n) {
  std::vector<double> ts;
  ts.reserve(static_cast<std::size_t>(n));
  for (long long i = 0; i < n; ++i)
    ts.push_back(n == 1 ? t0
                        : (i + 1 == n ? t1
                                      : t0 + (t1 - t0) * (static_cast<double>(i) / static_cast<double>(n - 1))));
  return ts;
}

MotionSample sample_motion(const AnyMotion& motion, double t, const Vector3<double>& point) {
  Kinematics<double> k;
  try {
    k = std::visit([&](const auto& m) { return kinematics(m, t, point); }, motion);
  } catch (const std::exception& e) {
    throw Error(ExitStatus::invalid_input,
                "the motion cannot be evaluated at t = " + fmt_t(t) + ": " + e.what());
  }
  return sample_from_kinematics(k, t);
}

MotionSample sample_from_kinematics(const Kinematics<double>& k, double t) {
  if (k.degenerate)
    throw Error(ExitStatus::invalid_input,
                "the weight S~S of the motion is (close to) zero at t = " + fmt_t(t) + " (relative weight " +
                    fmt::format("{:.3g}", k.relative_norm) +
                    "): the pose is degenerate there; check the signs of neighbouring control poses");
  // x + 0.0 is x except that −0 becomes +0: no output prints a negative zero.
  const auto unsigned_zero = [](Vector3<double> v) { return Vector3<double>(v.array() + 0.0); };
  Pose<double> pose = k.pose;
  for (int i = 0; i < 8; ++i) pose[i] += 0.0;
  MotionSample s{t + 0.0,
                 pose,
                 unsigned_zero(k.position),
                 unsigned_zero(k.velocity),
                 unsigned_zero(k.axis_angle.axis),
                 unsigned_zero(k.angular_velocity_world),
                 k.axis_angle.angle + 0.0,
                 k.axis_angle.axis_defined};
  if (!s.pose.is_finite() || !finite(s.position) || !finite(s.velocity) || !finite(s.axis) ||
      !finite(s.angular_velocity) || !std::isfinite(s.angle))
    throw Error(ExitStatus::invalid_input, "the motion overflows or is undefined at t = " + fmt_t(t));
  return s;
}

Json samples_json(const std::vector<MotionSample>& samples) {
  Json arr = Json::array();
  for (const auto& s : samples) {
    Json pose = Json::array();
    for (int i = 0; i < 8; ++i) pose.push_back(s.pose[i]);
    arr.push_back({{"t", s.t},
                   {"pose", pose},
                   {"position", vec(s.position)},
                   {"velocity", vec(s.velocity)},
                   {"axis", vec(s.axis)},
                   {"axis_defined", s.axis_defined},
                   {"angle", s.angle},
                   {"angular_velocity", vec(s.angular_velocity)}});
  }
  return arr;
}

std::string samples_csv(const std::vector<MotionSample>& samples) {
  std::string text =
      "t,pose_1,pose_εe01,pose_εe02,pose_εe03,pose_e12,pose_e13,pose_e23,pose_εω,"
      "position_x,position_y,position_z,velocity_x,velocity_y,velocity_z,"
      "axis_x,axis_y,axis_z,axis_defined,angle,angular_velocity_x,angular_velocity_y,angular_velocity_z\n";
  for (const auto& s : samples) {
    text += fmt::format("{}", s.t);
    for (int i = 0; i < 8; ++i) text += fmt::format(",{}", s.pose[i]);
    for (const auto* v : {&s.position, &s.velocity, &s.axis}) text += fmt::format(",{},{},{}", v->x(), v->y(), v->z());
    text += fmt::format(",{},{}", s.axis_defined ? 1 : 0, s.angle);
    text += fmt::format(",{},{},{}\n", s.angular_velocity.x(), s.angular_velocity.y(), s.angular_velocity.z());
  }
  return text;
}

void write_samples_text(std::ostream& out, const std::vector<MotionSample>& samples) {
  const auto v3 = [](const Vector3<double>& v) { return fmt::format("({:.9g}, {:.9g}, {:.9g})", v.x(), v.y(), v.z()); };
  for (const auto& s : samples) {
    out << fmt::format("t = {:.9g}\n  pose             ", s.t);
    for (int i = 0; i < 8; ++i) out << fmt::format("{}{:.9g}", i ? " " : "", s.pose[i]);
    out << "\n  position         " << v3(s.position) << "\n  velocity         " << v3(s.velocity)
        << "\n  axis             " << v3(s.axis) << (s.axis_defined ? "" : " (undefined: no rotation)")
        << fmt::format("\n  angle            {:.9g}", s.angle) << "\n  angular_velocity " << v3(s.angular_velocity)
        << '\n';
  }
}

}  // namespace g4motion::io
