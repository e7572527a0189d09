// g4motion reproduce: the reproduction package in-process (no Python: --figures is not used).
// The printed control poses of examples 1 and 3 are correct roundings of the computed ones, the
// exact derived properties meet the constraints, the Section 6 finite differences deviate in the
// expected order, bad input exits 1 / 2 and leaves nothing behind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_test_util.hpp"
#include "commands.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

using g4motion::cli::test::examples_path;
using Result = g4motion::cli::test::CommandResult;

Result run(const std::vector<std::string>& args) {
  return g4motion::cli::test::run_command(g4motion::cli::run_reproduce, args);
}

class ReproduceCommand : public g4motion::cli::test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    fs::create_directories(dir_ / "out");
  }
  std::string out_dir() const { return (dir_ / "out").string(); }
  bool out_dir_empty() const { return fs::is_empty(dir_ / "out"); }
  std::string write(const std::string& name, const std::string& text) { return write_file(name, text); }
};

// One successful run shared by the property tests (the command takes a fraction of a second).
const json& results() {
  static const json r = [] {
    // One directory per process: CTest runs the tests of this file in parallel processes.
    const fs::path dir =
        fs::temp_directory_path() / ("g4motion_reproduce_test_shared_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const Result res = run({"--examples", examples_path(), "--out", dir.string()});
    EXPECT_EQ(res.status, 0) << res.err;
    std::ifstream in(dir / "results.json");
    json j = json::parse(in);
    EXPECT_TRUE(fs::exists(dir / "report.md"));
    fs::remove_all(dir);
    return j;
  }();
  return r;
}

double vdiff(const json& a, const json& b) {
  double worst = 0;
  for (std::size_t k = 0; k < 3; ++k) worst = std::max(worst, std::abs(a[k].get<double>() - b[k].get<double>()));
  return worst;
}

TEST(Reproduce, PrintedControlPosesAreRoundingsOfComputed) {
  const json& ex = results()["examples"];
  for (const char* name : {"example1", "example3"}) {
    const json& e = ex[name];
    ASSERT_FALSE(e["printed_control_poses"].is_null()) << name;
    const json& c = e["control_poses"];
    const json& p = e["printed_control_poses"];
    ASSERT_EQ(c.size(), p.size());
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t k = 0; k < 8; ++k)
        EXPECT_LE(std::abs(c[i][k].get<double>() - p[i][k].get<double>()), 0.0005 + 1e-9)
            << name << " S" << i << " coefficient " << k;
    EXPECT_LE(e["worst_control_pose_difference"].get<double>(), 0.0005 + 1e-9);
  }
  EXPECT_TRUE(ex["example2"]["printed_control_poses"].is_null());
  EXPECT_EQ(ex["example2"]["control_poses"].size(), 5u);
}

TEST(Reproduce, ExactDerivedPropertiesMeetTheConstraints) {
  for (const auto& [name, e] : results()["examples"].items()) {
    for (const char* end : {"t0", "t1"}) {
      const json& x = e["derived"]["exact"][end];
      const json& c = e["constraints"][end];
      EXPECT_LE(vdiff(x["r"], c["r"]), 1e-9) << name << " " << end;
      EXPECT_LE(vdiff(x["v"], c["v"]), 1e-9) << name << " " << end;
      EXPECT_LE(vdiff(x["Omega"], c["Omega"]), 1e-9) << name << " " << end;
      EXPECT_LE(vdiff(x["a"], c["a"]), 1e-9) << name << " " << end;
      EXPECT_LE(std::abs(x["gamma"].get<double>() - c["gamma"].get<double>()), 1e-9) << name << " " << end;
    }
    EXPECT_LE(e["deviations_from_constraints"]["exact"]["worst_v_Omega"].get<double>(), 1e-9) << name;
    // The printed tables agree with the exact values to their 5-decimal rounding.
    EXPECT_LE(e["worst_exact_vs_printed_table"].get<double>(), 5e-6 + 1e-9) << name;
  }
}

