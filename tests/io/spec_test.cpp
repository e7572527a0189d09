// The solve spec reader (io/spec.hpp) and solve() (app/solve.hpp), as library functions: what each field becomes,
// the cases the mutation run showed missing (a degree-1 Bézier spec solves; a B-spline spec of
// degree 2 is refused naming /degree), and the statuses of the error hierarchy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

#include "g4motion/app/solve.hpp"
#include "g4motion/io/spec.hpp"
#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/kinematics.hpp"

namespace {

using g4motion::Pose;
using g4motion::io::ExitStatus;
using g4motion::io::InputError;
using g4motion::io::Json;
using g4motion::io::UnmetConstraintError;
using V = g4motion::Vector3<double>;

Json two_poses() {
  return Json::parse(R"({"angle_unit": "deg", "reference_point": [1, 0, 0],
    "poses": [{"t": 0, "position": [0, 0, 0], "axis": [0, 0, 2], "angle": 0},
              {"t": 2, "position": [1, 2, 3], "axis": [3, 0, 0], "angle": 90}]})");
}

std::string pointer_of_error(const Json& j) {
  try {
    (void)g4motion::app::solve(g4motion::io::parse_spec(j));
  } catch (const InputError& e) {
    return e.pointer();
  }
  return "(no error)";
}

TEST(Spec, FieldsAreConvertedAsDocumented) {
  const g4motion::io::SolveSpec s = g4motion::io::parse_spec(two_poses());
  EXPECT_EQ(s.motion, "bezier");
  EXPECT_FALSE(s.degree.has_value());
  EXPECT_EQ(s.reference_point, V(1, 0, 0));
  ASSERT_EQ(s.poses.size(), 2u);
  EXPECT_EQ(s.poses[1].t, 2.0);
  EXPECT_FALSE(s.poses[0].twist.has_value());
  // Degrees become radians and the axis is normalized: 90° about x.
  const Pose<double> expected =
      Pose<double>::from_position_axis_angle(V(1, 2, 3), V(1, 0, 0), std::numbers::pi / 2);
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(s.poses[1].pose[k], expected[k], 1e-15) << k;
}

TEST(Spec, DegreeOneBezierSolvesThroughBothPoses) {
  Json j = two_poses();
  j["degree"] = 1;
  const g4motion::io::SolveSpec spec = g4motion::io::parse_spec(j);
  const g4motion::io::MotionFile m = g4motion::app::solve(spec);
  EXPECT_EQ(m.kind, "bezier");
  EXPECT_EQ(m.degree, 1);
  ASSERT_EQ(m.control_poses.size(), 2u);
  EXPECT_EQ(m.t0, 0.0);
  EXPECT_EQ(m.t1, 2.0);
  const g4motion::BezierMotion<double> motion(m.control_poses, m.t0, m.t1);
  for (int i : {0, 1}) {
    const V want = spec.poses[i].pose.transform_point(V(1, 0, 0));
    EXPECT_LT((motion.evaluate(spec.poses[i].t).transform_point(V(1, 0, 0)) - want).norm(), 1e-14);
  }
}

TEST(Spec, BSplineDegreeTwoIsRefusedNamingDegree) {
  Json j = two_poses();
  j["motion"] = "bspline";
  j["degree"] = 2;
  try {
    (void)g4motion::io::parse_spec(j);
    FAIL() << "degree 2 accepted for a bspline";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/degree");
    EXPECT_EQ(e.status(), ExitStatus::invalid_input);
    EXPECT_NE(std::string(e.what()).find("between 3 and"), std::string::npos) << e.what();
  }
  j["degree"] = 3;
  EXPECT_NO_THROW((void)g4motion::io::parse_spec(j));
}

TEST(Spec, ErrorsNameTheFieldAndCarryTheirStatus) {
  Json j = two_poses();
  j["poses"][0]["velocity"] = {0, 0, 0};
  EXPECT_EQ(pointer_of_error(j), "/poses/0/angular_velocity");
  j["poses"][0]["angular_velocity"] = {100, 0, 0};  // far beyond the feasibility bound 2n/(t1 − t0)
  j["degree"] = 2;
  try {
    (void)g4motion::app::solve(g4motion::io::parse_spec(j));
    FAIL();
  } catch (const UnmetConstraintError& e) {
    EXPECT_EQ(e.status(), ExitStatus::unmet_constraints);
    EXPECT_EQ(e.pointer(), "/poses/0/angular_velocity");
  }
  EXPECT_EQ(g4motion::io::exit_status(UnmetConstraintError("/x", "m")), 3);
  EXPECT_EQ(g4motion::io::exit_status(g4motion::io::IoError("m")), 1);
  EXPECT_EQ(g4motion::io::exit_status(std::invalid_argument("m")), 2);
  EXPECT_EQ(g4motion::io::exit_status(std::runtime_error("m")), 1);
}

