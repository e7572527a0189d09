// Tests of g4motion::Laurent, the Laurent-series scalars of G4 (paper Section 2, eq. (2)), run over
// double, cpp_bin_float_50 and cpp_rational.
#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <boost/multiprecision/cpp_int.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "g4motion/algebra/laurent.hpp"

namespace {

using boost::multiprecision::cpp_bin_float_50;
using boost::multiprecision::cpp_rational;
using g4motion::Laurent;

template <class T>
class LaurentTest : public ::testing::Test {
 public:
  using L = Laurent<T>;
  static L eps() { return L::epsilon(); }
  static L mono(int c, int p) { return L::monomial(T(c), p); }
  // Σ c_k ε^(v+k)
  static L poly(int v, std::vector<int> cs) {
    L r;
    for (std::size_t k = 0; k < cs.size(); ++k) r += mono(cs[k], v + static_cast<int>(k));
    return r;
  }
};

using CoefficientTypes = ::testing::Types<double, cpp_bin_float_50, cpp_rational>;
TYPED_TEST_SUITE(LaurentTest, CoefficientTypes);

TYPED_TEST(LaurentTest, ConstructionAndInspection) {
  using T = TypeParam;
  using L = Laurent<T>;
  const L zero;
  EXPECT_TRUE(zero.is_zero());
  EXPECT_TRUE(zero.is_exact());
  EXPECT_EQ(zero.valuation(), L::kExact);
  EXPECT_EQ(zero.precision(), L::kExact);
  EXPECT_TRUE(zero.terms().empty());
  EXPECT_THROW((void)zero.leading_coefficient(), std::domain_error);

  const L three(T(3));
  EXPECT_EQ(three.valuation(), 0);
  EXPECT_EQ(three.max_power(), 0);
  EXPECT_EQ(three.coefficient(0), T(3));
  EXPECT_EQ(three.coefficient(1), T(0));
  EXPECT_EQ(L(T(0)), zero);  // a zero constant is the exact zero

  const L x = this->poly(-2, {5, 0, 0, -1, 7});  // 5ε⁻² − ε + 7ε²
  EXPECT_EQ(x.valuation(), -2);
  EXPECT_EQ(x.max_power(), 2);
  EXPECT_EQ(x.leading_coefficient(), T(5));
  EXPECT_EQ(x.coefficient(-1), T(0));
  EXPECT_EQ(x.coefficient(1), T(-1));
  const std::vector<std::pair<int, T>> expect = {{-2, T(5)}, {1, T(-1)}, {2, T(7)}};
  EXPECT_EQ(x.terms(), expect);
  EXPECT_EQ(L::epsilon(), L::monomial(T(1), 1));
}

TYPED_TEST(LaurentTest, CancellationTrimsTheValuation) {
  using T = TypeParam;
  using L = Laurent<T>;
  const L a = this->poly(0, {1, 2, 3});
  const L b = this->poly(0, {1, 2, 4});
  const L d = b - a;  // ε² only
  EXPECT_EQ(d.valuation(), 2);
  EXPECT_EQ(d.max_power(), 2);
  EXPECT_TRUE((a - a).is_zero());
  EXPECT_TRUE((a - a).is_exact());
  // x += y·z·ε^s, the accumulate primitive, agrees with the operators.
  L acc = a;
  acc.add_product(a, b, -3);
  EXPECT_EQ(acc, a + a * b * this->mono(1, -3));
  acc.sub_product(a, b, -3);
  EXPECT_EQ(acc, a);
}

TYPED_TEST(LaurentTest, LongExactProductsKeepEveryTerm) {
  using T = TypeParam;
  using L = Laurent<T>;
  // (1 + ε)^20: every binomial coefficient, none dropped.
  L p(T(1));
  for (int i = 0; i < 20; ++i) p *= (L(T(1)) + this->eps());
  ASSERT_TRUE(p.is_exact());
  EXPECT_EQ(p.valuation(), 0);
  EXPECT_EQ(p.max_power(), 20);
  long long binom = 1;
  for (int k = 0; k <= 20; ++k) {
    EXPECT_EQ(p.coefficient(k), T(binom)) << "k = " << k;
    binom = binom * (20 - k) / (k + 1);
  }
  // (1 − ε)(1 + ε + … + ε^30) = 1 − ε^31 exactly.
  L geo;
  for (int k = 0; k <= 30; ++k) geo += this->mono(1, k);
  EXPECT_EQ((L(T(1)) - this->eps()) * geo, L(T(1)) - this->mono(1, 31));
  // Negative powers: (ε⁻³ + 2ε²)³ = ε⁻⁹ + 6ε⁻⁴ + 12ε + 8ε⁶.
  const L q = this->mono(1, -3) + this->mono(2, 2);
  EXPECT_EQ(q * q * q,
            this->mono(1, -9) + this->mono(6, -4) + this->mono(12, 1) + this->mono(8, 6));
  // Scalars on either side.
  EXPECT_EQ(T(2) * q, q + q);
  EXPECT_EQ(q * 2, q + q);
  EXPECT_EQ(1 + q, q + L(T(1)));
  EXPECT_EQ(1 - q, -(q - 1));
}

TYPED_TEST(LaurentTest, PrecisionPropagates) {
  using T = TypeParam;
  using L = Laurent<T>;
  const L a = this->poly(0, {1, 1, 5}).truncated(3);   // 1 + ε + 5ε² + O(ε³)
  const L b = this->poly(1, {2, -1, 4}).truncated(4);  // 2ε − ε² + 4ε³ + O(ε⁴)
  EXPECT_EQ(a.precision(), 3);
  EXPECT_FALSE(a.is_exact());
  EXPECT_EQ((a + b).precision(), 3);  // min(pa, pb)
  EXPECT_EQ((a - b).max_power(), 2);  // ε³ of b is below the sum's resolution: dropped
  const L ab = a * b;                 // min(pa + vb, pb + va) = min(4, 4)
  EXPECT_EQ(ab.precision(), 4);
  // The known terms are those of the exact product.
  const L exact = this->poly(0, {1, 1, 5}) * this->poly(1, {2, -1, 4});
  EXPECT_TRUE(equal_up_to(ab, exact, 4));
  EXPECT_EQ(ab, exact.truncated(4));
  // An exact operand with a high valuation raises the product's precision.
  const L c = this->mono(3, -2);
  EXPECT_EQ((a * c).precision(), 1);
  EXPECT_EQ((a * this->mono(1, 5)).precision(), 8);
  // Exact zero times anything is exactly zero; O(ε^3)·O(ε^4) is O(ε^7).
  EXPECT_TRUE((L() * a).is_exact());
  EXPECT_EQ((L::big_o(3) * L::big_o(4)).precision(), 7);
  EXPECT_EQ((a + L::big_o(2)).precision(), 2);
  EXPECT_EQ(a.truncated(10), a);  // truncating beyond the precision changes nothing
}

TYPED_TEST(LaurentTest, InverseDivideSqrtMultiplyBack) {
  using T = TypeParam;
  using L = Laurent<T>;
  // Dyadic leading coefficients and small integers keep floating arithmetic exact here, so the
  // checks below are exact for every coefficient type.
  const std::vector<L> xs = {this->poly(0, {2, 3, -1, 5}), this->poly(-2, {4, -3, 0, 7, 1}),
                             this->poly(3, {-8, 1}), this->poly(0, {1, 0, 0, 0, 0, 0, 1})};
  for (const L& x : xs) {
    for (int n : {-3, 0, 1, 4, 9}) {
      const L inv = x.inverse(n);
      EXPECT_EQ(inv.precision(), n) << x;
      const L back = x * inv;  // known modulo ε^(n + v)
      EXPECT_EQ(back.precision(), n + x.valuation()) << x;
      EXPECT_TRUE(equal_up_to(back, L(T(1)), n + x.valuation())) << x << " n=" << n;
      const L y = this->poly(-1, {3, 1, 2});
      const L q = divide(y, x, n);
      EXPECT_EQ(q.precision(), n);
      EXPECT_TRUE(equal_up_to(q * x, y, n + x.valuation())) << y << " / " << x;
    }
  }
  const std::vector<L> squares = {this->poly(0, {4, 3, -1, 5}), this->poly(-4, {16, -3, 0, 7}),
                                  this->poly(2, {1, 1})};
  for (const L& x : squares) {
    for (int n : {0, 2, 6}) {
      const L r = x.sqrt(n);
      EXPECT_EQ(r.precision(), n);
      if (n <= x.valuation() / 2) {  // no term of the root below ε^n: nothing to multiply back
        EXPECT_TRUE(r.is_zero());
        continue;
      }
      EXPECT_GT(r.leading_coefficient(), T(0));
      EXPECT_TRUE(equal_up_to(r * r, x, n + x.valuation() / 2)) << x << " n=" << n;
      EXPECT_EQ((r * r).precision(), n + x.valuation() / 2);
    }
  }
  // Exact cases stay exact.
  EXPECT_EQ(this->mono(4, 2).inverse(0), L::monomial(T(1) / T(4), -2));
  EXPECT_TRUE(this->mono(4, 2).inverse(0).is_exact());
  const L sq = this->poly(0, {1, 2, 1});  // (1 + ε)²
  EXPECT_EQ(sq.sqrt(5), L(T(1)) + this->eps());
  EXPECT_TRUE(divide(sq, L(T(1)) + this->eps(), 3).is_exact());
  EXPECT_EQ(divide(sq, L(T(1)) + this->eps(), 3), L(T(1)) + this->eps());
  EXPECT_EQ(L().sqrt(4), L());
}

TYPED_TEST(LaurentTest, InverseOfInexactSeriesLosesPrecisionHonestly) {
  using T = TypeParam;
  using L = Laurent<T>;
  const L x = this->poly(-1, {2, 1, 1}).truncated(2);  // relative precision 3
  const L inv = x.inverse(10);
  EXPECT_EQ(inv.precision(), 4);  // relative 3 from valuation +1
  EXPECT_TRUE(equal_up_to(x * inv, L(T(1)), 3));
  const L r = this->poly(2, {4, 1}).truncated(5).sqrt(10);
  EXPECT_EQ(r.precision(), 4);  // relative 3 from valuation 1
}

TYPED_TEST(LaurentTest, DomainErrors) {
  using T = TypeParam;
  using L = Laurent<T>;
  EXPECT_THROW((void)L().inverse(3), std::domain_error);
  EXPECT_THROW((void)L::big_o(2).inverse(3), std::domain_error);
  EXPECT_THROW((void)divide(L(T(1)), L(), 3), std::domain_error);
  EXPECT_THROW((void)this->mono(-4, 0).sqrt(3), std::domain_error);  // negative leading term
  EXPECT_THROW((void)this->mono(4, 1).sqrt(3), std::domain_error);   // odd valuation
  EXPECT_THROW((void)(L(T(1)) / 0), std::domain_error);
  try {
    (void)this->mono(4, -3).sqrt(3);
    FAIL() << "no exception";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("odd valuation"), std::string::npos) << e.what();
  }
}

