// Tests of `g4motion demo`: it runs, is short, every internal check passes, and the numbers it
// prints agree with values worked out by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>

#include "commands.hpp"

namespace {

struct DemoRun {
  int code;
  std::string out, err;
};

DemoRun demo(const g4motion::cli::Args& args) {
  std::ostringstream out, err;
  const int code = g4motion::cli::run_demo(args, out, err);
  return {code, out.str(), err.str()};
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(Demo, RunsShortAndAllChecksPass) {
  const DemoRun r = demo({});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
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
  const DemoRun help = demo({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_TRUE(contains(help.out, "usage: g4motion demo"));
  const DemoRun bad = demo({"--bogus"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "--bogus"));
}

}  // namespace
