// g4motion compare: the comparison experiment — the motion-design methods of the
// experiments library (g4motion/experiments/compare.hpp: the registry, the metrics, the suite
// distribution, the output files) on spec files, on a seeded suite (optionally one shard of it),
// or merging shard directories.
//
//   g4motion compare SPEC.json... [--methods LIST] [--out DIR] [--figures] [--threads N]
//   g4motion compare --suite N [--seed S] [--methods LIST] [--shard K/M] [--out DIR] [--resume]
//   g4motion compare --merge DIR... --out DIR [--partial] [--figures]
//
// Writes DIR/results.csv, DIR/summary.md, DIR/run.json, DIR/profiles.json (spec runs) and, with
// --figures, DIR/figures/*.png (/usr/bin/python3 scripts/compare_figures.py, matplotlib), all or
// nothing (a staging directory renamed into place). The problems run on every core (one thread
// each, results in problem order); a progress bar goes to standard error when it is a terminal.
// A suite run journals each completed problem in DIR/.compare-partial, which --resume continues
// after a kill and the commit removes; a merge refuses an incomplete or inconsistent set of shards
// unless --partial (compare_shards.hpp).
//
// Exit status: 0 success; 1 I/O error (or Python/matplotlib missing with --figures); 2 invalid
// input (a spec, named by file and JSON pointer; a bad option, method list or --shard; merge
// directories of different runs, or missing shards without --partial; a journal of another run);
// 3 a problem on which no method met its constraints (a method that fails while another succeeds
// is a row marked failed, not an error). Nothing is written on failure (a killed suite run, or one
// that cannot write its output, leaves its journal for --resume).
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <iostream>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "command.hpp"
#include "commands.hpp"
#include "g4motion/experiments/compare.hpp"
#include "g4motion/experiments/compare_output.hpp"
#include "g4motion/experiments/compare_shards.hpp"
#include "g4motion/experiments/compare_suite.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/limits.hpp"
#include "g4motion/io/files.hpp"
#include "g4motion/io/spec.hpp"

namespace g4motion::cli {

namespace {

// The usage text, with the registered methods and their roles (fitting/methods.hpp).
std::string compare_usage() {
  using experiments::MethodRole;
  const auto holder = [](MethodRole role) {
    const experiments::Method* m = experiments::method_with(role);
    return m ? m->name : std::string("-");
  };
  // The method names, wrapped at 96 columns under the option's text.
  std::string names = "  --methods  comma-separated:";
  std::size_t line_start = 0;
  const auto& registry = experiments::method_registry();
  for (std::size_t i = 0; i < registry.size(); ++i) {
    const std::string item = registry[i].name + (i + 1 < registry.size() ? "," : "");
    if (names.size() - line_start + 1 + item.size() > 96) {
      names += "\n";
      line_start = names.size();
      names += std::string(12, ' ');
    }
    names += " " + item;
  }
  std::string expensive;
  for (const experiments::Method& m : registry)
    if (m.has(MethodRole::expensive)) expensive += (expensive.empty() ? "" : ", ") + m.name;
  names += expensive.empty() ? " (default: all)\n" : " (default: all but " + expensive + ")\n";
  return "usage: g4motion compare SPEC.json... [--methods LIST] [--out DIR] [--figures]\n"
         "       g4motion compare --suite N [--seed S] [--methods LIST] [--shard K/M] [--out DIR]\n"
         "                        [--resume]\n"
         "       g4motion compare --merge DIR... --out DIR [--partial] [--figures]\n"
         "  Run motion-design methods on the same problems and measure them with one set of metrics:\n"
         "  constraint residuals, covariant-acceleration energy (and its ratio to " +
         holder(MethodRole::reference_optimum) +
         "),\n"
         "  swept energy, max speed and angular speed, path length, distance from the " +
         holder(MethodRole::path_reference) +
         " path,\n"
         "  world/body frame-change defects, construction time, evaluation time.\n" +
         names +
    "  --suite N  N problems drawn for the seed (default 1): 2-5 poses at increasing t (gaps\n"
    "             U(0.5, 1.5)), velocity pairs at both ends and, in half of the problems with 3+\n"
    "             poses, at every interior pose; |Omega| up to 90% of Theorem 5.1's bound 2n/T;\n"
    "             a box body (sides U(0.5, 2)), steps from 0.1 to 30 body sizes, turns < 2 rad;\n"
    "             the same problems for the same seed on any machine\n"
    "  --shard K/M  only problems i (0-based) with i mod M = K-1 (K 1-based), for job arrays\n"
    "  --resume   continue the suite run killed while writing into --out (its journal\n"
    "             DIR/.compare-partial of completed problems); without a journal, run it all\n"
    "  --merge    combine the output directories of shards (or runs) into --out; refused when a\n"
    "             shard is missing or the directories are of different runs\n"
    "  --partial  merge what is there (the titles say \"partial: X of N problems\")\n"
    "  --out      output directory (default compare_results): results.csv (one row per problem\n"
    "             and method), summary.md (median, p90, worst per method), run.json,\n"
    "             profiles.json (spec runs: sampled paths and speeds), figures/ with --figures\n"
    "  --figures  also run /usr/bin/python3 scripts/compare_figures.py (matplotlib): paths,\n"
    "             body frames and speed profiles per spec, the distribution of energy ratios\n"
    "  --script   the figures script (default scripts/compare_figures.py of $G4MOTION_SOURCE_DIR,\n"
    "             of the installation (share/g4motion) or of the source tree g4motion was built from)\n"
    "  --threads  worker threads (default: the number of cores)\n"
    "exit status: 0 ok, 1 I/O error, 2 invalid input, 3 a problem no method could solve\n";
}

// A progress bar on standard error, drawn only when it is a terminal.
class Progress {
 public:
  explicit Progress(std::ostream& err) : on_(&err == &std::cerr && ::isatty(STDERR_FILENO)), err_(err) {}
  void operator()(std::size_t done, std::size_t total) const {
    if (!on_) return;
    const std::size_t width = 40, filled = total ? done * width / total : width;
    err_ << "\r[" << std::string(filled, '#') << std::string(width - filled, ' ') << "] " << done
         << "/" << total << (done == total ? "\n" : "") << std::flush;
  }