TEST(LaurentRational, SqrtNeedsAPerfectSquare) {
  using L = Laurent<cpp_rational>;
  EXPECT_THROW((void)L(cpp_rational(2)).sqrt(3), std::domain_error);
  EXPECT_THROW((void)L(cpp_rational(4, 3)).sqrt(3), std::domain_error);
  EXPECT_THROW((void)L(cpp_rational(3, 4)).sqrt(3), std::domain_error);
  EXPECT_EQ(L(cpp_rational(9, 4)).sqrt(3), L(cpp_rational(3, 2)));
  // 9/4 + ε: √ = 3/2 + ε/3 − ε²/27 + …; the recurrence stays rational.
  const L x = L(cpp_rational(9, 4)) + L::epsilon();
  const L r = x.sqrt(6);
  EXPECT_EQ(r.coefficient(0), cpp_rational(3, 2));
  EXPECT_EQ(r.coefficient(1), cpp_rational(1, 3));
  EXPECT_EQ(r.coefficient(2), cpp_rational(-1, 27));
  EXPECT_EQ(r * r - x, (r * r - x).truncated(6));
  EXPECT_TRUE(equal_up_to(r * r, x, 6));
}

TEST(LaurentFloating, SqrtOfNonSquareIsCorrectToTolerance) {
  using L = Laurent<double>;
  const L x = L(2.0) + L::monomial(3.0, 1) - L::monomial(1.0, 3);
  const L r = x.sqrt(7);
  const L d = r * r - x;
  for (const auto& [p, c] : d.terms()) EXPECT_NEAR(c, 0.0, 1e-14) << "power " << p;
  using F = Laurent<cpp_bin_float_50>;
  const F y = F(cpp_bin_float_50(2)) + F::epsilon();
  const F s = y.sqrt(5);
  for (const auto& [p, c] : (s * s - y).terms()) {
    EXPECT_LT(abs(c), cpp_bin_float_50("1e-45")) << "power " << p;
  }
}

