// Tests of the fast 8-coefficient pose (algebra/pose.hpp) against independent computations:
// Eigen's Isometry3d / Quaternion arithmetic, finite differences, and the closed forms of
// papers/mullineux2018/conventions.md.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <ceres/jet.h>

#include "g4motion/algebra/pose.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using P = Pose<double>;
using V3 = Vector3<double>;

// Shared random inputs (tests/support/random.hpp), with this file's scales.
V3 random_vector(test::Rng& rng, double scale = 5.0) {
  return test::random_vector<double>(rng, scale);
}
using test::max_abs_diff;
using test::random_axis;
P random_pose(test::Rng& rng) { return test::random_pose<double>(rng, 5.0); }
/// A general (non-unit, Study-condition-violating) even element.
P random_element(test::Rng& rng) { return test::random_even_element<double>(rng, 2.0); }

TEST(Pose, RotationIsRightHandedAboutTheAxis) {
  // conventions.md: +90° about k takes i to j.
  const V3 image = P::rotation(V3::UnitZ(), M_PI / 2).transform_point(V3::UnitX());
  EXPECT_NEAR((image - V3::UnitY()).norm(), 0.0, 1e-15);
}

TEST(Pose, PositionAxisAngleMatchesTheClosedFormOfTheErrata) {
  // S = c + s b + ε e0 (c u − s a×u) + ε s (a·u) ω with u = r/2, b = a1 e23 + a2 e31 + a3 e12.
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const V3 r = random_vector(rng);
    const V3 a = random_axis(rng);
    const double g = std::uniform_real_distribution<double>(-6, 6)(rng);
    const P s = P::from_position_axis_angle(r, a, g);
    const double c = std::cos(g / 2), sn = std::sin(g / 2);
    const V3 u = r / 2;
    const V3 t = c * u - sn * a.cross(u);
    const std::array<double, 8> expected = {c, t.x(), t.y(), t.z(), sn * a.z(), -sn * a.y(),
                                            sn * a.x(), sn * a.dot(u)};
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(s[i], expected[i], 1e-14) << "coefficient " << i;
    // Rotate about the origin, then place the reference point at r.
    EXPECT_NEAR((s.transform_point(V3::Zero()) - r).norm(), 0.0, 1e-13);
    const V3 x = random_vector(rng);
    const V3 want = Eigen::AngleAxisd(g, a) * x + r;
    EXPECT_NEAR((s.transform_point(x) - want).norm(), 0.0, 1e-12);
  }
}

TEST(Pose, ProductComposesLeftFactorFirst) {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    const P a = random_pose(rng), b = random_pose(rng);
    const V3 x = random_vector(rng);
    EXPECT_NEAR(((a * b).transform_point(x) - b.transform_point(a.transform_point(x))).norm(), 0,
                1e-11);
    const Eigen::Isometry3d composed = b.to_isometry() * a.to_isometry();
    EXPECT_NEAR(((a * b).to_isometry().matrix() - composed.matrix()).norm(), 0, 1e-12);
  }
}

// Every product kernel this processor can run against the written-out product: exactly on all 64
// pairs of basis elements (which pins down every entry of the kernels' sign and permutation
// tables), and to rounding on random general elements.
TEST(Pose, EverySupportedProductKernelEqualsTheWrittenOutProduct) {
  for (const InstructionSet kernel :
       {InstructionSet::generic, InstructionSet::avx2_fma, InstructionSet::avx512}) {
    if (!instruction_set_supported(kernel)) continue;
    SCOPED_TRACE(instruction_set_name(kernel));
    for (int k = 0; k < 8; ++k) {
      for (int j = 0; j < 8; ++j) {
        P a = P::zero(), b = P::zero();
        a[k] = 1.0;
        b[j] = 1.0;
        EXPECT_EQ(max_abs_diff(P::product_with(kernel, a, b), P::product_generic(a, b)), 0.0)
            << "basis pair " << k << ", " << j;
      }
    }
    std::mt19937_64 rng(33);
    for (int trial = 0; trial < 1000; ++trial) {
      const P a = random_element(rng), b = random_element(rng);
      EXPECT_LT(max_abs_diff(P::product_with(kernel, a, b), P::product_generic(a, b)), 1e-14);
    }
  }
  // operator* uses the best supported kernel.
  const P a = P::from_position_axis_angle(V3(1, 2, 3), V3(0, 0.6, 0.8), 0.7);
  const P b = P::from_position_axis_angle(V3(-2, 0.5, 1), V3(1, 0, 0), -1.1);
  EXPECT_EQ(max_abs_diff(a * b, P::product_with(best_instruction_set(), a, b)), 0.0);
}

