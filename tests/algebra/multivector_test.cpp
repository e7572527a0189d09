// Tests of g4motion::Multivector, the algebra G4 of Section 2 over Laurent-series scalars, run over
// double, cpp_bin_float_50 and cpp_rational.
#include <gtest/gtest.h>

#include <array>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "g4motion/algebra/exact_pose.hpp"
#include "g4motion/algebra/multivector.hpp"
#include "g4motion/algebra/pose.hpp"

namespace {

using boost::multiprecision::cpp_bin_float_50;
using boost::multiprecision::cpp_rational;
using g4motion::Laurent;
using g4motion::Multivector;

template <class T>
T tolerance() {
  if constexpr (std::is_same_v<T, cpp_rational>) {
    return T(0);
  } else if constexpr (std::is_same_v<T, double>) {
    return T(1e-12);
  } else {
    return T("1e-40");
  }
}

template <class T>
T absolute(const T& x) {
  return x < T(0) ? T(-x) : x;
}

// Every coefficient of every blade of a − b is within tol (exact equality for rationals).
template <class T>
::testing::AssertionResult near(const Multivector<T>& a, const Multivector<T>& b,
                                const T& tol = tolerance<T>()) {
  for (int m = 0; m < g4motion::kBladeCount; ++m) {
    const Laurent<T> d = a[m] - b[m];
    for (const auto& [p, c] : d.terms()) {
      if (absolute(c) > tol) {
        return ::testing::AssertionFailure()
               << "blade " << g4motion::blade_name(m) << " power " << p << ": " << a[m] << " vs "
               << b[m];
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// Seeded random rational-valued multivector with powers in [-1, 1] (valid in every T).
template <class T>
Multivector<T> random_multivector(std::mt19937& rng, int max_terms = 2) {
  std::uniform_int_distribution<int> num(-6, 6), den(1, 4), pw(-1, 1), nt(0, max_terms);
  Multivector<T> x;
  for (int m = 0; m < g4motion::kBladeCount; ++m) {
    const int n = nt(rng);
    for (int k = 0; k < n; ++k) x[m] += Laurent<T>::monomial(T(num(rng)) / T(den(rng)), pw(rng));
  }
  return x;
}

template <class T>
class MultivectorTest : public ::testing::Test {};
using CoefficientTypes = ::testing::Types<double, cpp_bin_float_50, cpp_rational>;
TYPED_TEST_SUITE(MultivectorTest, CoefficientTypes);

// Independent derivation of e_A e_B: concatenate the index lists, bubble-sort them with explicit
// adjacent transpositions (each flips the sign) and contract adjacent equal indices with the metric
// (e0 e0 = ε⁻¹, e_i e_i = 1). Returns sign, power of ε and the sorted index list.
struct BladeProduct {
  int sign;
  int eps_power;
  std::vector<int> indices;
};
BladeProduct multiply_index_lists(std::vector<int> v) {
  BladeProduct r{1, 0, {}};
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = 0; i + 1 < v.size(); ++i) {
      if (v[i] > v[i + 1]) {
        std::swap(v[i], v[i + 1]);
        r.sign = -r.sign;
        changed = true;
      } else if (v[i] == v[i + 1]) {
        if (v[i] == 0) r.eps_power -= 1;
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i),
                v.begin() + static_cast<std::ptrdiff_t>(i) + 2);
        changed = true;
        break;
      }
    }
  }
  r.indices = v;
  return r;
}
std::vector<int> indices_of(int mask) {
  std::vector<int> v;
  for (int i = 0; i < 4; ++i) {
    if (mask & (1 << i)) v.push_back(i);
  }
  return v;
}

TYPED_TEST(MultivectorTest, ProductTableMatchesAnIndependentDerivation) {
  using T = TypeParam;
  using M = Multivector<T>;
  int checked = 0;
  for (int a = 0; a < 16; ++a) {
    for (int b = 0; b < 16; ++b) {
      std::vector<int> cat = indices_of(a);
      for (int i : indices_of(b)) cat.push_back(i);
      const BladeProduct e = multiply_index_lists(cat);
      int mask = 0;
      for (int i : e.indices) mask |= 1 << i;
      const M expected = M::blade(mask, Laurent<T>::monomial(T(e.sign), e.eps_power));
      EXPECT_EQ(M::blade(a) * M::blade(b), expected)
          << g4motion::blade_name(a) << " * " << g4motion::blade_name(b);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 256);
}

TEST(Multivector, BladeNamesAreCanonical) {
  const std::vector<std::string> names = {"1",   "e0",   "e1",   "e01",  "e2",   "e02",
                                          "e12", "e012", "e3",   "e03",  "e13",  "e013",
                                          "e23", "e023", "e123", "e0123"};
  for (int m = 0; m < 16; ++m)
    EXPECT_EQ(g4motion::blade_name(m), names[static_cast<std::size_t>(m)]);
  EXPECT_THROW((void)g4motion::blade_name(16), std::out_of_range);
}

TYPED_TEST(MultivectorTest, MetricPseudoscalarAndPaperProducts) {
  using T = TypeParam;
  using M = Multivector<T>;
  using L = Laurent<T>;
  const M w = g4motion::omega<T>();
  EXPECT_EQ(w * w, M::scalar(L::monomial(T(1), -1)));  // ω² = 1/ε
  EXPECT_EQ(w * w * L::epsilon(), M::scalar(L(T(1))));  // εω² = 1
  const M e0 = M::blade(1), e1 = M::blade(2), e2 = M::blade(4);
  EXPECT_EQ(g4motion::inner(e0, e0), M::scalar(L::monomial(T(1), -1)));
  EXPECT_EQ(g4motion::inner(e1, e1), M::scalar(L(T(1))));
  EXPECT_TRUE(g4motion::inner(e1, e2).is_zero());
  EXPECT_EQ(g4motion::outer(e1, e2), M::blade(6));
  EXPECT_TRUE(g4motion::outer(e1, e1).is_zero());
  EXPECT_EQ(e1 * e2, -(e2 * e1));
}

TYPED_TEST(MultivectorTest, ReverseGradesAndParts) {
  using T = TypeParam;
  using M = Multivector<T>;
  std::mt19937 rng(7);
  const M x = random_multivector<T>(rng, 3);
  M sum;
  for (int k = 0; k <= 4; ++k) {
    const M g = x.grade(k);
    for (int m = 0; m < 16; ++m) {
      if (g4motion::blade_grade(m) != k) {
        EXPECT_TRUE(g[m].is_zero());
      }
    }
    const int sign = (k * (k - 1) / 2) % 2 == 0 ? 1 : -1;
    EXPECT_EQ(g.reverse(), sign > 0 ? g : -g) << "grade " << k;
    sum += g;
  }
  EXPECT_EQ(sum, x);
  EXPECT_EQ(x.even() + x.odd(), x);
  EXPECT_EQ(x.even(), x.grade(0) + x.grade(2) + x.grade(4));
  EXPECT_TRUE(x.even().is_even());
  EXPECT_EQ(x.reverse().reverse(), x);
}

TYPED_TEST(MultivectorTest, ReverseIsAnAntiAutomorphismAndTheProductIsAssociative) {
  using T = TypeParam;
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 10; ++trial) {
    const auto a = random_multivector<T>(rng), b = random_multivector<T>(rng),
               c = random_multivector<T>(rng);
    EXPECT_TRUE(near((a * b).reverse(), b.reverse() * a.reverse()));
    EXPECT_TRUE(near((a * b) * c, a * (b * c)));
    EXPECT_TRUE(near(a * (b + c), a * b + a * c));
  }
}

// Rodrigues: rotation of x through γ about unit a, from cos γ and sin γ.
template <class T>
std::array<T, 3> rotate(const std::array<T, 3>& a, const T& cg, const T& sg,
                        const std::array<T, 3>& x) {
  const T ax = a[0] * x[0] + a[1] * x[1] + a[2] * x[2];
  const std::array<T, 3> cr = {a[1] * x[2] - a[2] * x[1], a[2] * x[0] - a[0] * x[2],
                               a[0] * x[1] - a[1] * x[0]};
  std::array<T, 3> r;
  for (int i = 0; i < 3; ++i) r[i] = x[i] * cg + cr[i] * sg + a[i] * ax * (T(1) - cg);
  return r;
}

// S = c + s b + ε e0 (c u − s a×u) + ε s (a·u) ω with u = r/2 (conventions.md).
template <class T>
Multivector<T> closed_form_pose(const T& c, const T& s, const std::array<T, 3>& a,
                                const std::array<T, 3>& r) {
  using L = Laurent<T>;
  const std::array<T, 3> u = {r[0] / T(2), r[1] / T(2), r[2] / T(2)};
  const std::array<T, 3> axu = {a[1] * u[2] - a[2] * u[1], a[2] * u[0] - a[0] * u[2],
                                a[0] * u[1] - a[1] * u[0]};
  Multivector<T> S = Multivector<T>::scalar(L(c));
  S[12] = L(T(s * a[0]));   // e23
  S[10] = L(T(-s * a[1]));  // e31 = −e13
  S[6] = L(T(s * a[2]));    // e12
  const int e0i[3] = {3, 5, 9};
  for (int i = 0; i < 3; ++i) S[e0i[i]] = L::monomial(T(c * u[i] - s * axu[i]), 1);
  S[15] = L::monomial(T(s * (a[0] * u[0] + a[1] * u[1] + a[2] * u[2])), 1);
  return S;
}

TYPED_TEST(MultivectorTest, RotorTranslatorPoseAndAction) {
  using T = TypeParam;
  using L = Laurent<T>;
  // Exact half-angle (c, s) = (3/5, 4/5) and unit axis (2, 3, 6)/7.
  const T c = T(3) / T(5), s = T(4) / T(5);
  const std::array<T, 3> a = {T(2) / T(7), T(3) / T(7), T(6) / T(7)};
  const std::array<T, 3> r = {T(1), T(-2), T(1) / T(2)};
  const auto R = g4motion::rotor<T>(L(c), L(s), L(a[0]), L(a[1]), L(a[2]));
  const auto Tr = g4motion::translator<T>(L(r[0]), L(r[1]), L(r[2]));
  const auto S = R * Tr;
  EXPECT_TRUE(near(S, closed_form_pose<T>(c, s, a, r)));
  EXPECT_TRUE(near(R.reverse() * R, Multivector<T>::scalar(L(T(1)))));
  // S̄S = T̄T = 1 + ε|r|²/4 exactly (conventions.md: T̄T = 1 + ε|u|² with u = r/2).
  const T r2 = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) / T(4);
  EXPECT_TRUE(near(S.reverse() * S, Multivector<T>::scalar(L(T(1)) + L::monomial(r2, 1))));
  // act(S, e0 + x) = rotate x about a through γ, then translate by r (S = R T, R acts first).
  const T cg = c * c - s * s, sg = T(2) * c * s;
  const std::array<T, 3> x = {T(3), T(1) / T(3), T(-2)};
  const auto P = g4motion::point<T>(L(T(1)), L(x[0]), L(x[1]), L(x[2]));
  const auto Q = g4motion::act(S, P);
  EXPECT_TRUE(near(Q, Q.grade(1)));  // a vector (Lemma 2.1), up to rounding for floats
  const auto got = g4motion::cartesian(Q);
  const auto rx = rotate(a, cg, sg, x);
  for (int i = 0; i < 3; ++i) EXPECT_LE(absolute(T(got[i] - (rx[i] + r[i]))), tolerance<T>()) << i;
  EXPECT_LE(absolute(T(g4motion::weight(Q).standard_part() - T(1))), tolerance<T>());
}

