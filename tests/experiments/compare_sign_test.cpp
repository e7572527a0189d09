// Every figure a comparison prints is the same for the same rigid-body problem however its poses'
// signs are written: compare_problem on a problem and on the same problem with some poses negated
// (the 150°/510° example of two turns about z, the paper's examples, seeded suite problems) gives
// the same metrics for every default method, to 1e-9 relative; spec runs record their rule (the
// spec's "sign_rule", least_energy by default) and run.json says which.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "g4motion/experiments/compare.hpp"
#include "g4motion/experiments/compare_output.hpp"
#include "g4motion/experiments/compare_suite.hpp"
#include "g4motion/fitting/sign_rule.hpp"
#include "g4motion/io/spec.hpp"

namespace g4motion::experiments {
namespace {

using io::Json;

CompareProblem spec_problem(double degrees, const char* rule = nullptr) {
  Json j = Json::parse(R"({"angle_unit": "deg", "poses": [
    {"t": 0, "position": [0,0,0], "axis": [0,0,1], "angle": 0, "velocity": [0,0,0], "angular_velocity": [0,0,-171.88733853924697]},
    {"t": 1, "position": [0,0,0], "axis": [0,0,1], "angle": 150, "velocity": [0,0,0], "angular_velocity": [0,0,-171.88733853924697]}]})");
  j["poses"][1]["angle"] = degrees;
  if (rule) j["sign_rule"] = rule;
  return problem_from_spec(io::parse_spec(j), "long_way");
}

void expect_same_rows(const ProblemResult& a, const ProblemResult& b, const std::string& what) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  const auto close = [](double x, double y) { return std::abs(x - y) <= 1e-9 * (1 + std::abs(x)); };
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    const MethodRow &x = a.rows[i], &y = b.rows[i];
    ASSERT_EQ(x.ok, y.ok) << what << " " << x.method << ": " << x.reason << " / " << y.reason;
    if (!x.ok) continue;
    EXPECT_TRUE(close(x.energy_acc, y.energy_acc)) << what << " " << x.method << ": " << x.energy_acc << " vs " << y.energy_acc;
    EXPECT_TRUE(close(x.energy_swept, y.energy_swept)) << what << " " << x.method;
    EXPECT_TRUE(close(x.max_speed, y.max_speed)) << what << " " << x.method;
    EXPECT_TRUE(close(x.max_angular_speed, y.max_angular_speed)) << what << " " << x.method;
    EXPECT_TRUE(close(x.path_length, y.path_length)) << what << " " << x.method;
    EXPECT_EQ(x.meets_constraints, y.meets_constraints) << what << " " << x.method;
  }
}

TEST(CompareSigns, TheLongWayExampleGivesTheSameRowsWrittenWith150Or510Degrees) {
  const ProblemResult a = compare_problem(spec_problem(150), default_methods());
  const ProblemResult b = compare_problem(spec_problem(510), default_methods());
  expect_same_rows(a, b, "150/510");
  // The velocities ask for the turn of −210°: the G4 Bézier's energy is that of the short way
  // round in that direction (the given signs of 150° would cost about a hundred times more).
  const ProblemResult given = compare_problem(spec_problem(150, "given"), {"g4_bezier"});
  EXPECT_GT(given.rows[0].energy_acc, 20 * a.rows[0].energy_acc);
  const ProblemResult given510 = compare_problem(spec_problem(510, "given"), {"g4_bezier"});
  EXPECT_NEAR(given510.rows[0].energy_acc, a.rows[0].energy_acc, 1e-9 * a.rows[0].energy_acc);
}

TEST(CompareSigns, SuiteProblemsWithNegatedPosesGiveTheSameRows) {
  for (std::size_t i = 0; i < 12; ++i) {
    const CompareProblem p = draw_problem(1, i);
    CompareProblem q = p;
    for (std::size_t k = 0; k < q.problem.poses.size(); ++k)
      if ((i + k) % 2 == 1) q.problem.poses[k].pose = -q.problem.poses[k].pose;
    expect_same_rows(compare_problem(p, default_methods()), compare_problem(q, default_methods()),
                     "suite " + std::to_string(i));
  }
}

TEST(CompareSigns, TheRuleComesFromTheSpecAndRunJsonRecordsIt) {
  EXPECT_EQ(spec_problem(150).sign_rule, fitting::PoseSignRule::least_energy);
  EXPECT_EQ(spec_problem(150, "continuous").sign_rule, fitting::PoseSignRule::continuous);
  EXPECT_EQ(sign_rules_of({spec_problem(150), spec_problem(510)}), Json("least_energy"));
  CompareProblem other = spec_problem(150, "given");
  other.name = "other";
  const Json mixed = sign_rules_of({spec_problem(150), other});
  EXPECT_EQ(mixed, Json::parse(R"({"long_way": "least_energy", "other": "given"})"));
}

}  // namespace
}  // namespace g4motion::experiments
