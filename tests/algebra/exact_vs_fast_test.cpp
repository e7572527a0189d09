// The fast 8-coefficient Pose<T> equals the ε → 0 reduction of the exact Laurent-series multivector
// for every operation, on seeded random inputs: exactly for cpp_rational, to 1e-12 for double.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <boost/multiprecision/cpp_int.hpp>
#include <boost/multiprecision/eigen.hpp>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "g4motion/algebra/exact_pose.hpp"

namespace {

using boost::multiprecision::cpp_rational;
using g4motion::Laurent;
using g4motion::Multivector;
using g4motion::Pose;

template <class T>
struct Gen {
  std::mt19937 rng;
  explicit Gen(unsigned seed) : rng(seed) {}
  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
  T rational() { return T(uniform(-9, 9)) / T(uniform(1, 7)); }
  Pose<T> pose() {
    return Pose<T>(rational(), rational(), rational(), rational(), rational(), rational(),
                   rational(), rational());
  }
  // A pose whose rotational part has a rational norm: k·(1, 2, 2, 4)/5 permuted, random signs, so
  // that the exact normalization stays rational.
  Pose<T> pose_with_square_norm() {
    std::array<T, 4> q = {T(1), T(2), T(2), T(4)};
    std::shuffle(q.begin(), q.end(), rng);
    const T k = T(uniform(1, 9)) / T(uniform(1, 5));
    for (T& x : q) x *= k * T(uniform(0, 1) ? 1 : -1);
    return Pose<T>(q[0], rational(), rational(), rational(), q[1], q[2], q[3], rational());
  }
  g4motion::Vector4<T> homogeneous() {
    T w = 0;
    while (w == T(0)) w = rational();
    return g4motion::Vector4<T>(rational(), rational(), rational(), w);
  }
};

template <class T>
T tolerance() {
  if constexpr (std::is_same_v<T, cpp_rational>) {
    return T(0);
  } else {
    return T(1e-12);
  }
}

template <class T>
::testing::AssertionResult same(const Pose<T>& a, const Pose<T>& b) {
  for (int i = 0; i < 8; ++i) {
    const T d = a[i] - b[i];
    if ((d < T(0) ? T(-d) : d) > tolerance<T>()) {
      return ::testing::AssertionFailure() << "coefficient " << i << ": " << a[i] << " vs " << b[i];
    }
  }
  return ::testing::AssertionSuccess();
}

template <class T, int N>
::testing::AssertionResult same(const Eigen::Matrix<T, N, 1>& a, const Eigen::Matrix<T, N, 1>& b) {
  for (int i = 0; i < N; ++i) {
    const T d = a[i] - b[i];
    if ((d < T(0) ? T(-d) : d) > tolerance<T>()) {
      return ::testing::AssertionFailure() << "component " << i << ": " << a[i] << " vs " << b[i];
    }
  }
  return ::testing::AssertionSuccess();
}

// P = W e0 + X e1 + Y e2 + Z e3 from (X, Y, Z, W), and the ε⁰ reduction back
// (papers/mullineux2018/conventions.md).
template <class T>
Multivector<T> to_point(const g4motion::Vector4<T>& p) {
  return g4motion::point<T>(Laurent<T>(T(p[3])), Laurent<T>(T(p[0])), Laurent<T>(T(p[1])),
                            Laurent<T>(T(p[2])));
}
template <class T>
g4motion::Vector4<T> reduce_point(const Multivector<T>& m) {
  // Lemma 2.1: a vector. Exactly for rationals; for doubles up to round-off relative to the size
  // of the vector's coefficients.
  T scale(1);
  for (int mask : {1, 2, 4, 8}) {
    for (const auto& [pw, c] : m[mask].terms()) scale = std::max(scale, c < T(0) ? T(-c) : c);
  }
  for (int mask = 0; mask < 16; ++mask) {
    if (g4motion::blade_grade(mask) == 1) continue;
    for (const auto& [pw, c] : m[mask].terms()) {
      if ((c < T(0) ? T(-c) : c) > tolerance<T>() * scale) {
        ADD_FAILURE() << "not a vector: " << g4motion::blade_name(mask) << " = " << m[mask];
      }
    }
  }
  for (int mask : {1, 2, 4, 8}) EXPECT_GE(m[mask].valuation(), 0) << g4motion::blade_name(mask);
  return g4motion::Vector4<T>(m[2].coefficient(0), m[4].coefficient(0), m[8].coefficient(0),
                              m[1].coefficient(0));
}

template <class T>
class ExactVsFast : public ::testing::Test {};
using Types = ::testing::Types<cpp_rational, double>;
TYPED_TEST_SUITE(ExactVsFast, Types);

TYPED_TEST(ExactVsFast, ConversionRoundTripsAndRejectsWhatCannotReduce) {
  using T = TypeParam;
  Gen<T> g(1);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose<T> a = g.pose();
    EXPECT_EQ(g4motion::to_pose(g4motion::to_multivector(a)), a);
  }
  using L = Laurent<T>;
  Multivector<T> m = g4motion::to_multivector(g.pose());
  m[3] += L(T(1));  // an ε⁰ term on e01 would dominate as ε → 0
  EXPECT_THROW((void)g4motion::to_pose(m), std::domain_error);
  try {
    (void)g4motion::to_pose(m);
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("e01"), std::string::npos) << e.what();
  }
  Multivector<T> odd = g4motion::to_multivector(g.pose());
  odd[14] = L(T(2));  // e123
  EXPECT_THROW((void)g4motion::to_pose(odd), std::domain_error);
  Multivector<T> neg = g4motion::to_multivector(g.pose());
  neg[6] += L::monomial(T(1), -1);
  EXPECT_THROW((void)g4motion::to_pose(neg), std::domain_error);
  // Higher powers are discarded: T̄T = 1 + ε|u|² reduces to the identity.
  const auto T1 = g4motion::translator<T>(L(T(1)), L(T(2)), L(T(3)));
  EXPECT_EQ(g4motion::to_pose(T1.reverse() * T1), Pose<T>());
}