TYPED_TEST(MultivectorTest, RotorIsRightHanded) {
  using T = TypeParam;
  using L = Laurent<T>;
  // +γ about k takes i towards j: R̄ e1 R = cos γ e1 + sin γ e2 (checked with c = 3/5, s = 4/5).
  const T c = T(3) / T(5), s = T(4) / T(5);
  const auto R = g4motion::rotor<T>(L(c), L(s), L(T(0)), L(T(0)), L(T(1)));
  const auto img = g4motion::act(R, Multivector<T>::blade(2));
  EXPECT_TRUE(near(img, Multivector<T>::blade(2, L(T(c * c - s * s))) +
                            Multivector<T>::blade(4, L(T(2 * c * s)))));
}

TEST(MultivectorFloating, PoseFromAngleMatchesTheClosedForm) {
  using T = double;
  const std::array<T, 3> axis = {1.0, -2.0, 2.0};  // normalized inside: (1, −2, 2)/3
  const std::array<T, 3> a = {1.0 / 3, -2.0 / 3, 2.0 / 3};
  const std::array<T, 3> r = {0.5, 4.0, -3.0};
  const T gamma = 1.234;
  const auto S = g4motion::pose<T>(r, axis, gamma);
  EXPECT_TRUE(near(S, closed_form_pose<T>(std::cos(gamma / 2), std::sin(gamma / 2), a, r)));
  const std::array<T, 3> x = {1.5, -0.25, 2.0};
  const auto got =
      g4motion::cartesian(g4motion::act(S, g4motion::point<T>(1.0, x[0], x[1], x[2])));
  const auto rx = rotate(a, std::cos(gamma), std::sin(gamma), x);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], rx[i] + r[i], 1e-12);
  // +90° about k takes i to j.
  const auto q = g4motion::cartesian(g4motion::act(g4motion::rotor_angle<T>({0, 0, 1}, M_PI / 2),
                                                   g4motion::point<T>(1.0, 1.0, 0.0, 0.0)));
  EXPECT_NEAR(q[0], 0.0, 1e-15);
  EXPECT_NEAR(q[1], 1.0, 1e-15);
  EXPECT_THROW((void)g4motion::rotor_angle<T>({0, 0, 0}, 1.0), std::domain_error);
}

