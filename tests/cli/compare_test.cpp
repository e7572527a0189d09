// g4motion compare: the three forms (specs, --suite with --shard, --merge), the files
// it writes, exit statuses (2 invalid input with a JSON pointer, 3 a problem no method can solve),
// nothing half-written on failure, and invalid --shard / --methods.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_test_util.hpp"
#include "commands.hpp"
#include "g4motion/fitting/methods.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using Result = g4motion::cli::test::CommandResult;

// The name of registered method i (fitting/methods.hpp), and the first that claims to meet the
// constraints (the command is tested on whatever methods are registered).
std::string method(std::size_t i) { return g4motion::fitting::method_registry().at(i).name; }
std::string meeting_method() {
  for (const auto& m : g4motion::fitting::method_registry())
    if (m.claims(g4motion::fitting::MethodProperty::meets_constraints)) return m.name;
  return "";
}

Result run(const std::vector<std::string>& args) {
  return g4motion::cli::test::run_command(g4motion::cli::run_compare, args);
}

json examples() {
  std::ifstream in(g4motion::cli::test::examples_path());
  return json::parse(in);
}

std::string read(const fs::path& p) { return g4motion::cli::test::read_file(p); }

std::vector<std::string> lines(const std::string& text) {
  return g4motion::cli::test::split_lines(text);
}

// The rows of results.csv without the timing columns (construct_us, eval_ns: fields 15 and 16).
std::vector<std::string> untimed_rows(const fs::path& csv) {
  std::vector<std::string> out;
  for (const std::string& l : lines(read(csv))) {
    std::vector<std::string> f;
    std::stringstream s(l);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    if (f.size() > 16) f.erase(f.begin() + 14, f.begin() + 16);
    std::string joined;
    for (const auto& x : f) joined += x + ",";
    out.push_back(joined);
  }
  return out;
}

class CompareCommand : public g4motion::cli::test::TempDirTest {
 protected:
  std::string spec(const std::string& example) {
    const json ex = examples()["examples"][example];
    return write_file(example + ".json",
                      json{{"reference_point", ex["reference_point"]}, {"poses", ex["poses"]}}.dump());
  }
};

