// g4motion solve (issue 4): the paper's examples through the command, exit statuses, errors with
// JSON pointers, write-then-rename, nothing written on failure, no NaN.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/cli_test_util.hpp"
#include "commands.hpp"
#include "g4motion/io/motion_file.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

using Result = g4motion::cli::test::CommandResult;

json examples() {
  std::ifstream in(g4motion::cli::test::examples_path());
  return json::parse(in);
}

Result run(const std::vector<std::string>& args) {
  return g4motion::cli::test::run_command(g4motion::cli::run_solve, args);
}

class SolveCommand : public g4motion::cli::test::TempDirTest {
 protected:
  std::string write(const std::string& name, const std::string& text) { return write_file(name, text); }
  Result solve_text(const std::string& text) { return run({write("spec.json", text)}); }
  Result solve_json(const json& j) { return solve_text(j.dump()); }
  static json spec_of(const std::string& example) {
    json ex = examples()["examples"][example];
    return json{{"degree", ex["degree"]}, {"reference_point", ex["reference_point"]}, {"poses", ex["poses"]}};
  }
};

void expect_printed(const json& motion, const json& printed) {
  ASSERT_EQ(motion["control_poses"].size(), printed.size());
  for (std::size_t i = 0; i < printed.size(); ++i)
    for (std::size_t q = 0; q < 8; ++q)
      EXPECT_LE(std::abs(motion["control_poses"][i][q].get<double>() - printed[i][q].get<double>()), 0.0005 + 1e-9)
          << "S" << i << " coefficient " << q;
}

TEST_F(SolveCommand, PaperExamplesToFile) {
  for (const char* name : {"example1", "example3"}) {
    const std::string out = (dir_ / (std::string(name) + ".motion.json")).string();
    const Result r = run({write("spec.json", spec_of(name).dump()), "-o", out});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.out.empty());
    std::ifstream in(out);
    const json m = json::parse(in);
    EXPECT_EQ(m["motion"], "bezier");
    expect_printed(m, examples()["examples"][name]["printed_control_poses"]);
    // The file is what `g4motion sample` reads.
    EXPECT_NO_THROW(g4motion::io::make_motion(g4motion::io::parse_motion_file(m)));
    // No temporary file is left behind.
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir_)) files += e.path().string().find(".tmp.") != std::string::npos;
    EXPECT_EQ(files, 0);
  }
}

TEST_F(SolveCommand, DefaultDegreeAndStdout) {
  json s = spec_of("example3");
  s.erase("degree");
  const Result r = solve_json(s);
  ASSERT_EQ(r.status, 0) << r.err;
  const json m = json::parse(r.out);
  EXPECT_EQ(m["degree"], 4);
  expect_printed(m, examples()["examples"]["example3"]["printed_control_poses"]);
  // Degrees: 5 poses' worth of constraints, but |Ω0| = 9 needs 2n > 9: degree 5.
  s["poses"][0]["angular_velocity"] = json::array({9.0, 0.0, 0.0});
  const Result r5 = solve_json(s);
  ASSERT_EQ(r5.status, 0) << r5.err;
  EXPECT_EQ(json::parse(r5.out)["degree"], 5);
}

TEST_F(SolveCommand, DegreesUnit) {
  json s = spec_of("example3");
  for (auto& p : s["poses"]) p["angle"] = p["angle"].get<double>() * 180.0 / 3.14159265358979323846;
  s["angle_unit"] = "deg";
  const Result r = solve_json(s);
  ASSERT_EQ(r.status, 0) << r.err;
  expect_printed(json::parse(r.out), examples()["examples"]["example3"]["printed_control_poses"]);
}

TEST_F(SolveCommand, InvalidInputNamesTheField) {
  const json good = spec_of("example3");
  struct Case {
    std::string what;
    std::string text;
    std::string pointer;
  };
  auto with = [&](auto f) {
    json s = good;
    f(s);
    return s.dump();
  };
  const std::vector<Case> cases{
      {"malformed", "{\"poses\": [", "(document)"},
      {"not an object", "[1, 2]", "(document)"},
      {"unknown key", with([](json& s) { s["degre"] = 4; }), "/degre"},
      {"unknown pose key", with([](json& s) { s["poses"][0]["velocty"] = {1, 2, 3}; }), "/poses/0/velocty"},
      {"wrong type", with([](json& s) { s["poses"][1]["position"] = "here"; }), "/poses/1/position"},
      {"wrong element type", with([](json& s) { s["poses"][1]["position"][2] = "x"; }), "/poses/1/position/2"},
      {"missing number", with([](json& s) { s["poses"][2].erase("angle"); }), "/poses/2/angle"},
      {"non-finite", R"({"poses": [{"t": 0, "position": [0,0,0], "axis": [0,0,1], "angle": 1e999},
                                   {"t": 1, "position": [0,0,0], "axis": [0,0,1], "angle": 0}]})",
       "/poses/0/angle"},
      {"zero axis", with([](json& s) { s["poses"][1]["axis"] = {0, 0, 0}; }), "/poses/1/axis"},
      {"t not increasing", with([](json& s) { s["poses"][2]["t"] = 0.5; }), "/poses/2/t"},
      {"too few poses", with([](json& s) { s["poses"].erase(1); s["poses"].erase(1); }), "/poses"},
      {"degree too small", with([](json& s) { s["degree"] = 3; }), "/degree"},
      {"degree not integer", with([](json& s) { s["degree"] = 4.5; }), "/degree"},
      {"degree huge", with([](json& s) { s["degree"] = 1000000; }), "/degree"},
      {"velocity alone", with([](json& s) { s["poses"][0].erase("angular_velocity"); }), "/poses/0/angular_velocity"},
      {"bad motion", with([](json& s) { s["motion"] = "nurbs"; }), "/motion"},
      {"bad unit", with([](json& s) { s["angle_unit"] = "grad"; }), "/angle_unit"},
      // Two "velocity" entries: nlohmann would keep the last one silently.
      {"duplicate key", [&] {
         std::string t = good.dump();
         const std::string key = "\"velocity\":";
         return t.replace(t.find(key), key.size(), key + "[9,9,9]," + key);
       }(), "/poses/0/velocity"},
      {"duplicate top-level key", "{\"degree\": 5, " + good.dump().substr(1) , "/degree"},
      {"bspline without end velocity", with([](json& s) { s["motion"] = "bspline"; s.erase("degree"); s["poses"][2].erase("velocity"); s["poses"][2].erase("angular_velocity"); }), "/poses/2/velocity"},
  };
  for (const Case& c : cases) {
    const std::string out = (dir_ / "out.json").string();
    const Result r = run({write("spec.json", c.text), "-o", out});
    EXPECT_EQ(r.status, 2) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.pointer + ":"), std::string::npos) << c.what << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.what;
    EXPECT_TRUE(r.out.empty()) << c.what;
  }
  // A zero axis with a zero angle is the identity and fine.
  json s = good;
  s["poses"][1]["axis"] = {0, 0, 0};
  s["poses"][1]["angle"] = 0;
  EXPECT_EQ(solve_json(s).status, 0);
}