TEST(Pose, ProductIsAssociativeAndReverseIsAnAntiAutomorphism) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const P a = random_element(rng), b = random_element(rng), c = random_element(rng);
    EXPECT_LT(max_abs_diff((a * b) * c, a * (b * c)), 1e-13);
    EXPECT_LT(max_abs_diff((a * b).reverse(), b.reverse() * a.reverse()), 1e-14);
  }
}

TEST(Pose, ProductMatchesEigenDualQuaternionArithmetic) {
  // Independent: the common-convention dual quaternions multiplied with Eigen's quaternions,
  // Q_B Q_A = (r_B r_A, r_B d_A + d_B r_A), must equal the conversion of S_A S_B.
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 100; ++trial) {
    const P a = random_element(rng), b = random_element(rng);
    const DualQuaternion<double> qa = a.to_dual_quaternion(), qb = b.to_dual_quaternion();
    DualQuaternion<double> prod;
    prod.real = qb.real * qa.real;
    prod.dual.coeffs() = (qb.real * qa.dual).coeffs() + (qb.dual * qa.real).coeffs();
    EXPECT_LT(max_abs_diff(P::from_dual_quaternion(prod), a * b), 1e-13);
    EXPECT_LT(max_abs_diff(P::from_dual_quaternion(a.to_dual_quaternion()), a), 1e-15);
  }
}

TEST(Pose, UnitDualQuaternionMovesPointsLikeTheCommonConvention) {
  std::mt19937_64 rng(5);
  const P s = random_pose(rng);
  const DualQuaternion<double> dq = s.to_dual_quaternion();
  EXPECT_NEAR(dq.real.norm(), 1.0, 1e-14);
  // t = 2 d r*.
  const Eigen::Quaterniond t = dq.dual * dq.real.conjugate();
  EXPECT_NEAR(t.w(), 0.0, 1e-13);
  EXPECT_NEAR((2 * t.vec() - s.translation_part()).norm(), 0.0, 1e-12);
}

TEST(Pose, ConversionsRoundTrip) {
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 100; ++trial) {
    const P s = random_pose(rng);
    const P sign = s.scalar() < 0 ? -s : s;  // matrices do not see the sign of a pose
    auto canon = [](P x) { return x.scalar() < 0 ? -x : x; };
    EXPECT_LT(max_abs_diff(canon(P::from_isometry(s.to_isometry())), sign), 1e-12);
    EXPECT_LT(max_abs_diff(canon(P::from_matrix(s.to_matrix())), sign), 1e-12);
    const QuaternionTranslation<double> qt = s.to_quaternion_translation();
    EXPECT_LT(max_abs_diff(P::from_quaternion_translation(qt.rotation, qt.translation), s), 1e-13);
    const PositionAxisAngle<double> rag = s.to_position_axis_angle();
    EXPECT_TRUE(rag.axis_defined);
    EXPECT_GE(rag.angle, 0.0);
    EXPECT_LE(rag.angle, 2 * M_PI);
    EXPECT_LT(max_abs_diff(P::from_position_axis_angle(rag.position, rag.axis, rag.angle), s),
              1e-12);
    // Same rotation matrix as Eigen's.
    const Eigen::Matrix3d r = Eigen::Quaterniond(qt.rotation).toRotationMatrix();
    EXPECT_NEAR((r - s.rotation_matrix()).norm(), 0, 1e-13);
  }
}

