// Dual-quaternion linear blending is not a separate comparison method: blending the control poses
// with Bernstein weights, normalized as Kavan et al. do (divide by |q_real|, read the translation
// from the vector part of 2·dual·real*), is the same rigid motion as the G4 Bézier motion on the
// same control poses — the even subalgebra of G4 is the dual quaternions, and the additive Bézier
// combination (eqs. (5)–(6)) is linear in the coefficients. The dual quaternions here are built
// independently from each pose's rotation matrix and translation (only the sign of each real part
// is taken from the pose, as blending needs consistent signs).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "g4motion/motion/bezier.hpp"
#include "support/random.hpp"

namespace {

using g4motion::BezierMotion;
using g4motion::Pose;
using V = g4motion::Vector3<double>;
using Q = Eigen::Quaterniond;

struct Dq {
  Q real, dual;
};

Q scaled(const Q& q, double s) { return Q(q.w() * s, q.x() * s, q.y() * s, q.z() * s); }
Q sum(const Q& a, const Q& b) {
  return Q(a.w() + b.w(), a.x() + b.x(), a.y() + b.y(), a.z() + b.z());
}

Dq dual_quaternion_of(const Pose<double>& pose) {
  Q r(pose.rotation_matrix());
  if (r.dot(pose.to_quaternion_translation().rotation) < 0) r = scaled(r, -1);
  const V t = pose.translation_part();
  return {r, scaled(Q(0, t.x(), t.y(), t.z()) * r, 0.5)};
}

V blend_transform(const std::vector<Dq>& dq, double u, const V& x) {
  const int n = static_cast<int>(dq.size()) - 1;
  Dq b{Q(0, 0, 0, 0), Q(0, 0, 0, 0)};
  for (int i = 0; i <= n; ++i) {
    const double w = g4motion::bernstein(n, i, u);
    b.real = sum(b.real, scaled(dq[static_cast<std::size_t>(i)].real, w));
    b.dual = sum(b.dual, scaled(dq[static_cast<std::size_t>(i)].dual, w));
  }
  const double norm = b.real.norm();
  const Q r = scaled(b.real, 1 / norm), d = scaled(b.dual, 1 / norm);
  const Q t = scaled(d * r.conjugate(), 2);
  return r * x + V(t.x(), t.y(), t.z());
}

TEST(DualQuaternionBlend, IsTheG4BezierMotion) {
  g4motion::test::Rng rng(88);
  double worst = 0, moved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 6;
    const std::vector<Pose<double>> poses = g4motion::test::random_poses(rng, n + 1);
    std::vector<Dq> dq;
    for (const auto& p : poses) dq.push_back(dual_quaternion_of(p));
    const BezierMotion<double> bezier(poses, 0.0, 1.0);
    for (int k = 0; k <= 10; ++k) {
      const double u = k / 10.0;
      for (int j = 0; j < 3; ++j) {
        const V x = g4motion::test::random_vector(rng, 2.0);
        const V g4 = bezier.evaluate(u).transform_point(x);
        const V dlb = blend_transform(dq, u, x);
        worst = std::max(worst, (g4 - dlb).norm() / (1 + g4.norm()));
        moved = std::max(moved, (g4 - poses.front().transform_point(x)).norm());
      }
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(moved, 1.0);  // the motions do move: the comparison is not between two identities
}

TEST(DualQuaternionBlend, DiffersFromTheBlendWithoutTheDualPart) {
  // The agreement above needs the dual parts: blending the rotations alone and the translations
  // linearly (a product motion) is a different rigid motion.
  g4motion::test::Rng rng(5);
  const std::vector<Pose<double>> poses = g4motion::test::random_poses(rng, 4);
  const BezierMotion<double> bezier(poses, 0.0, 1.0);
  std::vector<Dq> dq;
  for (const auto& p : poses) dq.push_back(dual_quaternion_of(p));
  double differs = 0;
  for (int k = 1; k < 10; ++k) {
    const double u = k / 10.0;
    V t = V::Zero();
    for (int i = 0; i < 4; ++i)
      t += g4motion::bernstein(3, i, u) * poses[static_cast<std::size_t>(i)].translation_part();
    differs = std::max(differs, (bezier.evaluate(u).translation_part() - t).norm());
  }
  EXPECT_GT(differs, 1e-3);
}

}  // namespace
