// The public functions of algebra and motion take what Eigen users write: an Eigen expression
// (Vector3d::Zero(), a + b, 2 * a, r1 * r2) wherever a vector or matrix is expected. The scalar
// type comes from the other arguments (the vector parameters do not take part in deduction), or,
// for the functions of one vector, from the expression. Each call must compile (the
// static_asserts) and give the value, bit for bit, of the same call on the evaluated vector.
#include <gtest/gtest.h>

#include <random>

#include "g4motion/algebra/multivector.hpp"
#include "g4motion/algebra/pose.hpp"
#include "g4motion/algebra/quaternion.hpp"
#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/finite_difference.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/metrics.hpp"
#include "g4motion/motion/path_metrics.hpp"
#include "g4motion/motion/point_trajectory.hpp"
#include "g4motion/motion/slerp.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using P = Pose<double>;
using V = Vector3<double>;
using M3 = Matrix3<double>;

// The calls the header comments promise, as requirements on the argument types alone.
template <class Mo>
concept TakesExpressions = requires(const Mo& m, const V& a, const V& b, const P& s) {
  kinematics(m, 0.5, Eigen::Vector3d::Zero());
  kinematics(m, 0.5, a + b);
  kinematics_from_derivatives(0.5, m.evaluate_with_derivatives(0.5), 2.0 * a, 1);
  point_velocity(s, s, a - b);
  point_acceleration(s, s, s, Eigen::Vector3d::UnitX());
  fd_point_velocity(m, 0.5, a + b, 1e-3, FiniteDifference::kCentral);
  body_point_at(m, 0.5, a + b);
  path_length(m, Eigen::Vector3d::Zero(), 0.0, 1.0);
  max_path_deviation(m, m, a + b, 0.0, 1.0);
  sampled_paths(m, a * 2.0, 0.0, 1.0);
  max_speed(m, a + b);
  normalized_axis(a + b);
  pure_quaternion(a + b);
  rotation_angle_between(s.rotation_matrix() * s.rotation_matrix(), M3::Identity());
};
static_assert(TakesExpressions<BezierMotion<double>>);
static_assert(TakesExpressions<SlerpMotion<double>>);
static_assert(requires(const BezierMotion<double>& m, const V& a) { point_trajectory(m, a + a); });

TEST(ExpressionArguments, GiveTheValuesOfTheEvaluatedVectors) {
  std::mt19937_64 rng(2024);
  const BezierMotion<double> m(test::random_poses(rng, 5));
  const V a = test::random_vector<double>(rng), b = test::random_vector<double>(rng);
  const V sum = a + b;
  for (double t : {0.0, 0.37, 1.0}) {
    const Kinematics<double> k0 = kinematics(m, t, Eigen::Vector3d::Zero());
    const Kinematics<double> z = kinematics(m, t, V(0, 0, 0));
    EXPECT_EQ(k0.position, z.position);
    EXPECT_EQ(k0.velocity, z.velocity);
    EXPECT_EQ(k0.acceleration, z.acceleration);
    const Kinematics<double> ke = kinematics(m, t, a + b);
    const Kinematics<double> kv = kinematics(m, t, sum);
    EXPECT_EQ(ke.body_point, sum);
    EXPECT_EQ(ke.position, kv.position);
    EXPECT_EQ(ke.velocity, kv.velocity);
    EXPECT_EQ(ke.acceleration, kv.acceleration);
    EXPECT_EQ(ke.angular_velocity_world, kv.angular_velocity_world);
    const PoseDerivatives<double> d = m.evaluate_with_derivatives(t);
    EXPECT_EQ(point_velocity(d.pose, d.first, a + b), point_velocity(d.pose, d.first, sum));
    EXPECT_EQ(point_acceleration(d.pose, d.first, d.second, a + b),
              point_acceleration(d.pose, d.first, d.second, sum));
    EXPECT_EQ(body_point_at(m, t, a + b), body_point_at(m, t, sum));
  }
  EXPECT_EQ(path_length(m, a + b, 0.0, 1.0), path_length(m, sum, 0.0, 1.0));
  EXPECT_EQ(max_speed(m, a + b).value, max_speed(m, sum).value);
  EXPECT_EQ(normalized_axis(a + b), normalized_axis(sum));
  const Quaternion<double> q = pure_quaternion(a + b), qv = pure_quaternion(sum);
  EXPECT_EQ(q.x, qv.x);
  EXPECT_EQ(q.y, qv.y);
  EXPECT_EQ(q.z, qv.z);
  const P s = m.evaluate(0.4);
  const M3 r = s.rotation_matrix(), r2 = r * r;
  EXPECT_EQ(rotation_angle_between(r * r, M3::Identity()),
            rotation_angle_between(r2, M3::Identity()));
  EXPECT_EQ(point_trajectory(m, a + b).evaluate(0.3), point_trajectory(m, sum).evaluate(0.3));
}

}  // namespace
}  // namespace g4motion
