// Tests of the calc language as library functions (io/include/g4motion/io/calc.hpp): evaluation
// against values worked out by hand from the definitions (paper, Section 2), the printers, the
// errors (kind, position, message, caret), the limits, and the JSON round trip.
#include "g4motion/io/calc.hpp"

#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_int.hpp>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "g4motion/algebra/laurent.hpp"
#include "support/random.hpp"

namespace {

using namespace g4motion::io;
using boost::multiprecision::cpp_rational;
using nlohmann::json;

// The JSON of a program's value (as plain json, to compare with literals).
json as_json(const CalcValue& v) { return json::parse(to_json(v).dump()); }

json value(const std::string& expr, bool use_float = false) {
  try {
    return as_json(evaluate_calc(expr, use_float ? CalcMode::floating : CalcMode::exact));
  } catch (const std::exception& e) {
    ADD_FAILURE() << expr << ": " << e.what();
    return json();
  }
}

std::string text(const std::string& expr, bool use_float = false) {
  return to_text(evaluate_calc(expr, use_float ? CalcMode::floating : CalcMode::exact));
}

json J(const std::string& text) { return json::parse(text); }

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// How a program fails: malformed (CalcParseError) or not, where, what, and the formatted message.
struct Failure {
  bool malformed = false;
  std::size_t position = 0;
  std::string message, formatted;
};

Failure failure(const std::string& expr, CalcMode mode = CalcMode::exact) {
  try {
    (void)evaluate_calc(expr, mode);
  } catch (const CalcParseError& e) {
    return {true, e.position(), e.what(), format_calc_error(expr, e)};
  } catch (const CalcEvalError& e) {
    return {false, e.position(), e.what(), format_calc_error(expr, e)};
  }
  ADD_FAILURE() << "no error for: " << expr.substr(0, 200);
  return {};
}

TEST(CalcEval, MetricAndBasisProducts) {
  // e0^2 = 1/eps, e_i^2 = 1, anticommutation: worked out from the definitions (paper, Sec. 2).
  EXPECT_EQ(value("e0*e0"), J(R"({"1": {"-1": "1"}})"));
  EXPECT_EQ(value("e0^2"), J(R"({"1": {"-1": "1"}})"));
  EXPECT_EQ(value("e1*e1"), J(R"({"1": {"0": "1"}})"));
  EXPECT_EQ(value("e3*e3"), J(R"({"1": {"0": "1"}})"));
  EXPECT_EQ(value("e1*e2"), J(R"({"e12": {"0": "1"}})"));
  EXPECT_EQ(value("e2*e1"), J(R"({"e12": {"0": "-1"}})"));
  EXPECT_EQ(value("e3*e1"), J(R"({"e13": {"0": "-1"}})"));
  EXPECT_EQ(value("e1*e2*e1"), J(R"({"e2": {"0": "-1"}})"));
  EXPECT_EQ(value("e12*e12"), J(R"({"1": {"0": "-1"}})"));
  // e01 e01 = e0 e1 e0 e1 = -e0 e0 e1 e1 = -1/eps.
  EXPECT_EQ(value("e01*e01"), J(R"({"1": {"-1": "-1"}})"));
  // omega^2 = omega * rev(omega) = e0^2 e1^2 e2^2 e3^2 = 1/eps, so eps*omega^2 = 1.
  EXPECT_EQ(value("e0123*e0123"), J(R"({"1": {"-1": "1"}})"));
  EXPECT_EQ(value("w*w"), J(R"({"1": {"-1": "1"}})"));
  EXPECT_EQ(value("eps*w*w"), J(R"({"1": {"0": "1"}})"));
  EXPECT_EQ(value("w"), J(R"({"e0123": {"0": "1"}})"));
  EXPECT_EQ(value("e0*e1*e2*e3"), value("e0123"));
  EXPECT_EQ(value("e1*e2*e3"), J(R"({"e123": {"0": "1"}})"));
  EXPECT_EQ(value("e0*e2*e3"), J(R"({"e023": {"0": "1"}})"));
  EXPECT_EQ(value("e013"), J(R"({"e013": {"0": "1"}})"));
  EXPECT_EQ(value("e012"), J(R"({"e012": {"0": "1"}})"));
  // e0 anticommutes with e1, so e1 e0 = -e01; e0 e12 = e012 commutes (even blade).
  EXPECT_EQ(value("e1*e0"), J(R"({"e01": {"0": "-1"}})"));
  EXPECT_EQ(value("e12*e0 - e0*e12"), J("{}"));
}

TEST(CalcEval, LiteralsAreExactRationals) {
  EXPECT_EQ(value("0.1"), J(R"({"1": {"0": "1/10"}})"));
  EXPECT_EQ(value("0.1 + 0.2"), J(R"({"1": {"0": "3/10"}})"));
  EXPECT_EQ(value("0.1 + 0.2 - 0.3"), J("{}"));
  EXPECT_EQ(value("2.50"), J(R"({"1": {"0": "5/2"}})"));
  EXPECT_EQ(value("007"), J(R"({"1": {"0": "7"}})"));
  EXPECT_EQ(value("0"), J("{}"));
  EXPECT_EQ(value("123456789012345678901234567890 + 1"),
            J(R"({"1": {"0": "123456789012345678901234567891"}})"));
  EXPECT_EQ(value("1/3 + 1/6"), J(R"({"1": {"0": "1/2"}})"));
  EXPECT_EQ(value("3/4*e2"), J(R"({"e2": {"0": "3/4"}})"));
}

TEST(CalcEval, SpecExampleAndOperators) {
  EXPECT_EQ(value("2/eps*e0 - 1/2*e0 + 3*e1"),
            J(R"({"e0": {"-1": "2", "0": "-1/2"}, "e1": {"0": "3"}})"));
  EXPECT_EQ(value("e1 - e1"), J("{}"));
  EXPECT_EQ(value("-e1^2"), J(R"({"1": {"0": "-1"}})"));
  EXPECT_EQ(value("(-e1)^2"), J(R"({"1": {"0": "1"}})"));
  EXPECT_EQ(value("-2*3"), J(R"({"1": {"0": "-6"}})"));
  EXPECT_EQ(value("1 - 2 - 3"), J(R"({"1": {"0": "-4"}})"));
  EXPECT_EQ(value("12 / 2 / 3"), J(R"({"1": {"0": "2"}})"));
  EXPECT_EQ(value("2^3^2"), J(R"({"1": {"0": "512"}})"));
  EXPECT_EQ(value("(1/2)^3"), J(R"({"1": {"0": "1/8"}})"));
  EXPECT_EQ(value("1 - -2"), J(R"({"1": {"0": "3"}})"));
  EXPECT_EQ(value("(1 + eps)^3"), J(R"({"1": {"0": "1", "1": "3", "2": "3", "3": "1"}})"));
  EXPECT_EQ(value("(e1 + e2)^2"), J(R"({"1": {"0": "2"}})"));  // e1e2 + e2e1 = 0
  EXPECT_EQ(value("e12^2"), J(R"({"1": {"0": "-1"}})"));
  EXPECT_EQ(value("e12^3"), J(R"({"e12": {"0": "-1"}})"));
  EXPECT_EQ(value("e12^4"), J(R"({"1": {"0": "1"}})"));
  EXPECT_EQ(value("e12^0"), J(R"({"1": {"0": "1"}})"));
  EXPECT_EQ(value("e1^4096"), J(R"({"1": {"0": "1"}})"));
  EXPECT_EQ(value("eps^4096"), J(R"({"1": {"4096": "1"}})"));
  EXPECT_EQ(value("e0^(2*2)"), J(R"({"1": {"-2": "1"}})"));
  // (e1 + e2)^2 = 2, so (e1 + e2)^4096 = 2^2048 (computed here with cpp_int).
  const std::string two_2048 = (boost::multiprecision::cpp_int(1) << 2048).str();
  EXPECT_EQ(value("(e1 + e2)^4096"), (json{{"1", {{"0", two_2048}}}}));
  EXPECT_EQ(value("2^(3 - 1)"), J(R"({"1": {"0": "4"}})"));
}

TEST(CalcEval, StatementsAndNames) {
  // (1 + e1)^2 = 1 + 2 e1 + e1^2 = 2 + 2 e1.
  EXPECT_EQ(value("a = 1 + e1; b = a*a; b"), J(R"({"1": {"0": "2"}, "e1": {"0": "2"}})"));
  EXPECT_EQ(value("a = 3"), J(R"({"1": {"0": "3"}})"));
  EXPECT_EQ(value("a = 3; a = a*a; a"), J(R"({"1": {"0": "9"}})"));
  EXPECT_EQ(value("x_1 = e1; X2 = e2; x_1*X2"), J(R"({"e12": {"0": "1"}})"));
  EXPECT_EQ(value("a = 1;"), J(R"({"1": {"0": "1"}})"));
}

TEST(CalcEval, Division) {
  EXPECT_EQ(value("e1/2"), J(R"({"e1": {"0": "1/2"}})"));
  EXPECT_EQ(value("e1/eps"), J(R"({"e1": {"-1": "1"}})"));
  EXPECT_EQ(value("(3*e0 + e2)/(2*eps^2)"), J(R"({"e0": {"-2": "3/2"}, "e2": {"-2": "1/2"}})"));
  // Dividing by -e1*e1 = -1 (a scalar, computed).
  EXPECT_EQ(value("e2/(-e1*e1)"), J(R"({"e2": {"0": "-1"}})"));
  // 1/(1+eps) = sum (-eps)^k, kept to 8 powers past the valuation: eps^0 .. eps^7.
  json geometric = json::object();
  for (int k = 0; k < 8; ++k) geometric[std::to_string(k)] = k % 2 ? "-1" : "1";
  {
    const CalcValue q = evaluate_calc("1/(1 + eps)");
    EXPECT_EQ(as_json(q), (json{{"1", geometric}}));
    // The truncation is reported: known up to O(eps^8).
    EXPECT_EQ(
        truncation_notes(q),
        std::vector<std::string>{"the 1 coefficient is known only up to O(\xCE\xB5\xE2\x81\xB8)"});
    EXPECT_EQ(std::get<CalcExact>(q)[0].precision(), calc::kDivisionTerms);
  }
  // e0/(eps^-1 + 1) = eps e0/(1 + eps): valuation 1, powers 1..8.
  json shifted = json::object();
  for (int k = 0; k < 8; ++k) shifted[std::to_string(k + 1)] = k % 2 ? "-1" : "1";
  EXPECT_EQ(value("e0/(1/eps + 1)"), (json{{"e0", shifted}}));
  // A quotient that is a polynomial comes out exact: (1 + eps)^2/(1 + eps) = 1 + eps.
  EXPECT_EQ(value("(1 + eps)^2/(1 + eps)"), J(R"({"1": {"0": "1", "1": "1"}})"));
  // The text output shows the O() bound.
  EXPECT_EQ(to_text(evaluate_calc("1/(1 - eps)")),
            "1 + \xCE\xB5 + \xCE\xB5\xC2\xB2 + \xCE\xB5\xC2\xB3 + \xCE\xB5\xE2\x81\xB4 + "
            "\xCE\xB5\xE2\x81\xB5 + \xCE\xB5\xE2\x81\xB6 + \xCE\xB5\xE2\x81\xB7 + "
            "O(\xCE\xB5\xE2\x81\xB8)");
}

TEST(CalcEval, Functions) {
  EXPECT_EQ(value("rev(e12)"), J(R"({"e12": {"0": "-1"}})"));
  EXPECT_EQ(value("rev(e123)"), J(R"({"e123": {"0": "-1"}})"));
  EXPECT_EQ(value("rev(w)"), J(R"({"e0123": {"0": "1"}})"));
  EXPECT_EQ(value("rev(1 + e1 + e23)"),
            J(R"({"1": {"0": "1"}, "e1": {"0": "1"}, "e23": {"0": "-1"}})"));
  EXPECT_EQ(value("grade(1 + e1 + e12 + e123 + w, 2)"), J(R"({"e12": {"0": "1"}})"));
  EXPECT_EQ(value("grade(1 + e1 + e12 + e123 + w, 0)"), J(R"({"1": {"0": "1"}})"));
  EXPECT_EQ(value("grade(1 + e1 + e12 + e123 + w, 4)"), J(R"({"e0123": {"0": "1"}})"));
  EXPECT_EQ(value("grade(e1 + e2, 3)"), J("{}"));
  // x.y = (xy + yx)/2, x^y = (xy - yx)/2 (the paper's definitions).
  EXPECT_EQ(value("inner(e1, e1)"), J(R"({"1": {"0": "1"}})"));
  EXPECT_EQ(value("inner(e1, e2)"), J("{}"));
  EXPECT_EQ(value("inner(e0, e0)"), J(R"({"1": {"-1": "1"}})"));
  EXPECT_EQ(value("inner(e1 + 2*e2, 3*e1 + e2)"), J(R"({"1": {"0": "5"}})"));
  EXPECT_EQ(value("outer(e1, e2)"), J(R"({"e12": {"0": "1"}})"));
  EXPECT_EQ(value("outer(e1, e1)"), J("{}"));
  // e12 e23 = e13 and e23 e12 = e2 e3 e1 e2 = e1 e2 e3 e2 = -e13: they anticommute.
  EXPECT_EQ(value("outer(e12, e23)"), J(R"({"e13": {"0": "1"}})"));
  EXPECT_EQ(value("inner(e12, e23)"), J("{}"));
  EXPECT_EQ(value("inner(e12, e12)"), J(R"({"1": {"0": "-1"}})"));
  EXPECT_EQ(value("point(1, 2, 3)"),
            J(R"({"e0": {"0": "1"}, "e1": {"0": "1"}, "e2": {"0": "2"}, "e3": {"0": "3"}})"));
  EXPECT_EQ(value("point(1/2, eps, 0)"),
            J(R"({"e0": {"0": "1"}, "e1": {"0": "1/2"}, "e2": {"1": "1"}})"));
  // translator(d) = 1 + eps e0 d / 2.
  EXPECT_EQ(value("translator(2, 4, 6)"),
            J(R"({"1": {"0": "1"}, "e01": {"1": "1"}, "e02": {"1": "2"}, "e03": {"1": "3"}})"));
  // rev(T) T = 1 + eps |u|^2 with u = d/2 = (1, 2, 3).
  EXPECT_EQ(value("T = translator(2, 4, 6); rev(T)*T"), J(R"({"1": {"0": "1", "1": "14"}})"));
  EXPECT_EQ(value("limit(1 + eps*e1)"), J(R"({"1": {"0": "1"}})"));
  EXPECT_EQ(value("limit(eps*e0*e0 + e2)"), J(R"({"1": {"0": "1"}, "e2": {"0": "1"}})"));
  EXPECT_EQ(value("limit(eps)"), J("{}"));
  EXPECT_EQ(value("limit(1/(1 + eps))"), J(R"({"1": {"0": "1"}})"));  // exact after the limit
  // Translating the point (1, 2, 3) through d = (2, 4, 6) gives (3, 6, 9).
  EXPECT_EQ(value("T = translator(2, 4, 6); limit(rev(T)*point(1, 2, 3)*T)"),
            J(R"({"e0": {"0": "1"}, "e1": {"0": "3"}, "e2": {"0": "6"}, "e3": {"0": "9"}})"));
}

TEST(CalcEval, RotorOnAVector) {
  // R = c + s e12 with c = 3/5, s = 4/5: rev(R) e1 R = (c^2 - s^2) e1 + 2cs e2 (by hand).
  EXPECT_EQ(value("R = 3/5 + 4/5*e12; rev(R)*R"), J(R"({"1": {"0": "1"}})"));
  EXPECT_EQ(value("R = 3/5 + 4/5*e12; rev(R)*e1*R"),
            J(R"({"e1": {"0": "-7/25"}, "e2": {"0": "24/25"}})"));
  EXPECT_EQ(value("R = 3/5 + 4/5*e12; rev(R)*e3*R"), J(R"({"e3": {"0": "1"}})"));
  // The e0 part is untouched: rev(R) e0 R = e0 (R has no e0).
  EXPECT_EQ(value("R = 3/5 + 4/5*e12; rev(R)*e0*R"), J(R"({"e0": {"0": "1"}})"));
}

TEST(CalcEval, SignedBladeNamesRotorAndWeight) {
  // A blade named with its indices in any order is the signed ascending blade, checked against
  // the product of its basis vectors (which anticommute).
  EXPECT_EQ(value("e31"), J(R"({"e13": {"0": "-1"}})"));
  EXPECT_EQ(value("e21 + e12"), J("{}"));
  EXPECT_EQ(value("e31 - e3*e1"), J("{}"));
  EXPECT_EQ(value("e102 - e1*e0*e2"), J("{}"));
  EXPECT_EQ(value("e3210 - e3*e2*e1*e0"), J("{}"));
  EXPECT_EQ(value("e2301 - e0123"), J("{}"));  // an even permutation
  // rotor(ax, ay, az, c, s) = c + s (ax e23 + ay e31 + az e12), eq. (3).
  EXPECT_EQ(value("rotor(0, 0, 1, 3/5, 4/5) - (3/5 + 4/5*e12)"), J("{}"));
  EXPECT_EQ(value("rotor(1, 2, 2, 1, 1/3)"),
            J(R"({"1": {"0": "1"}, "e23": {"0": "1/3"}, "e13": {"0": "-2/3"}, "e12": {"0": "2/3"}})"));
  // About y, right-handed, cos(γ/2) = 3/5, sin(γ/2) = 4/5: z ↦ cos γ z + sin γ x with
  // cos γ = c² − s² = −7/25, sin γ = 2cs = 24/25 (by hand).
  EXPECT_EQ(value("R = rotor(0, 1, 0, 3/5, 4/5); rev(R)*e3*R"),
            J(R"({"e1": {"0": "24/25"}, "e3": {"0": "-7/25"}})"));
  EXPECT_EQ(value("R = rotor(0, 1, 0, 3/5, 4/5); rev(R)*R"), J(R"({"1": {"0": "1"}})"));
  // weight(P) = w(P), the e0 coefficient of a vector (Section 2); the ε terms of a translated
  // point are kept (Lemma 2.4: 1 − 7ε for the case below; Lemma 2.3's w(ŪPU) = w(P) to leading order).
  EXPECT_EQ(value("weight(point(1, 2, 3))"), J(R"({"1": {"0": "1"}})"));
  EXPECT_EQ(value("weight(2*e0 + e1 - e3)"), J(R"({"1": {"0": "2"}})"));
  EXPECT_EQ(value("weight(e1)"), J("{}"));
  EXPECT_EQ(value("u = 1*e1 + 2*e2; T = 1 + eps*e0*u; P = e0 + e1 + 3*e3; weight(rev(T)*P*T)"),
            J(R"({"1": {"0": "1", "1": "-7"}})"));
}

TEST(CalcEval, Lemma24TranslatedPoint) {
  // Proof of Lemma 2.4: T = 1 + eps e0 u, P = e0 + v,
  //   rev(T) P T = [1 - eps u^2 - 2 eps (u.v)] e0 + (2u + v) - eps u v u.
  // u = e1 + 2e2, v = 3e3: u^2 = 5, u.v = 0, uvu = -u^2 v = -15 e3 (u _|_ v), so
  // e0: 1 - 5 eps; e1: 2; e2: 4; e3: 3 + 15 eps.
  const std::string setup = "u = 1*e1 + 2*e2; T = 1 + eps*e0*u; P = e0 + 3*e3; ";
  EXPECT_EQ(value(setup + "rev(T)*P*T"),
            J(R"({"e0": {"0": "1", "1": "-5"}, "e1": {"0": "2"}, "e2": {"0": "4"},
                  "e3": {"0": "3", "1": "15"}})"));
  // v = e1 + 3e3: u.v = 1, uvu = 2(u.v)u - u^2 v = 2u - 5v = -3e1 + 4e2 - 15e3, so
  // e0: 1 - 7 eps; e1: 3 + 3 eps; e2: 4 - 4 eps; e3: 3 + 15 eps.
  const std::string setup2 = "u = 1*e1 + 2*e2; v = e1 + 3*e3; T = 1 + eps*e0*u; P = e0 + v; ";
  EXPECT_EQ(value(setup2 + "rev(T)*P*T"),
            J(R"({"e0": {"0": "1", "1": "-7"}, "e1": {"0": "3", "1": "3"},
                  "e2": {"0": "4", "1": "-4"}, "e3": {"0": "3", "1": "15"}})"));
  // And the paper's right-hand side, typed in, agrees with the product.
  EXPECT_EQ(value(setup2 + "rev(T)*P*T - ((1 - eps*u*u - 2*eps*inner(u, v))*e0 + 2*u + v "
                           "- eps*u*v*u)"),
            J("{}"));
  // The same translator through translator(): 1 + eps e0 u = translator(2u).
  EXPECT_EQ(value(setup2 + "rev(T)*P*T - rev(translator(2, 4, 0))*P*translator(2, 4, 0)"), J("{}"));
}

TEST(CalcEval, FloatMode) {
  EXPECT_EQ(value("e0*e0", true), J(R"({"1": {"-1": "1"}})"));
  EXPECT_EQ(value("0.1", true), J(R"({"1": {"0": "0.1"}})"));
  EXPECT_EQ(value("3/4*e1", true), J(R"({"e1": {"0": "0.75"}})"));
  // Coefficients round-trip: the printed text reads back as the same double.
  const json third = value("1/3", true);
  EXPECT_EQ(std::stod(third["1"]["0"].get<std::string>()), 1.0 / 3.0);
  const json sum = value("0.1 + 0.2", true);
  EXPECT_EQ(std::stod(sum["1"]["0"].get<std::string>()), 0.1 + 0.2);
  // Not exact: 0.1 + 0.2 - 0.3 is not zero in double (it is in the default exact mode).
  const json diff = value("0.1 + 0.2 - 0.3", true);
  ASSERT_TRUE(diff.contains("1"));
  EXPECT_EQ(std::stod(diff["1"]["0"].get<std::string>()), 0.1 + 0.2 - 0.3);
  // 2cs with c = 0.6, s = 0.8, to double rounding.
  EXPECT_NEAR(
      std::stod(value("R = 0.6 + 0.8*e12; limit(rev(R)*e1*R)", true)["e2"]["0"].get<std::string>()),
      0.96, 1e-15);
  EXPECT_EQ(failure("1/0", CalcMode::floating).message, "division by zero");
  const Failure big = failure("1" + std::string(400, '0'), CalcMode::floating);  // beyond double
  EXPECT_FALSE(big.malformed);
  EXPECT_EQ(big.position, 0u);
  EXPECT_EQ(big.message, "number out of range");
  EXPECT_TRUE(contains(failure("e1^0.5", CalcMode::floating).message, "integer"));
  EXPECT_EQ(value("1/(1 + eps)", true)["1"].size(), 8u);
}

TEST(CalcPrint, TextInThePapersStyle) {
  // Coefficients of a blade are one series, in increasing powers of eps; blades in the print
  // order (by grade, then lexicographically); no newline.
  EXPECT_EQ(text("2/eps*e0 - 1/2*e0 + 3*e1"), "(2\xCE\xB5\xE2\x81\xBB\xC2\xB9 - 1/2) e0 + 3 e1");
  EXPECT_EQ(
      text("e1/eps^3 - 2*eps^2*e123 + (1 + eps)^3"),
      "1 + 3\xCE\xB5 + 3\xCE\xB5\xC2\xB2 + \xCE\xB5\xC2\xB3 + \xCE\xB5\xE2\x81\xBB\xC2\xB3 e1 - "
      "2\xCE\xB5\xC2\xB2 e123");
  EXPECT_EQ(text("0.1 + 1/3*w"), "1/10 + 1/3 e0123");
  EXPECT_EQ(text("0.1 + 1/3*w", true), "0.1 + 0.3333333333333333 e0123");
  EXPECT_EQ(text("e1 - e1"), "0");
  EXPECT_EQ(text("-e23"), "-e23");
  // Not the grammar's order: e23 before e123, e0 before e1.
  EXPECT_EQ(text("e123 + e23 + e1 + e0"), "e0 + e1 + e23 + e123");
}

TEST(CalcPrint, JsonKeysInPrintOrder) {
  // The order of the keys is fixed (ordered_json): blades by grade then lexicographically,
  // exponents increasing.
  EXPECT_EQ(to_json(evaluate_calc("w + e123 + e23 + e1 + e0 + 2 + 1/eps^2 + eps")).dump(),
            R"({"1":{"-2":"1","0":"2","1":"1"},"e0":{"0":"1"},"e1":{"0":"1"},"e23":{"0":"1"},)"
            R"("e123":{"0":"1"},"e0123":{"0":"1"}})");
  EXPECT_EQ(to_json(evaluate_calc("e1 - e1")).dump(), "{}");
  EXPECT_EQ(to_json(evaluate_calc("-3/4*e0/eps")).dump(), R"({"e0":{"-1":"-3/4"}})");
  EXPECT_EQ(to_json(evaluate_calc("1/3", CalcMode::floating)).dump(),
            R"({"1":{"0":"0.3333333333333333"}})");
  EXPECT_TRUE(truncation_notes(evaluate_calc("e1 + e2")).empty());
  // Two truncated coefficients, in the blade order: e0/(1+eps) has valuation 0 (O(eps^8)),
  // e12/(eps + eps^2) = e12/eps (1 - eps + ...) has valuation -1 (O(eps^7)).
  EXPECT_EQ(truncation_notes(evaluate_calc("e12/(eps + eps^2) + e0/(1 + eps)")),
            (std::vector<std::string>{
                "the e0 coefficient is known only up to O(\xCE\xB5\xE2\x81\xB8)",
                "the e12 coefficient is known only up to O(\xCE\xB5\xE2\x81\xB7)"}));
}

TEST(CalcErrors, MalformedExpressions) {
  for (const char* expr : {"", "1 +", "(1", "1 2", "$", "e1 +* e2", "1..2", ")", "rev(",
                           "a = ", "= 1", "2e1", "1;2 3", "e1 ** 2", "1 + \xCE\xB5"}) {
    const Failure f = failure(expr);
    EXPECT_TRUE(f.malformed) << expr;
    EXPECT_TRUE(f.formatted.starts_with("malformed expression: error at column ")) << f.formatted;
  }
  // The caret is under the offending character.
  EXPECT_EQ(failure("1 + )").formatted,
            "malformed expression: error at column 5: unexpected ')' (expected a number, name or "
            "'(')\n  1 + )\n      ^\n");
  EXPECT_TRUE(contains(failure("(1 + 2").formatted, "  (1 + 2\n        ^\n"));
}

TEST(CalcErrors, EvaluationErrorsAreLocated) {
  // The offending node: the operator of a division, the exponent, the name, the assignment target.
  const Failure div = failure("e1 + 2/(eps - eps)");
  EXPECT_EQ(div.position, 6u);
  EXPECT_EQ(div.message, "division by zero");
  EXPECT_EQ(div.formatted,
            "cannot evaluate: error at column 7: division by zero\n  e1 + 2/(eps - eps)\n"
            "        ^\n");
  EXPECT_EQ(failure("e1^(0 - 3)").position, 4u);  // the exponent, a sum, is at its first term
  EXPECT_EQ(failure("a = 1;\nb = c").formatted,
            "cannot evaluate: error at line 2, column 5: unknown name 'c'\n  b = c\n      ^\n");
  EXPECT_EQ(failure("x = 1; eps = 2").position, 7u);
  // Errors of the algebra come out located, too (limit of 1/eps at the call).
  const Failure lim = failure("1 + limit(e1/eps)");
  EXPECT_EQ(lim.position, 4u);
  EXPECT_TRUE(contains(lim.message, "negative powers")) << lim.message;
  // Both kinds are SourceErrors with exit status 2.
  try {
    (void)evaluate_calc("1/0");
    FAIL() << "no error";
  } catch (const SourceError& e) {
    EXPECT_EQ(e.status(), ExitStatus::invalid_input);
    EXPECT_EQ(exit_status(e), 2);
  }
}

TEST(CalcErrors, EvaluationErrors) {
  struct Case {
    const char* expr;
    const char* message;
    const char* caret;  // the source line and caret line expected in the diagnostic
  };
  const Case cases[] = {
      {"1/0", "division by zero", "  1/0\n   ^\n"},
      {"e1/(eps - eps)", "division by zero", nullptr},
      {"e2/(e1*e1 - 1)", "division by zero", nullptr},
      {"1/e1", "scalar", "  1/e1\n   ^\n"},
      {"1/(1 + e1)", "scalar", nullptr},
      {"e1^-1", "negative exponent", "  e1^-1\n     ^\n"},
      {"e1^(1/2)", "integer", nullptr},
      {"e1^0.5", "integer", nullptr},
      {"e1^eps", "integer", nullptr},
      {"e1^e1", "scalar", nullptr},
      {"e1^4097", "4096", nullptr},
      {"e1^(1/(1 + eps))", "exact integer", nullptr},
      {"e1^(2*2^70)", "out of range", nullptr},
      {"1/(1 + e1/(1 + eps) - e1/(1 + eps))", "scalar", nullptr},  // an O(eps^8) e1 part
      {"2^(2^40)", "4096", nullptr},
      {"limit(e0*e0)", "negative powers", "  limit(e0*e0)\n  ^\n"},
      {"limit(e1/eps + 1)", "negative powers", nullptr},
      {"x + 1", "unknown name 'x'", "  x + 1\n  ^\n"},
      {"e11", "unknown name 'e11'", nullptr},
      {"weight(e12)", "must be a vector", nullptr},
      {"weight(1 + e0)", "has a 1 component", nullptr},
      {"rotor(0, 0, 1, 3/5)", "argument", nullptr},
      {"rotor(e1, 0, 1, 3/5, 4/5)", "scalar", nullptr},
      {"e4", "unknown name", nullptr},
      {"epsilon", "unknown name", nullptr},
      {"foo(1)", "unknown function 'foo'", nullptr},
      {"rev", "function", nullptr},
      {"e1(2)", "not a function", nullptr},
      {"a = 1; a(2)", "not a function", nullptr},
      {"rev(e1, e2)", "1 argument", "  rev(e1, e2)\n  ^\n"},
      {"rev()", "1 argument", nullptr},
      {"limit()", "1 argument", nullptr},
      {"grade(e1)", "2 arguments", nullptr},
      {"inner(e1)", "2 arguments", nullptr},
      {"outer(e1, e2, e3)", "2 arguments", nullptr},
      {"point(1, 2)", "3 arguments", nullptr},
      {"translator(1, 2, 3, 4)", "3 arguments", nullptr},
      {"grade(e1, 5)", "0..4", "  grade(e1, 5)\n            ^\n"},
      {"grade(e1, -1)", "0..4", nullptr},
      {"grade(e1, 1.5)", "integer", nullptr},
      {"grade(e1, e1)", "scalar", nullptr},
      {"point(e1, 2, 3)", "scalar", nullptr},
      {"translator(1, 2, e12)", "scalar", nullptr},
      {"eps = 2", "built-in", nullptr},
      {"e1 = 3", "built-in", nullptr},
      {"w = 3", "built-in", nullptr},
      {"rev = 1", "built-in", nullptr},
      {"a = 1; b", "unknown name 'b'", "  a = 1; b\n         ^\n"},
      {"b = b + 1", "unknown name 'b'", nullptr},
  };
  for (const Case& c : cases) {
    const Failure f = failure(c.expr);
    EXPECT_FALSE(f.malformed) << c.expr;
    EXPECT_TRUE(contains(f.message, c.message)) << c.expr << "\n" << f.message;
    EXPECT_TRUE(f.formatted.starts_with("cannot evaluate: error at column ")) << f.formatted;
    if (c.caret) {
      EXPECT_TRUE(contains(f.formatted, c.caret)) << c.expr << "\n" << f.formatted;
    }
  }
}

TEST(CalcErrors, PathologicalInputIsRejectedQuickly) {
  // Deep nesting: an error, not a stack overflow (100 times kMaxDepth, within the program length
  // limit).
  const std::string deep = std::string(25600, '(') + "1" + std::string(25600, ')');
  EXPECT_TRUE(contains(failure(deep).message, "nested too deeply"));
  EXPECT_TRUE(contains(failure("e1*" + std::string(5000, '-') + "1").message, "nested too deeply"));
  EXPECT_TRUE(failure("2" + std::string(5000, '^') + "2").malformed);
  std::string tower = "1";
  for (int i = 0; i < 5000; ++i) tower += "^1";
  EXPECT_TRUE(contains(failure(tower).message, "nested too deeply"));
  std::string calls;
  for (int i = 0; i < 5000; ++i) calls += "rev(";
  EXPECT_TRUE(contains(failure(calls + "1").message, "nested too deeply"));
  // Results that would take too long or too much memory.
  EXPECT_TRUE(contains(failure("(1 + eps)^4096").message, "too large"));
  EXPECT_TRUE(contains(failure("(eps^4096)^4096").message, "too large"));
  EXPECT_TRUE(contains(failure("(2^4096)^4096").message, "too large"));
  EXPECT_TRUE(contains(failure("a = 2^4096; a = a^4096; a").message, "too large"));
  EXPECT_TRUE(contains(failure("a = 3^4096; a = a*a; a = a*a; a = a*a; a = a*a; a = a*a; "
                               "a = a*a; a = a*a; a = a*a; a = a*a; a = a*a; a")
                           .message,
                       "too large"));
  // A long flat sum is fine (chains do not nest).
  std::string sum = "1";
  for (int i = 1; i < 10000; ++i) sum += "+1";
  EXPECT_EQ(value(sum), J(R"({"1": {"0": "10000"}})"));
}

TEST(CalcLimits, BoundsAreWhereTheyAreSaid) {
  // The exponent limit, on both sides.
  EXPECT_EQ(value("(-1)^" + std::to_string(calc::kMaxExponent)), J(R"({"1": {"0": "1"}})"));
  EXPECT_TRUE(contains(failure("e1^" + std::to_string(calc::kMaxExponent + 1)).message,
                       "exceeds the limit 4096"));
  // The span limit of a power: (1 + eps^8)^k spans 8k powers of eps.
  const std::int64_t k = calc::kMaxPowerSpan / 8;
  EXPECT_EQ(value("(1 + eps^8)^" + std::to_string(k))["1"].size(), static_cast<std::size_t>(k) + 1);
  EXPECT_TRUE(
      contains(failure("(1 + eps^8)^" + std::to_string(k + 1)).message, "span more than 1024"));
  // Division by a non-monomial: kDivisionTerms powers past the quotient's valuation.
  const CalcExact q = std::get<CalcExact>(evaluate_calc("e2/(eps^3 + eps^4)"));
  EXPECT_EQ(q[4].valuation(), -3);
  EXPECT_EQ(q[4].precision(), -3 + calc::kDivisionTerms);
  EXPECT_EQ(q[4].terms().size(), static_cast<std::size_t>(calc::kDivisionTerms));
  // Nesting: kMaxDepth levels of parentheses are fine, one more is not.
  const int d = calc::kMaxDepth - 1;  // the whole expression is one level
  EXPECT_EQ(value(std::string(d, '(') + "e1" + std::string(d, ')')), J(R"({"e1": {"0": "1"}})"));
  EXPECT_TRUE(failure(std::string(d + 1, '(') + "e1" + std::string(d + 1, ')')).malformed);
}

// A random exact multivector as a calc expression and, built independently with the algebra's
// own constructors, as a value: a sum of terms c ε^k e_A.
struct RandomElement {
  std::string source;
  CalcExact value;
};

RandomElement random_element(g4motion::test::Rng& rng) {
  static const char* kNames[16] = {"1",  "e0",  "e1",  "e01",  "e2",  "e02",  "e12",  "e012",
                                   "e3", "e03", "e13", "e013", "e23", "e023", "e123", "w"};
  std::uniform_int_distribution<int> terms(1, 5), mask(0, 15), power(-3, 3), num(-50, 50),
      den(1, 12);
  RandomElement r;
  const int n = terms(rng);
  for (int i = 0; i < n; ++i) {
    const int m = mask(rng), k = power(rng), a = num(rng), b = den(rng);
    const cpp_rational c(a, b);
    r.value = r.value + CalcExact::blade(m, g4motion::Laurent<cpp_rational>::monomial(c, k));
    if (i) r.source += " + ";
    r.source += "(" + std::to_string(a) + ")/" + std::to_string(b) + "*" + kNames[m];
    if (k > 0) r.source += "*eps^" + std::to_string(k);
    if (k < 0) r.source += "/eps^" + std::to_string(-k);
  }
  return r;
}

TEST(CalcRoundTrip, RandomExactExpressionsEvaluateAndReadBack) {
  g4motion::test::Rng rng(20180501);
  for (int trial = 0; trial < 40; ++trial) {
    const RandomElement a = random_element(rng), b = random_element(rng);
    // Sums and geometric products evaluate to what the algebra computes directly.
    const std::string source =
        "a = " + a.source + "; b = " + b.source + "; a*b - rev(b) + grade(a, 2)";
    const CalcExact expected = a.value * b.value - b.value.reverse() + a.value.grade(2);
    const CalcValue v = evaluate_calc(source);
    ASSERT_EQ(std::get<CalcExact>(v), expected) << source;
    // Printed as JSON and read back: the same value, and the same text.
    const CalcValue back = calc_value_from_json(json::parse(to_json(v).dump()));
    EXPECT_EQ(std::get<CalcExact>(back), expected) << source;
    EXPECT_EQ(to_text(back), to_text(v));
    // The same program in doubles reads back bit for bit (shortest round-trip text).
    const CalcValue f = evaluate_calc(source, CalcMode::floating);
    const CalcValue fback =
        calc_value_from_json(json::parse(to_json(f).dump()), CalcMode::floating);
    EXPECT_EQ(std::get<CalcFloat>(fback), std::get<CalcFloat>(f)) << source;
  }
}

TEST(CalcRoundTrip, ReadingJsonRejectsWhatToJsonDoesNotWrite) {
  const auto pointer_of = [](const std::string& text) {
    try {
      (void)calc_value_from_json(json::parse(text));
    } catch (const InputError& e) {
      return e.pointer();
    }
    ADD_FAILURE() << "no error for " << text;
    return std::string("?");
  };
  EXPECT_EQ(pointer_of("[]"), "");
  EXPECT_EQ(pointer_of(R"({"e21": {"0": "1"}})"), "/e21");
  EXPECT_EQ(pointer_of(R"({"e1": 1})"), "/e1");
  EXPECT_EQ(pointer_of(R"({"e1": {"x": "1"}})"), "/e1/x");
  EXPECT_EQ(pointer_of(R"({"e1": {"+1": "1"}})"), "/e1/+1");
  EXPECT_EQ(pointer_of(R"({"e1": {"0": 1}})"), "/e1/0");
  EXPECT_EQ(pointer_of(R"({"e1": {"0": "1/0"}})"), "/e1/0");
  EXPECT_EQ(pointer_of(R"({"e1": {"0": "0.5"}})"), "/e1/0");  // exact mode: n or n/d only
  EXPECT_EQ(as_json(calc_value_from_json(J(R"({"e1": {"0": "0.5"}})"), CalcMode::floating)),
            J(R"({"e1": {"0": "0.5"}})"));
  EXPECT_EQ(as_json(calc_value_from_json(J("{}"))), J("{}"));
}

}  // namespace
