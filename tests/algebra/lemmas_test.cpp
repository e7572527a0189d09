// Lemmas 2.1–2.4 of Mullineux, Cripps & Cross (CAGD 2018), Section 2, verified in exact rational
// arithmetic (cpp_rational coefficients) on seeded random rational inputs.
#include <gtest/gtest.h>

#include <array>
#include <boost/multiprecision/cpp_int.hpp>
#include <random>
#include <utility>

#include "g4motion/algebra/multivector.hpp"

namespace {

using Q = boost::multiprecision::cpp_rational;
using L = g4motion::Laurent<Q>;
using M = g4motion::Multivector<Q>;
using Vec = std::array<Q, 3>;

constexpr int kE0i[3] = {3, 5, 9};  // e01, e02, e03
constexpr int kEi[3] = {2, 4, 8};   // e1, e2, e3

const L kEps = L::epsilon();

Q dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Σ x_i e_i (a vector not involving e0).
M euclidean(const Vec& x) {
  M m;
  for (int i = 0; i < 3; ++i) m[kEi[i]] = L(x[i]);
  return m;
}
Vec components(const M& v) {  // the ε⁰ e1, e2, e3 coefficients of an exact constant vector
  return {v[2].coefficient(0), v[4].coefficient(0), v[8].coefficient(0)};
}

struct Rng {
  std::mt19937 gen;
  explicit Rng(unsigned seed) : gen(seed) {}
  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen); }
  Q rational() { return Q(uniform(-9, 9), uniform(1, 6)); }
  Q nonzero() {
    Q q = 0;
    while (q == 0) q = rational();
    return q;
  }
  Vec vec() { return {rational(), rational(), rational()}; }
  // A random even element with Laurent coefficients (powers −1..1).
  M even() {
    M x;
    for (int m = 0; m < 16; ++m) {
      if (g4motion::blade_grade(m) % 2 != 0) continue;
      const int n = uniform(0, 2);
      for (int k = 0; k < n; ++k) x[m] += L::monomial(rational(), uniform(-1, 1));
    }
    return x;
  }
  // An exact unit rotor: Pythagorean (c, s) and a rational unit axis, random signs/order.
  struct Rot {
    Q c, s;
    Vec a;
    M R;
  };
  Rot rotor() {
    static const std::array<std::pair<int, int>, 4> cs = {{{3, 5}, {5, 13}, {8, 17}, {7, 25}}};
    static const std::array<std::array<int, 4>, 5> axes = {
        {{1, 2, 2, 3}, {2, 3, 6, 7}, {1, 4, 8, 9}, {2, 6, 9, 11}, {4, 4, 7, 9}}};
    const auto [p, h] = cs[static_cast<std::size_t>(uniform(0, 3))];
    // The other leg: h² − p² (the bindings are copied: clang 14 cannot capture them).
    const int q = [p = p, h = h] {
      int k = 1;
      while (k * k != h * h - p * p) ++k;
      return k;
    }();
    Rot r;
    r.c = Q(p, h) * (uniform(0, 1) ? 1 : -1);
    r.s = Q(q, h) * (uniform(0, 1) ? 1 : -1);
    if (uniform(0, 1)) std::swap(r.c, r.s);
    const auto ax = axes[static_cast<std::size_t>(uniform(0, 4))];
    std::array<int, 3> perm = {0, 1, 2};
    std::shuffle(perm.begin(), perm.end(), gen);
    for (int i = 0; i < 3; ++i) {
      r.a[static_cast<std::size_t>(i)] =
          Q(ax[static_cast<std::size_t>(perm[static_cast<std::size_t>(i)])], ax[3]) *
          (uniform(0, 1) ? 1 : -1);
    }
    r.R = g4motion::rotor<Q>(L(r.c), L(r.s), L(r.a[0]), L(r.a[1]), L(r.a[2]));
    return r;
  }
};

// T = 1 + ε e0 u, the translation through 2u of eq. (4).
M translator_u(const Vec& u) {
  M t = M::scalar(L(Q(1)));
  for (int i = 0; i < 3; ++i) t[kE0i[i]] = L::monomial(u[i], 1);
  return t;
}

bool is_vector(const M& x) { return x == x.grade(1); }