TYPED_TEST(ExactVsFast, ProductAndReverse) {
  using T = TypeParam;
  Gen<T> g(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose<T> a = g.pose(), b = g.pose();
    const auto ma = g4motion::to_multivector(a), mb = g4motion::to_multivector(b);
    EXPECT_TRUE(same(g4motion::to_pose(ma * mb), a * b));
    EXPECT_TRUE(same(g4motion::to_pose(ma.reverse()), a.reverse()));
    EXPECT_TRUE(same(g4motion::to_pose(ma * mb * ma.reverse()), a * b * a.reverse()));
  }
}

TYPED_TEST(ExactVsFast, PointActionAndSymmetricSandwich) {
  using T = TypeParam;
  Gen<T> g(3);
  for (int trial = 0; trial < 40; ++trial) {
    const Pose<T> s = g.pose(), v = g.pose();
    const auto ms = g4motion::to_multivector(s), mv = g4motion::to_multivector(v);
    const g4motion::Vector4<T> p = g.homogeneous();
    const auto P = to_point(p);
    // Homogeneous action S̄PS.
    EXPECT_TRUE(same(reduce_point(g4motion::act(ms, P)), s.act(p)));
    // ½(ŪPV + V̄PU).
    const auto Q = (ms.reverse() * P * mv + mv.reverse() * P * ms) * Laurent<T>(T(1) / T(2));
    EXPECT_TRUE(same(reduce_point(Q), sandwich(s, p, v)));
    // Cartesian point of S̄PS for w(P) = 1.
    const g4motion::Vector3<T> x(g.rational(), g.rational(), g.rational());
    const auto img =
        g4motion::act(ms, g4motion::point<T>(Laurent<T>(T(1)), Laurent<T>(T(x[0])),
                                             Laurent<T>(T(x[1])), Laurent<T>(T(x[2]))));
    const auto c = g4motion::cartesian(img);
    EXPECT_TRUE(same(g4motion::Vector3<T>(c[0], c[1], c[2]), s.transform_point(x)));
  }
}

TYPED_TEST(ExactVsFast, Normalization) {
  using T = TypeParam;
  Gen<T> g(4);
  for (int trial = 0; trial < 30; ++trial) {
    const Pose<T> s = g.pose_with_square_norm();
    const auto exact = g4motion::normalized(g4motion::to_multivector(s), 3);
    // The fast normalization: S times the inverse pseudoscalar root of S̄S = a + εbω to leading
    // order, (√a + ε b/(2√a) ω)⁻¹ = 1/√a − ε b/(2a√a) ω; for doubles Pose::normalized() itself.
    Pose<T> fast;
    if constexpr (std::is_same_v<T, double>) {
      fast = s.normalized();
    } else {
      const auto w = s.norm();
      const T root = Laurent<T>(w.scalar).sqrt(1).coefficient(0);  // exact rational root
      fast = s * g4motion::Pseudoscalar<T>{T(1) / root, T(-w.omega / (T(2) * w.scalar * root))};
    }
    EXPECT_TRUE(same(g4motion::to_pose(exact), fast));
    // Both leave the transform unchanged.
    const g4motion::Vector3<T> x(g.rational(), g.rational(), g.rational());
    EXPECT_TRUE(same(fast.transform_point(x), s.transform_point(x)));
  }
}

}  // namespace
