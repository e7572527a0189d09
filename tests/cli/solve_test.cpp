// g4motion solve: the paper's examples through the command, exit statuses, errors with
// JSON pointers, write-then-rename, nothing written on failure, no NaN.
#include <gtest/gtest.h>

#include <cmath>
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
  // Every angular quantity in degrees: angles and angular velocities.
  for (auto& p : s["poses"]) {
    p["angle"] = p["angle"].get<double>() * 180.0 / 3.14159265358979323846;
    if (p.contains("angular_velocity"))
      for (auto& w : p["angular_velocity"]) w = w.get<double>() * 180.0 / 3.14159265358979323846;
  }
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
      {"acceleration alone", with([](json& s) { s["poses"][0]["acceleration"] = {1, 0, 0}; }),
       "/poses/0/angular_acceleration"},
      {"accelerations without velocities", with([](json& s) {
         s["poses"][1]["acceleration"] = {1, 0, 0};
         s["poses"][1]["angular_acceleration"] = {0, 0, 1};
       }),
       "/poses/1/acceleration"},
      {"non-finite acceleration", [&] {
         json s = good;
         s["poses"][0]["acceleration"] = {1, 0, 0};
         s["poses"][0]["angular_acceleration"] = {0, 0, 1};
         std::string t = s.dump();
         const std::string key = "\"angular_acceleration\":[0,0,1]";
         return t.replace(t.find(key), key.size(), "\"angular_acceleration\":[0,0,-1e999]");
       }(), "/poses/0/angular_acceleration/2"},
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
  // B-spline: interior velocities are met (fitting/interpolation.hpp), as the sampled motion shows.
  json b = spec_of("example3");
  b.erase("degree");
  b["motion"] = "bspline";
  b["poses"][1]["velocity"] = {1, 0, 0};
  b["poses"][1]["angular_velocity"] = {0, 0, 1};
  const Result rb = solve_json(b);
  ASSERT_EQ(rb.status, 0) << rb.err;
  const std::string motion = write("bspline.motion.json", rb.out);
  const std::string t = json(b["poses"][1]["t"]).dump();
  const Result mid = g4motion::cli::test::run_command(g4motion::cli::run_sample, {motion, "--t", t, "--json"});
  ASSERT_EQ(mid.status, 0) << mid.err;
  const json at = json::parse(mid.out)[0];
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(at["velocity"][i].get<double>(), b["poses"][1]["velocity"][i].get<double>(), 1e-9) << i;
    EXPECT_NEAR(at["angular_velocity"][i].get<double>(), b["poses"][1]["angular_velocity"][i].get<double>(), 1e-9)
        << i;
  }
}

// Example 1's poses and velocities with accelerations at both ends.
json with_end_accelerations(json s) {
  s.erase("degree");
  s["poses"][0]["acceleration"] = {0.5, -1.0, 2.0};
  s["poses"][0]["angular_acceleration"] = {0.3, 0.2, -0.1};
  s["poses"][1]["acceleration"] = {-1.0, 0.0, 1.0};
  s["poses"][1]["angular_acceleration"] = {0.0, 0.5, 0.25};
  return s;
}

// |a − b| / |b| for 3-vectors given as JSON arrays.
double relative_error(const json& a, const json& b) {
  double d = 0, n = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    d += std::pow(a[i].get<double>() - b[i].get<double>(), 2);
    n += std::pow(b[i].get<double>(), 2);
  }
  return std::sqrt(d / n);
}

