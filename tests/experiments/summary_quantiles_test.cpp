// The per-method statistics of summary.md (summary_markdown): the median and 90th percentile are
// numpy's default quantile (linear between the closest ranks, q = p (n − 1) on the sorted values),
// checked on runs of one, two, five and ten problems against values worked out by hand from that
// definition (other rank rules, such as q = p n, give other figures from five values on); rows
// that failed do not count.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "g4motion/experiments/compare_output.hpp"

namespace g4motion::experiments {
namespace {

// The run of one method "m" with energy_acc = values[i] on problem i, and a failed row whose
// energy is far larger than every value.
CompareRun run_of(const std::vector<double>& values) {
  RunInfo info;
  info.methods = {"m"};
  std::vector<ProblemResult> problems;
  for (std::size_t i = 0; i < values.size(); ++i) {
    MethodRow row;
    row.problem = std::to_string(i);
    row.method = "m";
    row.ok = true;
    row.meets_constraints = true;
    row.energy_acc = values[i];
    problems.push_back({row.problem, {row}, {}});
  }
  MethodRow failed;
  failed.problem = std::to_string(values.size());
  failed.method = "m";
  failed.reason = "refused";
  failed.energy_acc = 1e9;
  problems.push_back({failed.problem, {failed}, {}});
  return make_run(info, problems);
}

// The energy_acc table row of method "m".
std::string energy_row(const std::string& summary) {
  const std::string heading =
      "## energy_acc\n\n| method | n | median | p90 | worst |\n|---|---|---|---|---|\n";
  const std::size_t at = summary.find(heading);
  if (at == std::string::npos) return "<no energy_acc table>";
  const std::size_t begin = at + heading.size();
  return summary.substr(begin, summary.find('\n', begin) - begin);
}

TEST(SummaryQuantiles, AreLinearBetweenTheClosestRanks) {
  // 1, 2, 4, 8, 16 (given out of order): median at rank 0.5 · 4 = 2 → 4; p90 at rank 3.6 →
  // 8 + 0.6 (16 − 8) = 12.8.
  EXPECT_EQ(energy_row(summary_markdown(run_of({8, 1, 16, 4, 2}))), "| m | 5 | 4 | 12.8 | 16 |");
  // k² for k = 1..10: median at rank 4.5 → 25 + 0.5 (36 − 25) = 30.5; p90 at rank 8.1 →
  // 81 + 0.1 (100 − 81) = 82.9.
  EXPECT_EQ(energy_row(summary_markdown(run_of({49, 1, 100, 4, 81, 9, 64, 16, 36, 25}))),
            "| m | 10 | 30.5 | 82.9 | 100 |");
  // One and two values: the value itself; the mean of the two, and 10 % of the way down from the
  // larger.
  EXPECT_EQ(energy_row(summary_markdown(run_of({3}))), "| m | 1 | 3 | 3 | 3 |");
  EXPECT_EQ(energy_row(summary_markdown(run_of({2, 1}))), "| m | 2 | 1.5 | 1.9 | 2 |");
}

}  // namespace
}  // namespace g4motion::experiments
