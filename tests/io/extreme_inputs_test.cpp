// Finite but absurd numbers (docs/limits.md): 1e300 positions, angles of 1e20 rad, parameters
// 1e-300 apart, axes of 1e±300, control poses whose weight overflows, knot spans of a denormal.
// Each gives either a correct result — checked against the constraints by the exact kinematics —
// or an io::Error naming what is wrong; never a NaN, never a hang.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>

#include "g4motion/io/samples.hpp"
#include "g4motion/app/solve.hpp"
#include "g4motion/io/spec.hpp"
#include "g4motion/motion/kinematics.hpp"

namespace {

using namespace g4motion;
using namespace g4motion::io;
using g4motion::app::solve;
using V = Vector3<double>;

double relative_error(const V& got, const V& expected, double scale) {
  return (got - expected).norm() / std::max(scale, 1e-300);
}

// Solves `spec_text` and checks every constraint with the exact kinematics of the solved motion,
// relative to the largest magnitude of its kind in the spec.
// With `sampled` (the default), every constraint's sample (sample_from_kinematics) must be finite;
// without, only what the constraints are about (a motion whose acceleration overflows).
void expect_constraints_met(const std::string& spec_text, bool sampled = true) {
  const SolveSpec spec = parse_spec(parse_spec_text(spec_text));
  const MotionFile file = solve(spec);
  const AnyMotion motion = make_motion(file);
  double r_scale = 0, v_scale = 0, w_scale = 0;
  const double span = spec.poses.back().t - spec.poses.front().t;
  for (const auto& c : spec.poses) {
    r_scale = std::max(r_scale, c.pose.translation_part().norm());
    if (c.twist) {
      v_scale = std::max(v_scale, c.twist->velocity.norm());
      w_scale = std::max(w_scale, c.twist->angular_velocity.norm());
    }
  }
  v_scale = std::max(v_scale, r_scale / span);
  w_scale = std::max(w_scale, 1.0 / span);
  for (std::size_t i = 0; i < spec.poses.size(); ++i) {
    const auto& c = spec.poses[i];
    const Kinematics<double> k = kinematics(motion, c.t, spec.reference_point);
    ASSERT_FALSE(k.degenerate) << i;
    ASSERT_TRUE(k.position.allFinite() && k.velocity.allFinite() &&
                k.angular_velocity_world.allFinite())
        << i;
    if (sampled) (void)sample_from_kinematics(k, c.t);  // finite, or it throws
    EXPECT_LE(relative_error(k.position, c.pose.transform_point(spec.reference_point),
                             std::max(r_scale, 1.0)),
              1e-9)
        << i;
    // The rotation: S(t) normalized against the constraint's pose, up to the sign of S.
    const Pose<double> unit = k.pose * (1.0 / std::sqrt(k.norm.scalar));
    const auto q = [](const Pose<double>& p) {
      const auto r = p.real_quat();
      return Eigen::Vector4d(r.w, r.x, r.y, r.z);
    };
    const double same = (q(unit) - q(c.pose)).norm(), opposite = (q(unit) + q(c.pose)).norm();
    EXPECT_LE(std::min(same, opposite), 1e-9) << i;
    if (c.twist) {
      EXPECT_LE(relative_error(k.velocity, c.twist->velocity, v_scale), 1e-9) << i;
      EXPECT_LE(relative_error(k.angular_velocity_world, c.twist->angular_velocity, w_scale), 1e-9)
          << i;
    }
  }
}

// The message of the io::Error the solve of `spec_text` throws, "<none>" if it solves.
std::string solve_error(const std::string& spec_text) {
  try {
    (void)solve(parse_spec(parse_spec_text(spec_text)));
  } catch (const Error& e) {
    return e.what();
  }
  return "<none>";
}

TEST(ExtremeInputs, HugePositionsAndVelocitiesSolveCorrectly) {
  expect_constraints_met(R"({"poses": [
    {"t": 0, "position": [1e300, 0, 0], "axis": [0, 0, 1], "angle": 0, "velocity": [1e300, 0, 0],
     "angular_velocity": [0, 0, 1]},
    {"t": 1, "position": [-1e300, 1e300, 0], "axis": [0, 0, 1], "angle": 1, "velocity": [0, 0, 0],
     "angular_velocity": [0, 0, 0]}]})");
}

TEST(ExtremeInputs, HugeAnglesAreTakenModuloTwoPi) {
  // sin and cos of 1e20 rad are exact in double (the argument is reduced exactly).
  expect_constraints_met(R"({"poses": [
    {"t": 0, "position": [0, 0, 0], "axis": [0, 0, 1], "angle": 1e20},
    {"t": 1, "position": [1, 0, 0], "axis": [0, 1, 0], "angle": -1e20, "velocity": [0, 0, 0],
     "angular_velocity": [0, 0, 0]}]})");
}

TEST(ExtremeInputs, ParametersATinyDistanceApart) {
  // Over 1e-300 the solved motion is correct, but its acceleration (about 1/h² = 1e600) is beyond
  // double: its samples, which report the acceleration, are the overflow error.
  const std::string tiny = R"({"poses": [
    {"t": 0, "position": [0, 0, 0], "axis": [0, 0, 1], "angle": 0, "velocity": [1, 0, 0],
     "angular_velocity": [0, 0, 1]},
    {"t": 1e-300, "position": [1, 0, 0], "axis": [0, 0, 1], "angle": 1}]})";
  expect_constraints_met(tiny, /*sampled=*/false);
  const AnyMotion motion = make_motion(solve(parse_spec(parse_spec_text(tiny))));
  try {
    (void)sample_motion(motion, 0.0, V::Zero());
    ADD_FAILURE() << "an acceleration of about 1e600 was sampled";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "the motion overflows or is undefined at t = 0");
  }
  expect_constraints_met(R"({"poses": [
    {"t": 1, "position": [0, 0, 0], "axis": [0, 0, 1], "angle": 0},
    {"t": 1.0000000000000002, "position": [1, 0, 0], "axis": [0, 0, 1], "angle": 1}]})");
}