TYPED_TEST(MultivectorTest, CartesianAndLimitRejectNegativePowers) {
  using T = TypeParam;
  using L = Laurent<T>;
  using M = Multivector<T>;
  const M bad = g4motion::point<T>(L(T(1)), L::monomial(T(1), -1), L(T(0)), L(T(0)));
  EXPECT_THROW((void)g4motion::cartesian(bad), std::domain_error);
  EXPECT_THROW((void)bad.limit(), std::domain_error);
  const M at_infinity = g4motion::point<T>(L::epsilon(), L(T(1)), L(T(0)), L(T(0)));
  EXPECT_THROW((void)g4motion::cartesian(at_infinity), std::domain_error);
  const M p =
      g4motion::point<T>(L(T(2)) + L::epsilon(), L(T(4)), L(T(6)) - L::epsilon(), L::epsilon());
  const auto x = g4motion::cartesian(p);
  EXPECT_EQ(x[0], T(2));
  EXPECT_EQ(x[1], T(3));
  EXPECT_EQ(x[2], T(0));
  const M lim = p.limit();
  EXPECT_EQ(lim, g4motion::point<T>(L(T(2)), L(T(4)), L(T(6)), L()));
}

TYPED_TEST(MultivectorTest, NormalizationByAPseudoscalarKeepsTheTransform) {
  using T = TypeParam;
  using L = Laurent<T>;
  using M = Multivector<T>;
  const T c = T(5) / T(13), s = T(12) / T(13);
  const auto R = g4motion::rotor<T>(L(c), L(s), L(T(1) / T(3)), L(T(2) / T(3)), L(T(-2) / T(3)));
  const auto S0 = R * g4motion::translator<T>(L(T(2)), L(T(-1)), L(T(3)));
  // λ = 2 + 3εω, a pseudoscalar: λS has the same transform and S̄S = λ²(1 + ε|u|²).
  M lam = M::scalar(L(T(2)));
  lam[15] = L::monomial(T(3), 1);
  const M S = lam * S0;
  const int N = 6;
  const M Sn = g4motion::normalized(S, N);
  EXPECT_GE(Sn.precision(), N);
  const M n = Sn.reverse() * Sn;
  for (int m = 0; m < 16; ++m) {
    const Laurent<T> expect = m == 0 ? L(T(1)) : L();
    for (int p = -2; p < N; ++p) {
      EXPECT_LE(absolute(T(n[m].coefficient(p) - expect.coefficient(p))), tolerance<T>())
          << g4motion::blade_name(m) << " power " << p;
    }
  }
  const auto P = g4motion::point<T>(L(T(1)), L(T(1)), L(T(2)), L(T(-3)));
  const auto x0 = g4motion::cartesian(g4motion::act(S0, P));
  const auto x1 = g4motion::cartesian(g4motion::act(Sn, P));
  for (int i = 0; i < 3; ++i) EXPECT_LE(absolute(T(x0[i] - x1[i])), tolerance<T>());
  EXPECT_THROW((void)g4motion::normalized(M::blade(2), 3), std::domain_error);  // odd element
}

