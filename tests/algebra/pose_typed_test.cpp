// The meaning-level properties of Pose, one typed suite over every scalar the library is templated
// on (double, ceres::Jet, 50-digit Boost.Multiprecision), with a tolerance per scalar: a property
// that holds only for doubles, or only to double precision in 50 digits, fails here. The kernel
// equality tests (bit for bit) stay double-only, in pose_test.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <ceres/jet.h>

#include "g4motion/algebra/pose.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using Jet = ceres::Jet<double, 2>;
using Float50 = boost::multiprecision::cpp_bin_float_50;

template <class T>
struct Scalar;
template <>
struct Scalar<double> {
  static constexpr double tolerance = 1e-11;
};
template <>
struct Scalar<Jet> {
  static constexpr double tolerance = 1e-11;  // on the value parts
};
template <>
struct Scalar<Float50> {
  static constexpr double tolerance = 1e-40;
};

template <class T>
class PoseProperties : public ::testing::Test {
 protected:
  using P = Pose<T>;
  using V = Vector3<T>;
  static constexpr double tol = Scalar<T>::tolerance;
  static constexpr int kTrials = 20;

  /// A unit pose whose axis is unit in T (random_axis is unit to double precision only).
  P unit_pose() {
    const V r = test::random_vector<T>(rng, 3.0);
    const V a = normalized_axis<T>(test::random_axis<T>(rng));
    std::uniform_real_distribution<double> ang(-3.0, 3.0);
    return P::from_position_axis_angle(r, a, T(ang(rng)));
  }
  static double diff(const V& a, const V& b) {
    using std::abs;
    double m = 0;
    for (int i = 0; i < 3; ++i) m = std::max(m, test::to_double(T(abs(a[i] - b[i]))));
    return m;
  }
  test::Rng rng{2024};
};

using Scalars = ::testing::Types<double, Jet, Float50>;
TYPED_TEST_SUITE(PoseProperties, Scalars);

TYPED_TEST(PoseProperties, ProductIsAssociativeWithIdentity) {
  using P = typename TestFixture::P;
  for (int k = 0; k < TestFixture::kTrials; ++k) {
    const P a = test::random_even_element<TypeParam>(this->rng),
            b = test::random_even_element<TypeParam>(this->rng),
            c = test::random_even_element<TypeParam>(this->rng);
    EXPECT_LT(test::max_abs_diff((a * b) * c, a * (b * c)), 10 * this->tol);
    EXPECT_EQ(a * P::identity(), a);
    EXPECT_EQ(P::identity() * a, a);
  }
}

TYPED_TEST(PoseProperties, ReverseIsAnAntiAutomorphismAndInvertsUnitPoses) {
  using P = typename TestFixture::P;
  for (int k = 0; k < TestFixture::kTrials; ++k) {
    const P a = test::random_even_element<TypeParam>(this->rng),
            b = test::random_even_element<TypeParam>(this->rng);
    EXPECT_LT(test::max_abs_diff((a * b).reverse(), b.reverse() * a.reverse()), this->tol);
    EXPECT_EQ(a.reverse().reverse(), a);
    const P s = this->unit_pose();
    EXPECT_LT(test::max_abs_diff(s.reverse() * s, P::identity()), this->tol);
    EXPECT_LT(test::max_abs_diff(s * s.reverse(), P::identity()), this->tol);
  }
}

TYPED_TEST(PoseProperties, TransformOfPointsAgreesWithTheMatrixAndComposes) {
  using P = typename TestFixture::P;
  using V = typename TestFixture::V;
  for (int k = 0; k < TestFixture::kTrials; ++k) {
    const P a = this->unit_pose(), b = this->unit_pose();
    const V x = test::random_vector<TypeParam>(this->rng);
    Vector4<TypeParam> h;
    h << x, TypeParam(1);
    const Vector4<TypeParam> m = a.to_matrix() * h;
    EXPECT_LT(this->diff(a.transform_point(x), V(m.template head<3>())), 10 * this->tol);
    // S_A S_B: S_A acts first.
    EXPECT_LT(this->diff((a * b).transform_point(x), b.transform_point(a.transform_point(x))),
              10 * this->tol);
    // A non-unit multiple moves points the same way.
    EXPECT_LT(this->diff((a * TypeParam(2.5)).transform_point(x), a.transform_point(x)),
              10 * this->tol);
  }
}

TYPED_TEST(PoseProperties, ConversionsRoundTrip) {
  using P = typename TestFixture::P;
  for (int k = 0; k < TestFixture::kTrials; ++k) {
    const P s = this->unit_pose();
    const PositionAxisAngle<TypeParam> raa = s.to_position_axis_angle();
    ASSERT_TRUE(raa.axis_defined);
    const P back = P::from_position_axis_angle(raa.position, raa.axis, raa.angle);
    // (r, a, γ) fixes the pose up to sign; to_position_axis_angle keeps the sign of cos(γ/2).
    EXPECT_LT(test::max_abs_diff(back, s), 10 * this->tol);
    const QuaternionTranslation<TypeParam> qt = s.to_quaternion_translation();
    const P from_qt = P::from_quaternion_translation(qt.rotation, qt.translation);
    const P same_sign =
        test::to_double(from_qt.scalar()) * test::to_double(s.scalar()) < 0 ? -from_qt : from_qt;
    EXPECT_LT(test::max_abs_diff(same_sign, s), 10 * this->tol);
    EXPECT_LT(test::max_abs_diff(P::from_dual_quaternion(s.to_dual_quaternion()), s), this->tol);
    EXPECT_LT(test::max_abs_diff(P::from_quats(s.real_quat(), s.dual_quat()), s), 0.0 + this->tol);
  }
}

TYPED_TEST(PoseProperties, ExpInvertsLogAndSlerpMeetsItsEnds) {
  using P = typename TestFixture::P;
  for (int k = 0; k < TestFixture::kTrials; ++k) {
    const P u = this->unit_pose(), v = this->unit_pose();
    EXPECT_LT(test::max_abs_diff(exp(log(u)), u), 10 * this->tol);
    EXPECT_LT(test::max_abs_diff(slerp(u, v, TypeParam(0)), u), 10 * this->tol);
    EXPECT_LT(test::max_abs_diff(slerp(u, v, TypeParam(1)), v), 100 * this->tol);
  }
}

TYPED_TEST(PoseProperties, NormalizationMakesTheNormOneAndKeepsTheTransform) {
  using P = typename TestFixture::P;
  using V = typename TestFixture::V;
  for (int k = 0; k < TestFixture::kTrials; ++k) {
    const P s = test::random_even_element<TypeParam>(this->rng);
    const P n = s.normalized();
    const Pseudoscalar<TypeParam> w = n.norm();
    using std::abs;
    EXPECT_LT(test::to_double(TypeParam(abs(w.scalar - TypeParam(1)))), this->tol);
    EXPECT_LT(test::to_double(TypeParam(abs(w.omega))), this->tol);
    const V x = test::random_vector<TypeParam>(this->rng);
    EXPECT_LT(this->diff(n.transform_point(x), s.transform_point(x)), 100 * this->tol);
  }
}

}  // namespace
}  // namespace g4motion
