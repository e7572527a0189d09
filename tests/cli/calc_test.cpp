// Tests of `g4motion calc`: the tokenizer and parser (syntax only), then the evaluator through
// run_calc in-process (exit codes and the JSON output), then the real binary once.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <boost/multiprecision/cpp_int.hpp>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "calc_parser.hpp"
#include "commands.hpp"

namespace {

using namespace g4motion::cli::calc;

std::string sx(const std::string& src) {
  const Program p = parse(src);
  std::string out;
  for (std::size_t i = 0; i < p.statements.size(); ++i) {
    if (i) out += "; ";
    if (p.statements[i].target) out += *p.statements[i].target + " = ";
    out += to_sexpr(p.statements[i].expr);
  }
  return out;
}

std::size_t parse_error_pos(const std::string& src) {
  try {
    parse(src);
  } catch (const ParseError& e) {
    return e.pos();
  }
  ADD_FAILURE() << "no parse error for: " << src;
  return static_cast<std::size_t>(-1);
}

TEST(CalcTokenizer, KindsAndPositions) {
  const auto t = tokenize("a = 0.25*e012^(2) ;x");
  ASSERT_EQ(t.size(), 12u);
  EXPECT_EQ(t[0].kind, TokenKind::Name);
  EXPECT_EQ(t[0].text, "a");
  EXPECT_EQ(t[1].kind, TokenKind::Assign);
  EXPECT_EQ(t[2].kind, TokenKind::Number);
  EXPECT_EQ(t[2].text, "0.25");
  EXPECT_EQ(t[2].pos, 4u);
  EXPECT_EQ(t[3].kind, TokenKind::Star);
  EXPECT_EQ(t[4].text, "e012");
  EXPECT_EQ(t[5].kind, TokenKind::Caret);
  EXPECT_EQ(t[6].kind, TokenKind::LParen);
  EXPECT_EQ(t[8].kind, TokenKind::RParen);
  EXPECT_EQ(t[9].kind, TokenKind::Semicolon);
  EXPECT_EQ(t[9].pos, 18u);
  EXPECT_EQ(t[11].kind, TokenKind::End);
  EXPECT_EQ(t[11].pos, 20u);
}

TEST(CalcTokenizer, RejectsBadCharactersAtTheirPosition) {
  EXPECT_EQ(parse_error_pos("1 + $"), 4u);
  EXPECT_EQ(parse_error_pos("1 + #2"), 4u);
  EXPECT_EQ(parse_error_pos("1.x"), 2u);    // digit required after '.'
  EXPECT_EQ(parse_error_pos("1.5.2"), 3u);  // a second '.'
  EXPECT_EQ(parse_error_pos(".5"), 0u);
  EXPECT_EQ(parse_error_pos("2e1"), 1u);           // no scientific notation, no juxtaposition
  EXPECT_EQ(parse_error_pos("1 + \xCE\xB5"), 4u);  // a UTF-8 epsilon
}

TEST(CalcParser, PrecedenceAndAssociativity) {
  EXPECT_EQ(sx("1 + 2 * 3"), "(1 + (2 * 3))");
  EXPECT_EQ(sx("1 - 2 - 3"), "(1 - 2 - 3)");  // flat, evaluated left to right
  EXPECT_EQ(sx("1 / 2 * 3"), "(1 / 2 * 3)");
  EXPECT_EQ(sx("-e1^2"), "(-(e1^2))");
  EXPECT_EQ(sx("-2*3"), "((-2) * 3)");
  EXPECT_EQ(sx("2^3^2"), "(2^(3^2))");  // right-associative
  EXPECT_EQ(sx("2^-1"), "(2^(-1))");
  EXPECT_EQ(sx("(1 + 2) * 3"), "((1 + 2) * 3)");
  EXPECT_EQ(sx("--e1"), "(-(-e1))");
  EXPECT_EQ(sx("1 - -2"), "(1 - (-2))");
  EXPECT_EQ(sx("(e1 + e2)^2"), "((e1 + e2)^2)");
  EXPECT_EQ(sx("eps*e0^2"), "(eps * (e0^2))");
}

TEST(CalcParser, CallsAndStatements) {
  EXPECT_EQ(sx("grade(e1 + e12, 2)"), "grade((e1 + e12), 2)");
  EXPECT_EQ(sx("f()"), "f()");
  EXPECT_EQ(sx("a = 1; b = a*2; b"), "a = 1; b = (a * 2); b");
  EXPECT_EQ(sx("1;;2;"), "1; 2");
  EXPECT_EQ(sx("  x\n+\ty  "), "(x + y)");
  EXPECT_EQ(sx("rev(translator(1, 2, 3))"), "rev(translator(1, 2, 3))");
}

TEST(CalcParser, MalformedExpressionsPointAtTheOffendingCharacter) {
  EXPECT_EQ(parse_error_pos(""), 0u);
  EXPECT_EQ(parse_error_pos(" ; "), 3u);
  EXPECT_EQ(parse_error_pos("1 +"), 3u);
  EXPECT_EQ(parse_error_pos("1 + * 2"), 4u);
  EXPECT_EQ(parse_error_pos("(1 + 2"), 6u);
  EXPECT_EQ(parse_error_pos("1 + 2)"), 5u);
  EXPECT_EQ(parse_error_pos("1 2"), 2u);
  EXPECT_EQ(parse_error_pos("e1 e2"), 3u);
  EXPECT_EQ(parse_error_pos("rev(e1"), 6u);
  EXPECT_EQ(parse_error_pos("rev(e1,)"), 7u);
  EXPECT_EQ(parse_error_pos("rev(,e1)"), 4u);
  EXPECT_EQ(parse_error_pos("a = = 1"), 4u);
  EXPECT_EQ(parse_error_pos("a = b = 1"), 6u);
  EXPECT_EQ(parse_error_pos("1 = 2"), 2u);
  EXPECT_EQ(parse_error_pos("+1"), 0u);  // no unary plus in the spec
  EXPECT_EQ(parse_error_pos("2^"), 2u);
  EXPECT_EQ(parse_error_pos("()"), 1u);
  EXPECT_EQ(parse_error_pos("1,2"), 1u);
}

TEST(CalcParser, NestingIsLimited) {
  const int n = kMaxDepth + 10;
  EXPECT_NO_THROW(parse(std::string(100, '(') + "1" + std::string(100, ')')));
  const std::string deep = std::string(n, '(') + "1" + std::string(n, ')');
  EXPECT_THROW(parse(deep), ParseError);
  std::string minus(100000, '-');
  EXPECT_THROW(parse(minus + "1"), ParseError);
  std::string tower = "2";
  for (int i = 0; i < 100000; ++i) tower += "^2";
  EXPECT_THROW(parse(tower), ParseError);
  std::string calls;
  for (int i = 0; i < 100000; ++i) calls += "rev(";
  EXPECT_THROW(parse(calls), ParseError);
  // A long flat sum is fine: chains do not nest.
  std::string sum = "1";
  for (int i = 0; i < 100000; ++i) sum += "+1";
  EXPECT_NO_THROW(parse(sum));
}

TEST(CalcParser, DiagnosticHasCaretUnderTheColumn) {
  const std::string d = format_diagnostic("1 + )", 4, "unexpected ')'");
  EXPECT_EQ(d, "error at column 5: unexpected ')'\n  1 + )\n      ^\n");
  // Columns count characters, not bytes; multi-line sources name the line.
  const std::string u = format_diagnostic("\xCE\xB5 + $", 5, "bad");
  EXPECT_EQ(u, "error at column 5: bad\n  \xCE\xB5 + $\n      ^\n");
  const std::string m = format_diagnostic("a = 1;\nb = )", 11, "bad");
  EXPECT_EQ(m, "error at line 2, column 5: bad\n  b = )\n      ^\n");
  const std::string end = format_diagnostic("1 +", 3, "unexpected end");
  EXPECT_EQ(end, "error at column 4: unexpected end\n  1 +\n     ^\n");
}

// ---- evaluation through run_calc ----------------------------------------------------------

using nlohmann::json;

struct CalcRun {
  int code;
  std::string out, err;
};

CalcRun calc(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int code = g4motion::cli::run_calc(args, out, err);
  return {code, out.str(), err.str()};
}

// The --json value of an expression that must evaluate (exit 0, nothing on stderr).
json value(const std::string& expr, bool use_float = false) {
  std::vector<std::string> args = {"--json"};
  if (use_float) args.push_back("--float");
  args.push_back(expr);
  const CalcRun r = calc(args);
  EXPECT_EQ(r.code, 0) << expr << "\n" << r.err;
  EXPECT_EQ(r.err, "") << expr;
  try {
    return json::parse(r.out);
  } catch (const json::exception& e) {
    ADD_FAILURE() << expr << ": output is not JSON: " << r.out;
    return json();
  }
}

// A single blade with integer/rational coefficients by power: {"e0": {"-1": "1"}}.
json J(const std::string& text) { return json::parse(text); }

// An expression that must fail with exit status 2, a message on stderr and nothing on stdout.
std::string fails(const std::string& expr) {
  const CalcRun r = calc({expr});
  EXPECT_EQ(r.code, 2) << expr << "\n" << r.out;
  EXPECT_EQ(r.out, "") << expr;
  EXPECT_NE(r.err.find("g4motion calc: "), std::string::npos) << expr << "\n" << r.err;
  EXPECT_NE(r.err.find('^'), std::string::npos) << "no caret for: " << expr << "\n" << r.err;
  return r.err;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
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
    const CalcRun r = calc({"--json", "1/(1 + eps)"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(json::parse(r.out), (json{{"1", geometric}}));
    EXPECT_TRUE(contains(r.err, "O(")) << r.err;  // the truncation is reported
  }
  // e0/(eps^-1 + 1) = eps e0/(1 + eps): valuation 1, powers 1..8.
  json shifted = json::object();
  for (int k = 0; k < 8; ++k) shifted[std::to_string(k + 1)] = k % 2 ? "-1" : "1";
  EXPECT_EQ(calc({"--json", "e0/(1/eps + 1)"}).code, 0);
  EXPECT_EQ(json::parse(calc({"--json", "e0/(1/eps + 1)"}).out), (json{{"e0", shifted}}));
  // A quotient that is a polynomial comes out exact: (1 + eps)^2/(1 + eps) = 1 + eps.
  EXPECT_EQ(value("(1 + eps)^2/(1 + eps)"), J(R"({"1": {"0": "1", "1": "1"}})"));
  // The text output shows the O() bound.
  const CalcRun t = calc({"1/(1 - eps)"});
  EXPECT_EQ(t.code, 0);
  EXPECT_TRUE(contains(t.out, "O(")) << t.out;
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
  EXPECT_EQ(calc({"--float", "1/0"}).code, 2);
  EXPECT_EQ(calc({"--float", "1" + std::string(400, '0')}).code, 2);  // beyond double
  EXPECT_EQ(calc({"--float", "e1^0.5"}).code, 2);
  const CalcRun series = calc({"--float", "--json", "1/(1 + eps)"});
  EXPECT_EQ(series.code, 0);
  EXPECT_EQ(json::parse(series.out)["1"].size(), 8u);
}

TEST(CalcEval, TextOutput) {
  const CalcRun r = calc({"2/eps*e0 + 3*e1"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(contains(r.out, "e0")) << r.out;
  EXPECT_TRUE(contains(r.out, "e1")) << r.out;
  EXPECT_TRUE(contains(r.out, "\xCE\xB5")) << r.out;  // ε
  EXPECT_EQ(r.out.back(), '\n');
  const CalcRun zero = calc({"e1 - e1"});
  EXPECT_EQ(zero.code, 0);
  EXPECT_EQ(zero.out, "0\n");
}

TEST(CalcErrors, MalformedExpressions) {
  for (const char* expr : {"", "1 +", "(1", "1 2", "$", "e1 +* e2", "1..2", ")", "rev(",
                           "a = ", "= 1", "2e1", "1;2 3", "e1 ** 2", "1 + \xCE\xB5"}) {
    const std::string err = fails(expr);
    EXPECT_TRUE(contains(err, "malformed")) << expr << "\n" << err;
  }
  // The caret is under the offending character.
  EXPECT_TRUE(contains(fails("1 + )"), "column 5: unexpected ')'"));
  EXPECT_TRUE(contains(fails("1 + )"), "  1 + )\n      ^\n"));
  EXPECT_TRUE(contains(fails("(1 + 2"), "  (1 + 2\n        ^\n"));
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
      {"1 + e21", "-e12", "  1 + e21\n      ^\n"},
      {"e31", "-e13", nullptr},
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
    const std::string err = fails(c.expr);
    EXPECT_TRUE(contains(err, "cannot evaluate")) << c.expr << "\n" << err;
    EXPECT_TRUE(contains(err, c.message)) << c.expr << "\n" << err;
    if (c.caret) {
      EXPECT_TRUE(contains(err, c.caret)) << c.expr << "\n" << err;
    }
  }
}

TEST(CalcErrors, PathologicalInputIsRejectedQuickly) {
  // Deep nesting: an error, not a stack overflow.
  const std::string deep = std::string(100000, '(') + "1" + std::string(100000, ')');
  EXPECT_TRUE(contains(fails(deep), "nested too deeply"));
  EXPECT_TRUE(contains(fails("e1*" + std::string(5000, '-') + "1"), "nested too deeply"));
  EXPECT_TRUE(contains(fails("2" + std::string(5000, '^') + "2"), "malformed"));
  std::string tower = "1";
  for (int i = 0; i < 5000; ++i) tower += "^1";
  EXPECT_TRUE(contains(fails(tower), "nested too deeply"));
  std::string calls;
  for (int i = 0; i < 5000; ++i) calls += "rev(";
  EXPECT_TRUE(contains(fails(calls + "1"), "nested too deeply"));
  // Results that would take too long or too much memory.
  EXPECT_TRUE(contains(fails("(1 + eps)^4096"), "too large"));
  EXPECT_TRUE(contains(fails("(eps^4096)^4096"), "too large"));
  EXPECT_TRUE(contains(fails("(2^4096)^4096"), "too large"));
  EXPECT_TRUE(contains(fails("a = 2^4096; a = a^4096; a"), "too large"));
  EXPECT_TRUE(contains(fails("a = 3^4096; a = a*a; a = a*a; a = a*a; a = a*a; a = a*a; a = a*a; "
                             "a = a*a; a = a*a; a = a*a; a = a*a; a"),
                       "too large"));
  // A long flat sum is fine (chains do not nest).
  std::string sum = "1";
  for (int i = 1; i < 10000; ++i) sum += "+1";
  EXPECT_EQ(value(sum), J(R"({"1": {"0": "10000"}})"));
}

TEST(CalcOptions, HelpUnknownOptionsAndArguments) {
  const CalcRun help = calc({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_TRUE(contains(help.out, "usage: g4motion calc"));
  EXPECT_EQ(calc({"-h"}).code, 0);
  const CalcRun bad = calc({"--bogus", "1"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "--bogus"));
  EXPECT_EQ(calc({}).code, 2);
  EXPECT_EQ(calc({"--json"}).code, 2);
  EXPECT_EQ(calc({"1", "2"}).code, 2);
  // An expression starting with '-' is an expression; '--' also ends the options.
  const CalcRun neg = calc({"--json", "-e1^2"});
  EXPECT_EQ(neg.code, 0) << neg.err;
  EXPECT_EQ(json::parse(neg.out), J(R"({"1": {"0": "-1"}})"));
  const CalcRun dashdash = calc({"--json", "--", "--e1"});
  EXPECT_EQ(dashdash.code, 0) << dashdash.err;
  EXPECT_EQ(json::parse(dashdash.out), J(R"({"e1": {"0": "1"}})"));
  // Option order does not matter.
  EXPECT_EQ(json::parse(calc({"e0*e0", "--float", "--json"}).out), J(R"({"1": {"-1": "1"}})"));
}

// The real binary: exit status 2 and the caret on stderr, end to end.
TEST(CalcBinary, ExitStatusEndToEnd) {
  const char* bin = std::getenv("G4MOTION_BIN");
  if (bin == nullptr) GTEST_SKIP() << "G4MOTION_BIN is not set (run through ctest)";
  auto run = [&](const std::string& args, std::string& output, const std::string& env = "") {
    const std::string cmd = env + " '" + bin + "' calc " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (p == nullptr) return -1;
    char buf[4096];
    std::size_t n;
    output.clear();
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) output.append(buf, n);
    const int status = pclose(p);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string output;
  EXPECT_EQ(run("'1 + * 2'", output), 2);
  EXPECT_TRUE(contains(output, "  1 + * 2\n      ^")) << output;
  EXPECT_EQ(run("'1/0'", output), 2);
  EXPECT_EQ(run("--nope 1", output), 2);
  EXPECT_EQ(run("--json 'eps*w*w'", output), 0);
  EXPECT_EQ(json::parse(output), J(R"({"1": {"0": "1"}})"));
  // G4MOTION_ISA limits the run-time kernels; every limit gives the same doubles, and a bad value
  // is a clear error, not a crash.
  const std::string expr = "--float --json 'S = (1 + 0.3*e12)*(1 + 0.5*eps*e01 - 0.25*eps*e03); rev(S)*point(1,2,3)*S'";
  std::string unlimited;
  ASSERT_EQ(run(expr, unlimited), 0) << unlimited;
  for (const char* isa : {"generic", "avx2", "avx512", ""}) {
    EXPECT_EQ(run(expr, output, std::string("G4MOTION_ISA=") + isa), 0) << isa << ": " << output;
    EXPECT_EQ(output, unlimited) << isa;
  }
  EXPECT_EQ(run("'e1*e2'", output, "G4MOTION_ISA=sse9"), 2);
  EXPECT_TRUE(contains(output, "g4motion: G4MOTION_ISA must be one of generic, avx2, avx512 (or unset); got 'sse9'"))
      << output;
}

}  // namespace