TYPED_TEST(MultivectorTest, DecomposeRecoversLambdaRotorTranslator) {
  using T = TypeParam;
  using L = Laurent<T>;
  using M = Multivector<T>;
  const T c = T(7) / T(25), s = T(24) / T(25);
  const auto R = g4motion::rotor<T>(L(c), L(s), L(T(2) / T(3)), L(T(-1) / T(3)), L(T(2) / T(3)));
  const std::array<T, 3> u = {T(1) / T(2), T(3), T(-2)};
  M Tr = M::scalar(L(T(1)));  // T = 1 + ε e0 u (eq. (4))
  Tr[3] = L::monomial(u[0], 1);
  Tr[5] = L::monomial(u[1], 1);
  Tr[9] = L::monomial(u[2], 1);
  M lam = M::scalar(L(T(3)));
  lam[15] = L::monomial(T(-1), 1);
  const M S = lam * R * Tr;
  const int N = 5;
  const auto d = g4motion::decompose(S, N);
  // The recurrences divide by ε (β²/ε, q²/ε), so floating round-off grows with the power of ε.
  const T tol = tolerance<T>() * T(1000);
  const auto close_to = [&](const M& x, const M& y) {
    return near(x.truncated(N), y.truncated(N), tol);
  };
  EXPECT_TRUE(close_to(d.rotor, R));
  EXPECT_TRUE(close_to(d.translator, Tr));
  EXPECT_TRUE(close_to(d.lambda, lam));
  EXPECT_TRUE(close_to(d.lambda * d.rotor * d.translator, S));
}