TEST(Pose, NegativeAngleComesBackWithTheOppositeAxis) {
  const V3 a = V3(0.914, -0.304, 0.269).normalized();
  const P s = P::from_position_axis_angle(V3(10, 0, -20), a, -0.5585053606381855);
  const PositionAxisAngle<double> rag = s.to_position_axis_angle();
  EXPECT_NEAR(rag.angle, 0.5585053606381855, 1e-14);
  EXPECT_NEAR((rag.axis + a).norm(), 0.0, 1e-14);
  EXPECT_NEAR((rag.position - V3(10, 0, -20)).norm(), 0.0, 1e-13);
}

TEST(Pose, IdentityRotationHasUndefinedAxis) {
  const PositionAxisAngle<double> rag = P::translation(V3(1, 2, 3)).to_position_axis_angle();
  EXPECT_FALSE(rag.axis_defined);
  EXPECT_EQ(rag.angle, 0.0);
  EXPECT_EQ(rag.axis, V3::UnitZ());
  // Rotation through 2π: the pose −1 (a different pose of the same transform).
  const PositionAxisAngle<double> full = (-P::identity()).to_position_axis_angle();
  EXPECT_FALSE(full.axis_defined);
  EXPECT_NEAR(full.angle, 2 * M_PI, 1e-15);
}

TEST(Pose, FromMatrixRejectsNonRigidMatrices) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 2;
  EXPECT_THROW(P::from_matrix(m), std::invalid_argument);
  m = Eigen::Matrix4d::Identity();
  m(2, 2) = -1;  // a reflection
  EXPECT_THROW(P::from_matrix(m), std::invalid_argument);
  m = Eigen::Matrix4d::Identity();
  m(3, 0) = 0.5;  // projective row
  EXPECT_THROW(P::from_matrix(m), std::invalid_argument);
}

TEST(Pose, NormalizationAndPseudoscalarFactorsLeaveTheTransformUnchanged) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const P s = random_element(rng);
    const P n = s.normalized();
    EXPECT_NEAR(n.norm().scalar, 1.0, 1e-13);
    EXPECT_NEAR(n.norm().omega, 0.0, 1e-13);
    const V3 x = random_vector(rng);
    EXPECT_NEAR((n.transform_point(x) - s.transform_point(x)).norm(), 0, 1e-10);
    const P l = s * Pseudoscalar<double>{0.7, -1.9};
    EXPECT_NEAR((l.transform_point(x) - s.transform_point(x)).norm(), 0, 1e-10);
    // act() agrees with transform_point() after dividing by the weight.
    Eigen::Vector4d p;
    p << x, 1.0;
    const Eigen::Vector4d h = s.act(p);
    EXPECT_NEAR((h.head<3>() / h.w() - s.transform_point(x)).norm(), 0, 1e-10);
  }
  EXPECT_THROW(P::zero().normalized(), std::domain_error);
}

TEST(Pose, SandwichIsSymmetricAndItsWeightIsTheHalfAngleCosine) {
  // Lemma 2.4(ii): for unit U, V the weight of ½(ŪPV + V̄PU) is c·w(P), c = cos of half the
  // rotation angle of V Ū.
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 100; ++trial) {
    const P u = random_pose(rng), v = random_pose(rng);
    Eigen::Vector4d p;
    p << random_vector(rng), 1.7;
    const Eigen::Vector4d q1 = sandwich(u, p, v), q2 = sandwich(v, p, u);
    EXPECT_NEAR((q1 - q2).norm(), 0, 1e-12);
    EXPECT_NEAR(q1.w(), (v * u.reverse()).scalar() * 1.7, 1e-12);
  }
}

