// slerp_same_poses, the paper's own comparison (Section 3): the slerp tableau on the G4 Bézier
// control poses passes through the end poses and misses the end velocities and, on examples 2 and
// 3, the mid pose (README: by up to 0.45 / 0.058 / 0.18); it does not claim to meet the
// constraints.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "g4motion/experiments/compare.hpp"
#include "g4motion/io/files.hpp"
#include "g4motion/io/spec.hpp"

namespace g4motion::experiments {
namespace {

std::string source_dir() {
  if (const char* dir = std::getenv("G4MOTION_SOURCE_DIR")) return dir;
  const std::string f = __FILE__;
  return f.substr(0, f.rfind("/tests/"));
}

CompareProblem example_problem(const std::string& example) {
  static const io::Json doc =
      io::parse_spec_text(io::read_text_file(source_dir() + "/papers/mullineux2018/examples.json"));
  const io::Json& ex = doc["examples"][example];
  const io::Json spec{{"reference_point", ex["reference_point"]}, {"poses", ex["poses"]}};
  return problem_from_spec(io::parse_spec(spec), example);
}

class SlerpSamePoses : public ::testing::TestWithParam<const char*> {};

TEST_P(SlerpSamePoses, MissesTheEndVelocitiesAndTheMidPoses) {
  const Method& slerp = find_method("slerp_same_poses");
  EXPECT_FALSE(slerp.claims(MethodProperty::meets_constraints));
  const CompareProblem p = example_problem(GetParam());
  const MethodRow row = compare_problem(p, {slerp.name}).rows.at(0);
  ASSERT_TRUE(row.ok) << row.reason;
  EXPECT_FALSE(row.meets_constraints);
  EXPECT_GT(row.residual_velocity, 1e-3);
  if (p.problem.poses.size() == 2) {
    EXPECT_LT(row.residual_position, 1e-9);
  } else {
    EXPECT_GT(row.residual_position, 1e-3);
  }
  const AnyMotion m = slerp.construct(p).motion;
  const Vector3<double>& r = p.problem.reference_point;
  for (const auto* c : {&p.problem.poses.front(), &p.problem.poses.back()})
    EXPECT_LT(rotation_angle_between_poses(m.evaluate(c->t), c->pose) +
                  (m.evaluate(c->t).transform_point(r) - c->pose.transform_point(r)).norm(),
              1e-9);
}

INSTANTIATE_TEST_SUITE_P(Paper, SlerpSamePoses,
                         ::testing::Values("example1", "example2", "example3"));

}  // namespace
}  // namespace g4motion::experiments