TEST_F(SolveCommand, InfeasibleConstraintsSayWhatWorks) {
  json s = spec_of("example1");
  s["poses"][1]["angular_velocity"] = {0, 0, 7.0};  // |Ω1| = 7 ≥ 2·3
  const std::string out = (dir_ / "out.json").string();
  std::ofstream(out) << "previous";
  const Result r = run({write("spec.json", s.dump()), "-o", out});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("/poses/1/angular_velocity"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("degree 4"), std::string::npos) << r.err;
  std::ifstream in(out);
  std::string previous;
  in >> previous;
  EXPECT_EQ(previous, "previous");  // untouched
  s.erase("degree");
  const Result ok = solve_json(s);
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(json::parse(ok.out)["degree"], 4);
  // B-spline: interior velocities are refused with a clear message (status 3).
  json b = spec_of("example3");
  b.erase("degree");
  b["motion"] = "bspline";
  b["poses"][1]["velocity"] = {1, 0, 0};
  b["poses"][1]["angular_velocity"] = {0, 0, 1};
  const Result rb = solve_json(b);
  EXPECT_EQ(rb.status, 3);
  EXPECT_NE(rb.err.find("/poses/1/velocity"), std::string::npos) << rb.err;
  EXPECT_NE(rb.err.find("interior"), std::string::npos) << rb.err;
}

TEST_F(SolveCommand, BSpline) {
  json b = spec_of("example3");
  b.erase("degree");
  b["motion"] = "bspline";
  const Result r = solve_json(b);
  ASSERT_EQ(r.status, 0) << r.err;
  const json m = json::parse(r.out);
  EXPECT_EQ(m["motion"], "bspline");
  EXPECT_EQ(m["control_poses"].size(), 5u);
  EXPECT_NO_THROW(g4motion::io::make_motion(g4motion::io::parse_motion_file(m)));
}

TEST_F(SolveCommand, IoErrorsAndUsage) {
  EXPECT_EQ(run({(dir_ / "missing.json").string()}).status, 1);
  const std::string spec = write("spec.json", spec_of("example1").dump());
  const Result r = run({spec, "-o", (dir_ / "no" / "such" / "dir" / "m.json").string()});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(run({}).status, 2);
  EXPECT_EQ(run({spec, "-o"}).status, 2);
  EXPECT_EQ(run({spec, "--frobnicate"}).status, 2);
  EXPECT_EQ(run({"--help"}).status, 0);
}

TEST_F(SolveCommand, NoNaNWhateverTheInput) {
  // Mutate the numbers of a valid spec wildly; the status is one of 0/2/3 and a successful
  // output is finite (nlohmann writes NaN/inf as null).
  std::mt19937_64 rng(17);
  const double values[] = {0.0, -0.0, 1e-300, 1e300, -1e308, 5.9999999999, 6.0, 1e-12, 1e154, -3.0};
  std::uniform_int_distribution<int> pick(0, 9);
  for (int trial = 0; trial < 150; ++trial) {
    json s = spec_of("example1");
    if (trial % 3 == 0) s.erase("degree");
    for (int m = 0; m < 3; ++m) {
      auto& p = s["poses"][static_cast<std::size_t>(rng() % 2)];
      const char* keys[] = {"position", "axis", "velocity", "angular_velocity"};
      const char* key = keys[rng() % 4];
      p[key][rng() % 3] = values[pick(rng)];
      if (rng() % 5 == 0) p["angle"] = values[pick(rng)];
    }
    const Result r = solve_json(s);
    EXPECT_TRUE(r.status == 0 || r.status == 2 || r.status == 3) << r.status << r.err;
    if (r.status == 0) {
      EXPECT_EQ(r.out.find("null"), std::string::npos) << s.dump();
      EXPECT_NO_THROW(g4motion::io::parse_motion_file(json::parse(r.out)));
    } else {
      EXPECT_TRUE(r.out.empty());
      EXPECT_FALSE(r.err.empty());
    }
  }
}

}  // namespace
