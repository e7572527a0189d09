// Suites that cannot silently lose data (compare_shards.hpp): a shard process killed (SIGKILL)
// midway and run again with --resume ends with the files of an uninterrupted run, and a merge
// refuses an incomplete or inconsistent set of shard directories unless --partial.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_test_util.hpp"
#include "commands.hpp"

extern char** environ;

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using Result = g4motion::cli::test::CommandResult;

Result run(const std::vector<std::string>& args) {
  return g4motion::cli::test::run_command(g4motion::cli::run_compare, args);
}

std::string read(const fs::path& p) { return g4motion::cli::test::read_file(p); }

std::vector<std::string> lines(const std::string& text) {
  return g4motion::cli::test::split_lines(text);
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream s(line);
  for (std::string x; std::getline(s, x, ',');) f.push_back(x);
  return f;
}

// results.csv without the timing columns (named by the header).
std::string untimed(const std::string& csv) {
  const std::vector<std::string> all = lines(csv);
  std::vector<std::size_t> timing;
  const std::vector<std::string> header = fields(all.at(0));
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == "construct_us" || header[i] == "eval_ns") timing.push_back(i);
  std::string out;
  for (const std::string& l : all) {
    const std::vector<std::string> f = fields(l);
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (std::find(timing.begin(), timing.end(), i) != timing.end()) continue;
      out += f[i];
      out += ',';
    }
    out += '\n';
  }
  return out;
}

// summary.md without the sections of the timing columns.
std::string untimed_summary(const std::string& md) {
  std::string out;
  bool skipping = false;
  for (const std::string& l : lines(md)) {
    if (l.rfind("## ", 0) == 0) skipping = l == "## construct_us" || l == "## eval_ns";
    if (!skipping) out += l + "\n";
  }
  return out;
}

// The rows of each problem in results.csv text (keyed by problem, timing columns kept).
std::map<std::string, std::string> rows_by_problem(const std::string& csv) {
  std::map<std::string, std::string> out;
  const std::vector<std::string> all = lines(csv);
  for (std::size_t i = 1; i < all.size(); ++i) out[fields(all[i]).at(0)] += all[i] + "\n";
  return out;
}