TEST(Pose, BatchedTransformEqualsPointwise) {
  std::mt19937_64 rng(9);
  const P s = random_element(rng);
  std::vector<V3> in(257), out(257);
  for (auto& x : in) x = random_vector(rng);
  transform_points<double>(s, in, out);
  for (std::size_t i = 0; i < in.size(); ++i)
    EXPECT_NEAR((out[i] - s.transform_point(in[i])).norm(), 0, 1e-11);
  std::vector<V3> short_out(3);
  EXPECT_THROW(transform_points<double>(s, in, short_out), std::invalid_argument);
}

TEST(Pose, ExpLogRoundTrip) {
  std::mt19937_64 rng(10);
  for (int trial = 0; trial < 200; ++trial) {
    const P s = random_pose(rng);
    const P l = log(s);
    EXPECT_NEAR(l.scalar(), 0.0, 1e-14);
    EXPECT_NEAR(l.omega(), 0.0, 1e-13);
    EXPECT_LT(max_abs_diff(exp(l), s), 1e-12);
    // General elements: exp(log S) = S.
    const P g = random_element(rng);
    EXPECT_LT(max_abs_diff(exp(log(g)), g), 1e-11);
  }
}

TEST(Pose, ExpOfABivectorIsTheScrewMotion) {
  // exp(−θ/2 n·(e23, e31, e12) ...) — check against the Taylor series Σ Bᵏ/k! summed directly.
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    P b = P::zero();
    const V3 r = random_vector(rng, 1.2), d = random_vector(rng, 2.0);
    b[P::kE23] = r.x(); b[P::kE13] = r.y(); b[P::kE12] = r.z();
    b[P::kE01] = d.x(); b[P::kE02] = d.y(); b[P::kE03] = d.z();
    P sum = P::identity(), term = P::identity();
    for (int k = 1; k < 60; ++k) {
      term = term * b / double(k);
      sum += term;
    }
    EXPECT_LT(max_abs_diff(exp(b), sum), 1e-12);
  }
}

TEST(Pose, SeriesBranchesAreContinuous) {
  // Around the switch to Taylor series at φ² = sqrt(machine epsilon).
  const double th = std::sqrt(std::numeric_limits<double>::epsilon());
  for (double f : {0.5, 0.999, 1.001, 2.0}) {
    P b = P::zero();
    b[P::kE12] = std::sqrt(th * f);
    b[P::kE01] = 0.3; b[P::kE02] = -0.7; b[P::kE03] = 1.1;
    const P e = exp(b);
    // Exact: rotation about e3 through 2φ combined with translation; check via log and via the
    // product of many small steps (exp(b) = exp(b/N)^N with exp(b/N) ≈ 1 + b/N + b²/2N²).
    EXPECT_LT(max_abs_diff(log(e), b), 1e-12) << f;
    P small = P::identity() + b / 1024.0 + b * b / (2.0 * 1024 * 1024) +
              b * b * b / (6.0 * 1024.0 * 1024 * 1024);
    P prod = P::identity();
    for (int i = 0; i < 1024; ++i) prod = prod * small;
    EXPECT_LT(max_abs_diff(prod, e), 1e-11) << f;
  }
}

TEST(Pose, PowerAndSlerp) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 50; ++trial) {
    const P s = random_pose(rng);
    EXPECT_LT(max_abs_diff(pow(s, 2.0), s * s), 1e-11);
    const P h = pow(s, 0.5);
    EXPECT_LT(max_abs_diff(h * h, s), 1e-11);
    const P u = random_pose(rng), v = random_pose(rng);
    EXPECT_LT(max_abs_diff(slerp(u, v, 0.0), u), 1e-12);
    EXPECT_LT(max_abs_diff(slerp(u, v, 1.0), v), 1e-11);
  }
  // Pure rotations with a positive quaternion dot: equal to Eigen's quaternion slerp.
  const P u = P::rotation(V3(1, 2, 3).normalized(), 0.4);
  const P v = P::rotation(V3(-1, 0, 2).normalized(), 1.3);
  const Eigen::Quaterniond qu = u.to_quaternion_translation().rotation;
  const Eigen::Quaterniond qv = v.to_quaternion_translation().rotation;
  for (double t : {0.1, 0.5, 0.8}) {
    const Eigen::Quaterniond qs = qu.slerp(t, qv);
    const Eigen::Quaterniond mine = slerp(u, v, t).to_quaternion_translation().rotation;
    EXPECT_NEAR((qs.coeffs() - mine.coeffs()).norm(), 0, 1e-12);
  }
  EXPECT_THROW(log(-P::identity()), std::domain_error);
}

