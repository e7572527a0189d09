// Usage errors of every subcommand (command.hpp): exactly two lines on standard error, the first
// naming the value at fault and what is allowed, the second pointing at --help; status 2; never the
// whole usage text (which --help prints on standard output).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli/cli_test_util.hpp"
#include "commands.hpp"

namespace {

using g4motion::cli::Args;
using g4motion::cli::test::CommandResult;
using g4motion::cli::test::run_command;

struct Case {
  std::string command;
  Args args;
  std::string first_line;  ///< what the first line must contain
};

CommandResult run(const std::string& command, const Args& args) {
  using namespace g4motion::cli;
  if (command == "calc") return run_command(run_calc, args);
  if (command == "sample") return run_command(run_sample, args);
  if (command == "solve") return run_command(run_solve, args);
  if (command == "demo") return run_command(run_demo, args);
  if (command == "reproduce") return run_command(run_reproduce, args);
  return run_command(run_compare, args);
}

void expect_one_line_and_help(const Case& c) {
  const CommandResult r = run(c.command, c.args);
  std::string shown = c.command;
  for (const std::string& a : c.args) shown += " " + a;
  EXPECT_EQ(r.status, 2) << shown << "\n" << r.err;
  const std::string prefix = "g4motion " + c.command + ": ";
  const std::string help = "see 'g4motion " + c.command + " --help'\n";
  const auto newline = r.err.find('\n');
  ASSERT_NE(newline, std::string::npos) << shown;
  const std::string first = r.err.substr(0, newline);
  EXPECT_EQ(first.rfind(prefix, 0), 0u) << shown << "\n" << r.err;
  EXPECT_NE(first.find(c.first_line), std::string::npos) << shown << "\n" << r.err;
  EXPECT_EQ(r.err.substr(newline + 1), help) << shown << "\n" << r.err;
  EXPECT_EQ(r.err.find("usage:"), std::string::npos) << shown;
  EXPECT_TRUE(r.out.empty()) << shown;
}

TEST(UsageErrors, AnUnknownOptionNamesItAndTheOptionsOfTheCommand) {
  for (const Case& c : std::vector<Case>{
           {"sample",
            {"--bogus"},
            "unknown option '--bogus' (options: --t, --n, --point, --json, --csv)"},
           {"solve", {"--bogus"}, "unknown option '--bogus' (options: --output)"},
           {"calc", {"--bogus"}, "unknown option '--bogus'"},
           {"demo", {"--bogus"}, "unknown option '--bogus' (it takes none)"},
           {"reproduce",
            {"--bogus"},
            "unknown option '--bogus' (options: --examples, --out, --script, --figures)"},
           {"compare",
            {"--suite", "3", "--bogus"},
            "unknown option '--bogus' (options: --methods, --suite"},
       })
    expect_one_line_and_help(c);
}

TEST(UsageErrors, AnUnexpectedArgumentIsNamed) {
  for (const Case& c : std::vector<Case>{{"demo", {"extra"}, "unexpected argument 'extra'"},
                                         {"reproduce", {"extra"}, "unexpected argument 'extra'"}})
    expect_one_line_and_help(c);
}

TEST(UsageErrors, ABadValueIsNamedWithWhatIsAllowed) {
  for (const Case& c : std::vector<Case>{
           // Not a number, negative (CLI11 alone would wrap it to 2^64 - 1), out of range, past
           // 2^64.
           {"compare",
            {"--suite", "abc"},
            "--suite: 'abc' is not allowed: expected an integer from 1 to 1000000"},
           {"compare",
            {"--suite", "-3"},
            "--suite: '-3' is not allowed: expected an integer from 1 to 1000000"},
           {"compare",
            {"--suite", "0"},
            "--suite: '0' is not allowed: expected an integer from 1 to 1000000"},
           {"compare", {"--suite", "1000001"}, "--suite: '1000001' is not allowed"},
           {"compare",
            {"--suite", "2", "--seed", "-1"},
            "--seed: '-1' is not allowed: expected an integer from 0 to 2^64 - 1"},
           {"compare",
            {"--suite", "2", "--seed", "18446744073709551616"},
            "--seed: '18446744073709551616' is not allowed"},
           {"compare",
            {"--suite", "2", "--threads", "x"},
            "--threads: 'x' is not allowed: expected an integer of at least 1"},
           {"compare",
            {"--suite", "2", "--threads", "0"},
            "--threads: '0' is not allowed: expected an integer of at least 1"},
           {"compare",
            {"--suite", "4", "--shard", "5/4"},
            "--shard must be K/M with integers 1 <= K <= M, got '5/4'"},
           {"compare", {"--suite", "4", "--shard", "x"}, "got 'x'"},
           {"sample", {"m.json", "--n", "abc"}, "--n: 'abc' is not an integer"},
           {"sample", {"m.json", "--t", "1,a"}, "'a' is not a number"},
       })
    expect_one_line_and_help(c);
}

TEST(UsageErrors, AnUnknownMethodIsNamedWithTheKnownOnes) {
  expect_one_line_and_help({"compare",
                            {"--suite", "4", "--methods", "g4_bezier,nonsense"},
                            "--methods: unknown method 'nonsense' (known: g4_bezier, "});
}

TEST(UsageErrors, AMissingOrRepeatedValueIsNamed) {
  for (const Case& c : std::vector<Case>{
           {"compare", {"--suite", "3", "--out"}, "--out needs a value"},
           {"reproduce", {"--out"}, "--out needs a value"},
           {"compare", {"--suite", "2", "--suite", "3"}, "--suite is given more than once"},
           {"solve", {}, "missing SPEC.json"},
       })
    expect_one_line_and_help(c);
}

TEST(UsageErrors, HelpStillPrintsTheUsage) {
  for (const std::string command : {"calc", "sample", "solve", "demo", "reproduce", "compare"}) {
    const CommandResult r = run(command, {"--help"});
    EXPECT_EQ(r.status, 0) << command;
    EXPECT_EQ(r.out.rfind("usage: g4motion " + command, 0), 0u) << command << "\n" << r.out;
  }
}

}  // namespace