TEST(ExtremeInputs, AxesOfAnyFiniteSizeAndTinyRatesOverALongDomain) {
  // |Ω| = 1e-300 over a domain of 1e300: sin β0 = |Ω|(t1 − t0)/2n = 0.5, feasible (|Ω|² and
  // 4m² both underflow to zero if formed directly).
  expect_constraints_met(R"({"poses": [
    {"t": 0, "position": [0, 0, 0], "axis": [1e300, 1e300, 0], "angle": 0.5,
     "velocity": [1e-300, 0, 0], "angular_velocity": [1e-300, 0, 0]},
    {"t": 1e300, "position": [1, 0, 0], "axis": [0, 0, 1e-300], "angle": 1}]})");
}

TEST(ExtremeInputs, OverflowsAndUnreachableDegreesAreNamed) {
  // |Ω| = 1 over a domain of 1e300 needs a degree of 5e299 (the spec with `degree_field` first).
  const auto spec = [](const std::string& degree_field) {
    return R"({)" + degree_field + R"("poses": [
    {"t": 0, "position": [1e300, 0, 0], "axis": [0, 0, 1], "angle": 0, "velocity": [1e300, 0, 0],
     "angular_velocity": [0, 0, 1]},
    {"t": 1e300, "position": [-1e300, 1e300, 0], "axis": [0, 0, 1], "angle": 1}]})";
  };
  // Without a degree: said as such, with what would work.
  const std::string e = solve_error(spec(""));
  EXPECT_NE(e.find("/poses: the constraints need a Bezier motion of degree beyond 2147483646, "
                   "above the maximum 32"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("|Omega| (t1 - t0) / 2 is smaller"), std::string::npos) << e;
  // With the degree given, Theorem 5.1's bound is named, in numbers that show it.
  const std::string d = solve_error(spec(R"("degree": 4, )"));
  EXPECT_NE(d.find("/poses/0/angular_velocity: start angular velocity |Omega| = 1 needs |Omega| < "
                   "2n/(t1 - t0) = 8e-300"),
            std::string::npos)
      << d;
  EXPECT_NE(d.find("no degree up to 32 meets it"), std::string::npos) << d;
  // Positions of 1e308 over a domain of 1e-300: finite control poses whose kinematics overflow.
  const std::string o = solve_error(R"({"poses": [
    {"t": 0, "position": [1e308, 0, 0], "axis": [0, 0, 1], "angle": 0},
    {"t": 1e-300, "position": [-1e308, 0, 0], "axis": [0, 0, 1], "angle": 0,
     "velocity": [1e308, 0, 0], "angular_velocity": [0, 0, 0]}]})");
  EXPECT_NE(o.find("overflows double precision"), std::string::npos) << o;
}

// The message of the io::Error sampling the motion file `text` at t throws ("<none>" if none).
std::string sample_error(const std::string& text, double t) {
  try {
    const MotionSample s = sample_motion(make_motion(parse_motion_file_text(text)), t, V::Zero());
    EXPECT_TRUE(s.pose.is_finite() && s.velocity.allFinite() && s.position.allFinite() &&
                std::isfinite(s.angle));
  } catch (const Error& e) {
    return e.what();
  }
  return "<none>";
}

TEST(ExtremeInputs, MotionFilesThatOverflowSayWhere) {
  // The weight S̄S of 1e300 overflows: an error naming t, not "relative weight nan".
  const std::string w = sample_error(
      R"({"motion": "bezier", "degree": 1,
          "control_poses": [[1e300, 0, 0, 0, 0, 0, 0, 0], [1, 0, 0, 0, 1e300, 0, 0, 0]]})",
      0.0);
  EXPECT_EQ(w, "the motion overflows or is undefined at t = 0");
  // Knot spans of a denormal: the derivative overflows.
  const std::string k = sample_error(
      R"({"motion": "bspline", "degree": 1,
          "control_poses": [[1, 0, 0, 0, 0, 0, 0, 0], [1, 1, 0, 0, 0, 0, 0, 0],
                            [1, 2, 0, 0, 0, 0, 0, 0]],
          "knots": [0, 0, 5e-324, 1e-323, 1e-323]})",
      0.0);
  EXPECT_EQ(k, "the motion overflows or is undefined at t = 0");
  // A domain of 1e-300: rates of 1e300, correct.
  EXPECT_EQ(
      sample_error(
          R"({"motion": "bezier", "degree": 1,
              "control_poses": [[1, 0, 0, 0, 0, 0, 0, 0], [1, 1, 0, 0, 0, 0, 0, 0]],
              "domain": [0, 1e-300]})",
          5e-301),
      "<none>");
  const MotionSample s = sample_motion(
      make_motion(parse_motion_file_text(
          R"({"motion": "bezier", "degree": 1,
              "control_poses": [[1, 0, 0, 0, 0, 0, 0, 0], [1, 1, 0, 0, 0, 0, 0, 0]],
              "domain": [0, 1e-300]})")),
      5e-301, V::Zero());
  // S(t) = 1 + εe01·t/1e-300: the origin moves by 2·(εe01 coefficient) along x at 2e300 per unit t.
  EXPECT_NEAR(s.position.x(), 1.0, 1e-15);
  EXPECT_NEAR(s.velocity.x() / 2e300, 1.0, 1e-15);
}

}  // namespace
