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
  // Degrees become radians and the axis is normalized: 90° about x. The position (1, 2, 3) is the
  // reference point's; 90° about x leaves the reference point (1, 0, 0) where it is, so the body
  // origin goes to (0, 2, 3).
  const Pose<double> expected =
      Pose<double>::from_position_axis_angle(V(0, 2, 3), V(1, 0, 0), std::numbers::pi / 2);
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(s.poses[1].pose[k], expected[k], 1e-15) << k;
  EXPECT_FALSE(s.sign_rule.has_value());
}

// Every angular quantity is in the spec's angle_unit: the same spec written in degrees and in
// radians reads as the same constraints and solves to the same motion.
TEST(Spec, AngleUnitAppliesToEveryAngularQuantity) {
  const auto spec = [](double unit, const char* name) {
    Json j = Json::parse(R"({"reference_point": [0.2, 0, 0.1], "poses": [
      {"t": 0, "position": [0, 0, 0], "axis": [0, 0, 1], "angle": 0, "velocity": [1, 0, 0],
       "angular_velocity": [0, 0, 0], "acceleration": [0, 0, 0], "angular_acceleration": [0, 0, 0]},
      {"t": 1, "position": [1, 1, 0], "axis": [0, 1, 1], "angle": 0},
      {"t": 2, "position": [2, 0, 1], "axis": [1, 0, 0], "angle": 0, "velocity": [1, 0, 0],
       "angular_velocity": [0, 0, 0]}]})");
    j["angle_unit"] = name;
    j["poses"][0]["angular_velocity"] = {10 * unit, 0, -20 * unit};
    j["poses"][0]["angular_acceleration"] = {0, 15 * unit, 5 * unit};
    j["poses"][1]["angle"] = 75 * unit;
    j["poses"][2]["angle"] = -40 * unit;
    j["poses"][2]["angular_velocity"] = {0, 30 * unit, 0};
    return j;
  };
  const double deg = std::numbers::pi / 180;
  const g4motion::io::SolveSpec d = g4motion::io::parse_spec(spec(1, "deg"));
  const g4motion::io::SolveSpec r = g4motion::io::parse_spec(spec(deg, "rad"));
  ASSERT_EQ(d.poses.size(), r.poses.size());
  for (std::size_t i = 0; i < d.poses.size(); ++i) {
    for (int k = 0; k < 8; ++k) EXPECT_NEAR(d.poses[i].pose[k], r.poses[i].pose[k], 1e-15) << i;
    ASSERT_EQ(d.poses[i].twist.has_value(), r.poses[i].twist.has_value());
    if (d.poses[i].twist) {
      EXPECT_LT((d.poses[i].twist->angular_velocity - r.poses[i].twist->angular_velocity).norm(), 1e-15) << i;
    }
    if (d.poses[i].rate) {
      EXPECT_LT((d.poses[i].rate->angular_acceleration - r.poses[i].rate->angular_acceleration).norm(), 1e-15) << i;
    }
  }
  EXPECT_NEAR(d.poses[0].twist->angular_velocity.z(), -20 * deg, 1e-16);  // 20°/t, not 20 rad/t
  const g4motion::io::MotionFile md = g4motion::app::solve(d), mr = g4motion::app::solve(r);
  EXPECT_EQ(md.degree, mr.degree);
  ASSERT_EQ(md.control_poses.size(), mr.control_poses.size());
  for (std::size_t i = 0; i < md.control_poses.size(); ++i)
    for (int k = 0; k < 8; ++k) EXPECT_NEAR(md.control_poses[i][k], mr.control_poses[i][k], 1e-12) << i;
}

// "position" is the world position of the reference point: with the reference point off the body
// origin, the solved motion puts that point at the given position; with it at the origin the pose
// is R(a, γ)T(position), the paper's.
TEST(Spec, PositionIsWhereTheReferencePointGoes) {
  const Json j = Json::parse(R"({"angle_unit": "deg", "reference_point": [0, 0, 0.1], "poses": [
    {"t": 0, "position": [0.5, 0, 0.3], "axis": [0, 1, 0], "angle": 60, "velocity": [0, 0, 1],
     "angular_velocity": [0, 10, 0]},
    {"t": 1, "position": [1, 0.5, 0.2], "axis": [1, 1, 0], "angle": -35},
    {"t": 2, "position": [1.5, 0, 0], "axis": [0, 0, 1], "angle": 120, "velocity": [1, 0, 0],
     "angular_velocity": [0, 0, 0]}]})");
  const g4motion::io::SolveSpec s = g4motion::io::parse_spec(j);
  const g4motion::io::MotionFile file = g4motion::app::solve(s);
  const g4motion::BezierMotion<double> m(file.control_poses, file.t0, file.t1);
  for (std::size_t i = 0; i < s.poses.size(); ++i) {
    const V want(j["poses"][i]["position"][0].get<double>(), j["poses"][i]["position"][1].get<double>(),
                 j["poses"][i]["position"][2].get<double>());
    EXPECT_LT((s.poses[i].pose.transform_point(s.reference_point) - want).norm(), 1e-15) << i;
    EXPECT_LT((m.evaluate(s.poses[i].t).transform_point(s.reference_point) - want).norm(), 1e-12) << i;
  }
  // 60° about y takes (0, 0, 0.1) to 0.1·(sin 60°, 0, cos 60°): the body origin is below it.
  const V origin = s.poses[0].pose.transform_point(V::Zero());
  EXPECT_LT((origin - V(0.5 - 0.1 * std::sqrt(3.0) / 2, 0, 0.3 - 0.05)).norm(), 1e-15);
  // The reference point at the origin: the paper's pose, bit for bit.
  Json at_origin = j;
  at_origin["reference_point"] = {0, 0, 0};
  const g4motion::io::SolveSpec o = g4motion::io::parse_spec(at_origin);
  EXPECT_EQ(o.poses[0].pose, Pose<double>::from_position_axis_angle(V(0.5, 0, 0.3), V(0, 1, 0), std::numbers::pi / 3));
}

TEST(Spec, SignRuleIsReadByName) {
  Json j = two_poses();
  j["sign_rule"] = "least_energy";
  EXPECT_EQ(g4motion::io::parse_spec(j).sign_rule, g4motion::fitting::PoseSignRule::least_energy);
  j["sign_rule"] = "continuous";
  EXPECT_EQ(g4motion::io::parse_spec(j).sign_rule, g4motion::fitting::PoseSignRule::continuous);
  for (const Json& bad : {Json("shortest"), Json(1)}) {
    j["sign_rule"] = bad;
    EXPECT_EQ(pointer_of_error(j), "/sign_rule");
  }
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
  // 6000°/t ≈ 105 rad/t (the spec is in degrees): far beyond the feasibility bound 2n/(t1 − t0).
  j["poses"][0]["angular_velocity"] = {6000, 0, 0};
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