TEST_F(CompareCommand, SpecsWriteTheResults) {
  const fs::path out = dir_ / "out";
  const std::string first = meeting_method(), second = method(2), third = method(3);
  ASSERT_TRUE(first != second && first != third);
  const Result r = run({spec("example1"), spec("example3"), "--methods",
                        first + "," + second + "," + third, "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // no progress bar when stderr is not a terminal
  const std::vector<std::string> csv = lines(read(out / "results.csv"));
  ASSERT_EQ(csv.size(), 1u + 2 * 3);
  EXPECT_EQ(csv[0].rfind("problem,method,residual_position,residual_rotation,residual_velocity,"
                         "residual_angular_velocity,energy_acc,energy_ratio,energy_swept,max_speed,"
                         "max_angular_speed,path_length,world_frame_defect,body_frame_defect,"
                         "construct_us,eval_ns",
                         0),
            0u);
  EXPECT_EQ(csv[1].rfind("example1," + first + ",", 0), 0u);
  EXPECT_EQ(csv[6].rfind("example3," + third + ",", 0), 0u);
  const json prof = json::parse(read(out / "profiles.json"));
  EXPECT_EQ(prof["problems"].size(), 2u);
  const json info = json::parse(read(out / "run.json"));
  EXPECT_EQ(info["kind"], "specs");
  EXPECT_EQ(info["sign_rule"], "least_energy");  // neither spec sets one: the comparison's default
  EXPECT_NE(read(out / "summary.md").find("| " + first + " | 2 | 0 | **✓** |"),
            std::string::npos);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_FALSE(e.path().filename().string().starts_with(".compare-staging-"));
}

TEST_F(CompareCommand, InvalidInputIsStatus2AndWritesNothing) {
  const fs::path out = dir_ / "out";
  json bad = json::parse(read(spec("example1")));
  bad["poses"][1]["axis"] = {0, 0, 0};
  const std::string bad_path = write_file("bad.json", bad.dump());
  Result r = run({spec("example1"), bad_path, "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.json: /poses/1/axis"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // A bad body is pointed at too.
  bad = json::parse(read(spec("example1")));
  bad["body"] = {{"mass", -1}};
  r = run({write_file("body.json", bad.dump()), "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/body/mass"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // A body key given twice.
  bad = json::parse(read(spec("example1")));
  bad["body"] = {{"mass", 2}};
  std::string text = bad.dump();
  text.insert(text.find("\"mass\""), "\"mass\":1,");
  r = run({write_file("twice.json", text), "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("twice.json: /body/mass: duplicate key"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // Usage errors.
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {},
           {"--suite", "4", "--shard", "0/3"},
           {"--suite", "4", "--shard", "4/3"},
           {"--suite", "4", "--shard", "x"},
           {spec("example1"), "--shard", "1/2"},
           {"--suite", "4", "--methods", method(0) + ",nonsense"},
           {"--suite", "0"},
           {"--suite", "1000001"},  // limits::kMaxSuiteProblems
           {spec("example1"), "--suite", "3"},
           {"--merge", out.string()},
           {"--suite", "3", "--bogus"}}) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--out", out.string()});
    if (args.size() == 2 && args[0] == "--merge") a = args;
    const Result u = run(a);
    EXPECT_EQ(u.status, 2) << a.front() << " " << u.err;
    EXPECT_NE(u.err.find("see 'g4motion compare --help'"), std::string::npos) << u.err;
    EXPECT_EQ(u.err.find("usage:"), std::string::npos) << u.err;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run({"--help"}).status, 0);
}

TEST_F(CompareCommand, NoMethodMeetsTheConstraintsIsStatus3) {
  // An end angular velocity no B-spline on these parameters meets (|Omega| >= 2d/(knot interval)
  // for every degree its three poses allow), and only the B-spline: status 3, nothing written.
  json s = json::parse(read(spec("example3")));
  s["poses"][0]["angular_velocity"] = {0, 0, 40};
  const std::string path = write_file("fast_start.json", s.dump());
  const fs::path out = dir_ / "out";
  Result r = run({path, "--methods", "g4_bspline", "--out", out.string()});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("no method met the constraints"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // With another method that succeeds it is a row marked failed.
  r = run({path, "--methods", "g4_bspline,g4_bezier", "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> csv = lines(read(out / "results.csv"));
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_NE(csv[1].find(",failed,"), std::string::npos) << csv[1];
  EXPECT_NE(csv[2].find(",ok,"), std::string::npos) << csv[2];
}

TEST_F(CompareCommand, ShardsMergeIntoTheUnshardedRun) {
  const std::string methods = method(0) + "," + method(3) + "," + method(4);
  const fs::path whole = dir_ / "whole";
  ASSERT_EQ(run({"--suite", "7", "--seed", "11", "--methods", methods, "--out", whole.string()}).status, 0);
  std::vector<std::string> merge{"--merge"};
  for (int k = 1; k <= 3; ++k) {
    const fs::path d = dir_ / ("shard" + std::to_string(k));
    const Result r = run({"--suite", "7", "--seed", "11", "--methods", methods, "--shard",
                          std::to_string(k) + "/3", "--out", d.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    merge.push_back(d.string());
  }
  const fs::path merged = dir_ / "merged";
  merge.insert(merge.end(), {"--out", merged.string()});
  const Result m = run(merge);
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(untimed_rows(merged / "results.csv"), untimed_rows(whole / "results.csv"));
  EXPECT_EQ(untimed_rows(whole / "results.csv").size(), 1u + 7 * 3);
  EXPECT_EQ(json::parse(read(merged / "run.json"))["shards"], json({"1/3", "2/3", "3/3"}));
  // Different seeds do not merge (status 2, nothing written).
  const fs::path other = dir_ / "other";
  ASSERT_EQ(run({"--suite", "3", "--seed", "12", "--methods", methods, "--out", other.string()}).status, 0);
  const fs::path bad = dir_ / "bad";
  const Result b = run({"--merge", whole.string(), other.string(), "--out", bad.string()});
  EXPECT_EQ(b.status, 2) << b.err;
  EXPECT_FALSE(fs::exists(bad));
  // A run.json with a key given twice is refused, naming it.
  {
    const std::string original = read(other / "run.json");
    std::string run_json = original;
    run_json.insert(1, "\"seed\": 12, ");
    std::ofstream(other / "run.json") << run_json;
    const Result d = run({"--merge", whole.string(), other.string(), "--out", bad.string()});
    EXPECT_EQ(d.status, 2) << d.err;
    EXPECT_NE(d.err.find("/seed: duplicate key"), std::string::npos) << d.err;
    EXPECT_FALSE(fs::exists(bad));
    std::ofstream(other / "run.json") << original;
    ASSERT_EQ(run({"--merge", other.string(), "--out", bad.string()}).status, 0);
    fs::remove_all(bad);
  }
  // A results.csv over the limit of limits::kMaxResultsCsvBytes (1 GiB) is refused before it is
  // read (a sparse file: nothing is written).
  {
    fs::resize_file(other / "results.csv", (std::uintmax_t{1} << 30) + 1);
    const Result big = run({"--merge", other.string(), "--out", bad.string()});
    EXPECT_EQ(big.status, 2) << big.err;
    EXPECT_NE(big.err.find("more than the limit of 1024 MiB"), std::string::npos) << big.err;
    EXPECT_FALSE(fs::exists(bad));
  }
  // A missing directory is an I/O error.
  EXPECT_EQ(run({"--merge", (dir_ / "missing").string(), "--out", bad.string()}).status, 1);
  EXPECT_FALSE(fs::exists(bad));
}

TEST_F(CompareCommand, Figures) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "no matplotlib";
  const fs::path out = dir_ / "out";
  const std::string script = g4motion::cli::test::source_dir() + "/scripts/compare_figures.py";
  const Result r = run({spec("example2"), "--methods", method(0) + "," + method(4), "--figures",
                        "--script", script, "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(fs::file_size(out / "figures" / "example2.png"), 1000u);
  EXPECT_GT(fs::file_size(out / "figures" / "energy_ratios.png"), 1000u);
  // A missing script: status 1, nothing written.
  const fs::path none = dir_ / "none";
  EXPECT_EQ(run({spec("example2"), "--figures", "--script", "/nonexistent.py", "--out", none.string()}).status, 1);
  EXPECT_FALSE(fs::exists(none));
}

}  // namespace