// Starts $G4MOTION_BIN compare ARGS as a child process.
pid_t spawn_compare(const std::vector<std::string>& args) {
  const char* bin = std::getenv("G4MOTION_BIN");
  std::vector<std::string> argv{bin, "compare"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c;
  for (std::string& a : argv) c.push_back(a.data());
  c.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, bin, &actions, nullptr, c.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

class CompareShards : public g4motion::cli::test::TempDirTest {};

// Shard 2/3 of a 24-problem suite with zefran_kumar (about 0.1 s a problem on one thread) is
// killed once its journal holds two whole problems; --resume computes the rest.
TEST_F(CompareShards, AKilledShardResumesToTheFilesOfAnUninterruptedRun) {
  if (std::getenv("G4MOTION_BIN") == nullptr)
    GTEST_SKIP() << "G4MOTION_BIN is not set (run through ctest)";
  const std::vector<std::string> suite{
      "--suite", "24",  "--seed",    "3", "--methods", "g4_bezier,zefran_kumar",
      "--shard", "2/3", "--threads", "1"};
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = suite;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const fs::path whole = dir_ / "whole", shard = dir_ / "shard";
  ASSERT_EQ(run(with({"--out", whole.string()})).status, 0);

  const fs::path journal = shard / ".compare-partial" / "rows.csv";
  const pid_t pid = spawn_compare(with({"--out", shard.string()}));
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::size_t journaled = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    journaled = fs::exists(journal) ? lines(read(journal)).size() : 0;
    if (journaled >= 1 + 2 * 2) break;  // the header and two problems of two rows
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the shard finished before it was killed";
  // Killed midway: no output, the journal holds some problems but not all 8 of the shard.
  EXPECT_FALSE(fs::exists(shard / "results.csv"));
  const std::string before = read(journal);
  const std::size_t done = rows_by_problem(before).size();
  EXPECT_GE(done, 2u);
  EXPECT_LT(done, 8u);
  // A record torn by the kill (a write cut short) is dropped on resume.
  std::ofstream(journal, std::ios::app) << "7,g4_bezier,0.1,0.2";

  // Without --resume the journal is not overwritten.
  const Result refused = run(with({"--out", shard.string()}));
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("holds an interrupted run"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--resume continues it"), std::string::npos) << refused.err;
  // With --resume but another seed it is refused, naming the difference.
  std::vector<std::string> other = with({"--out", shard.string(), "--resume"});
  other[3] = "4";
  const Result differs = run(other);
  EXPECT_EQ(differs.status, 2);
  EXPECT_NE(differs.err.find("seed 3 there, 4 here"), std::string::npos) << differs.err;

  const Result resumed = run(with({"--out", shard.string(), "--resume"}));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_FALSE(fs::exists(shard / ".compare-partial"));
  EXPECT_EQ(read(shard / "run.json"), read(whole / "run.json"));
  EXPECT_EQ(untimed(read(shard / "results.csv")), untimed(read(whole / "results.csv")));
  EXPECT_EQ(untimed_summary(read(shard / "summary.md")),
            untimed_summary(read(whole / "summary.md")));
  EXPECT_EQ(lines(read(shard / "results.csv")).size(), 1u + 8 * 2);
  // The journaled problems were not computed again: their rows, timing columns included, are the
  // journal's.
  const std::map<std::string, std::string> final_rows =
      rows_by_problem(read(shard / "results.csv"));
  for (const auto& [problem, rows] : rows_by_problem(before))
    EXPECT_EQ(final_rows.at(problem), rows) << problem;

  // --resume where there is no journal is a whole run.
  const fs::path fresh = dir_ / "fresh";
  ASSERT_EQ(run(with({"--out", fresh.string(), "--resume"})).status, 0);
  EXPECT_EQ(untimed(read(fresh / "results.csv")), untimed(read(whole / "results.csv")));
}

class CompareMerge : public g4motion::cli::test::TempDirTest {
 protected:
  // Shard k/4 of the 10-problem suite of seed 3 into dir_/s<k>.
  std::string shard(int k) {
    return shard_of("s" + std::to_string(k), "3", std::to_string(k) + "/4");
  }
  // Shard K/M of the 10-problem suite of `seed` into dir_/name.
  std::string shard_of(const std::string& name, const std::string& seed, const std::string& k_m) {
    const fs::path d = dir_ / name;
    const Result r = run({"--suite", "10", "--seed", seed, "--methods", "g4_bezier,screw_bezier",
                          "--shard", k_m, "--out", d.string()});
    EXPECT_EQ(r.status, 0) << r.err;
    return d.string();
  }
  Result merge(std::vector<std::string> dirs, const std::string& out, bool partial = false) {
    dirs.insert(dirs.begin(), "--merge");
    dirs.insert(dirs.end(), {"--out", (dir_ / out).string()});
    if (partial) dirs.push_back("--partial");
    return run(dirs);
  }
};

TEST_F(CompareMerge, RunJsonRecordsTheRun) {
  const json j = json::parse(read(fs::path(shard(2)) / "run.json"));
  EXPECT_EQ(j["kind"], "suite");
  EXPECT_EQ(j["n"], 10);
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["methods"], json({"g4_bezier", "screw_bezier"}));
  EXPECT_EQ(j["shards"], json({"2/4"}));
  EXPECT_EQ(j["problems"], 3);  // 1, 5, 9
  EXPECT_EQ(j["partial"], false);
  EXPECT_TRUE(j["version"].is_string() && !j["version"].get<std::string>().empty());
}

TEST_F(CompareMerge, AnIncompleteSetIsRefusedNamingTheMissingShards) {
  const std::string s1 = shard(1), s2 = shard(2), s3 = shard(3), s4 = shard(4);
  const Result r = merge({s1, s3}, "m");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("shards 2/4 and 4/4 are missing (5 of 10 problems present)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--partial"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "m"));
  const Result one = merge({s1, s2, s4}, "m");
  EXPECT_NE(one.err.find("shard 3/4 is missing (8 of 10 problems present)"), std::string::npos)
      << one.err;

  // --partial merges them and every title says so.
  ASSERT_EQ(merge({s1, s3}, "p", true).status, 0);
  const json j = json::parse(read(dir_ / "p" / "run.json"));
  EXPECT_EQ(j["partial"], true);
  EXPECT_EQ(j["problems"], 5);
  EXPECT_EQ(lines(read(dir_ / "p" / "summary.md")).at(0),
            "# g4motion compare: summary (partial: 5 of 10 problems)");
  // The partial merge with the missing shards is the whole suite again.
  ASSERT_EQ(merge({(dir_ / "p").string(), s2, s4}, "all").status, 0);
  ASSERT_EQ(merge({s1, s2, s3, s4}, "direct").status, 0);
  EXPECT_EQ(untimed(read(dir_ / "all" / "results.csv")),
            untimed(read(dir_ / "direct" / "results.csv")));
  EXPECT_EQ(json::parse(read(dir_ / "all" / "run.json"))["partial"], false);
  EXPECT_EQ(lines(read(dir_ / "all" / "summary.md")).at(0), "# g4motion compare: summary");
}

TEST_F(CompareMerge, AnInconsistentSetIsRefusedNamingWhatDiffers) {
  const std::string s1 = shard(1), s2 = shard(2);
  const auto refused = [&](const std::vector<std::string>& dirs, const std::string& what) {
    const Result r = merge(dirs, "m");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "m"));
  };
  // Another seed, another shard count, another version.
  refused({s1, shard_of("seed8", "8", "2/4")}, "a different run: seed 8 here, 3 in");
  refused({s1, shard_of("of3", "3", "2/3")}, "shard count M = 3 here (2/3), 4 in");
  json j = json::parse(read(fs::path(s2) / "run.json"));
  const std::string original = read(fs::path(s2) / "run.json");
  j["version"] = "0.0.1";
  std::ofstream(fs::path(s2) / "run.json") << j.dump();
  refused({s1, s2}, "a different run: version 0.0.1 here");
  std::ofstream(fs::path(s2) / "run.json") << original;
  // The same shard twice.
  refused({s1, s1}, "shard 1/4 is merged twice");
  // A results.csv that lost its last problem (cut at a line boundary), or a row of one.
  const std::string csv = read(fs::path(s2) / "results.csv");
  std::vector<std::string> l = lines(csv);
  std::string cut;
  for (std::size_t i = 0; i + 2 < l.size(); ++i) cut += l[i] + "\n";
  std::ofstream(fs::path(s2) / "results.csv") << cut;
  refused({s1, s2}, "2 problems, but run.json says 3");
  cut += l[l.size() - 2] + "\n";
  std::ofstream(fs::path(s2) / "results.csv") << cut;
  refused({s1, s2}, "problem 9 has rows of g4_bezier, not one of each method");
  std::ofstream(fs::path(s2) / "results.csv") << csv;
  // A directory with the journal of an interrupted run.
  fs::create_directory(fs::path(s2) / ".compare-partial");
  refused({s1, s2}, "holds an interrupted run");
}

}  // namespace
