// Tests of `g4motion demo` and of the library function behind it (lemma_2_4_demo,
// g4motion/experiments/demo.hpp): it runs, is short, every internal check passes, the numbers it
// prints agree with values worked out by hand, and the command prints the report's lines.
#include "g4motion/experiments/demo.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "cli/cli_test_util.hpp"
#include "commands.hpp"

namespace {

using g4motion::cli::test::CommandResult;

CommandResult demo(const g4motion::cli::Args& args) {
  return g4motion::cli::test::run_command(g4motion::cli::run_demo, args);
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(Demo, RunsShortAndAllChecksPass) {
  const CommandResult r = demo({});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(contains(r.out, "all checks passed")) << r.out;
  EXPECT_FALSE(contains(r.out, "FAILED")) << r.out;
  EXPECT_TRUE(contains(r.out, "Lemma 2.4 (i)"));
  EXPECT_TRUE(contains(r.out, "Lemma 2.4 (ii)"));
  const auto lines = std::count(r.out.begin(), r.out.end(), '\n');
  EXPECT_GE(lines, 15);
  EXPECT_LE(lines, 40);
}

TEST(Demo, PrintsHandComputedValues) {
  const std::string out = demo({}).out;
  // Rotor c = 3/5, s = 4/5 about a = (2/3, 1/3, 2/3): R = 3/5 + 8/15 e12 - 4/15 e13 + 8/15 e23
  // (e31 = -e13).
  EXPECT_TRUE(contains(out, "3/5 + 8/15 e12 - 4/15 e13 + 8/15 e23")) << out;
  // T through d = (2, -1, 4): u = (1, -1/2, 2), |u|^2 = 21/4, so T̄T = 1 + (21/4)ε.
  EXPECT_TRUE(contains(out, "1 + (21/4)\xCE\xB5")) << out;
  // w(T̄PT) = 1 - εu² - 2ε(u·v) with u·v = 1 - 1 + 6 = 6: 1 - (69/4)ε.
  EXPECT_TRUE(contains(out, "1 - (69/4)\xCE\xB5")) << out;
  // Rodrigues by hand: cos γ = c² - s² = -7/25, sin γ = 2cs = 24/25, a·v = 10/3,
  // a×v = (-1/3, -4/3, 1): the rotated v is (101/45, -94/225, 667/225) (norm² 14), plus d.
  EXPECT_TRUE(contains(out, "(191/45, -319/225, 1567/225)")) << out;
  // Lemma 2.4 (ii): w(Q) tends to c = 3/5.
  EXPECT_TRUE(contains(out, "\xE2\x86\x92 3/5")) << out;
}

TEST(Demo, Options) {
  const CommandResult help = demo({"--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_TRUE(contains(help.out, "usage: g4motion demo"));
  const CommandResult bad = demo({"--bogus"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.out, "");
  const std::string see_help = "see 'g4motion demo --help'\n";
  EXPECT_EQ(bad.err, "g4motion demo: unknown option '--bogus' (it takes none)\n" + see_help);
  EXPECT_EQ(demo({"x"}).err, "g4motion demo: unexpected argument 'x'\n" + see_help);
}

TEST(Demo, ReportLinesAndChecks) {
  const g4motion::experiments::DemoReport report = g4motion::experiments::lemma_2_4_demo();
  EXPECT_TRUE(report.all_passed());
  ASSERT_EQ(report.checks.size(), 8u);
  // Each check is one line, "    check: <claim> ✓", in order; no line holds a newline.
  std::size_t next = 0;
  for (const std::string& line : report.lines) {
    EXPECT_EQ(line.find('\n'), std::string::npos) << line;
    if (!line.starts_with("    check: ")) continue;
    ASSERT_LT(next, report.checks.size()) << line;
    EXPECT_TRUE(report.checks[next].holds) << line;
    EXPECT_EQ(line, "    check: " + report.checks[next].claim + " \xE2\x9C\x93");
    ++next;
  }
  EXPECT_EQ(next, report.checks.size());
  EXPECT_EQ(report.lines.back(), "all checks passed");
  // The command prints exactly these lines.
  std::string text;
  for (const std::string& line : report.lines) text += line + '\n';
  EXPECT_EQ(demo({}).out, text);
  // A failed check makes the report fail.
  g4motion::experiments::DemoReport failed = report;
  failed.checks[3].holds = false;
  EXPECT_FALSE(failed.all_passed());
}

}  // namespace