TYPED_TEST(MultivectorTest, Printing) {
  using T = TypeParam;
  using L = Laurent<T>;
  using M = Multivector<T>;
  EXPECT_EQ((M::blade(1, L::monomial(T(2), -1)) + M::blade(2, L(T(1)) - L::epsilon())).to_string(),
            "2ε⁻¹ e0 + (1 - ε) e1");
  EXPECT_EQ(M().to_string(), "0");
  EXPECT_EQ((M::blade(6, L(T(-1))) + M::scalar(L(T(3)))).to_string(), "3 - e12");
  EXPECT_EQ((M::blade(15, L::epsilon()) - M::blade(3, L::monomial(T(2), 1))).to_string(),
            "-2ε e01 + ε e0123");
}

// The product's dense fast paths (all-monomial operands, short exact series) against a plain
// accumulation over blade pairs with Laurent add_product / sub_product: identical terms, valuations
// and precisions, bit for bit.
Multivector<double> reference_product(const Multivector<double>& a, const Multivector<double>& b) {
  Multivector<double> r;
  for (int i = 0; i < g4motion::kBladeCount; ++i) {
    if (a[i].is_exact_zero()) continue;
    for (int j = 0; j < g4motion::kBladeCount; ++j) {
      if (b[j].is_exact_zero()) continue;
      Laurent<double>& out = r[i ^ j];
      if (g4motion::blade_product_sign(i, j) > 0) {
        out.add_product(a[i], b[j], g4motion::blade_product_shift(i, j));
      } else {
        out.sub_product(a[i], b[j], g4motion::blade_product_shift(i, j));
      }
    }
  }
  return r;
}

void expect_identical(const Multivector<double>& x, const Multivector<double>& y);

// The product by every all-monomial kernel this processor supports (the scalar one always, the
// AVX2 and AVX-512 ones where available), each checked against the reference accumulation.
void expect_every_kernel_matches_reference(const Multivector<double>& a,
                                           const Multivector<double>& b) {
  using g4motion::InstructionSet;
  const Multivector<double> expected = reference_product(a, b);
  for (const InstructionSet kernel :
       {InstructionSet::generic, InstructionSet::avx2_fma, InstructionSet::avx512}) {
    if (!g4motion::instruction_set_supported(kernel)) continue;
    SCOPED_TRACE(kernel == InstructionSet::generic     ? "scalar kernel"
                 : kernel == InstructionSet::avx2_fma ? "AVX2 kernel"
                                                      : "AVX-512 kernel");
    expect_identical(Multivector<double>::product(a, b, kernel), expected);
  }
  expect_identical(a * b, expected);
}

void expect_identical(const Multivector<double>& x, const Multivector<double>& y) {
  for (int m = 0; m < g4motion::kBladeCount; ++m) {
    SCOPED_TRACE(g4motion::blade_name(m));
    EXPECT_EQ(x[m].valuation(), y[m].valuation());
    EXPECT_EQ(x[m].max_power(), y[m].max_power());
    EXPECT_EQ(x[m].precision(), y[m].precision());
    EXPECT_EQ(x[m].size(), y[m].size());
    EXPECT_EQ(x[m].terms(), y[m].terms());  // exact comparison of the doubles
  }
}

