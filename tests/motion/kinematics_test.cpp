// Kinematics from exact derivatives: a screw motion with known velocities, point velocity and
// acceleration against finite differences (with the expected order), the Section 6 procedure,
// angular accelerations, the body/world relation, degenerate-weight detection.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/bspline.hpp"
#include "g4motion/motion/finite_difference.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/slerp.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using test::max_abs_diff;
using P = Pose<double>;
using V = Vector3<double>;

TEST(Kinematics, ScrewMotionHasKnownVelocities) {
  // Slerp from the identity to a screw about the z axis: θ = 1.2 rad, advance d = 0.7, over [0, 2]:
  // Ω = (0, 0, θ/2), origin velocity (0, 0, d/2), point (1,0,0) velocity Ω × p + (0,0,d/2).
  const double th = 1.2, d = 0.7;
  const P g = P::rotation(V(0, 0, 1), th) * P::translation(V(0, 0, d));
  const SlerpMotion<double> m({P(), g}, 0.0, 2.0);
  for (double t : {0.0, 0.5, 1.3, 2.0}) {
    const auto k = kinematics(m, t, V(1, 0, 0));
    const double phi = th * t / 2;
    EXPECT_LT((k.position - V(std::cos(phi), std::sin(phi), d * t / 2)).norm(), 1e-13);
    EXPECT_LT((k.angular_velocity_world - V(0, 0, th / 2)).norm(), 1e-13);
    EXPECT_LT((k.angular_velocity_body - V(0, 0, th / 2)).norm(), 1e-13);
    EXPECT_LT((k.velocity - V(-std::sin(phi) * th / 2, std::cos(phi) * th / 2, d / 2)).norm(),
              1e-13);
    EXPECT_LT((k.acceleration - V(-std::cos(phi), -std::sin(phi), 0) * (th * th / 4)).norm(),
              1e-12);
    EXPECT_LT(k.angular_acceleration_world.norm(), 1e-13);
    EXPECT_NEAR(k.axis_angle.angle, phi, 1e-13);
    EXPECT_NEAR(k.norm.scalar, 1.0, 1e-14);
    EXPECT_FALSE(k.degenerate);
  }
  EXPECT_FALSE(kinematics(m, 0.0).axis_angle.axis_defined);  // identity: axis undefined
}

template <class Motion>
void check_against_fd(const Motion& m, const char* name) {
  const V x(0.3, -1.1, 0.8);
  double worst_v = 0, worst_a = 0, worst_w = 0, worst_al = 0;
  for (double t : {0.15, 0.5, 0.85}) {
    const auto k = kinematics(m, t, x);
    // Velocity: central O(h²) and forward O(h) error ratios.
    const auto pos = [&](double s) -> V { return m.evaluate(s).transform_point(x); };
    const double c1 =
        (finite_difference(pos, t, 1e-2, FiniteDifference::kCentral) - k.velocity).norm();
    const double c2 =
        (finite_difference(pos, t, 5e-3, FiniteDifference::kCentral) - k.velocity).norm();
    EXPECT_NEAR(c1 / c2, 4.0, 0.3) << name << " t=" << t;
    const double f1 =
        (finite_difference(pos, t, 1e-2, FiniteDifference::kForwardThreePoint) - k.velocity).norm();
    const double f2 =
        (finite_difference(pos, t, 5e-3, FiniteDifference::kForwardThreePoint) - k.velocity).norm();
    EXPECT_NEAR(f1 / f2, 4.0, 0.4) << name << " t=" << t;
    const double b1 =
        (finite_difference(pos, t, 1e-2, FiniteDifference::kBackward) - k.velocity).norm();
    const double b2 =
        (finite_difference(pos, t, 5e-3, FiniteDifference::kBackward) - k.velocity).norm();
    EXPECT_NEAR(b1 / b2, 2.0, 0.15) << name << " t=" << t;
    worst_v = std::max(
        worst_v, (finite_difference(pos, t, 1e-5, FiniteDifference::kCentral) - k.velocity).norm());
    worst_a = std::max(worst_a, (second_difference(pos, t, 1e-4) - k.acceleration).norm() /
                                    std::max(1.0, k.acceleration.norm()));
    // Ω by the paper's Section 6 procedure (four point velocities), central, h = 1e-5.
    const auto rates = fd_rates_section6(m, t, 1e-5, FiniteDifference::kCentral);
    worst_w = std::max(worst_w, (rates.angular_velocity - k.angular_velocity_world).norm());
    EXPECT_LT((rates.velocity - kinematics(m, t).velocity).norm(), 1e-7);
    // Body Ω = Rᵀ Ω_world.
    EXPECT_LT(
        (k.pose.rotation_matrix().transpose() * k.angular_velocity_world - k.angular_velocity_body)
            .norm(),
        1e-12);
    // α by central differences of the exact Ω.
    const auto om = [&](double s) -> V { return kinematics(m, s).angular_velocity_world; };
    const auto omb = [&](double s) -> V { return kinematics(m, s).angular_velocity_body; };
    worst_al = std::max(worst_al, (finite_difference(om, t, 1e-5, FiniteDifference::kCentral) -
                                   k.angular_acceleration_world)
                                      .norm());
    worst_al = std::max(worst_al, (finite_difference(omb, t, 1e-5, FiniteDifference::kCentral) -
                                   k.angular_acceleration_body)
                                      .norm());
  }
  EXPECT_LT(worst_v, 1e-7) << name;
  EXPECT_LT(worst_a, 1e-5) << name;
  EXPECT_LT(worst_w, 1e-7) << name;
  EXPECT_LT(worst_al, 1e-6) << name;
  std::cout << "[ kinematics ] " << name << ": |v − central FD(1e-5)| " << worst_v
            << ", rel |a − 2nd diff(1e-4)| " << worst_a << ", |Ω − Section-6 FD| " << worst_w
            << ", |α − FD| " << worst_al << "\n";
}