// Two poses with velocities and accelerations at both ends (the poses and velocities of the
// paper's example 1).
Json with_accelerations() {
  return Json::parse(R"({"poses": [
    {"t": 0, "position": [0, 0, 0], "axis": [0, 0, 1], "angle": 0, "velocity": [1, 1, 1],
     "angular_velocity": [1, 2, 3], "acceleration": [0.5, -1, 2],
     "angular_acceleration": [0.3, 0.2, -0.1]},
    {"t": 1, "position": [8, 10, 12], "axis": [1, 2, 3], "angle": 1.9591272264231663,
     "velocity": [1, 5, 3], "angular_velocity": [2, 1, 1], "acceleration": [-1, 0, 1],
     "angular_acceleration": [0, 0.5, 0.25]}]})");
}

// The InputError parse_spec throws for `j`: "pointer: message", or "(no error)".
std::string parse_error(const Json& j) {
  try {
    (void)g4motion::io::parse_spec(j);
  } catch (const InputError& e) {
    EXPECT_EQ(e.status(), ExitStatus::invalid_input);
    return e.what();  // "pointer: message"
  }
  return "(no error)";
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

TEST(Spec, AccelerationsAreReadWithTheirVelocities) {
  Json j = with_accelerations();
  j["poses"].insert(
      j["poses"].begin() + 1,
      Json::parse(R"({"t": 0.5, "position": [1, 2, 3], "axis": [0, 1, 0], "angle": 0.5})"));
  const g4motion::io::SolveSpec s = g4motion::io::parse_spec(j);
  ASSERT_EQ(s.poses.size(), 3u);
  ASSERT_TRUE(s.poses[0].rate.has_value());
  EXPECT_EQ(s.poses[0].rate->acceleration, V(0.5, -1, 2));
  EXPECT_EQ(s.poses[0].rate->angular_acceleration, V(0.3, 0.2, -0.1));
  EXPECT_FALSE(s.poses[1].rate.has_value());
  EXPECT_FALSE(s.poses[1].twist.has_value());
  ASSERT_TRUE(s.poses[2].rate.has_value());
  EXPECT_EQ(s.poses[2].rate->acceleration, V(-1, 0, 1));
  EXPECT_EQ(s.poses[2].rate->angular_acceleration, V(0, 0.5, 0.25));
  // Velocities without accelerations stay as they were.
  Json v = with_accelerations();
  v["poses"][1].erase("acceleration");
  v["poses"][1].erase("angular_acceleration");
  const g4motion::io::SolveSpec sv = g4motion::io::parse_spec(v);
  EXPECT_TRUE(sv.poses[1].twist.has_value());
  EXPECT_FALSE(sv.poses[1].rate.has_value());
}

TEST(Spec, AccelerationsComeTogetherOnlyWithVelocitiesAndFinite) {
  // One without the other: the error is at the missing one.
  Json j = with_accelerations();
  j["poses"][0].erase("angular_acceleration");
  EXPECT_TRUE(starts_with(parse_error(j), "/poses/0/angular_acceleration: missing"))
      << parse_error(j);
  j = with_accelerations();
  j["poses"][1].erase("acceleration");
  EXPECT_TRUE(starts_with(parse_error(j), "/poses/1/acceleration: missing")) << parse_error(j);
  // Without the velocities of the same pose: the error names the acceleration and says why.
  j = with_accelerations();
  j["poses"][1].erase("velocity");
  j["poses"][1].erase("angular_velocity");
  const std::string e = parse_error(j);
  EXPECT_TRUE(starts_with(e, "/poses/1/acceleration: ")) << e;
  EXPECT_NE(e.find("need velocity and angular_velocity"), std::string::npos) << e;
  // Not finite, or not a 3-vector: at the component.
  j = with_accelerations();
  j["poses"][0]["angular_acceleration"][2] = std::nan("");
  EXPECT_TRUE(
      starts_with(parse_error(j), "/poses/0/angular_acceleration/2: expected a finite number"))
      << parse_error(j);
  j = with_accelerations();
  j["poses"][1]["acceleration"][0] = INFINITY;
  EXPECT_TRUE(starts_with(parse_error(j), "/poses/1/acceleration/0: expected a finite number"))
      << parse_error(j);
  j = with_accelerations();
  j["poses"][1]["acceleration"] = {1, 2};
  EXPECT_TRUE(starts_with(parse_error(j), "/poses/1/acceleration: expected an array of 3 numbers"))
      << parse_error(j);
  // From text, a number beyond double is refused by the reader at its pointer.
  std::string text = with_accelerations().dump();
  text.replace(text.find("0.3"), 3, "1e999");
  try {
    (void)g4motion::io::parse_spec(g4motion::io::parse_spec_text(text));
    FAIL() << "1e999 accepted";
  } catch (const InputError& x) {
    EXPECT_EQ(x.pointer(), "/poses/0/angular_acceleration/0");
  }
  // Unknown keys are still refused, and the message lists the new ones.
  j = with_accelerations();
  j["poses"][0]["angular_accel"] = {0, 0, 0};
  const std::string u = parse_error(j);
  EXPECT_TRUE(starts_with(u, "/poses/0/angular_accel: unknown field")) << u;
  EXPECT_NE(u.find("acceleration, angular_acceleration)"), std::string::npos) << u;
}

// |a − b| relative to |b|.
double relative(const V& a, const V& b) { return (a - b).norm() / b.norm(); }

TEST(Spec, EndAccelerationsAreMetAndCountInTheDegree) {
  const g4motion::io::SolveSpec spec = g4motion::io::parse_spec(with_accelerations());
  const g4motion::io::MotionFile m = g4motion::app::solve(spec);
  // Two poses, two velocity pairs, two acceleration pairs: six control poses.
  EXPECT_EQ(m.kind, "bezier");
  EXPECT_EQ(m.degree, 5);
  const g4motion::BezierMotion<double> motion(m.control_poses, m.t0, m.t1);
  for (const std::size_t i : {std::size_t{0}, std::size_t{1}}) {
    const auto& c = spec.poses[i];
    const auto k = g4motion::kinematics(motion, c.t, spec.reference_point);
    EXPECT_LE((k.position - c.pose.transform_point(spec.reference_point)).norm(),
              1e-12 * (1 + k.position.norm()))
        << i;
    EXPECT_LE(relative(k.velocity, c.twist->velocity), 1e-12) << i;
    EXPECT_LE(relative(k.angular_velocity_world, c.twist->angular_velocity), 1e-12) << i;
    EXPECT_LE(relative(k.acceleration, c.rate->acceleration), 1e-9) << i;
    EXPECT_LE(relative(k.angular_acceleration_world, c.rate->angular_acceleration), 1e-9) << i;
  }
  // A degree below the count is invalid input at /degree naming the degree needed.
  Json j = with_accelerations();
  j["degree"] = 4;
  try {
    (void)g4motion::app::solve(g4motion::io::parse_spec(j));
    FAIL() << "degree 4 accepted for 6 constraints";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/degree");
    EXPECT_EQ(e.status(), ExitStatus::invalid_input);
    EXPECT_NE(std::string(e.what()).find("(degree 5)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("accelerations"), std::string::npos) << e.what();
  }
}

TEST(Spec, AnInfeasibleAccelerationIsUnmetAtItsPose) {
  // An end angular acceleration far beyond what degree 5 can turn (|B_r| >= 1,
  // end_construction.hpp): status 3 at the pose's angular_acceleration, with a degree that works.
  Json j = with_accelerations();
  j["degree"] = 5;
  j["poses"][1]["angular_acceleration"] = {300, 0, 0};
  try {
    (void)g4motion::app::solve(g4motion::io::parse_spec(j));
    FAIL() << "an angular acceleration of 300 met at degree 5";
  } catch (const UnmetConstraintError& e) {
    EXPECT_EQ(e.status(), ExitStatus::unmet_constraints);
    EXPECT_EQ(e.pointer(), "/poses/1/angular_acceleration");
    EXPECT_NE(std::string(e.what()).find("use degree"), std::string::npos) << e.what();
  }
  // Without the degree, the smallest one that works is chosen and meets it.
  j.erase("degree");
  const g4motion::io::SolveSpec spec = g4motion::io::parse_spec(j);
  const g4motion::io::MotionFile m = g4motion::app::solve(spec);
  EXPECT_GT(m.degree, 5);
  const g4motion::BezierMotion<double> motion(m.control_poses, m.t0, m.t1);
  const auto k = g4motion::kinematics(motion, 1.0, spec.reference_point);
  EXPECT_LE(relative(k.angular_acceleration_world, V(300, 0, 0)), 1e-9);
}

TEST(Json, ParseErrorsAreLocatedByPointer) {
  using g4motion::io::parse_json;
  try {
    parse_json(R"({"a": [1, {"b/c": 1e999}]})");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/a/1/b~1c");
  }
  try {
    parse_json("{\"a\": ");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "");
    EXPECT_NE(std::string(e.what()).find("(document): malformed JSON"), std::string::npos)
        << e.what();
  }
  std::string deep;
  for (int i = 0; i <= g4motion::io::kMaxJsonDepth; ++i) deep += "[";
  EXPECT_THROW(parse_json(deep), InputError);
  EXPECT_EQ(g4motion::io::read_vector3(Json::parse("[1, 2, 3]"), "/v"), V(1, 2, 3));
  try {
    g4motion::io::read_vector3(Json::parse("[1, \"x\", 3]"), "/v");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/v/1");
  }
}

}  // namespace
