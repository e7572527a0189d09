// The comparison's output directory: results.csv (written and read back), summary.md,
// profiles.json, run.json (what was run, and the roles of its methods for the figures script),
// all written all or nothing (merging shard directories: compare_shards.hpp). Nothing here
// prints.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "g4motion/experiments/compare.hpp"
#include "g4motion/experiments/method_row.hpp"
#include "g4motion/io/json.hpp"

namespace g4motion::experiments {

/// What was run, recorded in run.json and checked by merge (compare_shards.hpp): "kind" ("specs"
/// or "suite"), "methods", "version", "problems", "partial", and for a suite "n", "seed" and
/// "shards" (the shards it holds, e.g. ["1/3"]). run.json also lists, under "roles", the methods
/// of the run that hold each role of the registry (methods.hpp), which the figures script reads.
struct RunInfo {
  std::string kind = "specs";
  std::vector<std::string> methods;
  std::size_t n = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> shards;
  /// run.json's "sign_rule": the rule (fitting/sign_rule.hpp) with which every problem's
  /// sign-dependent methods signed its poses — a name, or an object {problem: rule} when the
  /// problems differ (sign_rules_of); null: not recorded.
  io::Json sign_rule;
  std::string version;       ///< of the program that computed the rows
  std::size_t problems = 0;  ///< how many problems the run holds (make_run counts them)
  bool partial = false;      ///< a merge that lacks problems of the suite (--partial)
};

/// The problems' sign rules as run.json records them: the name when all share one (or there are
/// none), else an object {problem: name}.
io::Json sign_rules_of(const std::vector<fitting::CompareProblem>& problems);

/// The rows of a run, problem after problem, and how it was run.
struct CompareRun {
  RunInfo info;
  std::vector<MethodRow> rows;
  std::vector<ProblemResult> problems;  ///< with profiles (empty after a merge)
};

/// results.csv: a header, then one row per problem and method; numbers in their shortest
/// round-trip form, empty fields for unset values, the reason quoted as CSV.
std::string results_csv(const std::vector<MethodRow>& rows);
/// The rows of results.csv text (as results_csv writes them); io::InputError("<name>:<line>", ..)
/// for anything else.
std::vector<MethodRow> parse_results_csv(const std::string& text, const std::string& name);

/// summary.md: for each method, how many rows failed, and the median, 90th percentile and worst
/// (largest) of each metric over its succeeded rows; the methods whose every row met every
/// constraint are marked.
std::string summary_markdown(const CompareRun& run);

/// profiles.json: {"problems": [{"problem": P, "methods": [{"method": M, "t": [..],
/// "position": [[x, y, z], ..], "axes": [[[..], ..] × 3], "speed": [..], "angular_speed":
/// [..]}]}]}.
io::Json profiles_json(const std::vector<ProblemResult>& problems);

io::Json run_info_json(const RunInfo& info);

/// The run built from problem results (rows in problem order).
CompareRun make_run(RunInfo info, std::vector<ProblemResult> problems);

/// find_script("compare_figures.py") (reproduction.hpp: from any working directory).
std::string default_compare_figures_script();

struct WrittenComparison {
  std::string dir;
  std::vector<std::string> files;  ///< relative to dir
};

/// Writes DIR/results.csv, DIR/summary.md, DIR/run.json, DIR/profiles.json (when a problem has
/// profiles) and, with a figures script, DIR/figures/*.png (`/usr/bin/python3 SCRIPT DIR_STAGED`),
/// all or nothing (io::StagedDirectory). Throws io::IoError.
WrittenComparison write_comparison(const CompareRun& run, const std::string& dir,
                                   const std::optional<std::string>& figures_script);

}  // namespace g4motion::experiments
