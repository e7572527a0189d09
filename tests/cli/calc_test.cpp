// Tests of the `g4motion calc` command: its arguments, output streams and exit statuses, in-process
// through run_calc and once through the real binary. The language itself (parser, evaluator,
// printers, errors) is tested as library functions in tests/io/calc_test.cpp and
// tests/io/calc_parser_test.cpp.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/cli_test_util.hpp"
#include "commands.hpp"

namespace {

using nlohmann::json;

using g4motion::cli::test::CommandResult;

CommandResult calc(const g4motion::cli::Args& args) {
  return g4motion::cli::test::run_command(g4motion::cli::run_calc, args);
}

json J(const std::string& text) { return json::parse(text); }

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(CalcCommand, PrintsTheValueOnStdout) {
  // Text: the paper's style, one line.
  const CommandResult t = calc({"2/eps*e0 - 1/2*e0 + 3*e1"});
  EXPECT_EQ(t.status, 0);
  EXPECT_EQ(t.out, "(2\xCE\xB5\xE2\x81\xBB\xC2\xB9 - 1/2) e0 + 3 e1\n");
  EXPECT_EQ(t.err, "");
  EXPECT_EQ(calc({"e1 - e1"}).out, "0\n");
  // --json: one line of JSON, keys in print order.
  const CommandResult j = calc({"--json", "e2 + 2/eps*e0 - 1/2*e0"});
  EXPECT_EQ(j.status, 0);
  EXPECT_EQ(j.out, "{\"e0\":{\"-1\":\"2\",\"0\":\"-1/2\"},\"e2\":{\"0\":\"1\"}}\n");
  EXPECT_EQ(j.err, "");
  // --float: doubles, shortest round-trip text.
  EXPECT_EQ(calc({"--float", "--json", "1/3 + 0.1"}).out,
            "{\"1\":{\"0\":\"0.43333333333333335\"}}\n");
  EXPECT_EQ(calc({"--float", "3/4*e1"}).out, "0.75 e1\n");
}

TEST(CalcCommand, TruncatedSeries) {
  // Text shows the O() bound; --json, which has no field for it, notes it on stderr.
  const CommandResult t = calc({"1/(1 - eps)"});
  EXPECT_EQ(t.status, 0);
  EXPECT_TRUE(contains(t.out, " + O(\xCE\xB5\xE2\x81\xB8)\n")) << t.out;
  EXPECT_EQ(t.err, "");
  const CommandResult j = calc({"--json", "e12/(eps + eps^2) + e0/(1 + eps)"});
  EXPECT_EQ(j.status, 0);
  EXPECT_EQ(json::parse(j.out).size(), 2u);
  EXPECT_EQ(
      j.err,
      "g4motion calc: note: the e0 coefficient is known only up to O(\xCE\xB5\xE2\x81\xB8)\n"
      "g4motion calc: note: the e12 coefficient is known only up to O(\xCE\xB5\xE2\x81\xB7)\n");
}

TEST(CalcCommand, ErrorsGoToStderrWithStatus2) {
  const CommandResult malformed = calc({"1 + )"});
  EXPECT_EQ(malformed.status, 2);
  EXPECT_EQ(malformed.out, "");
  EXPECT_EQ(malformed.err,
            "g4motion calc: malformed expression: error at column 5: unexpected ')' (expected a "
            "number, name or '(')\n  1 + )\n      ^\n");
  const CommandResult eval = calc({"--json", "1/0"});
  EXPECT_EQ(eval.status, 2);
  EXPECT_EQ(eval.out, "");
  EXPECT_EQ(eval.err,
            "g4motion calc: cannot evaluate: error at column 2: division by zero\n  1/0\n   ^\n");
  const CommandResult big = calc({"--float", "1" + std::string(400, '0')});  // beyond double
  EXPECT_EQ(big.status, 2);
  EXPECT_TRUE(
      big.err.starts_with("g4motion calc: cannot evaluate: error at column 1: number out "
                          "of range\n"))
      << big.err;
}

TEST(CalcOptions, HelpUnknownOptionsAndArguments) {
  const CommandResult help = calc({"--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_TRUE(contains(help.out, "usage: g4motion calc"));
  EXPECT_EQ(calc({"-h"}).status, 0);
  EXPECT_EQ(help.err, "");
  EXPECT_EQ(calc({"-h"}).out, help.out);
  // Usage errors: the message, then the pointer to --help, on stderr; status 2.
  const std::string see_help = "see 'g4motion calc --help'\n";
  const CommandResult bad = calc({"--bogus", "1"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.out, "");
  EXPECT_EQ(bad.err, "g4motion calc: unknown option '--bogus'\n" + see_help);
  EXPECT_EQ(calc({"1", "--json", "--e1"}).err, "g4motion calc: unknown option '--e1'\n" + see_help);
  EXPECT_EQ(calc({}).status, 2);
  EXPECT_EQ(calc({}).err,
            "g4motion calc: expected exactly one EXPR argument, got 0 (quote the expression)\n" +
                see_help);
  EXPECT_EQ(calc({"--json"}).status, 2);
  EXPECT_EQ(calc({"1", "2"}).status, 2);
  EXPECT_TRUE(
      calc({"1", "2"}).err.starts_with("g4motion calc: expected exactly one EXPR argument, got 2"));
  // An expression starting with '-' is an expression; '--' also ends the options.
  const CommandResult neg = calc({"--json", "-e1^2"});
  EXPECT_EQ(neg.status, 0) << neg.err;
  EXPECT_EQ(json::parse(neg.out), J(R"({"1": {"0": "-1"}})"));
  EXPECT_EQ(calc({"-1"}).out, "-1\n");
  const CommandResult dashdash = calc({"--json", "--", "--e1"});
  EXPECT_EQ(dashdash.status, 0) << dashdash.err;
  EXPECT_EQ(json::parse(dashdash.out), J(R"({"e1": {"0": "1"}})"));
  // After '--' even '--json' and '--' are arguments (here two EXPRs, one too many).
  EXPECT_EQ(calc({"--", "--json", "1"}).status, 2);
  EXPECT_EQ(calc({"--", "--"}).status, 2);  // '--' is not an expression
  EXPECT_TRUE(calc({"--", "--"}).err.starts_with("g4motion calc: malformed expression"));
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
  const std::string expr =
      "--float --json 'S = (1 + 0.3*e12)*(1 + 0.5*eps*e01 - 0.25*eps*e03); rev(S)*point(1,2,3)*S'";
  std::string unlimited;
  ASSERT_EQ(run(expr, unlimited), 0) << unlimited;
  for (const char* isa : {"generic", "avx2", "avx512", ""}) {
    EXPECT_EQ(run(expr, output, std::string("G4MOTION_ISA=") + isa), 0) << isa << ": " << output;
    EXPECT_EQ(output, unlimited) << isa;
  }
  EXPECT_EQ(run("'e1*e2'", output, "G4MOTION_ISA=sse9"), 2);
  EXPECT_TRUE(contains(
      output, "g4motion: G4MOTION_ISA must be one of generic, avx2, avx512 (or unset); got 'sse9'"))
      << output;
}

}  // namespace