 private:
  bool on_;
  std::ostream& err_;
};

}  // namespace

int run_compare(const Args& args, std::ostream& out, std::ostream& err) {
  Command cmd("compare", compare_usage());
  std::vector<std::string> specs, merge;
  std::string methods_text, shard_text, suite_text, seed_text, out_dir = "compare_results", script;
  std::optional<std::size_t> suite;
  std::uint64_t seed = 1;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool figures = false, resume = false, partial = false;
  const std::string suite_sizes = "an integer from 1 to " +
                                  std::to_string(io::limits::kMaxSuiteProblems) +
                                  " (the limit of one suite)";
  CLI::App& app = cmd.app();
  app.add_option("SPEC.json", specs);
  app.add_option("--methods", methods_text)->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  app.add_option("--suite", suite_text)->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  app.add_option("--seed", seed_text)->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  app.add_option("--shard", shard_text)->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  app.add_option("--merge", merge)->expected(1, -1);
  app.add_option("--out", out_dir)->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  app.add_option("--script", script)->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  app.add_option("--threads", threads, "an integer of at least 1")
      ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  app.add_flag("--figures", figures);
  app.add_flag("--resume", resume);
  app.add_flag("--partial", partial);
  if (const auto status = cmd.parse(args, out, err)) return *status;
  // A run keeps its results until it writes them, and a merge holds every shard's: a suite has at
  // most limits::kMaxSuiteProblems problems (--shard splits the work, not the memory of the merge).
  if (app.count("--suite")) {
    const auto n =
        integer_in(suite_text, 1, static_cast<std::uint64_t>(io::limits::kMaxSuiteProblems));
    if (!n) return cmd.bad_value("--suite", suite_text, suite_sizes, err);
    suite = static_cast<std::size_t>(*n);
  }
  if (app.count("--seed")) {
    const auto s = integer_in(seed_text, 0, UINT64_MAX);
    if (!s) return cmd.bad_value("--seed", seed_text, "an integer from 0 to 2^64 - 1", err);
    seed = *s;
  }

  const bool merging = app.count("--merge") > 0;
  const int forms = (specs.empty() ? 0 : 1) + (suite ? 1 : 0) + (merging ? 1 : 0);
  if (forms == 0) return cmd.usage_error("give SPEC.json files, --suite N or --merge DIR...", err);
  if (forms > 1) return cmd.usage_error("SPEC.json files, --suite and --merge exclude each other", err);
  if (!suite && (app.count("--seed") || app.count("--shard") || resume))
    return cmd.usage_error("--seed, --shard and --resume go with --suite", err);
  if (!merging && partial) return cmd.usage_error("--partial goes with --merge", err);
  if (merging && app.count("--methods"))
    return cmd.usage_error("--methods does not go with --merge (the merged runs name them)", err);
  if (merging && !app.count("--out")) return cmd.usage_error("--merge needs --out DIR", err);
  if (out_dir.empty()) return cmd.usage_error("--out needs a value", err);
  if (app.count("--script") && script.empty()) return cmd.usage_error("--script needs a value", err);
  if (threads < 1)
    return cmd.bad_value("--threads", std::to_string(threads), "an integer of at least 1", err);
  if (script.empty()) script = experiments::default_compare_figures_script();
  const std::optional<std::string> figures_script =
      figures ? std::optional<std::string>(script) : std::nullopt;

  std::vector<std::string> methods = experiments::default_methods();
  experiments::Shard shard;
  try {
    if (app.count("--methods")) methods = experiments::parse_method_list(methods_text);
  } catch (const std::invalid_argument& e) {
    return cmd.usage_error(std::string("--methods: ") + e.what(), err);
  }
  try {
    if (app.count("--shard")) shard = experiments::parse_shard(shard_text);
  } catch (const std::invalid_argument& e) {
    return cmd.usage_error(e.what(), err);
  }

  experiments::CompareRun run;
  std::optional<experiments::SuiteJournal> journal;  // of a suite run
  try {
    if (merging) {
      run = experiments::merge_run_directories(merge, partial);
    } else {
      experiments::RunInfo info;
      info.methods = methods;
      info.version = experiments::program_version();
      std::vector<experiments::CompareProblem> problems;
      experiments::CompareOptions options;
      const Progress progress(err);
      std::vector<experiments::ProblemResult> results;
      if (suite) {
        info.kind = "suite";
        info.n = *suite;
        info.seed = seed;
        info.shards = {std::to_string(shard.k) + "/" + std::to_string(shard.m)};
        info.sign_rule = experiments::sign_rules_of(problems);  // the suite's: the default rule
        journal.emplace(out_dir, info, resume);
        results = experiments::run_journaled_suite(*journal, info, shard, options, threads,
                                                   std::cref(progress));
      } else {
        options.profiles = true;
        std::set<std::string> names;
        for (const std::string& path : specs) {
          const std::string name = experiments::problem_name_of_path(path);
          if (!names.insert(name).second)
            throw io::InputError("", "two specs are named '" + name + "'").under(path + ": ");
          try {
            problems.push_back(experiments::problem_from_spec(
                io::parse_spec(io::parse_spec_text(io::read_text_file(path))), name));
          } catch (const io::InputError& e) {
            return cmd.fail(e, err, path);
          }
        }
        info.sign_rule = experiments::sign_rules_of(problems);
        results =
            experiments::compare_problems(problems, methods, options, threads, std::cref(progress));
      }
      for (std::size_t i = 0; i < results.size(); ++i)
        if (!results[i].any_succeeded()) {
          std::string why;
          for (const auto& r : results[i].rows) why += "; " + r.method + ": " + r.reason;
          const std::string where = suite ? "problem " + results[i].problem : specs[i];
          err << "g4motion compare: " << where << ": no method met the constraints" << why << '\n';
          if (journal) journal->remove();
          return static_cast<int>(io::ExitStatus::unmet_constraints);
        }
      run = experiments::make_run(std::move(info), std::move(results));
    }
  } catch (const io::IoError& e) {
    return cmd.fail(e, err);
  } catch (const io::InputError& e) {
    return cmd.fail(e, err);
  }

  try {
    const experiments::WrittenComparison w = experiments::write_comparison(run, out_dir, figures_script);
    if (journal) journal->remove();  // the output is in place: the journal has done its work
    out << "g4motion compare: wrote " << w.files.size() << " files to " << w.dir << " ("
        << run.rows.size() << " rows)\n";
  } catch (const std::exception& e) {
    cmd.fail(e, err);
    return static_cast<int>(io::ExitStatus::io_error);
  }
  return 0;
}

}  // namespace g4motion::cli