TEST(Lemmas, PseudoscalarRotorAndTranslatorNorms) {
  Rng rng(11);
  const M w = g4motion::omega<Q>();
  EXPECT_EQ(w * w, M::scalar(L::monomial(Q(1), -1)));  // ω² = 1/ε
  EXPECT_EQ(w * w * kEps, M::scalar(L(Q(1))));          // εω² = 1
  for (int trial = 0; trial < 20; ++trial) {
    const auto r = rng.rotor();
    ASSERT_EQ(r.c * r.c + r.s * r.s, 1);
    ASSERT_EQ(dot(r.a, r.a), 1);
    EXPECT_EQ(r.R.reverse() * r.R, M::scalar(L(Q(1))));  // R̄R = 1 exactly
    const Vec u = rng.vec();
    const M T = translator_u(u);
    // T̄T = 1 + ε|u|² exactly (so T̄T = 1 only to leading order; conventions.md).
    EXPECT_EQ(T.reverse() * T, M::scalar(L(Q(1)) + kEps * dot(u, u)));
  }
}

TEST(Lemmas, Lemma21SandwichesOfVectorsAreVectors) {
  Rng rng(21);
  int non_vector_one_sided = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const M U = rng.even(), V = rng.even();
    M P = euclidean(rng.vec());
    P[1] = L(rng.rational()) + L::monomial(rng.rational(), rng.uniform(-1, 1));
    const M UPU = U.reverse() * P * U;
    EXPECT_TRUE(is_vector(UPU)) << UPU;
    const M Qs = (U.reverse() * P * V + V.reverse() * P * U) * L(Q(1, 2));
    EXPECT_TRUE(is_vector(Qs)) << Qs;
    EXPECT_EQ(Qs.reverse(), Qs);  // odd and self-reverse ⇒ vector (the lemma's proof)
    if (!is_vector(U.reverse() * P * V)) ++non_vector_one_sided;
  }
  // The symmetrization matters: ŪPV alone is generally not a vector.
  EXPECT_GT(non_vector_one_sided, 0);
}

TEST(Lemmas, Lemma22And23TranslationRotationTranslationIsRotationTranslation) {
  Rng rng(23);
  for (int trial = 0; trial < 20; ++trial) {
    const auto r = rng.rotor();
    const Vec u1 = rng.vec(), u2 = rng.vec();
    const M T1 = translator_u(u1), T2 = translator_u(u2);
    const M S = T1 * r.R * T2;
    // TR = R(1 + ε e0 R̄uR) (Section 2), exactly.
    const Vec u1r = components(r.R.reverse() * euclidean(u1) * r.R);
    EXPECT_EQ(r.R.reverse() * T1 * r.R, translator_u(u1r));
    // So T1 R T2 = R T with T = R̄ T1 R T2 = (1 + εe0 u')(1 + εe0 u2), u' = R̄u1R:
    const M T = r.R.reverse() * S;
    EXPECT_EQ(r.R * T, S);
    // … = 1 + εe0(u' + u2) − ε(u'·u2) − ε(u'∧u2): a translation (the extra ε terms are a scalar
    // and a Euclidean bivector of order ε, which vanish from the transform as ε → 0).
    Vec sum;
    for (int i = 0; i < 3; ++i) sum[i] = u1r[i] + u2[i];
    M expect = translator_u(sum) - M::scalar(kEps * dot(u1r, u2));
    expect -= g4motion::outer(euclidean(u1r), euclidean(u2)) * kEps;
    EXPECT_EQ(T, expect);
    // As transforms, T1 R T2 = R T(u' + u2): rotate, then translate through 2(u' + u2).
    const Vec x = rng.vec();
    M P = euclidean(x);
    P[1] = L(Q(1));
    const Vec y1 = g4motion::cartesian(g4motion::act(S, P));
    const Vec y2 = g4motion::cartesian(g4motion::act(M(r.R * translator_u(sum)), P));
    EXPECT_EQ(y1, y2);
    const Vec rx = components(r.R.reverse() * euclidean(x) * r.R);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(y1[i], rx[i] + 2 * sum[i]);
  }
}