TYPED_TEST(LaurentTest, StandardPart) {
  using T = TypeParam;
  using L = Laurent<T>;
  EXPECT_EQ(this->poly(0, {3, 1, 4}).standard_part(), T(3));
  EXPECT_EQ(this->poly(1, {3, 1}).standard_part(), T(0));
  EXPECT_EQ(L().standard_part(), T(0));
  EXPECT_THROW((void)this->poly(-1, {3, 1}).standard_part(), std::domain_error);
  EXPECT_THROW((void)L::big_o(0).standard_part(), std::domain_error);
  EXPECT_EQ(L::big_o(1).standard_part(), T(0));
}

TYPED_TEST(LaurentTest, ComparisonByLeadingTerm) {
  using T = TypeParam;
  using L = Laurent<T>;
  const L e = this->eps();
  const L one(T(1));
  EXPECT_LT(L(), e);          // ε is positive
  EXPECT_LT(e, one);          // … and infinitesimal
  EXPECT_LT(e * e, e);
  EXPECT_LT(-e, L());
  EXPECT_LT(one - e, one);
  EXPECT_GT(this->mono(1, -1), L(T(1000000)));  // ε⁻¹ is infinite
  EXPECT_GT(one + this->mono(1, 5), one);
  EXPECT_LE(one, one);
  EXPECT_GE(one, one);
  EXPECT_FALSE(one < one);
  EXPECT_TRUE(one == one);
  EXPECT_FALSE(one == one.truncated(5));  // same terms, different precision
  EXPECT_TRUE(equal_up_to(one, one + this->mono(7, 3), 3));
  EXPECT_FALSE(equal_up_to(one, one + this->mono(7, 3), 4));
  EXPECT_FALSE(equal_up_to(one.truncated(2), one, 3));  // not known that far
}