TEST(Pose, RatesMatchFiniteDifferences) {
  // An unnormalized additive path S(t) = A + tB + t²C, as Bézier motions are.
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 50; ++trial) {
    const P a = random_pose(rng), b = random_element(rng) * 0.3, c = random_element(rng) * 0.2;
    const double t = 0.37, h = 1e-5;
    auto S = [&](double x) { return a + b * x + c * (x * x); };
    const P ds = b + c * (2 * t);
    const V3 x = random_vector(rng, 2.0);
    const V3 fd = (S(t + h).transform_point(x) - S(t - h).transform_point(x)) / (2 * h);
    EXPECT_NEAR((point_velocity(S(t), ds, x) - fd).norm(), 0, 1e-6 * (1 + fd.norm()));
    // Ω from R' Rᵀ = [Ω]× (world frame) and Rᵀ R' = [Ω_body]×.
    const Eigen::Matrix3d r = S(t).rotation_matrix();
    const Eigen::Matrix3d dr = (S(t + h).rotation_matrix() - S(t - h).rotation_matrix()) / (2 * h);
    const Eigen::Matrix3d w = dr * r.transpose(), wb = r.transpose() * dr;
    const V3 omega(w(2, 1), w(0, 2), w(1, 0)), omega_body(wb(2, 1), wb(0, 2), wb(1, 0));
    EXPECT_NEAR((angular_velocity_world(S(t), ds) - omega).norm(), 0, 1e-6);
    EXPECT_NEAR((angular_velocity_body(S(t), ds) - omega_body).norm(), 0, 1e-6);
  }
}

TEST(Pose, WorksWithCeresJets) {
  // d/dλ of the moved point for S = A + λB, by forward-mode Jets, against the rate formula.
  using J = ceres::Jet<double, 1>;
  std::mt19937_64 rng(14);
  const P a = random_pose(rng), b = random_element(rng);
  Pose<J> s;
  for (int i = 0; i < 8; ++i) s[i] = J(a[i], 0) + J(b[i], 0) * J(0.0, 0);
  for (int i = 0; i < 8; ++i) s[i].v[0] = b[i];
  const V3 x(0.3, -1, 2);
  const Vector3<J> moved = s.transform_point(x.cast<J>());
  const V3 rate = point_velocity(a, b, x);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(moved[k].v[0], rate[k], 1e-12);
  // exp/log compile and differentiate through the series branch at the identity.
  Pose<J> zero_screw = Pose<J>::zero();
  zero_screw[P::kE12] = J(0.0, 0);
  zero_screw[P::kE12].v[0] = 1.0;
  const Pose<J> e = exp(zero_screw);
  EXPECT_EQ(e.scalar().a, 1.0);
  EXPECT_NEAR(e.e12().v[0], 1.0, 1e-15);  // d/dφ sin φ at 0
  const Pose<J> back = log(e);
  EXPECT_NEAR(back.e12().v[0], 1.0, 1e-14);
}

TEST(Pose, WorksInFiftyDigits) {
  using M = boost::multiprecision::cpp_bin_float_50;
  std::mt19937_64 rng(15);
  const P d = random_pose(rng);
  const Pose<M> s = d.cast<M>().normalized();
  const Pose<M> back = exp(log(s));
  for (int i = 0; i < 8; ++i) EXPECT_LT(boost::multiprecision::abs(back[i] - s[i]), M("1e-45"));
  const Pose<M> n = (s * s.reverse());
  EXPECT_LT(boost::multiprecision::abs(n.scalar() - M(1)), M("1e-45"));
}

}  // namespace
}  // namespace g4motion