TEST(Lemmas, Lemma24ProofExpressionForTheTranslatedPoint) {
  Rng rng(24);
  for (int trial = 0; trial < 25; ++trial) {
    const Vec u = rng.vec(), v = rng.vec();
    const M T = translator_u(u);
    M P = euclidean(v);
    P[1] = L(Q(1));  // P = e0 + v
    // uvu, from the identity uvu = 2(u·v)u − u²v, and as a geometric product.
    Vec uvu;
    for (int i = 0; i < 3; ++i) uvu[i] = 2 * dot(u, v) * u[i] - dot(u, u) * v[i];
    EXPECT_EQ(euclidean(u) * euclidean(v) * euclidean(u), euclidean(uvu));
    // T̄PT = [1 − εu² − 2ε(u·v)]e0 + (2u + v) − εuvu, term by term.
    Vec two_u_v;
    for (int i = 0; i < 3; ++i) two_u_v[i] = 2 * u[i] + v[i];
    M expect = M::blade(1, L(Q(1)) - kEps * dot(u, u) - kEps * (2 * dot(u, v)));
    expect += euclidean(two_u_v);
    expect -= euclidean(uvu) * kEps;
    EXPECT_EQ(T.reverse() * P * T, expect);
  }
}

TEST(Lemmas, Lemma24iWeightIsPreservedToLeadingOrder) {
  Rng rng(241);
  for (int trial = 0; trial < 20; ++trial) {
    const auto r = rng.rotor();
    const Vec u = rng.vec(), v = rng.vec();
    const Q W = rng.nonzero();
    const M U = r.R * translator_u(u);
    M P = euclidean(v);
    P[1] = L(W);
    EXPECT_EQ(U.reverse() * U, M::scalar(L(Q(1)) + kEps * dot(u, u)));  // ŪU = 1 to leading order
    const M img = U.reverse() * P * U;
    ASSERT_TRUE(is_vector(img));
    const L w = g4motion::weight(img);
    EXPECT_EQ(w.standard_part(), W);  // (i): w(ŪPU) = w(P) as ε → 0
    // Exactly: R̄PR = We0 + R̄vR, then the proof's expression with v' = R̄vR and weight W.
    const Vec vr = components(r.R.reverse() * euclidean(v) * r.R);
    EXPECT_EQ(w, L(W) - kEps * (W * dot(u, u)) - kEps * (2 * dot(u, vr)));
  }
}

TEST(Lemmas, Lemma24iiSymmetricSandwichWeightIsTheHalfAngleCosine) {
  Rng rng(242);
  for (int trial = 0; trial < 20; ++trial) {
    const auto ru = rng.rotor(), rv = rng.rotor();
    const M U = ru.R * translator_u(rng.vec());
    const M V = rv.R * translator_u(rng.vec());
    const Q W = rng.nonzero();
    M P = euclidean(rng.vec());
    P[1] = L(W);
    const M Qv = (U.reverse() * P * V + V.reverse() * P * U) * L(Q(1, 2));
    ASSERT_TRUE(is_vector(Qv));  // Q is a point
    // c = cos of half the rotation angle of VŪ: the scalar part of R_V R̄_U, i.e.
    // c_V c_U + s_V s_U (a_V·a_U), computed from the rotor parameters directly.
    const Q c = rv.c * ru.c + rv.s * ru.s * dot(rv.a, ru.a);
    EXPECT_EQ((V * U.reverse())[0].standard_part(), c);
    EXPECT_EQ(g4motion::weight(Qv).standard_part(), c * W);  // (ii): w(Q) = c·w(P)
  }
}

TEST(Lemmas, Lemma24iiProofExpression) {
  // For S = RT, P = e0 + v: Q = ½(PS + S̄P) = [c − εc(u·v) + εsα]e0 + cu + cv + s[(b∧u) − (b∧v)]
  // with α = ½(ubv − vbu) a scalar. Checked exactly, term by term.
  Rng rng(243);
  for (int trial = 0; trial < 20; ++trial) {
    const auto r = rng.rotor();
    const Vec u = rng.vec(), v = rng.vec();
    const M S = r.R * translator_u(u);
    M P = euclidean(v);
    P[1] = L(Q(1));
    const M Qv = (P * S + S.reverse() * P) * L(Q(1, 2));
    const M b = (r.R - M::scalar(L(r.c))) * L(Q(1) / r.s);  // the unit bivector b of eq. (3)
    const M uu = euclidean(u), vv = euclidean(v);
    const M alpha = (uu * b * vv - vv * b * uu) * L(Q(1, 2));
    ASSERT_EQ(alpha, alpha.grade(0)) << alpha;  // a scalar, as the proof says
    M expect = M::blade(1, L(r.c) - kEps * (r.c * dot(u, v)) + kEps * alpha[0] * r.s);
    expect += uu * L(r.c) + vv * L(r.c);
    expect += (g4motion::outer(b, uu) - g4motion::outer(b, vv)) * L(r.s);
    EXPECT_EQ(Qv, expect);
  }
}

}  // namespace