TEST(Reproduce, FiniteDifferenceDeviationsAreOrdered) {
  for (const auto& [name, e] : results()["examples"].items()) {
    const json& d = e["deviations_from_constraints"];
    const double fb = d["forward_backward"]["worst_v_Omega"].get<double>();
    const double tp = d["three_point"]["worst_v_Omega"].get<double>();
    const double c = d["central"]["worst_v_Omega"].get<double>();
    const double x = d["exact"]["worst_v_Omega"].get<double>();
    EXPECT_GT(fb, c) << name;
    EXPECT_GT(fb, tp) << name;
    EXPECT_GT(c, x) << name;
    EXPECT_GT(fb, 1e-3) << name;  // "matched exactly" does not hold with h = 0.001
    EXPECT_LT(c, 1e-2) << name;
  }
}

TEST(Reproduce, BaselinesAndSamples) {
  for (const auto& [name, e] : results()["examples"].items()) {
    const json& c = e["comparison"];
    EXPECT_LE(c["bezier"]["worst_end_error"].get<double>(), 1e-9) << name;
    EXPECT_LE(c["bezier"]["worst_pose_error"].get<double>(), 1e-9) << name;
    EXPECT_GT(c["slerp"]["worst_end_error"].get<double>(), 1e-6) << name;
    EXPECT_GT(c["matrix"]["worst_end_error"].get<double>(), 1e-6) << name;
    EXPECT_LE(c["matrix"]["derivative_check_vs_central_fd"].get<double>(), 1e-5) << name;
    EXPECT_GT(c["bezier"]["path_length"].get<double>(), 0.0) << name;
    EXPECT_EQ(e["samples"]["t"].size(), 101u);
    for (const char* m : {"bezier", "slerp", "matrix"}) {
      EXPECT_EQ(e["samples"][m]["reference"].size(), 101u);
      ASSERT_EQ(e["samples"][m]["axes"].size(), 3u);
      for (const json& a : e["samples"][m]["axes"]) EXPECT_EQ(a.size(), 101u);
    }
    // Every path starts at the first constraint's position (all three pass through the end poses).
    for (const char* m : {"bezier", "slerp", "matrix"})
      EXPECT_LE(vdiff(e["samples"][m]["reference"][0], e["constraints"]["t0"]["r"]), 1e-9) << name << m;
  }
}

TEST_F(ReproduceCommand, MissingExamplesFileExits1AndWritesNothing) {
  const Result r = run({"--examples", (dir_ / "no-such.json").string(), "--out", out_dir()});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no-such.json"), std::string::npos) << r.err;
  EXPECT_TRUE(out_dir_empty());
}

TEST_F(ReproduceCommand, MalformedExamplesExit2NamingTheField) {
  json ex;
  {
    std::ifstream in(examples_path());
    ex = json::parse(in);
  }
  ex["examples"]["example3"]["poses"][0]["velocity"] = {1, 2};
  Result r = run({"--examples", write("bad.json", ex.dump()), "--out", out_dir()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("/examples/example3/poses/0/velocity"), std::string::npos) << r.err;
  EXPECT_TRUE(out_dir_empty());

  r = run({"--examples", write("syntax.json", "{\"examples\": "), "--out", out_dir()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(out_dir_empty());

  ex["examples"]["example3"]["poses"][0]["velocity"] = {1, 2, 3};
  ex["examples"]["example1"]["printed_control_poses"][2][5] = "x";
  r = run({"--examples", write("bad2.json", ex.dump()), "--out", out_dir()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("/examples/example1/printed_control_poses/2/5"), std::string::npos) << r.err;
  EXPECT_TRUE(out_dir_empty());

  r = run({"--examples", write("empty.json", "{\"examples\": {}}"), "--out", out_dir()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("/examples"), std::string::npos) << r.err;
  EXPECT_TRUE(out_dir_empty());
}

TEST_F(ReproduceCommand, WritesIntoANewDirectoryAndBadOptionsExit2) {
  const fs::path sub = dir_ / "new" / "dir";
  const Result r = run({"--examples", examples_path(), "--out", sub.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(sub / "results.json"));
  EXPECT_TRUE(fs::exists(sub / "report.md"));
  for (const auto& entry : fs::directory_iterator(sub))
    EXPECT_NE(entry.path().filename().string().rfind(".reproduce-staging", 0), 0u) << entry.path();
  std::ifstream in(sub / "report.md");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("What does not reproduce"), std::string::npos);
  EXPECT_NE(ss.str().find("figures/example1.png"), std::string::npos);
  EXPECT_EQ(ss.str().find("nan"), std::string::npos);

  EXPECT_EQ(run({"--bogus"}).status, 2);
  EXPECT_EQ(run({"--out"}).status, 2);
}

}  // namespace