TEST(MultivectorFastProduct, PoseProductsEqualTheGenericAccumulation) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  auto random_pose = [&] {
    g4motion::Vector3<double> r(u(rng), u(rng), u(rng)), axis(u(rng), u(rng), u(rng));
    axis.normalize();
    return g4motion::to_multivector(
        g4motion::Pose<double>::from_position_axis_angle(r, axis, u(rng)));
  };
  for (int k = 0; k < 200; ++k) {
    const Multivector<double> a = random_pose(), b = random_pose();
    expect_every_kernel_matches_reference(a, b);
    expect_every_kernel_matches_reference(a, a.reverse());  // cancellations
    // odd operands: a pose times a point (the 16-lane kernel)
    const Multivector<double> p =
        g4motion::point<double>(Laurent<double>(1.0), Laurent<double>(u(rng)),
                                Laurent<double>(u(rng)), Laurent<double>(u(rng)));
    expect_every_kernel_matches_reference(a.reverse(), p);
    expect_every_kernel_matches_reference(p, a);
  }
}

TEST(MultivectorFastProduct, SparseMonomialProductsEqualTheGenericAccumulation) {
  // Small integer coefficients (so sums cancel to exact zero), random blades, each operand's
  // powers within base .. base + spread, base in [-3, 3] and spread 0..4 (spans up to 10, so the
  // 4- and 8-wide tables and the generic path are all reached).
  std::mt19937 rng(12);
  std::uniform_int_distribution<int> coin(0, 2), coef(-3, 3), base(-3, 3), spread(0, 4);
  auto random_sparse = [&](bool allow_series) {
    Multivector<double> x;
    const int lo = base(rng), s = spread(rng);
    std::uniform_int_distribution<int> pw(lo, lo + s);
    for (int m = 0; m < g4motion::kBladeCount; ++m) {
      if (coin(rng) == 0) continue;
      const int c = coef(rng);
      if (c == 0) continue;
      x[m] = Laurent<double>::monomial(c, pw(rng));
      if (allow_series && coin(rng) == 0) x[m] += Laurent<double>::monomial(coef(rng), pw(rng));
    }
    return x;
  };
  for (int k = 0; k < 3000; ++k) {
    const bool series = k % 3 == 2;
    const Multivector<double> a = random_sparse(series), b = random_sparse(series);
    expect_every_kernel_matches_reference(a, b);
    expect_every_kernel_matches_reference(b, a);
    expect_every_kernel_matches_reference(a, a + b);
    expect_every_kernel_matches_reference(a.even(), b.even());  // the 8-lane (even) kernel
  }
  // Zero operands, and an inexact coefficient (generic path).
  const Multivector<double> x = Multivector<double>::blade(3, Laurent<double>::monomial(2.0, 1)) +
                                Multivector<double>::blade(6, Laurent<double>(1.5));
  expect_every_kernel_matches_reference(x, Multivector<double>());
  expect_every_kernel_matches_reference(Multivector<double>(), x);
  Multivector<double> y = x;
  y[5] = Laurent<double>::big_o(2);
  expect_every_kernel_matches_reference(x, y);
  expect_every_kernel_matches_reference(y, x);
  // A coefficient moved to the heap and shrunk back to one term is still read correctly (the
  // vectorized kernel declines it).
  Multivector<double> z = x;
  z[6] += Laurent<double>::monomial(1.0, 3) + Laurent<double>::monomial(1.0, 5);
  z[6] -= Laurent<double>::monomial(1.0, 3) + Laurent<double>::monomial(1.0, 5);
  ASSERT_EQ(z[6].size(), 1u);
  expect_every_kernel_matches_reference(z, x);
  expect_every_kernel_matches_reference(x, z);
  // A product whose scalar part has more terms than fit inline, ε⁻¹ + 1 + ε² (from e0², 1²,
  // (εe1)²): the vectorized kernel declines it.
  const Multivector<double> w = Multivector<double>::blade(0, Laurent<double>(1.0)) +
                                Multivector<double>::blade(1, Laurent<double>(1.0)) +
                                Multivector<double>::blade(2, Laurent<double>::monomial(1.0, 1));
  ASSERT_EQ((w * w)[0].size(), 4u);
  expect_every_kernel_matches_reference(w, w);
}

}  // namespace