TEST_F(SolveCommand, EndAccelerationsAreMetInTheSampledMotion) {
  for (const char* motion : {"bezier", "bspline"}) {
    json s = with_end_accelerations(spec_of("example1"));
    s["motion"] = motion;
    const std::string out = (dir_ / (std::string(motion) + ".motion.json")).string();
    const Result r = run({write("spec.json", s.dump()), "-o", out});
    ASSERT_EQ(r.status, 0) << motion << ": " << r.err;
    std::ifstream in(out);
    const json m = json::parse(in);
    // The Bézier's default degree counts the accelerations: 2 poses + 2 velocity pairs + 2
    // acceleration pairs = 6 control poses.
    if (std::string(motion) == "bezier") {
      EXPECT_EQ(m["degree"], 5);
    }
    const Result sampled = g4motion::cli::test::run_command(g4motion::cli::run_sample, {out, "--t", "0,1", "--json"});
    ASSERT_EQ(sampled.status, 0) << sampled.err;
    const json a = json::parse(sampled.out);
    ASSERT_EQ(a.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      const json& p = s["poses"][i];
      EXPECT_LE(relative_error(a[i]["velocity"], p["velocity"]), 1e-12) << motion << " " << i;
      EXPECT_LE(relative_error(a[i]["angular_velocity"], p["angular_velocity"]), 1e-12) << motion << " " << i;
      EXPECT_LE(relative_error(a[i]["acceleration"], p["acceleration"]), 1e-9) << motion << " " << i;
      EXPECT_LE(relative_error(a[i]["angular_acceleration"], p["angular_acceleration"]), 1e-9) << motion << " " << i;
    }
  }
}

TEST_F(SolveCommand, AccelerationsThatCannotBeMetSayWhatWorks) {
  const json s = with_end_accelerations(spec_of("example1"));
  const std::string out = (dir_ / "out.json").string();
  // A degree below the count: invalid input (2) at /degree, naming the degree needed.
  json low = s;
  low["degree"] = 4;
  const Result r2 = run({write("spec.json", low.dump()), "-o", out});
  EXPECT_EQ(r2.status, 2) << r2.err;
  EXPECT_NE(r2.err.find("/degree:"), std::string::npos) << r2.err;
  EXPECT_NE(r2.err.find("(degree 5)"), std::string::npos) << r2.err;
  EXPECT_FALSE(fs::exists(out));
  // An end angular acceleration degree 5 cannot meet: unmet (3) at it, naming a degree that works.
  json hard = s;
  hard["degree"] = 5;
  hard["poses"][1]["angular_acceleration"] = {300.0, 0.0, 0.0};
  const Result r3 = run({write("spec.json", hard.dump()), "-o", out});
  EXPECT_EQ(r3.status, 3) << r3.err;
  EXPECT_NE(r3.err.find("/poses/1/angular_acceleration:"), std::string::npos) << r3.err;
  EXPECT_NE(r3.err.find("use degree"), std::string::npos) << r3.err;
  EXPECT_FALSE(fs::exists(out));
  // An interior acceleration: a Bézier meets it; a B-spline refuses it (3) at the field.
  json interior = s;
  interior["poses"].insert(interior["poses"].begin() + 1,
                           json{{"t", 0.5}, {"position", {4, 5, 6}}, {"axis", {0, 1, 0}}, {"angle", 0.5},
                                {"velocity", {8, 10, 12}}, {"angular_velocity", {0, 1, 0}},
                                {"acceleration", {0, 0, 1}}, {"angular_acceleration", {1, 0, 0}}});
  const Result rb = solve_json(interior);
  ASSERT_EQ(rb.status, 0) << rb.err;
  const std::string motion = write("interior.motion.json", rb.out);
  const Result mid = g4motion::cli::test::run_command(g4motion::cli::run_sample, {motion, "--t", "0.5", "--json"});
  ASSERT_EQ(mid.status, 0) << mid.err;
  EXPECT_LE(relative_error(json::parse(mid.out)[0]["acceleration"], json{0, 0, 1}), 1e-9) << mid.out;
  EXPECT_LE(relative_error(json::parse(mid.out)[0]["angular_acceleration"], json{1, 0, 0}), 1e-9) << mid.out;
  interior["motion"] = "bspline";
  const Result rs = run({write("spec.json", interior.dump()), "-o", out});
  EXPECT_EQ(rs.status, 3) << rs.err;
  EXPECT_NE(rs.err.find("/poses/1/acceleration:"), std::string::npos) << rs.err;
  EXPECT_FALSE(fs::exists(out));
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
