// Tests of the calc language's tokenizer and parser (syntax only) and of its diagnostics:
// io/include/g4motion/io/calc_parser.hpp.
#include "g4motion/io/calc_parser.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using namespace g4motion::io::calc;
using g4motion::io::CalcParseError;
using g4motion::io::SourceError;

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
  } catch (const CalcParseError& e) {
    return e.position();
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
  EXPECT_THROW(parse(deep), CalcParseError);
  std::string minus(100000, '-');
  EXPECT_THROW(parse(minus + "1"), CalcParseError);
  std::string tower = "2";
  for (int i = 0; i < 100000; ++i) tower += "^2";
  EXPECT_THROW(parse(tower), CalcParseError);
  std::string calls;
  for (int i = 0; i < 100000; ++i) calls += "rev(";
  EXPECT_THROW(parse(calls), CalcParseError);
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

TEST(CalcParser, ErrorsAreSourceErrorsWithStatus2) {
  try {
    parse("1 + )");
    FAIL() << "no error";
  } catch (const SourceError& e) {
    EXPECT_EQ(e.position(), 4u);
    EXPECT_EQ(std::string(e.what()), "unexpected ')' (expected a number, name or '(')");
    EXPECT_EQ(e.status(), g4motion::io::ExitStatus::invalid_input);
  }
}

}  // namespace
