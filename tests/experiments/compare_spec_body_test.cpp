// The spec's optional "body" (io/spec.hpp), which `g4motion compare` weighs its metrics with: the
// box and inertia forms against Body's own constructors, the default, the JSON pointers of invalid
// bodies, and that `solve` ignores it (the same motion file with and without a body).
#include <gtest/gtest.h>

#include <string>

#include "g4motion/app/solve.hpp"
#include "g4motion/experiments/compare.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/motion_file.hpp"
#include "g4motion/io/spec.hpp"

namespace g4motion::io {
namespace {

Json base_spec() {
  return parse_spec_text(R"({"reference_point": [0.5, 0, 0], "poses": [
      {"t": 0, "position": [0, 0, 0], "axis": [0, 0, 1], "angle": 0,
       "velocity": [1, 0, 0], "angular_velocity": [0, 0, 1]},
      {"t": 1, "position": [2, 1, 0], "axis": [0, 0, 1], "angle": 0.5,
       "velocity": [1, 1, 0], "angular_velocity": [0, 0, 0.5]}]})");
}

std::string pointer_of(const Json& spec) {
  try {
    parse_spec(spec);
  } catch (const InputError& e) {
    return e.pointer() + " | " + e.message();
  }
  return "<none>";
}

TEST(SpecBody, DefaultIsTheUnitCubeAtTheReferencePoint) {
  const SolveSpec s = parse_spec(base_spec());
  EXPECT_FALSE(s.body.has_value());
  const Body b = body_or_default(s);
  EXPECT_EQ(b.mass, 1.0);
  EXPECT_EQ(b.centre, Vector3<double>(0.5, 0, 0));
  EXPECT_TRUE(b.inertia.isApprox(Matrix3<double>::Identity() / 6.0, 1e-15));
  EXPECT_EQ(experiments::problem_from_spec(s, "x").body.centre, b.centre);
}

TEST(SpecBody, BoxAndInertiaForms) {
  Json j = base_spec();
  j["body"] = parse_spec_text(R"({"box": [1, 2, 3], "mass": 12})");
  SolveSpec s = parse_spec(j);
  ASSERT_TRUE(s.body.has_value());
  // I = m/12 diag(b² + c², a² + c², a² + b²) = diag(13, 10, 5), centred at the reference point.
  EXPECT_TRUE(s.body->inertia.isApprox(Vector3<double>(13, 10, 5).asDiagonal().toDenseMatrix(), 1e-15));
  EXPECT_EQ(s.body->centre, Vector3<double>(0.5, 0, 0));
  EXPECT_EQ(s.body->mass, 12.0);

  j["body"] = parse_spec_text(R"({"box": [1, 1, 1], "centre": [0, 0, 1]})");
  s = parse_spec(j);
  EXPECT_EQ(s.body->mass, 1.0);
  EXPECT_EQ(s.body->centre, Vector3<double>(0, 0, 1));

  j["body"] = parse_spec_text(
      R"({"mass": 2, "inertia": [[2, 0.1, 0], [0.1, 3, 0], [0, 0, 4]], "centre": [1, 2, 3]})");
  s = parse_spec(j);
  EXPECT_EQ(s.body->inertia(0, 1), 0.1);
  EXPECT_EQ(s.body->inertia(2, 2), 4.0);
  EXPECT_EQ(s.body->centre, Vector3<double>(1, 2, 3));

  j["body"] = parse_spec_text(R"({"mass": 3})");  // a unit cube of that mass
  s = parse_spec(j);
  EXPECT_TRUE(s.body->inertia.isApprox(Matrix3<double>::Identity() * 0.5, 1e-15));
}

TEST(SpecBody, InvalidBodiesArePointedAt) {
  const auto with = [](const char* body) {
    Json j = base_spec();
    j["body"] = parse_spec_text(body);
    return pointer_of(j);
  };
  EXPECT_EQ(with(R"([1, 2])"), "/body | expected an object");
  EXPECT_EQ(with(R"({"colour": "red"})").substr(0, 13), "/body/colour ");
  EXPECT_EQ(with(R"({"box": [1, 1, 1], "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]})").substr(0, 14),
            "/body/inertia ");
  EXPECT_EQ(with(R"({"mass": 0})"), "/body/mass | Body: mass must be positive and finite, got 0");
  EXPECT_EQ(with(R"({"mass": "x"})").substr(0, 11), "/body/mass ");
  EXPECT_EQ(with(R"({"box": [1, -2, 1]})").substr(0, 13), "/body/box/1 |");
  EXPECT_EQ(with(R"({"box": [1, 2]})").substr(0, 10), "/body/box ");
  EXPECT_EQ(with(R"({"centre": [0, 0]})").substr(0, 13), "/body/centre ");
  EXPECT_EQ(with(R"({"inertia": [[1, 0, 0], [0, 1, 0]]})").substr(0, 14), "/body/inertia ");
  EXPECT_EQ(with(R"({"inertia": [[1, 0, 0], [0, 1, 0], [0, 0]]})").substr(0, 16), "/body/inertia/2 ");
  const std::string asym = with(R"({"inertia": [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]})");
  EXPECT_EQ(asym.substr(0, 16), "/body/inertia | ");
  EXPECT_NE(asym.find("symmetric"), std::string::npos) << asym;
  const std::string triangle = with(R"({"inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 5]]})");
  EXPECT_NE(triangle.find("triangle"), std::string::npos) << triangle;
  EXPECT_NE(with(R"({"inertia": [[-1, 0, 0], [0, 1, 0], [0, 0, 1]]})").find("positive definite"),
            std::string::npos);
}

TEST(SpecBody, SolveIgnoresTheBody) {
  Json j = base_spec();
  const std::string without = motion_file_text(app::solve(parse_spec(j)));
  j["body"] = parse_spec_text(R"({"box": [3, 1, 0.2], "mass": 7, "centre": [1, 1, 1]})");
  EXPECT_EQ(motion_file_text(app::solve(parse_spec(j))), without);
}

}  // namespace
}  // namespace g4motion::io