TYPED_TEST(LaurentTest, PrintsInThePapersStyle) {
  using T = TypeParam;
  using L = Laurent<T>;
  EXPECT_EQ(this->poly(0, {1, -2, 3}).to_string(), "1 - 2ε + 3ε²");
  EXPECT_EQ((this->mono(2, -1) + 1).to_string(), "2ε⁻¹ + 1");
  EXPECT_EQ((-this->eps()).to_string(), "-ε");
  EXPECT_EQ(L().to_string(), "0");
  EXPECT_EQ((L(T(1)) + this->eps()).truncated(2).to_string(), "1 + ε + O(ε²)");
  EXPECT_EQ(L::big_o(0).to_string(), "O(1)");
  EXPECT_EQ(this->mono(-5, 12).to_string(), "-5ε¹²");
  EXPECT_EQ(this->mono(1, -10).to_string(), "ε⁻¹⁰");
  std::ostringstream os;
  os << this->poly(-1, {1, 0, 1});
  EXPECT_EQ(os.str(), "ε⁻¹ + ε");
}

TEST(LaurentRational, PrintsFractionsInParentheses) {
  using L = Laurent<cpp_rational>;
  EXPECT_EQ((L(cpp_rational(1, 2)) - L::monomial(cpp_rational(3, 4), 2)).to_string(),
            "1/2 - (3/4)ε²");
  EXPECT_EQ(L(cpp_rational(-7, 3)).to_string(), "-7/3");
}

TYPED_TEST(LaurentTest, CastAndTruncate) {
  using T = TypeParam;
  using L = Laurent<T>;
  const L x = this->poly(-1, {3, 0, -2, 1}).truncated(2);
  const Laurent<double> d = x.template cast<double>();
  EXPECT_EQ(d.precision(), 2);
  EXPECT_EQ(d.coefficient(-1), 3.0);
  EXPECT_EQ(d.coefficient(1), -2.0);
  EXPECT_EQ(d.max_power(), 1);
  const L t = this->poly(0, {1, 2, 3, 4}).truncated(2);
  EXPECT_EQ(t, L(T(1)) + this->mono(2, 1) + L::big_o(2));
  EXPECT_EQ(t.max_power(), 1);
  const Laurent<cpp_rational> q = Laurent<double>(0.5).cast<cpp_rational>();
  EXPECT_EQ(q, Laurent<cpp_rational>(cpp_rational(1, 2)));
}

TYPED_TEST(LaurentTest, AddMonomialIsAddingTheOneTermSeries) {
  // x.add_monomial(v, p) against x += monomial(v, p), the general sum (equal as series: the same
  // terms, trimmed, and the same precision): at every power from far below the known terms to far
  // above them (inside, just below, just above, with a gap, at and beyond the precision), with
  // coefficients that cancel a lowest, a highest or an inner term, and zero; from the exact zero, a
  // zero known modulo O(ε³), exact polynomials (one with an inner zero) and a truncated one.
  using T = TypeParam;
  using L = Laurent<T>;
  const std::vector<L> bases{L(),
                             L::big_o(3),
                             this->mono(5, 0),
                             this->poly(-2, {3, 0, -1, 4}),
                             this->poly(1, {2, 7}) + L::big_o(4),
                             this->poly(-1, {1, 1, 1}) + L::big_o(2)};
  int checked = 0;
  for (const L& base : bases) {
    for (int power = -7; power <= 7; ++power) {
      std::vector<T> values{T(0), T(1), T(-3)};
      if (base.coefficient(power) != T(0)) values.push_back(-base.coefficient(power));
      for (const T& v : values) {
        L a = base, b = base;
        a.add_monomial(v, power);
        b += L::monomial(v, power);
        EXPECT_EQ(a, b) << a.to_string() << " vs " << b.to_string() << " adding " << v << " at "
                        << power << " to " << base.to_string();
        // A second term on top of the first (the storage after one addition grows again).
        a.add_monomial(T(2), power - 3);
        b += L::monomial(T(2), power - 3);
        EXPECT_EQ(a, b) << base.to_string() << " + " << v << " at " << power;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 6 * 15 * 3);
  // Cancelling the only term of an exact monomial leaves the exact zero.
  L one = this->mono(4, 2);
  one.add_monomial(T(-4), 2);
  EXPECT_TRUE(one.is_exact_zero());
}

}  // namespace