TEST(Kinematics, ExactAgainstFiniteDifferences) {
  test::Rng rng(31);
  check_against_fd(BezierMotion<double>(test::random_poses(rng, 5, true)),
                   "bezier n4 (non-unit poses)");
  check_against_fd(BSplineMotion<double>::clamped_uniform(test::random_poses(rng, 6, true), 3),
                   "bspline d3");
  check_against_fd(SlerpMotion<double>(test::random_poses(rng, 4, true)), "slerp n3");
}

TEST(Kinematics, PaperStepOneThousandthOneSidedIsFirstOrder) {
  // Section 6 used h = 0.001; at the ends only one-sided differences are available.
  test::Rng rng(32);
  const BezierMotion<double> m(test::random_poses(rng, 4));
  const auto k0 = kinematics(m, 0.0);
  const auto fwd = fd_rates_section6(m, 0.0, 1e-3, FiniteDifference::kForward);
  const auto f3 = fd_rates_section6(m, 0.0, 1e-3, FiniteDifference::kForwardThreePoint);
  const double e_fwd = (fwd.velocity - k0.velocity).norm(),
               e_f3 = (f3.velocity - k0.velocity).norm();
  EXPECT_LT(e_f3, e_fwd);
  EXPECT_LT(e_f3, 1e-3 * std::max(1.0, k0.velocity.norm()));
  std::cout << "[ kinematics ] at t=0, h=0.001: |v error| forward " << e_fwd << ", three-point "
            << e_f3 << "; |Ω error| forward "
            << (fwd.angular_velocity - k0.angular_velocity_world).norm() << ", three-point "
            << (f3.angular_velocity - k0.angular_velocity_world).norm() << "\n";
}

TEST(Kinematics, DegenerateWeightIsDetected) {
  // S and −S are the same pose, but the additive motion between them passes through 0 at t = ½.
  const P s = P::from_position_axis_angle(V(1, 2, 3), V(0, 1, 0), 0.8);
  const BezierMotion<double> m({s, -s}, 0.0, 4.0);
  const auto k = kinematics(m, 2.0);
  EXPECT_TRUE(k.degenerate);
  EXPECT_EQ(k.relative_norm, 0.0);
  EXPECT_FALSE(kinematics(m, 1.0).degenerate);
  EXPECT_NEAR(kinematics(m, 1.0).relative_norm, 0.25, 1e-14);  // (1 − 2u)² at u = ¼
  const auto w = minimum_norm(m);
  EXPECT_NEAR(w.t, 2.0, 1e-6);
  EXPECT_LT(w.relative_norm, 1e-12);
  test::Rng rng(33);
  EXPECT_GT(minimum_norm(BezierMotion<double>(test::random_poses(rng, 4))).relative_norm, 1e-3);
}

}  // namespace
}  // namespace g4motion
